// Private to Lamina (not installed, not wrapped).
// The slice shader's gradient terms (one-voxel steps, index differences to world gradients, the
// gradient-opacity table's scale) and its Phong shading: the property's coefficients and the
// renderer's lights that are on (at most 6), as VTK's ray caster lights a volume.
#ifndef vtkTextureSliceShading_h
#define vtkTextureSliceShading_h

#include <string>

class vtkRenderer;
class vtkScalarTextureEncoder;
class vtkShaderProgram;
class vtkVolumeProperty;

namespace lamina
{
struct SliceFrame;

/// The gradient uniforms for one pass (or brick) of `texDims` texels: one-voxel steps and the
/// map from index differences to world gradients (in the pass's texture order: in-plane axes,
/// then the slicing axis, for stack `axis`; -1: a 3D texture), the gradient-opacity table's
/// scale, then the shading uniforms (SetShadingUniforms()). `encoders`: each component's (the
/// first `components`; for multi-component data each component's terms and coefficients too).
void SetGradientUniforms(vtkShaderProgram* program, vtkRenderer* ren, vtkVolumeProperty* property,
  const SliceFrame& f, int axis, const int texDims[3], bool cellData, bool shading,
  vtkScalarTextureEncoder* const* encoders, int components);

/// The #defines the slice shader compiles in for shading: whether it shades and weights by
/// gradient opacity, and how many lights of which kinds (the renderer's that are on, at most 6),
/// so that a program carries the code of those lights only.
// The shader's compile-time constants: shading on or off, gradient opacity, the lights' count
// and kinds, the specular model (vtkTextureSliceVolumeMapper::SpecularModels).
std::string ShadingDefines(vtkRenderer* ren, bool shading, bool gradientOpacity, int specularModel);

/// The property's Phong coefficients, two-sided lighting and the renderer's
/// lights that are on (at most 6; positions relative to the model origin `centre`).
void SetShadingUniforms(vtkShaderProgram* program, vtkRenderer* ren, vtkVolumeProperty* property,
  const double centre[3], bool shading);
}

#endif
