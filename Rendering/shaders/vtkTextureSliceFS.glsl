//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// One slab of the emission-absorption integral per slice, post-classified, for
// vtkTextureSliceVolumeMapper. Blended back to front into a float target.
//   composite: premultiplied OVER (glBlendFunc ONE, ONE_MINUS_SRC_ALPHA);
//   mip/minip: the scalar (negated for minip) in .r, coverage in .a, glBlendEquation MAX;
//   additive:  alpha * normalized scalar * segment / unit distance in .r, coverage in .a, summed;
//   average:   (alpha * normalized scalar * segment, segment) summed in .r and .g.
//
// The slices are cut from the volume box grown by one slice spacing, so that every slab that
// touches a pixel's chord has a fragment there; each fragment's slab, the half-way planes to
// its neighbours, is clamped to the pixel's exact chord (box, cropping, clipping planes, near
// plane, opaque geometry). The clamped slabs tile every chord exactly.
in vec3 texCoord;
in vec3 positionMC;
in vec3 boxPosition;            // this fragment in box coordinates ([0,1]^3 is the volume)

uniform sampler3D volumeTexture;
uniform sampler1D transferFunction;
uniform sampler2D sceneDepth;

uniform int blendMode;          // 0 composite, 1 mip, 2 minip, 3 additive, 4 average
uniform vec2 valueToTable;      // table coordinate = texel * x + y
uniform vec2 valueToUnit;       // normalized scalar (0..1 over the data range) = texel * x + y
uniform vec2 averageRange;      // average mode: normalized scalar range that counts
uniform vec3 eyeWC;             // camera position relative to the volume centre
uniform vec3 viewDirectionWC;   // direction of projection
uniform int parallelProjection;
uniform vec3 sliceNormalWC;     // unit normal of the slice planes (towards the camera)
uniform float sliceSpacing;     // world distance between slice planes
uniform float unitDistance;     // ScalarOpacityUnitDistance
uniform float nearPlane;        // offset of the camera's near plane along the normal
uniform int useSceneDepth;
uniform mat4 DCMCMatrix;        // clip -> model (the inverse of the vertex shader's matrix)
uniform vec2 viewportSize;
uniform vec3 directionToBox0;   // rows of the map from world directions to box coordinates
uniform vec3 directionToBox1;
uniform vec3 directionToBox2;
uniform vec3 texScale;          // box coordinates -> texture coordinates
uniform vec3 boxLow;            // the kept box (cropping) in box coordinates
uniform vec3 boxHigh;
uniform int numberOfClipPlanes; // clipping planes (model coordinates): dot(xyz, x) + w >= 0 kept
uniform vec4 clipPlanes[8];

const int extremeSamples = 8;   // samples per slab for mip/minip

// 1 - (1 - a)^e without the cancellation of the direct formula for faint samples.
float correctOpacity(float a, float e)
{
  if (a >= 1.0)
  {
    return 1.0;
  }
  float x = e * (a < 1e-3 ? -a * (1.0 + a * (0.5 + a / 3.0)) : log(1.0 - a)); // e * log(1 - a)
  return x > -1e-3 ? -x * (1.0 + x * (0.5 + x / 6.0)) : 1.0 - exp(x);
}

vec3 toBox(vec3 direction)
{
  return vec3(dot(directionToBox0, direction), dot(directionToBox1, direction),
    dot(directionToBox2, direction));
}

