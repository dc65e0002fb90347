//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// Resolves vtkTextureSliceVolumeMapper's float accumulation into premultiplied RGBA: written to
// the float result target and blended once into VTK's framebuffer (ONE, ONE_MINUS_SRC_ALPHA).
in vec2 texCoord;

uniform sampler2D accumulation;
uniform sampler1D transferFunction;
uniform int blendMode;       // 0 composite, 1 mip, 2 minip, 3 additive, 4 average
uniform vec2 valueToTable;

void main()
{
  vec4 acc = texture(accumulation, texCoord);
  if (blendMode == 0)
  {
    gl_FragData[0] = acc;
  }
  else if (blendMode == 1 || blendMode == 2)
  {
    if (acc.a <= 0.0)
    {
      discard; // no slice covered this pixel
    }
    float v = blendMode == 1 ? acc.r : -acc.r;
    vec4 c = texture(transferFunction, v * valueToTable.x + valueToTable.y);
    gl_FragData[0] = c; // premultiplied colour and opacity of the extreme value, uncorrected
  }
  else if (blendMode == 3)
  {
    if (acc.a <= 0.0)
    {
      discard;
    }
    float v = clamp(acc.r, 0.0, 1.0);
    gl_FragData[0] = vec4(v, v, v, 1.0);
  }
  else
  {
    if (acc.g <= 0.0)
    {
      discard;
    }
    float v = clamp(acc.r / acc.g, 0.0, 1.0);
    gl_FragData[0] = vec4(v, v, v, 1.0);
  }
}
