// The region of interest at this pixel: its boundary's crossings along the ray in depth order,
// up to 8, four to a texture (vtkTextureSliceRegionFS.glsl: offsets along the slice normal; the
// first is the eye's own where the eye lies inside the region; 3e38 past the pixel's last); the
// region is the parts between crossings 1-2, 3-4, 5-6 and 7-8.
uniform sampler2D regionLayers0; // crossings 1-4
uniform sampler2D regionLayers1; // crossings 5-8
uniform int regionLayerCount;    // the layers any pixel has

// The part of [lower, upper] in `part` (two crossings), kept when it is the longest so far.
void keepLongest(vec2 part, float lower, float upper, inout vec3 best)
{
  if (part.y < 1e38)
  {
    float lo = max(lower, min(part.x, part.y));
    float hi = min(upper, max(part.x, part.y));
    if (hi - lo > best.z)
    {
      best = vec3(lo, hi, hi - lo);
    }
  }
}

// The slab [lower, upper] clamped to the part of the region it overlaps most (a slab reaching
// over a gap in the region keeps its larger piece: the other is lost, less than a slab long);
// false where it meets none.
bool clampToRegion(inout float lower, inout float upper)
{
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec4 first = texelFetch(regionLayers0, pixel, 0);
  vec3 best = vec3(0.0);
  keepLongest(first.xy, lower, upper, best);
  if (regionLayerCount > 2)
  {
    keepLongest(first.zw, lower, upper, best);
  }
  if (regionLayerCount > 4)
  {
    vec4 second = texelFetch(regionLayers1, pixel, 0);
    keepLongest(second.xy, lower, upper, best);
    keepLongest(second.zw, lower, upper, best);
  }
  if (!(best.z > 0.0))
  {
    return false;
  }
  lower = best.x;
  upper = best.y;
  return true;
}
