//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec
// The mapper defines LAMINA_BLEND (the blend mode's code) here, and LAMINA_TWO_STACKS when the
// axis-aligned mode mixes two stacks.
//LAMINA::Defines

// Resolves vtkTextureSliceVolumeMapper's float accumulation into premultiplied RGBA: written to
// the float result target and blended once into VTK's framebuffer (ONE, ONE_MINUS_SRC_ALPHA).
// The axis-aligned mode near a stack switch accumulates two stacks; their pictures are mixed here,
// (1 - w) first + w second, so the image is continuous where the major axis changes.
in vec2 texCoord;

uniform sampler2D accumulation;
#ifdef LAMINA_TWO_STACKS
uniform sampler2D accumulation2; // the second stack's
uniform float secondWeight;
#endif
uniform sampler1D transferFunction;
const int blendMode = LAMINA_BLEND; // 0 composite, 1 mip, 2 minip, 3 average, 4 additive
uniform vec2 valueToTable;

// One accumulation's premultiplied picture; a pixel no slice covered is transparent.
vec4 resolve(vec4 acc)
{
  if (blendMode == 0)
  {
    return acc;
  }
  if (blendMode == 1 || blendMode == 2)
  {
    if (acc.a <= 0.0)
    {
      return vec4(0.0);
    }
    float v = blendMode == 1 ? acc.r : -acc.r;
    // premultiplied colour and opacity of the extreme value, uncorrected
    return texture(transferFunction, v * valueToTable.x + valueToTable.y);
  }
  if (blendMode == 4)
  {
    if (acc.a <= 0.0)
    {
      return vec4(0.0);
    }
    float v = clamp(acc.r, 0.0, 1.0);
    return vec4(v, v, v, 1.0);
  }
  if (acc.g <= 0.0)
  {
    return vec4(0.0);
  }
  float v = clamp(acc.r / acc.g, 0.0, 1.0);
  return vec4(v, v, v, 1.0);
}

void main()
{
  vec4 c = resolve(texture(accumulation, texCoord));
#ifdef LAMINA_TWO_STACKS
  c = mix(c, resolve(texture(accumulation2, texCoord)), secondWeight);
#endif
  if (c == vec4(0.0))
  {
    discard; // nothing here: VTK's framebuffer keeps its pixel
  }
  gl_FragData[0] = c;
}
