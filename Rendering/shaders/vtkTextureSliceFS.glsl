//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec
// The mapper defines LAMINA_MULTI_COMPONENT here for data of 2 to 4 components (a variant of
// its own: llvmpipe runs untaken branches too, so one-component data must not carry them), and
// LAMINA_AXIS_ALIGNED for the axis-aligned mode (quads of one stack, sampled from a 2D texture
// array with one layer per voxel plane: no 3D texture), LAMINA_REGIONS for view-aligned slices
// of several regions or bricks (each slab counted by the region that holds its sample),
// LAMINA_ISOSURFACE for the isosurface
// blend mode (and LAMINA_BLEND, the blend mode's code, always), LAMINA_GRADIENTS where the samples need the field's gradient (shading, gradient
// opacity), LAMINA_PREINTEGRATION for pre-integrated composite slabs, LAMINA_REGION_OF_INTEREST
// when only a region's inside is drawn, LAMINA_CROPPING for cropping region flags other than the
// sub-volume, LAMINA_EXTINCTION where composite opacity comes from the extinction table,
// LAMINA_MASK with a mask input (and LAMINA_LABEL_MAP for a label map), LAMINA_TRANSFER_2D for a
// 2D transfer function (with LAMINA_GRADIENTS).
//LAMINA::Defines

// One slab of the emission-absorption integral per slice, post-classified (or, composite,
// pre-integrated between the slab's two ends), for vtkTextureSliceVolumeMapper. Blended back to
// front (or front to back, UNDER) into a float target.
//   composite: premultiplied OVER (glBlendFunc ONE, ONE_MINUS_SRC_ALPHA);
//   mip/minip: the scalar (negated for minip) in .r, coverage in .a, glBlendEquation MAX;
//   additive:  alpha * normalized scalar * segment / unit distance in .r, coverage in .a, summed;
//   average:   (alpha * normalized scalar * segment, segment) summed in .r and .g.
//
// The slices are cut from the volume box grown by one slice spacing, so that every slab that
// touches a pixel's chord has a fragment there; each fragment's slab, the half-way planes to
// its neighbours, is clamped to the pixel's exact chord, computed once per frame by
// vtkTextureSliceChordFS.glsl (box, cropping, clipping planes, near plane, opaque geometry).
// The clamped slabs tile every chord exactly.
in vec3 texCoord;
in vec3 positionMC;

#ifdef LAMINA_AXIS_ALIGNED
// The stack: layer p is voxel plane p along the slicing axis, texels along its in-plane axes.
// texCoord is (s, t) in texel space and r, the box coordinate along the slicing axis (0..1).
uniform sampler2DArray stackTexture;
uniform vec2 layerMap;          // plane coordinate = r * x + y
uniform float layerCount;       // voxel planes in the stack
uniform int nearestPlanes;      // 1: nearest interpolation (one plane), 0: linear (two)
uniform float layerBase;        // the first plane this texture holds (a stack brick's)
uniform vec2 quadRange;         // offsets along the normal of the first and last quad drawn
uniform float nearDistance;     // the camera's near distance
flat in vec3 quadPlanes;        // this quad's planes p0, p1 and weight w (from the geometry)

// The planes of the quad being sampled: the fragment's own quad's (quadPlanes), or with thick
// slabs the sub-slab's.
vec3 slicePlanes;

// The volume at a texture position: bilinear in the plane, linear (or nearest) across planes,
// from one or two layers (Rezk-Salama et al. 2000). On the quad itself its own planes are taken.
vec4 sampleVolume(vec3 coord, bool onQuad)
{
  vec3 p = vec3(slicePlanes.xy - layerBase, slicePlanes.z);
  if (!onQuad)
  {
    float pc = clamp(coord.z * layerMap.x + layerMap.y, 0.0, layerCount - 1.0);
    float p0 = nearestPlanes != 0 ? floor(pc + 0.5) : floor(pc);
    p = vec3(p0, min(p0 + 1.0, layerCount - 1.0), nearestPlanes != 0 ? 0.0 : pc - p0);
  }
  vec4 a = texture(stackTexture, vec3(coord.xy, p.x));
  if (p.z > 0.0) // a branch, not a select: on a voxel plane the second layer is not fetched
  {
    a = mix(a, texture(stackTexture, vec3(coord.xy, p.y)), p.z);
  }
  return a;
}
#else
uniform sampler3D volumeTexture; // this brick's texels (the whole volume when it fits)

