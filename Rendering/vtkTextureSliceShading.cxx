#include "vtkTextureSliceShading.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceTables.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

namespace lamina
{
void SetGradientUniforms(vtkShaderProgram* program, vtkRenderer* ren, vtkVolumeProperty* property,
  const SliceFrame& f, int axis, const int texDims[3], bool cellData, bool gradientOpacity,
  bool shading, vtkScalarTextureEncoder* encoder)
{
  int order[3] = { 0, 1, 2 };
  if (axis >= 0)
  {
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(axis, order[0], order[1]);
    order[2] = axis;
  }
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
  program->SetUniformi("gradientOpacity", gradientOpacity ? 1 : 0);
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
  }
  SetShadingUniforms(program, ren, property, f.Centre, shading);
}

void SetShadingUniforms(vtkShaderProgram* program, vtkRenderer* ren, vtkVolumeProperty* property,
  const double centre[3], bool shading)
{
  program->SetUniformi("shade", shading ? 1 : 0);
  program->SetUniformf("ambient", static_cast<float>(property->GetAmbient(0)));
  program->SetUniformf("diffuse", static_cast<float>(property->GetDiffuse(0)));
  program->SetUniformf("specular", static_cast<float>(property->GetSpecular(0)));
  program->SetUniformf("specularPower", static_cast<float>(property->GetSpecularPower(0)));
  program->SetUniformi("twoSidedLighting", ren->GetTwoSidedLighting() ? 1 : 0);
  int kinds[6] = { 0, 0, 0, 0, 0, 0 };
  float diffuseColours[6][3], specularColours[6][3], directions[6][3], positions[6][3],
    attenuations[6][3], cones[6], exponents[6];
  int count = 0;
  vtkCollectionSimpleIterator it;
  vtkLightCollection* lights = ren->GetLights();
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch() || count == 6)
    {
      continue;
    }
    const double intensity = light->GetIntensity();
    double position[3], focal[3];
    light->GetTransformedPosition(position);
    light->GetTransformedFocalPoint(focal);
    double direction[3] = { focal[0] - position[0], focal[1] - position[1],
      focal[2] - position[2] };
    vtkMath::Normalize(direction);
    for (int c = 0; c < 3; ++c)
    {
      diffuseColours[count][c] = static_cast<float>(light->GetDiffuseColor()[c] * intensity);
      specularColours[count][c] = static_cast<float>(light->GetSpecularColor()[c] * intensity);
      directions[count][c] = static_cast<float>(direction[c]);
      positions[count][c] = static_cast<float>(position[c] - centre[c]);
      attenuations[count][c] = static_cast<float>(light->GetAttenuationValues()[c]);
    }
    kinds[count] = light->LightTypeIsHeadlight() ? 0 : (light->GetPositional() ? 2 : 1);
    cones[count] = light->GetPositional() && light->GetConeAngle() < 90.0
      ? static_cast<float>(std::cos(vtkMath::RadiansFromDegrees(light->GetConeAngle())))
      : -2.0f;
    exponents[count] = static_cast<float>(light->GetExponent());
    ++count;
  }
  program->SetUniformi("numberOfLights", count);
  if (count > 0)
  {
    program->SetUniform1iv("lightKind", count, kinds);
    program->SetUniform3fv("lightDiffuseColour", count, diffuseColours);
    program->SetUniform3fv("lightSpecularColour", count, specularColours);
    program->SetUniform3fv("lightDirection", count, directions);
    program->SetUniform3fv("lightPosition", count, positions);
    program->SetUniform3fv("lightAttenuation", count, attenuations);
    program->SetUniform1fv("lightConeCosine", count, cones);
    program->SetUniform1fv("lightExponent", count, exponents);
  }
}
}
