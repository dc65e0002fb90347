//VTK::System::Dec

// Slice polygons of vtkTextureSliceVolumeMapper: vertices in world orientation relative to the
// volume's centre ("model" coordinates), with their position in the slicing box (the volume
// grown by one slice spacing), mapped to the volume's box coordinates and to texel space.
in vec4 vertexMC;
in vec3 boxCoord;

uniform mat4 MCDCMatrix;     // model -> clip: VTK's world -> clip with the centre shift
uniform vec3 boxCoordScale;  // slicing box -> volume box coordinates
uniform vec3 boxCoordShift;
uniform vec3 texScale;       // volume box -> texture coordinates (point samples at texel centres)
uniform vec3 texShift;

out vec3 texCoord;
out vec3 positionMC;

void main()
{
  positionMC = vertexMC.xyz;
  texCoord = (boxCoord * boxCoordScale + boxCoordShift) * texScale + texShift;
  gl_Position = MCDCMatrix * vertexMC;
}