vec4 sampleVolume(vec3 coord, bool onQuad)
{
  return texture(volumeTexture, coord);
}

// The fragment's region of visible blocks, in the volume's box coordinates. A slab counts in
// the region that holds its sample (so each slab is drawn once along a ray, by one region, and a
// sample in a hidden block, which has zero opacity, is dropped with its region).

#endif
uniform sampler1D transferFunction;  // the table of component 0 (and of single components)
uniform sampler1D transferFunction1; // the tables of components 1..3 (multi-component data)
uniform sampler1D transferFunction2;
uniform sampler1D transferFunction3;
uniform sampler2D chords;       // per pixel: (lowest, highest offset, cosine, covered)

// 0 composite, 1 mip, 2 minip, 3 average, 4 additive, 5 isosurface (vtkVolumeMapper's codes):
// compiled in, so that a
// program carries no other blend mode's code (llvmpipe runs untaken branches on a uniform).
const int blendMode = LAMINA_BLEND;
uniform vec2 valueToTable;      // table coordinate = texel * x + y
uniform vec2 valueToUnit;       // normalized scalar (0..1 over the data range) = texel * x + y
uniform vec2 averageRange;      // average mode: normalized scalar range that counts
uniform vec3 eyeWC;             // camera position relative to the volume centre
uniform vec3 viewDirectionWC;   // direction of projection
uniform int parallelProjection;
uniform vec3 sliceNormalWC;     // unit normal of the slice planes (towards the camera)
uniform float sliceSpacing;     // world distance between slice planes
uniform float unitDistance;     // ScalarOpacityUnitDistance
uniform int numberOfComponents;
uniform int componentMode;      // 0 one or independent, 1 dependent two, 2 dependent RGBA
uniform vec2 valueToTables[4];  // per component: texel -> its table's coordinate
uniform float unitDistances[4]; // per component ScalarOpacityUnitDistance
uniform float componentWeights[4];
uniform float nearPlane;        // offset of the camera's near plane along the normal
uniform vec3 directionToBox0;   // rows of the map from world directions to box coordinates
uniform vec3 directionToBox1;
uniform vec3 directionToBox2;
uniform vec3 texScale;          // box coordinates -> texture coordinates
#ifdef LAMINA_GRADIENTS
//LAMINA::Gradients
#endif

#ifdef LAMINA_PREINTEGRATION
// The pre-integrated table (vtkTransferFunctionAdaptor): the premultiplied colour and opacity of
// a segment of length preIntegrationLength along which the scalar runs linearly from the front
// value (x) to the back value (y), with the attenuation inside it.
uniform sampler2D preIntegratedTable;
uniform vec2 valueToPreTable;      // table coordinate = texel * x + y (both axes)
uniform float preIntegrationLength; // the segment length the table holds
#endif

#ifdef LAMINA_TRANSFER_2D
// vtkVolumeProperty's 2D transfer function as VTK's ray caster reads it: RGBA (not premultiplied)
// at (the scalar normalized over its range, the gradient magnitude times the mean voxel spacing
// over a quarter of the range, clamped to 1), for the unit distance.
uniform sampler2D transfer2D;
uniform float gradientToUnit;
#endif

#ifdef LAMINA_ISOSURFACE
const int numberOfIsoValues = LAMINA_ISO_VALUES; // 1 to 8, compiled in
uniform float isoValues[8];     // in texel units, ascending
const int isoRefinements = 6;   // regula falsi (Illinois) steps per crossing
#endif