// The part of this pixel's ray (positionMC + t * ray) inside the kept box, on the kept side of
// every clipping plane and in front of the near plane, as an interval of t.
vec2 rayInterval(vec3 ray)
{
  vec3 r = toBox(ray);
  vec2 t = vec2(-1e30, 1e30);
  for (int i = 0; i < 3; ++i)
  {
    if (abs(r[i]) > 1e-12)
    {
      float ta = (boxLow[i] - boxPosition[i]) / r[i];
      float tb = (boxHigh[i] - boxPosition[i]) / r[i];
      t = vec2(max(t.x, min(ta, tb)), min(t.y, max(ta, tb)));
    }
    else if (boxPosition[i] < boxLow[i] || boxPosition[i] > boxHigh[i])
    {
      t = vec2(1.0, -1.0); // parallel to this slab of the box and outside it
    }
  }
  for (int i = 0; i < numberOfClipPlanes; ++i)
  {
    float rate = dot(clipPlanes[i].xyz, ray);
    float here = dot(clipPlanes[i].xyz, positionMC) + clipPlanes[i].w;
    if (rate > 1e-12)
    {
      t.x = max(t.x, -here / rate);
    }
    else if (rate < -1e-12)
    {
      t.y = min(t.y, -here / rate);
    }
    else if (here < 0.0)
    {
      t = vec2(1.0, -1.0);
    }
  }
  float toward = dot(ray, viewDirectionWC);
  if (toward > 1e-6)
  {
    float nearDistance = dot(eyeWC, sliceNormalWC) - nearPlane;
    t.x = max(t.x, (nearDistance - dot(positionMC - eyeWC, viewDirectionWC)) / toward);
  }
  if (useSceneDepth != 0)
  {
    // Opaque geometry ends the chord where the ray meets it.
    float depth = texelFetch(sceneDepth, ivec2(gl_FragCoord.xy), 0).r;
    if (depth < 1.0)
    {
      vec4 ndc = vec4(2.0 * gl_FragCoord.xy / viewportSize - 1.0, 2.0 * depth - 1.0, 1.0);
      vec4 hit = DCMCMatrix * ndc;
      t.y = min(t.y, dot(hit.xyz / hit.w - positionMC, ray));
    }
  }
  return t;
}

void main()
{
  vec3 ray = parallelProjection != 0 ? viewDirectionWC : normalize(positionMC - eyeWC);
  float cosine = dot(ray, sliceNormalWC); // < 0: the ray goes against the normal
  float d = dot(positionMC, sliceNormalWC);
  vec2 t = rayInterval(ray);
  if (!(t.x < t.y))
  {
    discard; // the ray misses the volume here, or geometry hides it
  }
  // The chord along the normal, and this slice's slab clamped to it. The front-most slice a
  // ray meets before the near plane stands for the rest of the chord up to the near plane
  // (the slice beyond it cannot be drawn).
  float dA = d + t.x * cosine;
  float dB = d + t.y * cosine;
  float dLow = min(dA, dB);
  float dHigh = max(dA, dB);
  float lower = max(d - 0.5 * sliceSpacing, dLow);
  float upper = d + sliceSpacing >= nearPlane ? dHigh : min(d + 0.5 * sliceSpacing, dHigh);
  if (!(lower < upper))
  {
    discard;
  }
  float absCosine = max(abs(cosine), 1e-6);
  float segment = (upper - lower) / absCosine;

  // The sample: at the fragment when it lies inside the chord, else at the chord's nearest end
  // (the slice is outside the volume there: its slab only reaches in).
  float tUpper = (upper - d) / cosine;
  float tLower = (lower - d) / cosine;
  float tHere = clamp(0.0, min(tUpper, tLower), max(tUpper, tLower));
  vec3 texStep = texScale * toBox(ray);
  float v = texture(volumeTexture, texCoord + texStep * tHere).r;

  if (blendMode == 1 || blendMode == 2)
  {
    // The extreme along the slab, from several samples across it.
    float sign = blendMode == 1 ? 1.0 : -1.0;
    float best = -1e30;
    for (int i = 0; i < extremeSamples; ++i)
    {
      float s = texture(volumeTexture,
        texCoord + texStep * mix(tUpper, tLower, (float(i) + 0.5) / float(extremeSamples))).r;
      if (!(isnan(s) || isinf(s)))
      {
        best = max(best, sign * s);
      }
    }
    if (best <= -1e30)
    {
      discard;
    }
    gl_FragData[0] = vec4(best, 0.0, 0.0, 1.0);
    return;
  }
  if (isnan(v) || isinf(v))
  {
    discard; // non-finite voxels are transparent
  }
  vec4 c = texture(transferFunction, v * valueToTable.x + valueToTable.y);

  if (blendMode == 0)
  {
    float e = segment / unitDistance;
    float a = correctOpacity(c.a, e);
    // The table holds premultiplied colour for the unit distance: rescale it to the new alpha.
    float ratio = c.a > 1e-7 ? a / c.a : e;
    gl_FragData[0] = vec4(c.rgb * ratio, a);
  }
  else
  {
    float s = v * valueToUnit.x + valueToUnit.y;
    if (blendMode == 3)
    {
      gl_FragData[0] = vec4(c.a * s * segment / unitDistance, 0.0, 0.0, 1.0);
    }
    else
    {
      bool counts = s >= averageRange.x && s <= averageRange.y;
      gl_FragData[0] = counts ? vec4(c.a * s * segment, segment, 0.0, 0.0) : vec4(0.0);
    }
  }
}
