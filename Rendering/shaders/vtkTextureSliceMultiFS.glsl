//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// The mapper defines LAMINA_REGION_OF_INTEREST here when a region of interest cuts volume 0,
// LAMINA_CROPPING when cropping region flags other than the sub-volume do,
// LAMINA_PREINTEGRATION for pre-integrated composite slabs, LAMINA_AXIS_ALIGNED for the
// axis-aligned mode (slices normal to a world axis, each volume sampled from a stack of 2D
// textures), LAMINA_REGIONS when a volume is drawn in bricks (each slice in pieces, one per
// brick of each bricked volume, every fragment kept by the piece whose bricks hold its pixel's
// point on the slice's lattice plane), and LAMINA_BLEND, the blend mode's code (0 composite, 1 mip, 2 minip, 3 average,
// 4 additive).
//LAMINA::Defines

// Several volumes in one scene (vtkMultiVolume), for vtkTextureSliceVolumeMapper: one set of
// view-aligned slices (axis-aligned: normal to the world axis nearest the view) through the box
// around them all, on the world lattice; each fragment's slab
// (the half-way planes to its neighbours) holds every volume that reaches into it, each clamped
// to that volume's own per-pixel chord, sampled from its own 3D texture through its own
// transform and classified through its own table. The media add up in the slab: optical depth
// tau = sum tau_i, colour the tau-weighted mean of the volumes' colours, opacity 1 - exp(-tau)
// (exact for media constant over the slab). Composited back to front (premultiplied OVER) into
// a float target.
//
// The other blend modes share no medium: each volume keeps its own term in its own channel i of
// two float targets, as one volume's slab keeps it (vtkTextureSliceFS.glsl), and the resolve
// (vtkTextureSliceResolveFS.glsl, LAMINA_MULTI_VOLUME) adds the volumes' pictures:
//   mip/minip: target 0 the slab's extreme texel value (negated for minip), target 1 coverage
//              (1), glBlendEquation MAX;
//   additive:  target 0 alpha * normalized scalar * segment / unit distance, target 1 the
//              segment, summed;
//   average:   target 0 alpha * normalized scalar * segment, target 1 the segment, where the
//              scalar counts, summed.
in vec3 texCoord; // unused: each volume has its own map
in vec3 positionMC;

uniform int numberOfVolumes;   // at most 4
#ifdef LAMINA_AXIS_ALIGNED
// Volume i's stack: layer p its voxel plane p along its stack axis, texels along its in-plane
// axes; textureRows map a model position to (s, t) in the plane and the plane coordinate.
uniform sampler2DArray volume0;
uniform sampler2DArray volume1;
uniform sampler2DArray volume2;
uniform sampler2DArray volume3;
uniform vec2 layerCount[4];     // volume i's planes, and 1 for nearest interpolation (else 0)
uniform float nearDistance;     // the camera's near distance
#else
uniform sampler3D volume0;
uniform sampler3D volume1;
uniform sampler3D volume2;
uniform sampler3D volume3;
#endif
uniform sampler1D transferFunction;  // volume i's table: premultiplied colour and opacity per
uniform sampler1D transferFunction1; // unit distance
uniform sampler1D transferFunction2;
uniform sampler1D transferFunction3;
uniform sampler2D chords0;      // per pixel: (lowest, highest offset, cosine, covered)
uniform sampler2D chords1;
uniform sampler2D chords2;
uniform sampler2D chords3;
uniform vec4 textureRows[12];   // model position -> volume i's texture coordinates: rows 3i..3i+2
uniform vec2 valueToTable[4];   // texel -> table coordinate
uniform float unitDistance[4];  // ScalarOpacityUnitDistance of each volume
#if LAMINA_BLEND != 0
uniform vec2 valueToUnit[4];    // texel -> normalized scalar (0..1 over volume i's range)
uniform vec2 averageRange[4];   // average: the normalized scalars that count, volume i's
const int extremeSamples = 8;   // samples per slab for mip/minip, as for one volume
#endif

uniform vec3 eyeWC;             // camera position relative to the model origin
uniform vec3 viewDirectionWC;
uniform int parallelProjection;
uniform vec3 sliceNormalWC;     // towards the camera
uniform float sliceSpacing;
uniform float nearPlane;        // offset of the near plane along the normal

#ifdef LAMINA_REGION_OF_INTEREST
//LAMINA::RegionClamp
#endif

