// Inserted at "//LAMINA::CutSort" of vtkTextureSliceFS.glsl and vtkTextureSliceMultiFS.glsl:
// the cut points of a slab (cropping planes, mask cell faces) put in order.

// Insertion sort of o[1..6] (o[0] and o[7] are the slab's ends), without branches: on llvmpipe a
// conditional swap in a loop left the pieces out of order where a slab crossed cuts along two
// axes.
void sortCuts(inout float o[8])
{
  for (int i = 2; i < 7; ++i)
  {
    for (int j = i; j > 1; --j)
    {
      float a = min(o[j - 1], o[j]);
      float b = max(o[j - 1], o[j]);
      o[j - 1] = a;
      o[j] = b;
    }
  }
}
