//VTK::System::Dec
// The mapper defines LAMINA_AXIS_ALIGNED here for the axis-aligned mode's variant.
//LAMINA::Defines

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
uniform int constantDepth;   // 1: every vertex at depth 0.5 (the early-termination test)

out vec3 texCoord;
out vec3 positionMC;
// The vertex's region of visible blocks or brick (box coordinates, in the stack's texture order
// in the axis-aligned mode; a sample counts where low <= p < high), used with several regions.
in vec3 regionLow;
in vec3 regionHigh;
flat out vec3 regionLowBox;
flat out vec3 regionHighBox;
// Thick polygons: the slices the polygon stands for, (lowest offset, count).
in vec2 slabGroup;
flat out vec2 slabs;
#ifdef LAMINA_AXIS_ALIGNED
// Axis-aligned quads: boxCoord is (s, t, r) over the box, s and t along the stack's in-plane
// axes, r along its slicing axis; planes are the quad's two voxel planes and their weight.
in vec3 planes;
flat out vec3 quadPlanes;
#endif

void main()
{
  positionMC = vertexMC.xyz;
#ifdef LAMINA_AXIS_ALIGNED
  quadPlanes = planes;
#endif
  vec3 box = boxCoord * boxCoordScale + boxCoordShift;
  texCoord = box * texScale + texShift;
  regionLowBox = regionLow;
  regionHighBox = regionHigh;
  slabs = slabGroup;
  gl_Position = MCDCMatrix * vertexMC;
  if (constantDepth != 0)
  {
    gl_Position.z = 0.0;
  }
}