#ifdef LAMINA_REGIONS
// Bricks: the piece's brick of each volume, as a box of its index coordinates (counted from its
// extent's first point; -1e30 .. 1e30 where the volume is not bricked or the brick is at the
// volume's side), half-open so that the pieces of one slice own each pixel once. The point
// tested is the pixel's ray at the slice's lattice plane, the same for every piece of the slice
// whatever the triangles' rounding.
uniform vec4 indexRows[12];     // model position -> volume i's index coordinates: rows 3i..3i+2
uniform vec3 brickLow[4];
uniform vec3 brickHigh[4];
uniform vec2 viewportSize;
uniform float latticePhase;     // slice planes at offsets k * sliceSpacing + latticePhase

//LAMINA::PixelRay

bool ownsPixel(float d)
{
  vec3 origin, step;
  pixelRayAt(2.0 * gl_FragCoord.xy / viewportSize - 1.0, origin, step);
  float plane = floor((d - latticePhase) / sliceSpacing + 0.5) * sliceSpacing + latticePhase;
  vec4 p = vec4(origin + step * ((plane - dot(origin, sliceNormalWC)) / dot(step, sliceNormalWC)),
    1.0);
  for (int i = 0; i < 4; ++i)
  {
    if (i >= numberOfVolumes)
    {
      break;
    }
    vec3 index = vec3(dot(indexRows[3 * i], p), dot(indexRows[3 * i + 1], p),
      dot(indexRows[3 * i + 2], p));
    if (any(lessThan(index, brickLow[i])) || any(greaterThanEqual(index, brickHigh[i])))
    {
      return false;
    }
  }
  return true;
}
#endif

#ifdef LAMINA_CROPPING
// Cropping region flags cut volume 0 (the mapper's input, in whose data coordinates VTK's
// cropping planes are given): its box coordinates.
uniform vec3 directionToBox0;   // rows of the map from world directions to volume 0's box
uniform vec3 directionToBox1;
uniform vec3 directionToBox2;
uniform vec3 boxOfOrigin0;      // volume 0's box coordinates of the model origin

vec3 toBox(vec3 direction)
{
  return vec3(dot(directionToBox0, direction), dot(directionToBox1, direction),
    dot(directionToBox2, direction));
}

vec3 boxOfModel(vec3 p)
{
  return toBox(p) + boxOfOrigin0;
}

//LAMINA::CutSort

//LAMINA::CropClamp
#endif

//LAMINA::TableLookup

//LAMINA::Opacity

vec4 chordOf(int i)
{
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  if (i == 0)
  {
    return texelFetch(chords0, pixel, 0);
  }
  if (i == 1)
  {
    return texelFetch(chords1, pixel, 0);
  }
  if (i == 2)
  {
    return texelFetch(chords2, pixel, 0);
  }
  return texelFetch(chords3, pixel, 0);
}

// Volume i's texture at `coord`: a 3D texture's (x, y, z), or a stack's (s, t, layer).
float volumeTexel(int i, vec3 coord)
{
  if (i == 0)
  {
    return texture(volume0, coord).r;
  }
  if (i == 1)
  {
    return texture(volume1, coord).r;
  }
  if (i == 2)
  {
    return texture(volume2, coord).r;
  }
  return texture(volume3, coord).r;
}

// Volume i's texel value at model position p (axis-aligned: bilinear in its two nearest planes,
// linear between them, or the nearest plane's, as Rezk-Salama et al. 2000).
float fetch(int i, vec3 p)
{
  vec4 p4 = vec4(p, 1.0);
  vec3 coord = vec3(dot(textureRows[3 * i], p4), dot(textureRows[3 * i + 1], p4),
    dot(textureRows[3 * i + 2], p4));
#ifdef LAMINA_AXIS_ALIGNED
  float last = layerCount[i].x - 1.0;
  float pc = clamp(coord.z, 0.0, last);
  float p0 = layerCount[i].y != 0.0 ? floor(pc + 0.5) : floor(pc);
  float near0 = volumeTexel(i, vec3(coord.xy, p0));
  if (layerCount[i].y != 0.0)
  {
    return near0;
  }
  return mix(near0, volumeTexel(i, vec3(coord.xy, min(p0 + 1.0, last))), pc - p0);
#else
  return volumeTexel(i, coord);
#endif
}

vec4 classify(int i, vec3 p)
{
  float v = fetch(i, p);
  if (isnan(v) || isinf(v))
  {
    return vec4(0.0); // non-finite voxels are transparent
  }
  return lookupTable(i, v * valueToTable[i].x + valueToTable[i].y);
}

