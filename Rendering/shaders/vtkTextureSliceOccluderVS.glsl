//VTK::System::Dec

// A brick's box for vtkTextureSliceVolumeMapper's occlusion query: drawn at the slices' depth
// (0.5) against the early-termination depth, colour writes off. No sample passing means every
// pixel the brick covers has already terminated: the brick is neither uploaded nor drawn.
in vec4 vertexMC;
uniform mat4 MCDCMatrix;

void main()
{
  gl_Position = MCDCMatrix * vertexMC;
  gl_Position.z = 0.0;
}
