//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// One slab of the emission-absorption integral per slice, post-classified, for
// vtkTextureSliceVolumeMapper. Blended back to front into a float target.
//   composite: premultiplied OVER (glBlendFunc ONE, ONE_MINUS_SRC_ALPHA);
//   mip/minip: the scalar (negated for minip) in .r, coverage in .a, glBlendEquation MAX;
//   additive:  alpha * normalized scalar * segment / unit distance in .r, coverage in .a, summed;
//   average:   (alpha * normalized scalar * segment, segment) summed in .r and .g.
in vec3 texCoord;
in vec3 positionMC;

uniform sampler3D volumeTexture;
uniform sampler1D transferFunction;
uniform sampler2D sceneDepth;

uniform int blendMode;          // 0 composite, 1 mip, 2 minip, 3 additive, 4 average
uniform vec2 valueToTable;      // table coordinate = texel * x + y
uniform vec2 valueToUnit;       // normalized scalar (0..1 over the data range) = texel * x + y
uniform vec2 averageRange;      // average mode: normalized scalar range that counts
uniform vec3 eyeWC;             // camera position relative to the volume centre
uniform vec3 viewDirectionWC;   // direction of projection (parallel)
uniform int parallelProjection;
uniform vec3 sliceNormalWC;     // unit normal of the slice planes
uniform float sliceSpacing;     // world distance between slice planes
uniform float unitDistance;     // ScalarOpacityUnitDistance
uniform int useSceneDepth;
uniform vec3 directionToBox0;   // rows of the map from world directions to box coordinates
uniform vec3 directionToBox1;
uniform vec3 directionToBox2;
uniform vec3 boxLow;            // the kept box (cropping) in box coordinates [0,1]^3
uniform vec3 boxHigh;
uniform float nearDistance;     // the camera's near plane, along the direction of projection
uniform float firstPlane;       // offsets along the normal (from the volume centre) of the
uniform float lastPlane;        // back-most and front-most slice
uniform int numberOfClipPlanes; // clipping planes (model coordinates): dot(xyz, x) + w >= 0 kept
uniform vec4 clipPlanes[8];
in vec3 boxPosition;            // this fragment in box coordinates

// The part of this pixel's ray (positionMC + t * ray) inside the kept box, on the kept side of
// every clipping plane and in front of the near plane, as an interval of t.
vec2 rayInterval(vec3 ray)
{
  vec3 r = vec3(dot(directionToBox0, ray), dot(directionToBox1, ray), dot(directionToBox2, ray));
  vec2 t = vec2(-1e30, 1e30);
  for (int i = 0; i < 3; ++i)
  {
    if (abs(r[i]) > 1e-12)
    {
      float ta = (boxLow[i] - boxPosition[i]) / r[i];
      float tb = (boxHigh[i] - boxPosition[i]) / r[i];
      t = vec2(max(t.x, min(ta, tb)), min(t.y, max(ta, tb)));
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
  }
  float toward = dot(ray, viewDirectionWC);
  if (toward > 1e-6)
  {
    t.x = max(t.x, (nearDistance - dot(positionMC - eyeWC, viewDirectionWC)) / toward);
  }
  return t;
}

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

void main()
{
  if (useSceneDepth != 0 && gl_FragCoord.z >= texelFetch(sceneDepth, ivec2(gl_FragCoord.xy), 0).r)
  {
    discard; // behind opaque geometry
  }
  float v = texture(volumeTexture, texCoord).r;
  if (isnan(v) || isinf(v))
  {
    discard; // non-finite voxels are transparent
  }
  vec4 c = texture(transferFunction, v * valueToTable.x + valueToTable.y);

  // The slab this slice stands for: half way to its neighbours, or to where the ray leaves the
  // volume when it has no neighbour on that side (so the slabs tile the ray's whole chord), and
  // the length of the pixel's ray through it: thickness / |cos(ray, normal)|.
  vec3 ray = parallelProjection != 0 ? viewDirectionWC : normalize(positionMC - eyeWC);
  float cosine = dot(ray, sliceNormalWC);
  float d = dot(positionMC, sliceNormalWC);
  vec2 t = rayInterval(ray);
  float dA = d + t.x * cosine;
  float dB = d + t.y * cosine;
  float dLow = min(dA, dB);
  float dHigh = max(dA, dB);
  // A neighbour exists when its plane is one of the slices (planes are sliceSpacing apart, so
  // the test against the first/last plane has a half-spacing margin) and the ray meets it
  // inside the volume. A neighbour lying on a clipping plane is kept by the slice geometry, so
  // that test leans towards it by a small tolerance (float rounding of the plane distances).
  float onPlane = 1e-3 * sliceSpacing;
  bool below = d - sliceSpacing > firstPlane - 0.5 * sliceSpacing &&
    d - sliceSpacing > dLow - onPlane;
  bool above = d + sliceSpacing < lastPlane + 0.5 * sliceSpacing &&
    d + sliceSpacing < dHigh + onPlane;
  float lower = below ? d - 0.5 * sliceSpacing : dLow;
  float upper = above ? d + 0.5 * sliceSpacing : dHigh;
  float segment = max(upper - lower, 0.0) / max(abs(cosine), 1e-6);

  if (blendMode == 0)
  {
    float e = segment / unitDistance;
    float a = correctOpacity(c.a, e);
    // The table holds premultiplied colour for the unit distance: rescale it to the new alpha.
    float ratio = c.a > 1e-7 ? a / c.a : e;
    gl_FragData[0] = vec4(c.rgb * ratio, a);
  }
  else if (blendMode == 1 || blendMode == 2)
  {
    gl_FragData[0] = vec4(blendMode == 1 ? v : -v, 0.0, 0.0, 1.0);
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
