//VTK::System::Dec
// VTK declares the fragment outputs here and turns gl_FragData[i] into them.
//VTK::Output::Dec

// vtkTextureSliceVolumeMapper's output to VTK's dual depth peeling (translucent geometry in the
// scene): the call's segments of each ray, composited by the mapper into float targets
// (premultiplied), written the way vtkDualDepthPeelingPass expects them. Initializing depth:
// target 0 the back segment, target 1 the front one. Peeling: target 0 the back segment, target
// 1 the front one under the front accumulated so far (lastFrontColorTex). Alpha blending: target
// 0 the segment, blended OVER by the pass.
in vec2 texCoord;

uniform sampler2D segment0;          // the front segment (alpha blending: the only one)
uniform sampler2D segment1;          // the back segment
uniform sampler2D lastFrontColorTex; // peeling: the front so far (bound by the pass)
uniform int ddpStage;                // 1 initializing depth, 2 peeling, 3 alpha blending

void main()
{
  vec4 front = texture(segment0, texCoord); // nearest: one texel a pixel
  if (ddpStage == 3)
  {
    gl_FragData[0] = front;
    return;
  }
  gl_FragData[0] = texture(segment1, texCoord);
  if (ddpStage == 2)
  {
    vec4 last = texelFetch(lastFrontColorTex, ivec2(gl_FragCoord.xy), 0);
    gl_FragData[1] =
      vec4((1.0 - last.a) * front.rgb + last.rgb, 1.0 - (1.0 - last.a) * (1.0 - front.a));
  }
  else
  {
    gl_FragData[1] = front;
  }
}
