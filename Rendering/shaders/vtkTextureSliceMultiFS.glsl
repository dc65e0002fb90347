//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// The mapper defines LAMINA_REGION_OF_INTEREST here when a region of interest cuts volume 0.
//LAMINA::Defines

// Several volumes in one scene (vtkMultiVolume), for vtkTextureSliceVolumeMapper: one set of
// view-aligned slices through the box around them all, on the world lattice; each fragment's slab
// (the half-way planes to its neighbours) holds every volume that reaches into it, each clamped
// to that volume's own per-pixel chord, sampled from its own 3D texture through its own
// transform and classified through its own table. The media add up in the slab: optical depth
// tau = sum tau_i, colour the tau-weighted mean of the volumes' colours, opacity 1 - exp(-tau)
// (exact for media constant over the slab). Composited back to front (premultiplied OVER) into
// a float target.
in vec3 texCoord; // unused: each volume has its own map
in vec3 positionMC;

uniform int numberOfVolumes;   // at most 4
uniform sampler3D volume0;
uniform sampler3D volume1;
uniform sampler3D volume2;
uniform sampler3D volume3;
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

uniform vec3 eyeWC;             // camera position relative to the model origin
uniform vec3 viewDirectionWC;
uniform int parallelProjection;
uniform vec3 sliceNormalWC;     // towards the camera
uniform float sliceSpacing;
uniform float nearPlane;        // offset of the near plane along the normal

#ifdef LAMINA_REGION_OF_INTEREST
//LAMINA::RegionClamp
#endif

//LAMINA::TableLookup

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

vec4 classify(int i, vec3 coord)
{
  float v;
  if (i == 0)
  {
    v = texture(volume0, coord).r;
  }
  else if (i == 1)
  {
    v = texture(volume1, coord).r;
  }
  else if (i == 2)
  {
    v = texture(volume2, coord).r;
  }
  else
  {
    v = texture(volume3, coord).r;
  }
  if (isnan(v) || isinf(v))
  {
    return vec4(0.0); // non-finite voxels are transparent
  }
  return lookupTable(i, v * valueToTable[i].x + valueToTable[i].y);
}

void main()
{
  float d = dot(positionMC, sliceNormalWC);
  // A slice within a ten-thousandth of a spacing of the near plane counts as clipped; the
  // front-most one behind it stands for every chord up to the near plane.
  float nearLimit = nearPlane - 1e-4 * sliceSpacing;
  if (d > nearLimit)
  {
    discard;
  }
  vec3 ray = parallelProjection != 0 ? viewDirectionWC : normalize(positionMC - eyeWC);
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
    float upper = d + sliceSpacing > nearLimit ? chord.y : min(d + 0.5 * sliceSpacing, chord.y);
#ifdef LAMINA_REGION_OF_INTEREST
    if (i == 0 && !clampToRegion(lower, upper))
    {
      continue; // volume 0 is drawn inside the region only
    }
#endif
    if (!(lower < upper))
    {
      continue;
    }
    float cosine = chord.z;
    float segment = (upper - lower) / max(abs(cosine), 1e-6);
    // The sample: at the fragment inside the chord, else at the chord's nearest end.
    float t = (clamp(d, lower, upper) - d) / cosine;
    vec4 p = vec4(positionMC + ray * t, 1.0);
    vec3 coord = vec3(dot(textureRows[3 * i], p), dot(textureRows[3 * i + 1], p),
      dot(textureRows[3 * i + 2], p));
    vec4 c = classify(i, coord);
    if (c.a <= 0.0)
    {
      continue;
    }
    float tauI = (c.a >= 1.0 ? 80.0 : -log(1.0 - c.a)) * segment / unitDistance[i];
    tau += tauI;
    colour += tauI * c.rgb / c.a;
  }
  if (!(tau > 0.0))
  {
    discard;
  }
  float alpha = 1.0 - exp(-tau);
  gl_FragData[0] = vec4(colour / tau * alpha, alpha);
}
