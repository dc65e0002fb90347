// Inserted at "//LAMINA::CropClamp" of vtkTextureSliceFS.glsl and vtkTextureSliceMultiFS.glsl
// (their cropping variants; the including shader defines toBox(direction) and
// boxOfModel(position), the maps from model to box coordinates): cropping
// with region flags (vtkVolumeMapper::SetCroppingRegionFlags): the planes split the box
// into 27 regions, region i + 3j + 9k (i, j, k: 0 below the first plane of x, y, z, 1 between
// the two, 2 above) is kept where its bit is set. A slab is clamped to the run of kept regions
// it overlaps most along its ray (one run, exactly, unless a cut region thinner than a slab lies
// inside it).
uniform vec3 cropLow;     // the planes, box coordinates (axis-aligned: the stack's order)
uniform vec3 cropHigh;
uniform vec3 cropWeights; // each box coordinate's weight in the region index (1, 3, 9)
uniform int cropFlags;

bool cropKeeps(vec3 p)
{
  vec3 index = step(cropLow, p) + step(cropHigh, p);
  int region = int(dot(index, cropWeights) + 0.5);
  return ((cropFlags >> region) & 1) != 0;
}

// [lower, upper] (offsets along the slice normal) clamped to the kept regions, along the ray
// through positionMC (at offset d) with `cosine` = ray . normal; false where it keeps nothing.
bool clampToCropping(vec3 ray, float d, float cosine, inout float lower, inout float upper)
{
  vec3 base = boxOfModel(positionMC);
  if (abs(cosine) < 1e-6)
  {
    return cropKeeps(base); // the ray runs along the slab: one point stands for it
  }
  vec3 rate = toBox(ray) / cosine; // box coordinates per unit of offset
  // The offsets where the ray crosses the six planes, clamped into the slab.
  float o[8];
  o[0] = lower;
  o[7] = upper;
  for (int k = 0; k < 3; ++k)
  {
    float r = abs(rate[k]) > 1e-12 ? rate[k] : 1e-12;
    o[1 + 2 * k] = clamp(d + (cropLow[k] - base[k]) / r, lower, upper);
    o[2 + 2 * k] = clamp(d + (cropHigh[k] - base[k]) / r, lower, upper);
  }
  sortCuts(o);
  // The longest run of kept pieces (an empty piece neither starts nor ends one).
  vec2 best = vec2(0.0, -1.0);
  float runStart = lower;
  bool inRun = false;
  for (int i = 0; i < 7; ++i)
  {
    float a = o[i];
    float b = o[i + 1];
    bool keep = b > a ? cropKeeps(base + rate * (0.5 * (a + b) - d)) : inRun;
    if (keep && !inRun)
    {
      runStart = a;
    }
    if (!keep && inRun && a - runStart > best.y - best.x)
    {
      best = vec2(runStart, a);
    }
    inRun = keep;
  }
  if (inRun && upper - runStart > best.y - best.x)
  {
    best = vec2(runStart, upper);
  }
  if (!(best.y > best.x))
  {
    return false;
  }
  lower = best.x;
  upper = best.y;
  return true;
}
