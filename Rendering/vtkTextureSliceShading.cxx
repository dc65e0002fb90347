#include "vtkTextureSliceShading.h"

#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkSpecularModelPrivate.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceTables.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lamina
{
void SetGradientUniforms(vtkShaderProgram* program, vtkRenderer* ren, vtkVolumeProperty* property,
  const SliceFrame& f, int axis, const int texDims[3], bool cellData, bool shading,
  vtkScalarTextureEncoder* const* encoders, int components)
{
  vtkScalarTextureEncoder* encoder = encoders[0];
  int order[3];
  BoxAxisOrder(axis, order);
  float step[3];
  for (int k = 0; k < 3; ++k)
  {
    const int a = order[k];
    // Texel space (3D texture, a stack's in-plane axes): 1/N; a stack's r: one plane of the box.
    const bool planeAxis = axis >= 0 && k == 2;
    const double planes = planeAxis ? (cellData ? texDims[a] : texDims[a] - 1.0) : texDims[a];
    step[k] = static_cast<float>(1.0 / std::max(1.0, planes));
  }
  program->SetUniform3f("gradientStep", step);
  const char* rows[3] = { "gradientToWorld0", "gradientToWorld1", "gradientToWorld2" };
  for (int c = 0; c < 3; ++c)
  {
    const float row[3] = { static_cast<float>(f.Inverse[order[0]][c]),
      static_cast<float>(f.Inverse[order[1]][c]), static_cast<float>(f.Inverse[order[2]][c]) };
    program->SetUniform3f(rows[c], row);
  }
  program->SetUniformf("texelToValue", static_cast<float>(encoder->GetValueScale()));
  {
    // VTK's ray caster looks the table up at |gradient| times the mean voxel spacing.
    const double* range = encoder->GetFiniteRange();
    const double width = range[1] > range[0] ? range[1] - range[0] : 1.0;
    const double meanSpacing = (ColumnNorm(f.IndexToWorld, 0) + ColumnNorm(f.IndexToWorld, 1) +
                                 ColumnNorm(f.IndexToWorld, 2)) /
      3.0;
    const double n = TransferTables::GradientTableSize;
    const float toTable[2] = { static_cast<float>(meanSpacing / (0.25 * width) * (n - 1) / n),
      static_cast<float>(0.5 / n) };
    program->SetUniform2f("gradientToTable", toTable);
    program->SetUniformf("gradientToUnit", static_cast<float>(meanSpacing / (0.25 * width)));
    if (components > 1)
    {
      float texelToValues[4] = { 1, 1, 1, 1 }, toUnits[4] = { 0, 0, 0, 0 }, lighting[4][4];
      for (int i = 0; i < 4; ++i)
      {
        const int c = i < components ? i : 0;
        const double* r = encoders[c]->GetFiniteRange();
        const double w = r[1] > r[0] ? r[1] - r[0] : 1.0;
        texelToValues[i] = static_cast<float>(encoders[c]->GetValueScale());
        toUnits[i] = static_cast<float>(meanSpacing / (0.25 * w));
        lighting[i][0] = static_cast<float>(property->GetAmbient(c));
        lighting[i][1] = static_cast<float>(property->GetDiffuse(c));
        lighting[i][2] = static_cast<float>(property->GetSpecular(c));
        lighting[i][3] = static_cast<float>(property->GetSpecularPower(c));
      }
      program->SetUniform1fv("texelToValues", 4, texelToValues);
      program->SetUniform1fv("gradientToUnits", 4, toUnits);
      program->SetUniform4fv("componentLighting", 4, lighting);
    }
  }
  SetShadingUniforms(program, ren, property, f.Centre, shading);
}

namespace
{
// The renderer's lights that are on (the first 6), as the shader takes them.
struct Lights
{
  int Count = 0;
  int Kinds[6] = { 0, 0, 0, 0, 0, 0 }; // 0 headlight, 1 directional, 2 positional
  float DiffuseColours[6][3], SpecularColours[6][3], Directions[6][3], Positions[6][3],
    Attenuations[6][3], Cones[6], Exponents[6];
};

// Positions relative to the model origin `centre`.
void CollectLights(vtkRenderer* ren, const double centre[3], Lights& l)
{
  vtkCollectionSimpleIterator it;
  vtkLightCollection* lights = ren->GetLights();
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch() || l.Count == 6)
    {
      continue;
    }
    const int i = l.Count++;
    const double intensity = light->GetIntensity();
    double position[3], focal[3];
    light->GetTransformedPosition(position);
    light->GetTransformedFocalPoint(focal);
    double direction[3] = { focal[0] - position[0], focal[1] - position[1],
      focal[2] - position[2] };
    vtkMath::Normalize(direction);
    for (int c = 0; c < 3; ++c)
    {
      l.DiffuseColours[i][c] = static_cast<float>(light->GetDiffuseColor()[c] * intensity);
      l.SpecularColours[i][c] = static_cast<float>(light->GetSpecularColor()[c] * intensity);
      l.Directions[i][c] = static_cast<float>(direction[c]);
      l.Positions[i][c] = static_cast<float>(position[c] - centre[c]);
      l.Attenuations[i][c] = static_cast<float>(light->GetAttenuationValues()[c]);
    }
    l.Kinds[i] = light->LightTypeIsHeadlight() ? 0 : (light->GetPositional() ? 2 : 1);
    l.Cones[i] = light->GetPositional() && light->GetConeAngle() < 90.0
      ? static_cast<float>(std::cos(vtkMath::RadiansFromDegrees(light->GetConeAngle())))
      : -2.0f;
    l.Exponents[i] = static_cast<float>(light->GetExponent());
  }
}
}