const int extremeSamples = 8;   // samples per slab for mip/minip

#if LAMINA_BLEND == 6 || defined(LAMINA_THIN)
uniform vec3 slicePlaneOrigin;  // the slice blend's plane, or a thin volume's own (model frame)
uniform vec3 slicePlaneNormal;

// The ray parameter (from the fragment at offset dP) and the offset of the ray's crossing of the
// plane, and whether the slab [lower, upper] holds it (false where the ray runs along it).
bool planeCrossing(vec3 ray, float dP, float cosine, float lower, float upper, out float tPlane,
  out float oPlane)
{
  float rate = dot(ray, slicePlaneNormal);
  tPlane = 0.0;
  oPlane = 0.0;
  if (abs(rate) < 1e-9)
  {
    return false;
  }
  tPlane = dot(slicePlaneOrigin - positionMC, slicePlaneNormal) / rate;
  oPlane = dP + tPlane * cosine;
  return oPlane >= min(lower, upper) && oPlane < max(lower, upper);
}
#endif

//LAMINA::Opacity

vec3 toBox(vec3 direction)
{
  return vec3(dot(directionToBox0, direction), dot(directionToBox1, direction),
    dot(directionToBox2, direction));
}

// A model position's box coordinates (the model origin is the box centre).
vec3 boxOfModel(vec3 p)
{
  return toBox(p) + vec3(0.5);
}

#ifdef LAMINA_REGIONS
// The fragment's region (or brick) in box coordinates (in the stack's texture order in the
// axis-aligned mode), and where this brick's texture holds the field.
flat in vec3 regionLowBox;
flat in vec3 regionHighBox;
uniform vec3 brickLow;
uniform vec3 brickHigh;

// Which region a sample belongs to is decided from the pixel's own ray and the slice's lattice
// plane alone, never from a triangle's interpolated attributes: the fragments that regions side
// by side draw for one slice at one pixel then all find the very same point, and exactly one of
// them keeps it (interpolation over different triangles differs in the last bits, enough to
// count a sample near a face twice or not at all).
//LAMINA::PixelRay
uniform vec2 viewportSize;
uniform float latticePhase;     // slice planes at offsets k * sliceSpacing + latticePhase
vec3 pixelOrigin;
vec3 pixelRay;

void findPixelRay()
{
  pixelRayAt(2.0 * gl_FragCoord.xy / viewportSize - 1.0, pixelOrigin, pixelRay);
}

// The lattice plane nearest to offset d (the slice this fragment belongs to).
float latticePlane(float d)
{
  return floor((d - latticePhase) / sliceSpacing + 0.5) * sliceSpacing + latticePhase;
}

// Whether the point of the pixel's ray at offset `offset` along the slice normal lies in this
// fragment's region (box coordinates; the model origin is the box centre).
bool inRegion(float offset)
{
  float rate = dot(pixelRay, sliceNormalWC);
  float t = (offset - dot(pixelOrigin, sliceNormalWC)) / rate;
  vec3 p = toBox(pixelOrigin + pixelRay * t) + vec3(0.5);
  return all(greaterThanEqual(p, regionLowBox)) && all(lessThan(p, regionHighBox));
}
#endif

#ifdef LAMINA_REGION_OF_INTEREST
//LAMINA::RegionClamp
#endif

#if defined(LAMINA_CROPPING) || defined(LAMINA_MASK)
//LAMINA::CutSort
#endif

#ifdef LAMINA_CROPPING
//LAMINA::CropClamp
#endif

#ifdef LAMINA_MASK
//LAMINA::Mask
#endif

#ifdef LAMINA_MULTI_COMPONENT
//LAMINA::Components
#endif

// Texture-space step per unit of ray parameter along this fragment's ray.
vec3 textureStep(vec3 ray)
{
  return texScale * toBox(ray);
}

