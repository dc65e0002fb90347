//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// Each pixel's chord through the volume, once per frame, for vtkTextureSliceVolumeMapper: the
// part of the pixel's ray inside the kept box (cropping), on the kept side of every clipping
// plane, beyond the near plane and in front of opaque geometry, as offsets along the slice
// normal (from the volume centre). Output: (lowest offset, highest offset, cosine of the ray
// with the normal, 1) or (0, 0, cosine, 0) where the ray misses.
// The mapper defines LAMINA_SCENE_DEPTH here when opaque geometry's depth stops the chords, and
// LAMINA_PEELING under VTK's dual depth peeling (a program without what a frame does not use).
//LAMINA::Defines
in vec2 texCoord; // [0,1]^2 over the viewport

#ifdef LAMINA_SCENE_DEPTH
uniform sampler2D sceneDepth;
#endif
uniform vec2 depthTerms;        // z_ndc of a view distance s: see main()
uniform vec3 sliceNormalWC;
uniform vec3 eyeWC;             // camera position relative to the volume centre
uniform vec3 viewDirectionWC;   // direction of projection
uniform int parallelProjection;
uniform float nearDistance;     // the camera's clipping range
uniform float farDistance;
uniform vec3 directionToBox0;   // rows of the map from world directions to box coordinates
uniform vec3 directionToBox1;
uniform vec3 directionToBox2;
uniform vec3 boxOfOrigin;       // box coordinates of the model origin (the volume centre)
uniform vec3 boxLow;            // the kept box (cropping) in box coordinates
uniform vec3 boxHigh;
// Clipping planes (model coordinates): dot(xyz, x) + w >= 0 kept; their count compiled in.
const int numberOfClipPlanes = LAMINA_CLIP_PLANES;
uniform vec4 clipPlanes[8];

#ifdef LAMINA_PEELING
// VTK's dual depth peeling with volumes (translucent geometry in the scene): the part of the ray
// this call draws, from the pass's textures (bound by vtkDualDepthPeelingPass::
// SetShaderParameters): window depths, half-open [z0, z1), so the calls tile every ray.
uniform int ddpStage;   // 0 no peeling, 1 initializing depth, 2 peeling, 3 alpha blending
uniform int ddpSegment; // 0 the front segment, 1 the back one
uniform sampler2D outerDepthTex; // (-near, far) window depths, -1 where empty
uniform sampler2D innerDepthTex;
uniform sampler2D opaqueDepthTex;
uniform sampler2D depthRangeTex;

// This call's segment of the pixel's ray in window depth; false where it has none.
bool peelSegment(out float z0, out float z1)
{
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  z0 = 0.0;
  z1 = 1.0;
  if (ddpStage == 3)
  {
    vec2 d = texelFetch(depthRangeTex, pixel, 0).xy;
    z0 = -d.x;
    z1 = d.y;
    return d.x != -1.0;
  }
  vec2 o = texelFetch(outerDepthTex, pixel, 0).xy;
  vec2 i = texelFetch(innerDepthTex, pixel, 0).xy;
  if (ddpStage == 1)
  {
    if (i.x != -1.0)
    {
      // Translucent geometry here: in front of its nearest layer, behind its farthest.
      if (ddpSegment == 0)
      {
        z1 = -i.x;
      }
      else
      {
        z0 = i.y;
        z1 = o.y >= 0.0 ? o.y : 1.0;
      }
      return true;
    }
    // No translucent geometry: all of the ray up to opaque geometry, as the back segment.
    z1 = i.y >= 0.0 ? i.y : 1.0;
    return ddpSegment == 1;
  }
  // Peeling: between the layers peeled now (outer) and the next ones (inner).
  if (o.x == -1.0)
  {
    return false;
  }
  float fs = -o.x, fe = -i.x, bs = i.y, be = o.y;
  bool back = true;
  if (i.x == -1.0)
  {
    fe = o.y;
    back = false;
  }
  float opaque = texelFetch(opaqueDepthTex, pixel, 0).x;
  if (fe >= opaque)
  {
    fe = opaque;
    back = false;
  }
  if (ddpSegment == 0)
  {
    z0 = fs;
    z1 = fe;
    return !(back && fs == bs && fe == be);
  }
  z0 = bs;
  z1 = be;
  return back;
}
#endif

//LAMINA::PixelRay

// The view distance of window depth `depth`: z_ndc = (A s + B) / s for perspective, A s + B for
// parallel, with A, B from the projection (s = -Z_view).
float viewDistance(float depth)
{
  float z = 2.0 * depth - 1.0;
  return parallelProjection != 0 ? (z - depthTerms.y) / depthTerms.x
                                 : depthTerms.y / (z - depthTerms.x);
}

vec3 toBox(vec3 direction)
{
  return vec3(dot(directionToBox0, direction), dot(directionToBox1, direction),
    dot(directionToBox2, direction));
}

void main()
{
  // The pixel's ray; t below is the distance along it, near <= s <= far.
  vec3 origin;
  vec3 step;
  pixelRayAt(2.0 * texCoord - 1.0, origin, step);
  float stepLength = length(step);
  vec3 ray = step / stepLength;
  float cosine = dot(ray, sliceNormalWC);
  // t: distance along the ray from its origin.
  vec2 t = vec2(nearDistance, farDistance) * stepLength;

  vec3 p = toBox(origin) + boxOfOrigin;
  vec3 r = toBox(ray);
  for (int i = 0; i < 3; ++i)
  {
    if (abs(r[i]) > 1e-12)
    {
      float ta = (boxLow[i] - p[i]) / r[i];
      float tb = (boxHigh[i] - p[i]) / r[i];
      t = vec2(max(t.x, min(ta, tb)), min(t.y, max(ta, tb)));
    }
    else if (p[i] < boxLow[i] || p[i] > boxHigh[i])
    {
      t = vec2(1.0, -1.0);
    }
  }
  for (int i = 0; i < numberOfClipPlanes; ++i)
  {
    float rate = dot(clipPlanes[i].xyz, ray);
    float side = dot(clipPlanes[i].xyz, origin) + clipPlanes[i].w;
    if (rate > 1e-12)
    {
      t.x = max(t.x, -side / rate);
    }
    else if (rate < -1e-12)
    {
      t.y = min(t.y, -side / rate);
    }
    else if (side < 0.0)
    {
      t = vec2(1.0, -1.0);
    }
  }
#ifdef LAMINA_PEELING
  {
    float z0, z1;
    if (!peelSegment(z0, z1) || !(z0 < z1))
    {
      t = vec2(1.0, -1.0);
    }
    else
    {
      t.x = max(t.x, viewDistance(z0) * stepLength);
      t.y = min(t.y, viewDistance(z1) * stepLength);
    }
  }
#endif
#ifdef LAMINA_SCENE_DEPTH
  {
    float depth = texelFetch(sceneDepth, ivec2(gl_FragCoord.xy), 0).r;
    if (depth < 1.0)
    {
      t.y = min(t.y, viewDistance(depth) * stepLength);
    }
  }
#endif
  if (t.x < t.y)
  {
    float d = dot(origin, sliceNormalWC);
    float dA = d + t.x * cosine;
    float dB = d + t.y * cosine;
    gl_FragData[0] = vec4(min(dA, dB), max(dA, dB), cosine, 1.0);
  }
  else
  {
    gl_FragData[0] = vec4(0.0, 0.0, cosine, 0.0);
  }
}