#ifdef LAMINA_PREINTEGRATION
// Each volume's pre-integrated table (vtkTransferFunctionAdaptor): the premultiplied colour and
// opacity of a segment of preIntegrationLength along which its scalar runs linearly from the
// front value (x) to the back value (y).
uniform sampler2D preIntegrated0;
uniform sampler2D preIntegrated1;
uniform sampler2D preIntegrated2;
uniform sampler2D preIntegrated3;
uniform vec2 valueToPreTable[4]; // texel -> volume i's table coordinate (both axes)
uniform float preIntegrationLength;

vec4 preIntegratedEntry(int i, vec2 ends)
{
  vec2 st = ends * valueToPreTable[i].x + valueToPreTable[i].y;
  if (i == 0)
  {
    return texture(preIntegrated0, st);
  }
  if (i == 1)
  {
    return texture(preIntegrated1, st);
  }
  if (i == 2)
  {
    return texture(preIntegrated2, st);
  }
  return texture(preIntegrated3, st);
}

// Volume i's slab [lower, upper] pre-integrated as one volume's is (vtkTextureSliceFS.glsl): two
// segments, from its front to its sample and from there to its back, each looked up in the table,
// taken from the table's length to its own and composited front to back. False where an end is
// not finite (non-finite voxels are transparent).
bool preIntegratedSlab(int i, float d, float lower, float upper, float cosine, float segment,
  vec3 ray, out vec4 slab)
{
  float tUpper = (upper - d) / cosine, tLower = (lower - d) / cosine;
  float tF = min(tUpper, tLower), tB = max(tUpper, tLower);
  float tHere = (clamp(d, lower, upper) - d) / cosine;
  float sFront = fetch(i, positionMC + ray * tF);
  float sBack = fetch(i, positionMC + ray * tB);
  float v = fetch(i, positionMC + ray * tHere);
  if (isnan(sFront) || isinf(sFront) || isnan(sBack) || isinf(sBack) || isnan(v) || isinf(v))
  {
    return false;
  }
  float w = tB > tF ? (tHere - tF) / (tB - tF) : 0.5; // the front segment's share
  vec4 front = overSegment(preIntegratedEntry(i, vec2(sFront, v)), w * segment / preIntegrationLength);
  vec4 back = overSegment(preIntegratedEntry(i, vec2(v, sBack)), (1.0 - w) * segment / preIntegrationLength);
  slab = front + (1.0 - front.a) * back;
  return true;
}
#endif

#if LAMINA_BLEND != 0
// Volume i's term of the slab [lower, upper] (offsets along the normal; d the fragment's) into
// channel i of values and lengths; false where it adds nothing.
bool blendTerms(int i, float d, float lower, float upper, float cosine, float segment, vec3 ray,
  inout vec4 values, inout vec4 lengths)
{
#if LAMINA_BLEND == 1 || LAMINA_BLEND == 2
  float sign = LAMINA_BLEND == 1 ? 1.0 : -1.0;
  float tUpper = (upper - d) / cosine, tLower = (lower - d) / cosine;
  float best = -1e30;
  for (int k = 0; k < extremeSamples; ++k)
  {
    float v = fetch(i, positionMC + ray * mix(tUpper, tLower, (float(k) + 0.5) / float(extremeSamples)));
    if (!(isnan(v) || isinf(v)))
    {
      best = max(best, sign * v);
    }
  }
  if (!(best > -1e30))
  {
    return false;
  }
  values[i] = best;
  lengths[i] = 1.0;
  return true;
#else
  float v = fetch(i, positionMC + ray * ((clamp(d, lower, upper) - d) / cosine));
  if (isnan(v) || isinf(v))
  {
    return false; // non-finite voxels are transparent
  }
  vec4 c = lookupTable(i, v * valueToTable[i].x + valueToTable[i].y);
  float s = v * valueToUnit[i].x + valueToUnit[i].y;
#if LAMINA_BLEND == 4
  values[i] = c.a * s * segment / unitDistance[i];
  lengths[i] = segment;
  return true;
#else
  if (!(s >= averageRange[i].x && s <= averageRange[i].y))
  {
    return false;
  }
  values[i] = c.a * s * segment;
  lengths[i] = segment;
  return true;
#endif
#endif
}
#endif

