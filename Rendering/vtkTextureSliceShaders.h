// Private to Lamina (not installed, not wrapped).
// The slicing shaders' variants: the blend-mode codes they take, the #defines of a variant, and
// the sources with their defines, made once per variant.
#ifndef vtkTextureSliceShaders_h
#define vtkTextureSliceShaders_h

#include "vtkVolumeMapper.h" // for its blend modes

#include <map>
#include <string>
#include <utility>

namespace lamina
{
// Shader blend-mode codes (see vtkTextureSliceFS.glsl): vtkVolumeMapper's own BlendModes, from
// COMPOSITE_BLEND (0) to SLICE_BLEND (6).
enum ShaderBlend
{
  SB_COMPOSITE = vtkVolumeMapper::COMPOSITE_BLEND,
  SB_MIP = vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
  SB_MINIP = vtkVolumeMapper::MINIMUM_INTENSITY_BLEND,
  SB_AVERAGE = vtkVolumeMapper::AVERAGE_INTENSITY_BLEND,
  SB_ADDITIVE = vtkVolumeMapper::ADDITIVE_BLEND,
  SB_ISOSURFACE = vtkVolumeMapper::ISOSURFACE_BLEND,
  SB_SLICE = vtkVolumeMapper::SLICE_BLEND,
};

// The four 1D tables' samplers as vtkTextureSliceTableLookup.glsl names them (a component's or a
// volume's table i).
constexpr const char* TableSamplers[4] = { "transferFunction", "transferFunction1",
  "transferFunction2", "transferFunction3" };

// Shader variants (#defines at "//LAMINA::Defines").
enum ShaderVariant
{
  VARIANT_MULTI_COMPONENT = 1,
  VARIANT_AXIS_ALIGNED = 2,
  VARIANT_ISOSURFACE = 4,
  VARIANT_GRADIENTS = 8,
  VARIANT_REGIONS = 16,
  VARIANT_PREINTEGRATION = 32,
  VARIANT_REGION_OF_INTEREST = 64,
  VARIANT_TWO_STACKS = 128,       // the resolve: two stacks' accumulations mixed
  VARIANT_SCENE_DEPTH = 4096,     // the chords: opaque geometry's depth stops them
  VARIANT_PEELING = 8192,         // the chords: a segment of VTK's dual depth peeling
  VARIANT_EXTINCTION = 16384,     // the slices: composite opacity from the extinction table
  VARIANT_CROPPING = 32768,       // the slices: cropping region flags (slabs clamped to the kept)
  VARIANT_THIN = 65536,           // the slices: a volume one sample thick (its plane's crossing)
  VARIANT_MASK = 131072,          // the slices: a mask input (binary: slabs clamped to it)
  VARIANT_LABEL_MAP = 262144,     // the slices, with VARIANT_MASK: the mask is a label map
  VARIANT_TRANSFER_2D = 524288,   // the slices: a 2D transfer function (scalar x gradient)
  VARIANT_MULTI_VOLUME = 1048576, // the resolve: several volumes' terms, a channel each
};

// The variant bits of a blend mode (a ShaderBlend), compiled in as LAMINA_BLEND: llvmpipe runs
// the untaken side of a branch on a uniform too, so each blend mode is a program of its own.
// Bits 8-11 (WithDefines() reads them back), below the chord program's flags.
constexpr int BlendVariant(int shaderBlend)
{
  return (shaderBlend + 1) << 8;
}
static_assert(
  BlendVariant(SB_SLICE) < VARIANT_SCENE_DEPTH && BlendVariant(SB_COMPOSITE) > VARIANT_TWO_STACKS,
  "the blend bits overlap the variant flags");

// A shader with "//LAMINA::Defines" replaced by the #defines of a variant (and the shared GLSL
// segments at "//LAMINA::Gradients", "//LAMINA::PixelRay", "//LAMINA::RegionClamp",
// "//LAMINA::CutSort", "//LAMINA::CropClamp", "//LAMINA::Mask", "//LAMINA::Components",
// "//LAMINA::Isosurface", "//LAMINA::TableLookup" and "//LAMINA::Opacity").
// `constants`: more #define lines (a program's compiled-in constants) after the variant's.
std::string WithDefines(const char* source, int variant, const std::string& constants = {});

// The variants of one shader source, made on first use.
class ShaderSources
{
public:
  explicit ShaderSources(const char* source)
    : Source(source)
  {
  }
  const std::string& Get(int variant, const std::string& constants = {});

private:
  const char* Source;
  std::map<std::pair<int, std::string>, std::string> Variants;
};
}

#endif
