// Inserted at "//LAMINA::Mask" of vtkTextureSliceFS.glsl (its mask variant, LAMINA_MASK; with
// LAMINA_LABEL_MAP a label map): vtkGPUVolumeRayCastMapper's mask input, one label per volume
// sample (a binary mask's 0 or 1), each holding over its nearest sample's cell. A slab is cut
// along its own ray where the ray crosses the cells' faces (up to two faces along each axis:
// the pieces are exact for a slab up to a voxel long along each), and each piece takes the label
// at its middle: a binary mask clamps the slab to the longest run of pieces it keeps (as cropping
// does), a label map composites the pieces, each with its label's row of the label table.
uniform sampler3D maskTexture; // the labels, unsigned normalized (8 or 16 bits)
uniform float maskLabelScale;  // 255 or 65535: texel value -> label
uniform vec3 maskRow0;         // rows of the map from box coordinates to mask texel coordinates
uniform vec3 maskRow1;
uniform vec3 maskRow2;
uniform vec3 maskShift;
uniform vec3 maskDims;         // texels per axis

vec3 maskCoordinate(vec3 b)
{
  return vec3(dot(maskRow0, b), dot(maskRow1, b), dot(maskRow2, b)) + maskShift;
}

int maskLabelAt(vec3 b)
{
  ivec3 i = clamp(ivec3(floor(maskCoordinate(b))), ivec3(0), ivec3(maskDims) - 1);
  return int(texelFetch(maskTexture, i, 0).r * maskLabelScale + 0.5);
}

const int maskPieceCount = 7;
float maskEnds[maskPieceCount + 1]; // the pieces' ends (offsets along the slice normal), ascending
int maskLabels[maskPieceCount];

// [lower, upper] (offsets along the slice normal) along the ray through positionMC (at offset d,
// `cosine` = ray . normal) cut into pieces at the mask's cell faces: their number, ends and
// labels in maskEnds and maskLabels.
int cutAtMask(vec3 ray, float d, float cosine, float lower, float upper)
{
  vec3 base = boxOfModel(positionMC);
  maskEnds[0] = lower;
  if (abs(cosine) < 1e-6)
  {
    maskEnds[1] = upper;
    maskLabels[0] = maskLabelAt(base); // the ray runs along the slab: one point stands for it
    return 1;
  }
  vec3 rate = toBox(ray) / cosine; // box coordinates per unit of offset
  vec3 mLow = maskCoordinate(base + rate * (lower - d));
  vec3 mHigh = maskCoordinate(base + rate * (upper - d));
  int n = 1;
  for (int k = 0; k < 3; ++k)
  {
    float a = min(mLow[k], mHigh[k]);
    float b = max(mLow[k], mHigh[k]);
    float first = floor(a) + 1.0;
    for (int j = 0; j < 2; ++j)
    {
      float face = first + float(j);
      if (face < b)
      {
        maskEnds[n++] = lower + (face - mLow[k]) / (mHigh[k] - mLow[k]) * (upper - lower);
      }
    }
  }
  for (int i = n; i <= maskPieceCount; ++i)
  {
    maskEnds[i] = upper; // the unused ends sort to the back
  }
  sortCuts(maskEnds);
  for (int i = 0; i < maskPieceCount; ++i)
  {
    if (i < n)
    {
      maskLabels[i] = maskLabelAt(base + rate * (0.5 * (maskEnds[i] + maskEnds[i + 1]) - d));
    }
  }
  return n;
}

#ifndef LAMINA_LABEL_MAP
// Whether the mask cut the last slab clamped: its sample is then taken at the middle of what
// is left (the slice's own point may lie outside it).
bool maskCutSlab = false;

// A binary mask: [lower, upper] clamped to the longest run of pieces where the mask is not 0;
// false where it keeps none.
bool clampToMask(vec3 ray, float d, float cosine, inout float lower, inout float upper)
{
  int n = cutAtMask(ray, d, cosine, lower, upper);
  vec2 best = vec2(0.0, -1.0);
  float runStart = lower;
  bool inRun = false;
  for (int i = 0; i < maskPieceCount; ++i)
  {
    if (i >= n)
    {
      break;
    }
    bool keep = maskLabels[i] != 0;
    if (keep && !inRun)
    {
      runStart = maskEnds[i];
    }
    if (keep && maskEnds[i + 1] - runStart > best.y - best.x)
    {
      best = vec2(runStart, maskEnds[i + 1]);
    }
    inRun = keep;
  }
  if (!(best.y > best.x))
  {
    return false;
  }
  maskCutSlab = best.x > lower || best.y < upper;
  lower = best.x;
  upper = best.y;
  return true;
}
#else
uniform sampler2D labelTable;   // row l: label l's premultiplied colour and opacity (unit distance)
uniform vec2 valueToLabelTable; // texel value -> the table's coordinate along a row
uniform int labelRows;          // labels from labelRows up take row 0 (the property's functions)
#ifdef LAMINA_LABEL_GRADIENT_OPACITY
uniform sampler2D labelGradientTable; // row l: label l's gradient opacity (1D table's coordinate)
#endif

// The composite slab [lower, upper] of the sample v (texel value) from the label map: each piece
// with its label's colour and opacity over its own length, front to back; gradient opacity
// (goFactor, the 1D table's) weights the unlabelled pieces, each label's own (at goCoord, the
// gradient magnitude's coordinate in the tables) the labelled ones, as VTK's ray caster weights
// them.
vec4 labelSlab(float v, vec3 ray, float d, float cosine, float lower, float upper, float goFactor,
  float goCoord)
{
  int n = cutAtMask(ray, d, cosine, lower, upper);
  float x = v * valueToLabelTable.x + valueToLabelTable.y;
  float perOffset = 1.0 / (max(abs(cosine), 1e-6) * unitDistance);
  vec4 slab = vec4(0.0);
  for (int i = 0; i < maskPieceCount; ++i)
  {
    if (i >= n)
    {
      break;
    }
    int p = cosine > 0.0 ? i : n - 1 - i; // front to back along the ray
    int label = maskLabels[p];
    int row = label < labelRows ? label : 0;
    vec4 c = texture(labelTable, vec2(x, (float(row) + 0.5) / float(labelRows)));
    vec4 piece = overSegment(c, (maskEnds[p + 1] - maskEnds[p]) * perOffset);
#ifdef LAMINA_LABEL_GRADIENT_OPACITY
    // A labelled piece takes its label's gradient opacity, an unlabelled one the 1D table's.
    piece *= label == 0 ? goFactor
                        : texture(labelGradientTable, vec2(goCoord, (float(row) + 0.5) / float(labelRows))).r;
#else
    piece *= label == 0 ? goFactor : 1.0;
#endif
    slab += (1.0 - slab.a) * piece;
  }
  return slab;
}
#endif
