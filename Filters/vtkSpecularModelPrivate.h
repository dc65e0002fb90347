// The specular term of gradient shading that VTK's own GPU ray caster takes, as Lamina's mappers
// and reference integrators take it by default (their SetSpecularModel). The VTK's version
// decides it in cmake/LaminaFlavour.cmake, the one place for the flavours' differences
// (LAMINA_VTK_SPECULAR_MODEL): 0 Blinn-Phong, (N.H)^p with H halfway between the light and the
// viewer, as VTK 9.1's vtkVolumeShaderComposer.h lights a sample; 1 Phong, (R.V)^p with R the
// direction to the light mirrored about N, as the shader composer of ParaView 5.11's VTK 9.2 and
// of VTK 9.3 does (`vDotR` in their shader source).
#ifndef vtkSpecularModelPrivate_h
#define vtkSpecularModelPrivate_h

#if !defined(LAMINA_VTK_SPECULAR_MODEL) ||                                                         \
  (LAMINA_VTK_SPECULAR_MODEL != 0 && LAMINA_VTK_SPECULAR_MODEL != 1)
#error "LAMINA_VTK_SPECULAR_MODEL must be 0 or 1 (cmake/LaminaFlavour.cmake sets it)"
#endif

namespace lamina
{
constexpr int VTKSpecularModel()
{
  return LAMINA_VTK_SPECULAR_MODEL;
}
}

#endif
