//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// Early termination for vtkTextureSliceVolumeMapper's front-to-back compositing: every pixel
// whose accumulated opacity has reached the threshold (EarlyTerminationOpacity) gets depth 0 in
// the termination depth target; the slices, drawn at depth 0.5 with GL_LESS, are then
// rejected there before their fragment shader runs. What is not drawn behind such a pixel would
// have changed it by at most 1 - threshold.
in vec2 texCoord;

uniform sampler2D accumulation;
uniform float threshold;

void main()
{
  if (texture(accumulation, texCoord).a < threshold)
  {
    discard;
  }
  gl_FragDepth = 0.0;
  gl_FragData[0] = vec4(0.0);
}
