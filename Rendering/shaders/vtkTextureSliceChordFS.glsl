//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// Each pixel's chord through the volume, once per frame, for vtkTextureSliceVolumeMapper: the
// part of the pixel's ray inside the kept box (cropping), on the kept side of every clipping
// plane, beyond the near plane and in front of opaque geometry, as offsets along the slice
// normal (from the volume centre). Output: (lowest offset, highest offset, cosine of the ray
// with the normal, 1) or (0, 0, cosine, 0) where the ray misses.
in vec2 texCoord; // [0,1]^2 over the viewport

uniform sampler2D sceneDepth;
uniform int useSceneDepth;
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
uniform int numberOfClipPlanes; // clipping planes (model coordinates): dot(xyz, x) + w >= 0 kept
uniform vec4 clipPlanes[8];

//LAMINA::PixelRay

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
  if (useSceneDepth != 0)
  {
    float depth = texelFetch(sceneDepth, ivec2(gl_FragCoord.xy), 0).r;
    if (depth < 1.0)
    {
      // The view distance of that depth: z_ndc = (A s + B) / s for perspective, A s + B for
      // parallel, with A, B from the projection (s = -Z_view).
      float z = 2.0 * depth - 1.0;
      float s = parallelProjection != 0 ? (z - depthTerms.y) / depthTerms.x
                                        : depthTerms.y / (z - depthTerms.x);
      t.y = min(t.y, s * stepLength);
    }
  }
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
