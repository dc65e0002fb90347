//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// One depth-peeling pass over the region of interest's boundary, for vtkTextureSliceVolumeMapper:
// the nearest crossing behind the previous pass's (depth clamping keeps the crossings in front
// of the near plane), as its offset along the slice normal (from the volume centre). The depth
// is the crossing's view distance mapped over the region's range, written by the shader so that
// crossings before the near plane sort too.
in vec3 positionMC;

uniform sampler2D previousDepth; // the last pass's depths (unused in the first pass)
uniform int firstLayer;
uniform vec3 sliceNormalWC;
uniform vec3 eyeWC;           // camera position relative to the volume centre
uniform vec3 viewDirectionWC; // direction of projection
uniform vec2 depthMap;        // depth = (view distance - x) * y

void main()
{
  float depth = clamp((dot(positionMC - eyeWC, viewDirectionWC) - depthMap.x) * depthMap.y, 0.0, 1.0);
  if (firstLayer == 0 && depth <= texelFetch(previousDepth, ivec2(gl_FragCoord.xy), 0).r)
  {
    discard; // peeled before
  }
  gl_FragDepth = depth;
  gl_FragData[0] = vec4(dot(positionMC, sliceNormalWC));
}