// This fragment's slab along the slice normal: the half-way planes to the slice's neighbours,
// clamped to the pixel's chord, [lower, upper] (d: the slice's own offset, snapped to its lattice
// plane with several regions). The front-most slice a ray meets before the near plane stands
// for the rest of the chord up to it (the slice beyond cannot be drawn). False where the slab is
// empty or the near plane clips the slice (the fragment, or this sub-slab of a thick slab, adds
// nothing). quadPoint: the slice's point on the pixel's ray (axis-aligned).
bool clampSlab(vec4 chord, vec3 ray, vec3 quadPoint, inout float d, out float lower, out float upper)
{
  float cosine = chord.z; // < 0: the ray goes against the normal
#ifdef LAMINA_AXIS_ALIGNED
  // The quad's slab, extended to the chord's end where no quad lies beyond it on this ray: past
  // the first or last quad of the stack, or where the neighbour towards the eye is cut away by
  // the near plane (the slabs then still tile the chord).
#ifdef LAMINA_REGIONS
  d = latticePlane(d); // the same plane, whatever the triangle's rounding
#endif
  lower = max(d - 0.5 * sliceSpacing, chord.x);
  upper = min(d + 0.5 * sliceSpacing, chord.y);
  if (d < quadRange.x + 0.5 * sliceSpacing)
  {
    lower = chord.x;
  }
  if (d > quadRange.y - 0.5 * sliceSpacing)
  {
    upper = chord.y;
  }
  // A quad within a ten-thousandth of a spacing of the near plane counts as clipped whether
  // or not GL clipped it, so that exactly one quad stands for the chord up to the near plane.
  float nearLimit = nearDistance + 1e-4 * sliceSpacing;
  if (dot(quadPoint - eyeWC, viewDirectionWC) < nearLimit)
  {
    return false;
  }
  if (abs(cosine) > 1e-6)
  {
    float towardsEye = cosine > 0.0 ? -1.0 : 1.0;
    float depth = dot(quadPoint - eyeWC, viewDirectionWC) +
      towardsEye * sliceSpacing / cosine * dot(ray, viewDirectionWC);
    if (depth < nearLimit)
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
#ifdef LAMINA_REGIONS
  d = latticePlane(d); // the same plane, whatever the triangle's rounding
#endif
  // A slice within a ten-thousandth of a spacing of the near plane counts as clipped whether or
  // not GL clipped it (a slice can lie on the near plane), so that exactly one slice, the
  // front-most one behind it, stands for the chord up to the near plane.
  float nearLimit = nearPlane - 1e-4 * sliceSpacing;
  if (d > nearLimit)
  {
    return false;
  }
  lower = max(d - 0.5 * sliceSpacing, chord.x);
  upper = d + sliceSpacing > nearLimit ? chord.y : min(d + 0.5 * sliceSpacing, chord.y);
#endif
#ifdef LAMINA_REGION_OF_INTEREST
  if (!clampToRegion(lower, upper))
  {
    return false; // outside the region of interest
  }
#endif
#ifdef LAMINA_CROPPING
  if (!(lower < upper) ||
    !clampToCropping(ray, dot(positionMC, sliceNormalWC), cosine, lower, upper))
  {
    return false; // in cropped regions only
  }
#endif
#if defined(LAMINA_MASK) && !defined(LAMINA_LABEL_MAP)
  if (!(lower < upper) || !clampToMask(ray, dot(positionMC, sliceNormalWC), cosine, lower, upper))
  {
    return false; // where the binary mask keeps the volume only
  }
#endif
  return lower < upper;
}

#ifdef LAMINA_ISOSURFACE
//LAMINA::Isosurface
#endif

// Maximum (sign 1) or minimum (sign -1) intensity: the extreme along the slab, from several
// samples across it (negated for the minimum); false where none is finite.
bool extremeSlab(float sign, float tUpper, float tLower, float upper, float lower, vec3 texStep,
  out float best)
{
  best = -1e30;
  for (int i = 0; i < extremeSamples; ++i)
  {
    float t = mix(tUpper, tLower, (float(i) + 0.5) / float(extremeSamples));
#ifdef LAMINA_REGIONS
    if (!inRegion(mix(upper, lower, (float(i) + 0.5) / float(extremeSamples))))
    {
      continue;
    }
#endif
    float s = sampleVolume(texCoord + texStep * t, false).r;
    if (!(isnan(s) || isinf(s)))
    {
      best = max(best, sign * s);
    }
  }
  return best > -1e30;
}

#if defined(LAMINA_PREINTEGRATION) && defined(LAMINA_THICK)
// A thick slab's sub-slabs, front to back, share their ends: the back end of the one before (its
// ray parameter and sample), which the next one's front end takes where the chord does not cut
// them apart, so a pre-integrated sub-slab fetches two samples, not three.
float sharedT = 1e30;
float sharedS = 0.0;
#endif

// The composite slab of colour c (the sample v's, at tHere) over its segment (world length),
// premultiplied; false where a pre-integrated end is not finite (non-finite voxels are
// transparent).
bool compositeSlab(vec4 c, float v, float tHere, float tUpper, float tLower, float segment,
  vec3 texStep, out vec4 slab)
{
#ifdef LAMINA_PREINTEGRATION
  // The slab as two segments along which the scalar runs linearly: from its front to the
  // slice's own sample and from there to its back (the ends sampled on the pixel's ray, so
  // neighbouring slabs share them), each looked up in the pre-integrated table, taken from the
  // table's segment length to its own (exact for a constant scalar) and composited front to
  // back. The middle sample costs no fetch (the slice reads it anyway) and finds the bends
  // of the field inside the slab one segment would miss (a peak crossed and left).
  float tF = min(tUpper, tLower), tB = max(tUpper, tLower);
#ifdef LAMINA_THICK
  float sFront = sharedS;
  if (abs(tF - sharedT) > 1e-6 * max(abs(tF), 1.0)) // a branch: shared, no fetch
  {
    sFront = sampleVolume(texCoord + texStep * tF, false).r;
  }
#else
  float sFront = sampleVolume(texCoord + texStep * tF, false).r;
#endif
  float sBack = sampleVolume(texCoord + texStep * tB, false).r;
#ifdef LAMINA_THICK
  sharedT = tB;
  sharedS = sBack;
#endif
  if (isnan(sFront) || isinf(sFront) || isnan(sBack) || isinf(sBack))
  {
    return false;
  }
  float w = tB > tF ? (tHere - tF) / (tB - tF) : 0.5; // the front segment's share
  vec4 front = overSegment(
    texture(preIntegratedTable, vec2(sFront, v) * valueToPreTable.x + valueToPreTable.y),
    w * segment / preIntegrationLength);
  vec4 back = overSegment(
    texture(preIntegratedTable, vec2(v, sBack) * valueToPreTable.x + valueToPreTable.y),
    (1.0 - w) * segment / preIntegrationLength);
  slab = front + (1.0 - front.a) * back;
#elif defined(LAMINA_EXTINCTION)
  // The extinction table: colour (not premultiplied) and the optical depth over the unit
  // distance; 1 - exp(x) without its cancellation for faint slabs.
  float x = -c.a * (segment / unitDistance);
  float a = x > -1e-3 ? -x * (1.0 + x * (0.5 + x / 6.0)) : 1.0 - exp(x);
  slab = vec4(c.rgb * a, a);
#else
  slab = overSegment(c, segment / unitDistance);
#endif
  return true;
}

// The additive (.r) and average (.rg) blends' terms of a sample of texel value v and colour c
// over a segment (world length).
vec4 sumTerms(vec4 c, float v, float segment)
{
  float s = v * valueToUnit.x + valueToUnit.y;
  if (blendMode == 4)
  {
    return vec4(c.a * s * segment / unitDistance, 0.0, 0.0, 1.0);
  }
  bool counts = s >= averageRange.x && s <= averageRange.y;
  return counts ? vec4(c.a * s * segment, segment, 0.0, 0.0) : vec4(0.0);
}

#if defined(LAMINA_TRANSFER_2D) || defined(LAMINA_LABEL_MAP)
// The composite slab [lower, upper] of the sample v (texel value) at tHere through a 2D transfer
// function or a label map: variants of their own (no extinction table, no pre-integration, no
// lookup in the 1D table). False where it adds nothing.
bool variantCompositeSlab(float v, float tHere, float segment, float cosine, float lower,
  float upper, vec3 ray, vec3 texStep, out vec4 value)
{
#ifdef LAMINA_TRANSFER_2D
  // The 2D transfer function at the sample's scalar and gradient magnitude, shaded with the
  // same gradient.
  vec3 g2 = gradientAt(texCoord + texStep * tHere);
  vec4 t2 = texture(transfer2D,
    vec2(v * valueToUnit.x + valueToUnit.y, min(length(g2) * gradientToUnit, 1.0)));
  value = overSegment(vec4(t2.rgb * t2.a, t2.a), segment / unitDistance);
  value = shadeWithGradient(value, g2, positionMC + ray * tHere, ray);
  return value.a > 0.0;
#elif defined(LAMINA_LABEL_MAP)
  // Each piece of the slab with its label's functions.
  float goFactor = 1.0, goCoord = 0.0;
#ifdef LAMINA_GRADIENTS
  vec3 g = gradientAt(texCoord + texStep * tHere);
  goFactor = gradientOpacityOf(g);
  goCoord = length(g) * gradientToTable.x + gradientToTable.y;
#endif
  value = labelSlab(v, ray, dot(positionMC, sliceNormalWC), cosine, lower, upper, goFactor, goCoord);
#ifdef LAMINA_GRADIENTS
  value = shadeWithGradient(value, g, positionMC + ray * tHere, ray);
#endif
  return value.a > 0.0;
#endif
}
#endif

// The slab [lower, upper] of the slice at offset d as the blend mode takes it, from the fragment
// on the plane at offset dP (the ray parameter t counts from there): premultiplied colour and
// opacity (composite, isosurface), the extreme in .r (MIP, MinIP), the sum's terms (additive in
// .r, average in .rg). tFirst: the isosurface's front-most crossing. False where the slab adds
// nothing (the fragment, or this sub-slab of a thick slab, is dropped).
bool slabValue(float d, float dP, float cosine, float lower, float upper, vec3 ray, vec3 texStep,
  out vec4 value, out float tFirst)
{
  value = vec4(0.0);
  tFirst = 1e30;
#ifdef LAMINA_ISOSURFACE
  return isosurfaceSlab(dP, cosine, lower, upper, ray, texStep, value, tFirst);
#else
#if LAMINA_BLEND == 6
  // The slice blend (VTK's SLICE_BLEND): the ray's crossing of the plane, drawn by the one slab
  // that holds it, its colour and opacity straight from the table (premultiplied, the unit
  // distance's: no opacity correction, as VTK's ray caster takes it).
  float tPlane, oPlane;
  if (!planeCrossing(ray, dP, cosine, lower, upper, tPlane, oPlane))
  {
    return false; // another slab's, outside the chord, or the ray runs along the plane
  }
#ifdef LAMINA_REGIONS
  if (!inRegion(oPlane))
  {
    return false; // another region's sample
  }
#endif
  float sv = sampleVolume(texCoord + texStep * tPlane, false).r;
  if (isnan(sv) || isinf(sv))
  {
    return false;
  }
  value = texture(transferFunction, sv * valueToTable.x + valueToTable.y);
  return value.a > 0.0;
#endif
#ifdef LAMINA_THIN
  // A volume one sample thick, as VTK's ray caster draws it: one sample per ray, where the ray
  // crosses the volume's plane (drawn by the slab that holds the crossing), standing for one
  // slice spacing (VTK's: one sample distance) whatever the ray's angle.
  float tPlane, oPlane;
  if (!planeCrossing(ray, dP, cosine, lower, upper, tPlane, oPlane))
  {
    return false;
  }
#ifdef LAMINA_REGIONS
  if (!inRegion(oPlane))
  {
    return false;
  }
#endif
  float segment = sliceSpacing;
  float tHere = tPlane;
  vec4 texel = sampleVolume(texCoord + texStep * tHere, false);
  float v = texel.r;
#ifdef LAMINA_MULTI_COMPONENT
  if (any(isnan(texel)) || any(isinf(texel)))
  {
    return false;
  }
  value = classifyComponents(texel, segment, texCoord + texStep * tHere, positionMC + ray * tHere, ray);
  return true;
#else
  if (isnan(v) || isinf(v))
  {
    return false;
  }
  if (blendMode == 1 || blendMode == 2)
  {
    value = vec4(blendMode == 1 ? v : -v, 0.0, 0.0, 1.0);
    return true;
  }
  vec4 c = texture(transferFunction, v * valueToTable.x + valueToTable.y);
  if (blendMode == 0)
  {
    value = overSegment(c, segment / unitDistance);
    return true;
  }
  value = sumTerms(c, v, segment);
  return true;
#endif
#else
  float segment = (upper - lower) / max(abs(cosine), 1e-6);
  float tUpper = (upper - dP) / cosine;
  float tLower = (lower - dP) / cosine;
  if (blendMode == 1 || blendMode == 2)
  {
    float best;
    bool found = extremeSlab(blendMode == 1 ? 1.0 : -1.0, tUpper, tLower, upper, lower, texStep, best);
    value = vec4(best, 0.0, 0.0, 1.0);
    return found;
  }
  // The sample: at the slice when it lies inside the chord, else at the chord's nearest end
  // (the slice is outside the volume there: its slab only reaches in).
  float tHere = clamp((d - dP) / cosine, min(tUpper, tLower), max(tUpper, tLower));
#if defined(LAMINA_MASK) && !defined(LAMINA_LABEL_MAP)
  if (maskCutSlab)
  {
    tHere = 0.5 * (tUpper + tLower); // the middle of the part the mask keeps
  }
#endif
#ifdef LAMINA_REGIONS
  if (!inRegion(clamp(d, lower, upper)))
  {
    return false; // another region's sample
  }
#endif
  vec4 texel = sampleVolume(texCoord + texStep * tHere, tHere == (d - dP) / cosine);
  float v = texel.r;
#ifdef LAMINA_MULTI_COMPONENT
  if (any(isnan(texel)) || any(isinf(texel)))
  {
    return false; // non-finite voxels are transparent
  }
  value = classifyComponents(texel, segment, texCoord + texStep * tHere, positionMC + ray * tHere, ray); // composite only
  return true;
#else
  if (isnan(v) || isinf(v))
  {
    return false; // non-finite voxels are transparent
  }
#if defined(LAMINA_TRANSFER_2D) || defined(LAMINA_LABEL_MAP)
  if (blendMode == 0)
  {
    return variantCompositeSlab(v, tHere, segment, cosine, lower, upper, ray, texStep, value);
  }
#endif
  vec4 c = texture(transferFunction, v * valueToTable.x + valueToTable.y);

  if (blendMode == 0)
  {
    vec4 slab;
    if (!compositeSlab(c, v, tHere, tUpper, tLower, segment, texStep, slab))
    {
      return false;
    }
#ifdef LAMINA_GRADIENTS
    float goFactor;
    slab = shadeSample(slab, texCoord + texStep * tHere, positionMC + ray * tHere, ray, goFactor);
    value = slab * goFactor;
#else
    value = slab;
#endif
    return true;
  }
  value = sumTerms(c, v, segment);
  return true;
#endif
#endif // LAMINA_THIN
#endif
}

#ifdef LAMINA_THICK
// A thick slab: this polygon stands for `count` consecutive slices of the lattice, at offsets
// slabs.x + j * sliceSpacing (j < slabs.y), and lies on the plane of the back-most of them. Its
// fragment walks their slabs front to back along its own ray, each clamped to the chord exactly
// as a slice of its own is, and combines them as the blend would have (so the picture is the
// one the separate slices give, within float rounding), then blends once.
flat in vec2 slabs;
const int thickSlabs = LAMINA_THICK; // the most slices a polygon stands for

// The next slab's value combined with what the slabs in front of it gave.
vec4 combineSlabs(vec4 front, vec4 value)
{
  if (blendMode == 0 || blendMode == 5)
  {
    return front + (1.0 - front.a) * value; // front to back
  }
  if (blendMode == 1 || blendMode == 2)
  {
    return vec4(max(front.r, value.r), 0.0, 0.0, 1.0);
  }
  return front + value; // additive, average
}
#endif

void main()
{
  vec4 chord = texelFetch(chords, ivec2(gl_FragCoord.xy), 0);
  if (chord.a == 0.0)
  {
    discard; // the ray misses the volume here, or geometry hides it
  }
  float d = dot(positionMC, sliceNormalWC);
  float cosine = chord.z; // < 0: the ray goes against the normal
  vec3 ray = parallelProjection != 0 ? viewDirectionWC : normalize(positionMC - eyeWC);
  vec3 texStep = textureStep(ray);
#ifdef LAMINA_REGIONS
  findPixelRay();
#endif
  vec4 value;
  float tFirst;
#ifdef LAMINA_AXIS_ALIGNED
  slicePlanes = quadPlanes;
#endif
#ifdef LAMINA_THICK
  int count = int(slabs.y);
#ifdef LAMINA_AXIS_ALIGNED
  // A quad drawn on its own (count -1) keeps its planes; a group's quads have plane coordinate
  // quadPlanes.x + j * quadPlanes.y (linear interpolation), j up the offsets.
  bool ownPlanes = count < 0;
  count = abs(count);
#endif
#ifdef LAMINA_REGIONS
  float dP = latticePlane(d);
#else
  float dP = d;
#endif
  bool found = false;
  value = blendMode == 1 || blendMode == 2 ? vec4(-1e30, 0.0, 0.0, 1.0) : vec4(0.0);
  tFirst = 1e30;
  for (int i = 0; i < thickSlabs; ++i)
  {
    if (i >= count)
    {
      break;
    }
    // Front to back along the ray: down the offsets when the ray goes against the normal.
    int j = cosine < 0.0 ? count - 1 - i : i;
    float dj = slabs.x + float(j) * sliceSpacing;
#ifdef LAMINA_AXIS_ALIGNED
    if (!ownPlanes)
    {
      float pc = clamp(quadPlanes.x + float(j) * quadPlanes.y, 0.0, layerCount - 1.0);
      float p0 = floor(pc);
      slicePlanes = vec3(p0, min(p0 + 1.0, layerCount - 1.0), pc - p0);
    }
#endif
    float t0 = (dj - dP) / cosine;
    float lower, upper;
    vec4 slab;
    float tSlab;
    if (clampSlab(chord, ray, positionMC + ray * t0, dj, lower, upper) &&
      slabValue(dj, dP, cosine, lower, upper, ray, texStep, slab, tSlab))
    {
      value = combineSlabs(value, slab);
      tFirst = min(tFirst, tSlab);
      found = true;
    }
  }
  if (!found)
  {
    discard;
  }
#else
  float lower, upper;
  if (!clampSlab(chord, ray, positionMC, d, lower, upper) ||
    !slabValue(d, d, cosine, lower, upper, ray, texStep, value, tFirst))
  {
    discard;
  }
#endif
  gl_FragData[0] = value;
#ifdef LAMINA_ISOSURFACE
  gl_FragData[1] = vec4(dot(positionMC + ray * tFirst - eyeWC, viewDirectionWC), 0.0, 0.0, 1.0);
#endif
}
