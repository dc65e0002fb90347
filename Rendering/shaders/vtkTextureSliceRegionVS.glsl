//VTK::System::Dec

// The boundary triangles of vtkTextureSliceVolumeMapper's region of interest, in the region's
// own (data) coordinates, for the depth-peeling passes that find every pixel's crossings.
in vec4 vertexDC; // a boundary corner in the data's coordinates

uniform mat4 dataToModel; // data -> model (world relative to the volume centre)
uniform mat4 MCDCMatrix;  // model -> clip

out vec3 positionMC;

void main()
{
  vec4 p = dataToModel * vertexDC;
  positionMC = p.xyz;
  gl_Position = MCDCMatrix * p;
}
