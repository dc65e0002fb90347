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
uniform vec3 viewToWorld0;      // rows of the camera's rotation, view -> world directions
uniform vec3 viewToWorld1;
uniform vec3 viewToWorld2;
uniform vec4 projectionX;       // the projection's first row (P00, P01, P02, P03)
uniform vec4 projectionY;       // (P11, P12, P13, unused)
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

vec3 toWorld(vec3 v)
{
  return vec3(dot(viewToWorld0, v), dot(viewToWorld1, v), dot(viewToWorld2, v));
}

vec3 toBox(vec3 direction)
{
  return vec3(dot(directionToBox0, direction), dot(directionToBox1, direction),
    dot(directionToBox2, direction));
}

void main()
{
  // The pixel's ray from the camera's own terms (no inverse projection: with a near plane very
  // close to the eye and a far one very far, unprojecting loses float precision): in view
  // coordinates a point of the ray is (X, Y, -s) (perspective, through the eye) or (X, Y, 0) +
  // s (0, 0, -1) (parallel), s the distance along the view direction, near <= s <= far.
  vec2 ndc = 2.0 * texCoord - 1.0;
  vec3 origin;
  vec3 step;
  if (parallelProjection != 0)
  {
    float Y = (ndc.y - projectionY.z) / projectionY.x;
    float X = (ndc.x - projectionX.w - projectionX.y * Y) / projectionX.x;
    origin = eyeWC + toWorld(vec3(X, Y, 0.0));
    step = viewDirectionWC;
  }
  else
  {
    float Y = (ndc.y + projectionY.y) / projectionY.x;
    float X = (ndc.x + projectionX.z - projectionX.y * Y) / projectionX.x;
    origin = eyeWC;
    step = toWorld(vec3(X, Y, -1.0));
  }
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