void main()
{
  float d = dot(positionMC, sliceNormalWC);
#ifdef LAMINA_REGIONS
  if (!ownsPixel(d))
  {
    discard; // another piece of this slice holds the pixel
  }
#endif
  vec3 ray = parallelProjection != 0 ? viewDirectionWC : normalize(positionMC - eyeWC);
  // A slice within a ten-thousandth of a spacing of the near plane counts as clipped; the
  // front-most one behind it on a ray stands for the chord up to the near plane.
#ifdef LAMINA_AXIS_ALIGNED
  // The slices are not parallel to the near plane: per ray, as one volume's axis-aligned quads.
  float nearLimit = nearDistance + 1e-4 * sliceSpacing;
  float depth = dot(positionMC - eyeWC, viewDirectionWC);
  if (depth < nearLimit)
  {
    discard;
  }
#else
  float nearLimit = nearPlane - 1e-4 * sliceSpacing;
  if (d > nearLimit)
  {
    discard;
  }
#endif
#if LAMINA_BLEND != 0
  vec4 values = LAMINA_BLEND == 1 || LAMINA_BLEND == 2 ? vec4(-1e30) : vec4(0.0);
  vec4 lengths = vec4(0.0);
  bool found = false;
#endif
  float tau = 0.0;
  vec3 colour = vec3(0.0); // sum of tau_i * colour_i
  for (int i = 0; i < 4; ++i)
  {
    if (i >= numberOfVolumes)
    {
      break;
    }
    vec4 chord = chordOf(i);
    if (chord.a == 0.0)
    {
      continue; // the ray misses this volume here
    }
    float lower = max(d - 0.5 * sliceSpacing, chord.x);
#ifdef LAMINA_AXIS_ALIGNED
    float upper = min(d + 0.5 * sliceSpacing, chord.y);
    // Where the neighbour towards the eye on this ray lies before the near plane, this slab
    // reaches to the chord's end on that side.
    if (abs(chord.z) > 1e-6)
    {
      float towardsEye = chord.z > 0.0 ? -1.0 : 1.0;
      if (depth + towardsEye * sliceSpacing / chord.z * dot(ray, viewDirectionWC) < nearLimit)
      {
        if (towardsEye > 0.0)
        {
          upper = chord.y;
        }
        else
        {
          lower = chord.x;
        }
      }
    }
#else
    float upper = d + sliceSpacing > nearLimit ? chord.y : min(d + 0.5 * sliceSpacing, chord.y);
#endif
#ifdef LAMINA_REGION_OF_INTEREST
    if (i == 0 && !clampToRegion(lower, upper))
    {
      continue; // volume 0 is drawn inside the region only
    }
#endif
#ifdef LAMINA_CROPPING
    if (i == 0 && (!(lower < upper) || !clampToCropping(ray, d, chord.z, lower, upper)))
    {
      continue; // volume 0 in its kept regions only
    }
#endif
    if (!(lower < upper))
    {
      continue;
    }
    float cosine = chord.z;
    float segment = (upper - lower) / max(abs(cosine), 1e-6);
#if LAMINA_BLEND != 0
    if (blendTerms(i, d, lower, upper, cosine, segment, ray, values, lengths))
    {
      found = true;
    }
    continue;
#endif
#ifdef LAMINA_PREINTEGRATION
    vec4 c;
    if (!preIntegratedSlab(i, d, lower, upper, cosine, segment, ray, c) || c.a <= 0.0)
    {
      continue;
    }
    float tauI = c.a >= 1.0 ? 80.0 : -log(1.0 - c.a); // the slab's own optical depth
#else
    // The sample: at the fragment inside the chord, else at the chord's nearest end.
    float t = (clamp(d, lower, upper) - d) / cosine;
    vec4 c = classify(i, positionMC + ray * t);
    if (c.a <= 0.0)
    {
      continue;
    }
    float tauI = (c.a >= 1.0 ? 80.0 : -log(1.0 - c.a)) * segment / unitDistance[i];
#endif
    tau += tauI;
    colour += tauI * c.rgb / c.a;
  }
#if LAMINA_BLEND != 0
  if (!found)
  {
    discard;
  }
  gl_FragData[0] = values;
  gl_FragData[1] = lengths;
  return;
#endif
  if (!(tau > 0.0))
  {
    discard;
  }
  float alpha = 1.0 - exp(-tau);
  gl_FragData[0] = vec4(colour / tau * alpha, alpha);
}
