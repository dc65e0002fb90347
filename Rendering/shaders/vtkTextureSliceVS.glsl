//VTK::System::Dec

// Slice polygons of vtkTextureSliceVolumeMapper: vertices in world orientation relative to the
// volume's centre ("model" coordinates), with their 3D texture coordinates (box space in
// [0,1]^3, mapped to texel space by the uniform transform).
in vec4 vertexMC;
in vec3 boxCoord;

uniform mat4 MCDCMatrix;   // model -> clip: VTK's world -> clip with the centre shift
uniform vec3 texScale;     // box space -> texture space: point data sample at texel centres
uniform vec3 texShift;

out vec3 texCoord;
out vec3 positionMC;
out vec3 boxPosition;

void main()
{
  positionMC = vertexMC.xyz;
  boxPosition = boxCoord;
  texCoord = boxCoord * texScale + texShift;
  gl_Position = MCDCMatrix * vertexMC;
}
