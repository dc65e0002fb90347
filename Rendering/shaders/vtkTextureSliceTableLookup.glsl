// Inserted at "//LAMINA::TableLookup" (the including shader declares the four 1D tables
// transferFunction, transferFunction1, transferFunction2 and transferFunction3): table i at table
// coordinate t. A component's table (vtkTextureSliceFS.glsl) or a volume's
// (vtkTextureSliceMultiFS.glsl).
vec4 lookupTable(int i, float t)
{
  if (i == 0)
  {
    return texture(transferFunction, t);
  }
  if (i == 1)
  {
    return texture(transferFunction1, t);
  }
  if (i == 2)
  {
    return texture(transferFunction2, t);
  }
  return texture(transferFunction3, t);
}