std::string ShadingDefines(vtkRenderer* ren, bool shading, bool gradientOpacity, int specularModel)
{
  const double origin[3] = { 0.0, 0.0, 0.0 };
  Lights l;
  if (shading)
  {
    CollectLights(ren, origin, l);
  }
  std::string text = std::string("#define LAMINA_SHADE ") + (shading ? "1" : "0") +
    "\n#define LAMINA_GRADIENT_OPACITY " + (gradientOpacity ? "1" : "0") +
    "\n#define LAMINA_SPECULAR_MODEL " + std::to_string(specularModel) +
    "\n#define LAMINA_LIGHTS " + std::to_string(l.Count) + "\n#define LAMINA_LIGHT_KINDS ";
  for (int i = 0; i < 6; ++i)
  {
    text += std::to_string(l.Kinds[i]) + (i < 5 ? ", " : "\n");
  }
  return text;
}

void SetShadingUniforms(vtkShaderProgram* program, vtkRenderer* ren, vtkVolumeProperty* property,
  const double centre[3], bool shading)
{
  program->SetUniformf("ambient", static_cast<float>(property->GetAmbient(0)));
  program->SetUniformf("diffuse", static_cast<float>(property->GetDiffuse(0)));
  program->SetUniformf("specular", static_cast<float>(property->GetSpecular(0)));
  program->SetUniformf("specularPower", static_cast<float>(property->GetSpecularPower(0)));
  program->SetUniformi("twoSidedLighting", ren->GetTwoSidedLighting() ? 1 : 0);
  if (!shading)
  {
    return;
  }
  Lights l;
  CollectLights(ren, centre, l);
  if (l.Count > 0)
  {
    program->SetUniform3fv("lightDiffuseColour", l.Count, l.DiffuseColours);
    program->SetUniform3fv("lightSpecularColour", l.Count, l.SpecularColours);
    program->SetUniform3fv("lightDirection", l.Count, l.Directions);
    program->SetUniform3fv("lightPosition", l.Count, l.Positions);
    program->SetUniform3fv("lightAttenuation", l.Count, l.Attenuations);
    program->SetUniform1fv("lightConeCosine", l.Count, l.Cones);
    program->SetUniform1fv("lightExponent", l.Count, l.Exponents);
  }
}
}

//------------------------------------------------------------------------------
int vtkTextureSliceVolumeMapper::GetVTKSpecularModel()
{
  return lamina::VTKSpecularModel() == 1 ? SPECULAR_PHONG : SPECULAR_BLINN_PHONG;
}
