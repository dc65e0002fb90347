//VTK::System::Dec

// A full-viewport quad for the resolve pass (the attributes vtkOpenGLQuadHelper binds).
in vec4 ndCoordIn;
in vec2 texCoordIn;
out vec2 texCoord;

void main()
{
  texCoord = texCoordIn;
  gl_Position = ndCoordIn;
}
