// Inserted at "//LAMINA::Isosurface" of vtkTextureSliceFS.glsl (its isosurface variant,
// LAMINA_ISOSURFACE): the crossings of the iso values inside a slab, refined on the field.
#ifdef LAMINA_REGIONS
// The slab [tFront, tBack] (as in one texture) clamped to where this brick's texture holds the
// field (the whole chord when the volume is one brick); the caller counts only crossings inside
// this fragment's region, so each is composited once, by the region that holds it. False where
// the brick holds none of it. (dP: the offset of the fragment's own plane, t's origin.)
bool clampToBrick(float dP, float cosine, float lower, float upper, out float tFront, out float tBack)
{
  vec3 p = toBox(pixelOrigin) + vec3(0.5);
  vec3 r = toBox(pixelRay);
  float t0 = -1e30, t1 = 1e30;
  for (int i = 0; i < 3; ++i)
  {
    if (abs(r[i]) > 1e-12)
    {
      float ta = (brickLow[i] - p[i]) / r[i];
      float tb = (brickHigh[i] - p[i]) / r[i];
      t0 = max(t0, min(ta, tb));
      t1 = min(t1, max(ta, tb));
    }
  }
  float dOrigin = dot(pixelOrigin, sliceNormalWC);
  float rate = dot(pixelRay, sliceNormalWC);
  float o0 = dOrigin + t0 * rate, o1 = dOrigin + t1 * rate;
  float validLower = max(lower, min(o0, o1));
  float validUpper = min(upper, max(o0, o1));
  if (!(validLower < validUpper))
  {
    return false;
  }
  float tUpper = (validUpper - dP) / cosine;
  float tLower = (validLower - dP) / cosine;
  tFront = min(tUpper, tLower);
  tBack = max(tUpper, tLower);
  return true;
}
#endif

// The ray parameter of iso value v's crossing between tFront and tBack (fa, fb: the field minus v
// there, of opposite signs), by isoRefinements steps of the Illinois method.
float refineCrossing(vec3 texStep, float v, float tFront, float tBack, float fa, float fb)
{
  float a = tFront, b = tBack;
  for (int k = 0; k < isoRefinements; ++k)
  {
    float t = (a * fb - b * fa) / (fb - fa);
    float ft = sampleVolume(texCoord + texStep * t, false).r - v;
    if ((ft >= 0.0) == (fa >= 0.0))
    {
      a = t;
      fa = ft;
      fb *= 0.5;
    }
    else
    {
      b = t;
      fb = ft;
      fa *= 0.5;
    }
  }
  return clamp((a * fb - b * fa) / (fb - fa), tFront, tBack);
}

// Every crossing of an iso value inside this slab, located by root refinement between the slab's
// ends (never snapped to a slice), composited front to back with the iso value's colour and
// opacity (VTK's isosurface blend: no opacity correction). The slabs tile the chord, so each
// crossing along the ray is found once; the entry point is not a crossing. firstCrossing: the
// ray parameter of the front-most one (its view depth goes to the second output, blended with
// MIN). False where the slab holds no crossing.
bool isosurfaceSlab(float dP, float cosine, float lower, float upper, vec3 ray, vec3 texStep,
  out vec4 surfaces, out float firstCrossing)
{
  float tUpper = (upper - dP) / cosine;
  float tLower = (lower - dP) / cosine;
  float tFront = min(tUpper, tLower);
  float tBack = max(tUpper, tLower);
#ifdef LAMINA_REGIONS
  if (!clampToBrick(dP, cosine, lower, upper, tFront, tBack))
  {
    return false;
  }
#endif
  float sFront = sampleVolume(texCoord + texStep * tFront, false).r;
  float sBack = sampleVolume(texCoord + texStep * tBack, false).r;
  if (isnan(sFront) || isinf(sFront) || isnan(sBack) || isinf(sBack))
  {
    return false;
  }
  float tCross[8];
  int crossings = 0;
  for (int i = 0; i < 8; ++i)
  {
    tCross[i] = 1e30;
    float v = i < numberOfIsoValues ? isoValues[i] : 0.0;
    if (i < numberOfIsoValues && (sFront >= v) != (sBack >= v))
    {
      float t = refineCrossing(texStep, v, tFront, tBack, sFront - v, sBack - v);
#ifdef LAMINA_REGIONS
      if (!inRegion(dP + t * cosine))
      {
        continue; // another region's crossing
      }
#endif
      tCross[i] = t;
      ++crossings;
    }
  }
  if (crossings == 0)
  {
    return false;
  }
  surfaces = vec4(0.0);
  firstCrossing = 1e30;
  for (int n = 0; n < 8 && n < crossings; ++n)
  {
    // The nearest crossing not yet composited.
    int best = 0;
    for (int i = 1; i < 8; ++i)
    {
      best = tCross[i] < tCross[best] ? i : best;
    }
    float t = tCross[best];
    tCross[best] = 1e30;
    vec4 c = texture(transferFunction, isoValues[best] * valueToTable.x + valueToTable.y);
#ifdef LAMINA_GRADIENTS
    // Lit at the refined crossing itself.
    float goFactor;
    c = shadeSample(c, texCoord + texStep * t, positionMC + ray * t, ray, goFactor);
    c *= goFactor;
#endif
    surfaces += (1.0 - surfaces.a) * c;
    firstCrossing = min(firstCrossing, t);
  }
  return true;
}
