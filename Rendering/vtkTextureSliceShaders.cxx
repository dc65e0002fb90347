#include "vtkTextureSliceShaders.h"

#include "vtkShaderProgram.h"

#include "vtkTextureSliceComponents.h"
#include "vtkTextureSliceCropClamp.h"
#include "vtkTextureSliceCutSort.h"
#include "vtkTextureSliceGradients.h"
#include "vtkTextureSliceIsosurface.h"
#include "vtkTextureSliceMaskPieces.h"
#include "vtkTextureSliceOpacity.h"
#include "vtkTextureSlicePixelRay.h"
#include "vtkTextureSliceRegionClamp.h"
#include "vtkTextureSliceTableLookup.h"

namespace lamina
{
std::string WithDefines(const char* source, int variant, const std::string& constants)
{
  static const struct
  {
    int Flag;
    const char* Define;
  } defines[] = {
    { VARIANT_MULTI_COMPONENT, "#define LAMINA_MULTI_COMPONENT\n" },
    { VARIANT_AXIS_ALIGNED, "#define LAMINA_AXIS_ALIGNED\n" },
    { VARIANT_ISOSURFACE, "#define LAMINA_ISOSURFACE\n" },
    { VARIANT_GRADIENTS, "#define LAMINA_GRADIENTS\n" },
    { VARIANT_REGIONS, "#define LAMINA_REGIONS\n" },
    { VARIANT_PREINTEGRATION, "#define LAMINA_PREINTEGRATION\n" },
    { VARIANT_REGION_OF_INTEREST, "#define LAMINA_REGION_OF_INTEREST\n" },
    { VARIANT_TWO_STACKS, "#define LAMINA_TWO_STACKS\n" },
    { VARIANT_SCENE_DEPTH, "#define LAMINA_SCENE_DEPTH\n" },
    { VARIANT_PEELING, "#define LAMINA_PEELING\n" },
    { VARIANT_EXTINCTION, "#define LAMINA_EXTINCTION\n" },
    { VARIANT_CROPPING, "#define LAMINA_CROPPING\n" },
    { VARIANT_THIN, "#define LAMINA_THIN\n" },
    { VARIANT_MASK, "#define LAMINA_MASK\n" },
    { VARIANT_LABEL_MAP, "#define LAMINA_LABEL_MAP\n" },
    { VARIANT_TRANSFER_2D, "#define LAMINA_TRANSFER_2D\n" },
    { VARIANT_MULTI_VOLUME, "#define LAMINA_MULTI_VOLUME\n" },
  };
  std::string text;
  for (const auto& d : defines)
  {
    if (variant & d.Flag)
    {
      text += d.Define;
    }
  }
  if (const int blend = (variant >> 8) & 15)
  {
    text += "#define LAMINA_BLEND " + std::to_string(blend - 1) + "\n";
  }
  std::string shader = source;
  vtkShaderProgram::Substitute(shader, "//LAMINA::Defines", text + constants);
  vtkShaderProgram::Substitute(shader, "//LAMINA::Gradients", vtkTextureSliceGradients);
  vtkShaderProgram::Substitute(shader, "//LAMINA::PixelRay", vtkTextureSlicePixelRay);
  vtkShaderProgram::Substitute(shader, "//LAMINA::RegionClamp", vtkTextureSliceRegionClamp);
  vtkShaderProgram::Substitute(shader, "//LAMINA::CutSort", vtkTextureSliceCutSort);
  vtkShaderProgram::Substitute(shader, "//LAMINA::CropClamp", vtkTextureSliceCropClamp);
  vtkShaderProgram::Substitute(shader, "//LAMINA::Mask", vtkTextureSliceMaskPieces);
  vtkShaderProgram::Substitute(shader, "//LAMINA::Components", vtkTextureSliceComponents);
  vtkShaderProgram::Substitute(shader, "//LAMINA::Isosurface", vtkTextureSliceIsosurface);
  vtkShaderProgram::Substitute(shader, "//LAMINA::TableLookup", vtkTextureSliceTableLookup);
  vtkShaderProgram::Substitute(shader, "//LAMINA::Opacity", vtkTextureSliceOpacity);
  return shader;
}

const std::string& ShaderSources::Get(int variant, const std::string& constants)
{
  const auto key = std::make_pair(variant, constants);
  auto it = this->Variants.find(key);
  if (it == this->Variants.end())
  {
    it = this->Variants.emplace(key, WithDefines(this->Source, variant, constants)).first;
  }
  return it->second;
}
}
