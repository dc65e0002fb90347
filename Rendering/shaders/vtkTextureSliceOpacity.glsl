// Inserted at "//LAMINA::Opacity" of vtkTextureSliceFS.glsl and vtkTextureSliceMultiFS.glsl: a
// table entry's opacity taken from the length it holds to another.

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

// Premultiplied colour and opacity of a table entry (for the unit distance) over a segment.
vec4 overSegment(vec4 c, float e)
{
  float a = correctOpacity(c.a, e);
  // The table holds premultiplied colour for the unit distance: rescale it to the new alpha.
  float ratio = c.a > 1e-7 ? a / c.a : e;
  return vec4(c.rgb * ratio, a);
}
