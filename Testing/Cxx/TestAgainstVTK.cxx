// vtkTextureSliceVolumeMapper (both slicing modes) against VTK's own mappers in the same
// process: vtkGPUVolumeRayCastMapper, vtkFixedPointVolumeRayCastMapper where it supports the
// mode, and for isosurfaces the polygonal surface of the same value (vtkFlyingEdges3D ->
// vtkPolyDataMapper, same lights). Matched settings: automatic sample-distance adjustment and
// jittering off, sample distance = the smallest voxel spacing / 2 (2 slices per voxel), the
// same property, camera and window. Our float result is compared with VTK's 8-bit window
// (premultiplied RGBA over transparent black). Where ours differs from VTK's because ours is
// closer to the exact integral, the test measures both against the fp64 reference integrator.
#define LAMINA_TEST_PREFIX "AgainstVTK"
#include "LaminaMapperTestScene.h"

#include "vtkContourValues.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFlyingEdges3D.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageInterpolator.h"
#include "vtkImplicitFunction.h"
#include "vtkLight.h"
#include "vtkMarschnerLobbSource.h"
#include "vtkMath.h"
#include "vtkPlane.h"
#include "vtkRTAnalyticSource.h"
#include "vtkUnsignedCharArray.h"

#include <functional>

#include <map>

namespace
{
// Marschner-Lobb's signal itself (MarschnerLobbImage samples it).
double MarschnerLobb(double x, double y, double z)
{
  return vtkMarschnerLobbSource::Evaluate(x, y, z);
}

// One scene, four volume mappers: ours in both modes and VTK's two ray casters, each set up for
// the comparison; Render(which) swaps the volume's mapper and returns the premultiplied RGBA.
struct Peers : Scene
{
  vtkNew<vtkTextureSliceVolumeMapper> Ours2D;
  vtkNew<vtkGPUVolumeRayCastMapper> GPU;
  vtkNew<vtkFixedPointVolumeRayCastMapper> CPU;

  Peers(int w, int h)
    : Scene(w, h)
  {
    this->Ours2D->SetSlicingModeToAxisAligned();
    this->Ours2D->KeepFloatResultOn();
    for (vtkTextureSliceVolumeMapper* m : { this->Mapper.GetPointer(), this->Ours2D.GetPointer() })
    {
      m->SetSlicesPerVoxel(2.0);
    }
    this->GPU->SetAutoAdjustSampleDistances(0);
    this->GPU->SetLockSampleDistanceToInputSpacing(0);
    this->GPU->SetUseJittering(0);
    this->CPU->SetAutoAdjustSampleDistances(0);
    this->CPU->SetLockSampleDistanceToInputSpacing(0);
    this->CPU->SetImageSampleDistance(1.0);
  }

  void SetInput(vtkImageData* image)
  {
    this->Scene::SetInput(image);
    this->Ours2D->SetInputData(image);
    this->GPU->SetInputData(image);
    this->CPU->SetInputData(image);
    double* spacing = image->GetSpacing();
    const double d = 0.5 * std::min(spacing[0], std::min(spacing[1], spacing[2]));
    this->GPU->SetSampleDistance(static_cast<float>(d));
    this->CPU->SetSampleDistance(static_cast<float>(d));
    this->CPU->SetInteractiveSampleDistance(static_cast<float>(d));
  }

  void SetBlendMode(int blend)
  {
    for (vtkVolumeMapper* m : std::initializer_list<vtkVolumeMapper*>{ this->Mapper.GetPointer(),
           this->Ours2D.GetPointer(), this->GPU.GetPointer(), this->CPU.GetPointer() })
    {
      m->SetBlendMode(blend);
    }
  }

  // "2d", "3d", "gpu", "cpu": that mapper's picture (ours: the float result; VTK's: the window).
  vtkSmartPointer<vtkImageData> RenderWith(const std::string& which)
  {
    vtkVolumeMapper* m = which == "3d" ? static_cast<vtkVolumeMapper*>(this->Mapper.GetPointer())
      : which == "2d"                  ? this->Ours2D.GetPointer()
      : which == "gpu"                 ? static_cast<vtkVolumeMapper*>(this->GPU.GetPointer())
                                       : this->CPU.GetPointer();
    this->Volume->SetMapper(m);
    if (which == "2d" || which == "3d")
    {
      this->Window->Render();
      auto* ours = static_cast<vtkTextureSliceVolumeMapper*>(m);
      EXPECT_TRUE(ours->GetLastRenderStatistics()->GetRendered()) << which;
      auto out = vtkSmartPointer<vtkImageData>::New();
      out->DeepCopy(ours->GetFloatResult());
      return out;
    }
    return lamina_test::RenderRGBA(this->Window);
  }
};

double RMSE(vtkImageData* a, vtkImageData* b)
{
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(a, b));
  return cmp->GetRMSE();
}

// What llvmpipe measures for each comparison (egl and xvfb alike; a rerun is bit-identical, and
// llvmpipe's code for another CPU moves these RMSEs by under 0.1%): ours in both modes against
// VTK's GPU ray caster (E3, E2), and in the unshaded modes against the fp64 reference (R3, R2;
// 0 where not measured). On llvmpipe each is asserted within 1.1x: a tenth more is a regression,
// of ours or of VTK's picture of the scene.
struct Measured
{
  double E3, E2, R3, R2;
};

// The entry of `label` in a table of llvmpipe measurements; a failure naming it where there is
// none (then 1 everywhere, which no bound below 1 lets pass).
const Measured& FindMeasured(const std::map<std::string, Measured>& table, const std::string& label)
{
  static const Measured none = { 1.0, 1.0, 1.0, 1.0 };
  const auto it = table.find(label);
  EXPECT_NE(it, table.end()) << label << ": no llvmpipe measurement to bound it by";
  return it == table.end() ? none : it->second;
}

const Measured& LlvmpipeMeasured(const std::string& label)
{
  static const std::map<std::string, Measured> table = {
    { "wavelet composite perspective", { 0.002362, 0.002373, 8.907e-05, 0.0001638 } },
    { "wavelet composite parallel", { 0.001989, 0.001998, 6.975e-05, 0.0001076 } },
    { "wavelet shaded perspective", { 0.002264, 0.002442, 0, 0 } },
    { "wavelet shaded parallel", { 0.001933, 0.002115, 0, 0 } },
    { "wavelet mip perspective", { 0.001044, 0.001042, 3.686e-05, 4.868e-05 } },
    { "wavelet mip parallel", { 0.0008806, 0.0008789, 3.089e-05, 3.795e-05 } },
    { "wavelet minip perspective", { 0.001639, 0.001627, 6.059e-05, 7.496e-05 } },
    { "wavelet minip parallel", { 0.001331, 0.001327, 4.782e-05, 5.131e-05 } },
    { "wavelet additive perspective", { 0.001925, 0.001951, 0.0001006, 0.0001615 } },
    { "wavelet additive parallel", { 0.001634, 0.001657, 8.19e-05, 9.443e-05 } },
    { "wavelet average perspective", { 0.0008495, 0.0008493, 8.161e-06, 1.681e-05 } },
    { "wavelet average parallel", { 0.0007237, 0.000724, 7.63e-06, 1.049e-05 } },
    { "marschner-lobb composite perspective", { 0.005132, 0.005145, 0.0002151, 0.0004056 } },
    { "marschner-lobb composite parallel", { 0.005177, 0.005177, 0.0001285, 0.0002122 } },
    { "marschner-lobb shaded perspective", { 0.004885, 0.00508, 0, 0 } },
    { "marschner-lobb shaded parallel", { 0.005293, 0.005405, 0, 0 } },
    { "marschner-lobb mip perspective", { 0.002654, 0.00262, 0.0002001, 0.0002477 } },
    { "marschner-lobb mip parallel", { 0.002203, 0.00221, 0.0001612, 0.0001572 } },
    { "marschner-lobb minip perspective", { 0.001875, 0.001865, 7.94e-05, 9.088e-05 } },
    { "marschner-lobb minip parallel", { 0.002358, 0.002368, 0.0001079, 9.469e-05 } },
    { "marschner-lobb additive perspective", { 0.007834, 0.007847, 0.0002435, 0.0003991 } },
    { "marschner-lobb additive parallel", { 0.008088, 0.008098, 0.0001446, 0.0002663 } },
    { "marschner-lobb average perspective", { 0.000925, 0.0009092, 5.012e-05, 8.027e-05 } },
    { "marschner-lobb average parallel", { 0.0009471, 0.0009297, 6.433e-05, 0.0001052 } },
    { "mri composite perspective", { 0.002863, 0.003067, 0.0007343, 0.002544 } },
    { "mri composite parallel", { 0.003441, 0.003507, 0.0007988, 0.002461 } },
    { "mri shaded perspective", { 0.005119, 0.006033, 0, 0 } },
    { "mri shaded parallel", { 0.005836, 0.006687, 0, 0 } },
    { "mri mip perspective", { 0.007802, 0.007233, 0.001059, 0.00164 } },
    { "mri mip parallel", { 0.008269, 0.007694, 0.001149, 0.001698 } },
    { "mri minip perspective", { 0.0005153, 0.0005085, 2.351e-05, 2.392e-05 } },
    { "mri minip parallel", { 0.0006692, 0.000664, 2.384e-05, 2.569e-05 } },
    { "mri additive perspective", { 0.00482, 0.004628, 0.001231, 0.004549 } },
    { "mri additive parallel", { 0.00551, 0.004967, 0.001338, 0.00434 } },
    { "mri average perspective", { 0.0007149, 0.000706, 3.977e-05, 0.0001293 } },
    { "mri average parallel", { 0.0008853, 0.0008736, 5.071e-05, 0.0001333 } },
    { "wavelet gradient-opacity", { 0.002186, 0.002323, 0, 0 } },
    { "wavelet gradient-opacity-shaded", { 0.001787, 0.001859, 0, 0 } },
    { "wavelet scene-light", { 0.003095, 0.003181, 0, 0 } },
    { "wavelet spot-light", { 0.007369, 0.007412, 0, 0 } },
    { "marschner-lobb gradient-opacity", { 0.004284, 0.004204, 0, 0 } },
    { "marschner-lobb gradient-opacity-shaded", { 0.003509, 0.003559, 0, 0 } },
    { "marschner-lobb scene-light", { 0.007024, 0.007098, 0, 0 } },
    { "marschner-lobb spot-light", { 0.0138, 0.01384, 0, 0 } },
    // VTK 9.2's and 9.3's ray caster (Phong's R.V) lights a positional light two-sided with
    // |R.V|^p, R built from |N.L|: highlights where R points away from the eye, which Lamina's
    // mirror reflection does not have (read in its shader source; measured through OSMesa, VTK
    // 9.3, not shown to be the whole of the difference).
    { "wavelet spot-light, VTK's Phong", { 0.01522, 0.01519, 0, 0 } },
    { "marschner-lobb spot-light, VTK's Phong", { 0.01592, 0.016, 0, 0 } },
    { "ch2 full resolution composite perspective", { 0.001691, 0.001732, 0, 0 } },
    { "ch2 full resolution composite parallel", { 0.002028, 0.00208, 0, 0 } },
    { "ch2 full resolution shaded perspective", { 0.00538, 0.005902, 0, 0 } },
    { "ch2 full resolution shaded parallel", { 0.006225, 0.006952, 0, 0 } },
    { "ch2 full resolution mip perspective", { 0.001978, 0.001831, 0, 0 } },
    { "ch2 full resolution mip parallel", { 0.002325, 0.002161, 0, 0 } },
    { "wavelet slice oblique", { 0.002668, 0.002668, 1.606e-06, 1.606e-06 } },
    { "wavelet slice voxel-plane", { 0.002097, 0.002097, 1.067e-06, 1.067e-06 } },
    { "mri slice oblique", { 0.007618, 0.007617, 0.0002434, 0.0001788 } },
    { "mri slice voxel-plane", { 0.006679, 0.006652, 0.0002309, 0.0001372 } },
  };
  return FindMeasured(table, label);
}

// What llvmpipe measures with cropping region flags (TEST CroppingRegionFlags), as Measured.
using CroppingMeasured = Measured;
const CroppingMeasured& CroppingLlvmpipe(const std::string& label)
{
  static const std::map<std::string, CroppingMeasured> table = {
    { "wavelet subvolume composite", { 0.007859, 0.007859, 1.786e-05, 2.717e-05 } },
    { "wavelet subvolume mip", { 0.004007, 0.004007, 1.435e-05, 2.112e-05 } },
    { "wavelet fence composite", { 0.004781, 0.004791, 0.0001068, 0.0001672 } },
    { "wavelet fence mip", { 0.001413, 0.001412, 3.817e-05, 5.223e-05 } },
    { "wavelet inverted-fence composite", { 0.01078, 0.0108, 9.065e-05, 0.0001571 } },
    { "wavelet inverted-fence mip", { 0.005521, 0.005517, 5.363e-05, 6.763e-05 } },
    { "wavelet cross composite", { 0.009404, 0.009417, 9.174e-05, 0.0001648 } },
    { "wavelet cross mip", { 0.002923, 0.002922, 3.317e-05, 4.779e-05 } },
    { "wavelet inverted-cross composite", { 0.008033, 0.008038, 0.0001169, 0.0002098 } },
    { "wavelet inverted-cross mip", { 0.001716, 0.001712, 4.116e-05, 5.522e-05 } },
    { "wavelet corners composite", { 0.008461, 0.008475, 6.093e-05, 0.000101 } },
    { "wavelet corners mip", { 0.004686, 0.004686, 3.793e-05, 4.423e-05 } },
    { "wavelet below-x0 composite", { 0.004882, 0.004883, 7.211e-05, 0.0001388 } },
    { "wavelet below-x0 mip", { 0.001986, 0.001979, 3.952e-05, 5.315e-05 } },
    { "mri subvolume composite", { 0.006395, 0.006346, 0.0001633, 0.0002527 } },
    { "mri subvolume mip", { 0.002448, 0.002447, 0.0001129, 9.538e-05 } },
    { "mri fence composite", { 0.006535, 0.006252, 0.0007498, 0.002496 } },
    { "mri fence mip", { 0.007188, 0.006649, 0.0009996, 0.001561 } },
    { "mri inverted-fence composite", { 0.009687, 0.01013, 0.0006669, 0.001654 } },
    { "mri inverted-fence mip", { 0.008118, 0.007997, 0.0005698, 0.0006987 } },
    { "mri cross composite", { 0.008325, 0.00803, 0.0006158, 0.001787 } },
    { "mri cross mip", { 0.005311, 0.004948, 0.0006762, 0.001081 } },
    { "mri inverted-cross composite", { 0.006609, 0.007503, 0.0008269, 0.002595 } },
    { "mri inverted-cross mip", { 0.007616, 0.007258, 0.0009219, 0.001307 } },
    { "mri corners composite", { 0.008453, 0.008539, 0.0005358, 0.001228 } },
    { "mri corners mip", { 0.006106, 0.00602, 0.0004647, 0.0005607 } },
    { "mri below-x0 composite", { 0.004485, 0.004914, 0.0004825, 0.001403 } },
    { "mri below-x0 mip", { 0.004242, 0.004086, 0.0004856, 0.0006182 } },
    { "wavelet subvolume additive", { 0, 0, 4.43e-05, 6.723e-05 } },
    { "wavelet subvolume average", { 0, 0, 2.499e-05, 3.074e-05 } },
    { "wavelet fence additive", { 0, 0, 0.0001377, 0.0001844 } },
    { "wavelet fence average", { 0, 0, 1.483e-05, 2.421e-05 } },
    { "wavelet inverted-fence additive", { 0, 0, 7.843e-05, 0.0001336 } },
    { "wavelet inverted-fence average", { 0, 0, 2.759e-05, 3.762e-05 } },
    { "wavelet cross additive", { 0, 0, 0.0001518, 0.0003677 } },
    { "wavelet cross average", { 0, 0, 2.816e-05, 3.642e-05 } },
    { "wavelet inverted-cross additive", { 0, 0, 0.0001844, 0.0003619 } },
    { "wavelet inverted-cross average", { 0, 0, 9.814e-06, 1.93e-05 } },
    { "wavelet corners additive", { 0, 0, 6.323e-05, 0.0001 } },
    { "wavelet corners average", { 0, 0, 2.066e-05, 3.037e-05 } },
    { "wavelet below-x0 additive", { 0, 0, 9.338e-05, 0.0001572 } },
    { "wavelet below-x0 average", { 0, 0, 1.108e-05, 2.115e-05 } },
  };
  return FindMeasured(table, label);
}

// The llvmpipe bound of a measured RMSE (1.1x), `other` on any other renderer.
double MeasuredBound(double measured, double other)
{
  return lamina_test::Bound(1.1 * measured, other);
}

// The scene as it stands through VTK's GPU ray caster and ours in both modes, and our RMSE to it.
struct Comparison
{
  vtkSmartPointer<vtkImageData> GPU, Ours3D, Ours2D;
  double E3 = 0.0, E2 = 0.0;
};

Comparison CompareWithGPU(Peers& p)
{
  Comparison c;
  c.GPU = p.RenderWith("gpu");
  c.Ours3D = p.RenderWith("3d");
  c.Ours2D = p.RenderWith("2d");
  c.E3 = RMSE(c.Ours3D, c.GPU);
  c.E2 = RMSE(c.Ours2D, c.GPU);
  return c;
}

}

//==============================================================================
// The scenes: the VTK wavelet (32^3), Marschner-Lobb (41^3) and ch2.nii.gz (resampled to 46 x 55
// x 46), each with its transfer function, camera and the iso value its isosurface tests use.
namespace
{
struct SceneSetup
{
  std::string Name;
  double Focal[3];
  double Distance;
  double ParallelScale;
  double Iso;
};

SceneSetup SetUpScene(Peers& p, const std::string& name)
{
  SceneSetup s{ name, { 0, 0, 0 }, 90.0, 28.0, 0.0 };
  if (name == "wavelet")
  {
    SetUpWavelet(p);
    p.Property->SetScalarOpacityUnitDistance(1.0);
    std::fill(s.Focal, s.Focal + 3, 0.5);
    s.Iso = 190.0;
  }
  else if (name == "marschner-lobb")
  {
    p.SetInput(MarschnerLobbImage());
    p.Color->AddRGBPoint(0.0, 0.1, 0.3, 0.9);
    p.Color->AddRGBPoint(0.5, 0.9, 0.8, 0.3);
    p.Color->AddRGBPoint(1.0, 0.9, 0.2, 0.1);
    p.Opacity->AddPoint(0.0, 0.0);
    p.Opacity->AddPoint(0.3, 0.0);
    p.Opacity->AddPoint(1.0, 0.25);
    p.Property->SetScalarOpacityUnitDistance(0.05); // one voxel
    s.Distance = 6.0;
    s.ParallelScale = 1.8;
    s.Iso = 0.5;
  }
  else
  {
    SetUpMRI(p, s.Focal);
    s.Distance = 500.0;
    s.ParallelScale = 120.0;
    s.Iso = 120.0;
  }
  // SetUpMRI / SetUpWavelet set the inputs of the scene's own mapper: the peers follow.
  p.SetInput(p.Image);
  return s;
}

void Look(Peers& p, const SceneSetup& s, bool parallel)
{
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  Aim(p.Camera(), s.Focal, dir, s.Distance, parallel, parallel ? s.ParallelScale : 30.0);
}

// A blend mode (shaded or not) and its RMSE bound against VTK's GPU ray caster.
struct BlendCase
{
  const char* Name;
  int Blend;
  bool Shade;
  double Bound;
};

// Bounds. Composite 4/255 and MIP 2/255 are the issue's; MinIP holds MIP's (one extreme per
// pixel), additive and average composite's (a sum along the ray: the ray caster's sampling
// error adds up as in composite). What they absorb: VTK's 8-bit output (+-0.5/255 per
// channel), its early termination at alpha > 1 - 1/255, its opacity correction only above
// table opacity 1e-4, and above all its sampling error at 2 samples per voxel (printed: the
// "vs the reference" values show VTK's picture 10-40x farther from the exact integral than
// ours, so the difference to VTK is VTK's error). FullResolutionMRI takes the first three.
const BlendCase BlendCases[] = {
  { "composite", vtkVolumeMapper::COMPOSITE_BLEND, false, 4.0 / 255 },
  { "shaded", vtkVolumeMapper::COMPOSITE_BLEND, true, 4.0 / 255 },
  { "mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false, 2.0 / 255 },
  { "minip", vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, false, 2.0 / 255 },
  { "additive", vtkVolumeMapper::ADDITIVE_BLEND, false, 4.0 / 255 },
  { "average", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, false, 4.0 / 255 },
};

// The cases [first, last) in turn, each from `s`'s view in perspective then parallel: `see`
// gets the case, the projection and the scene against VTK's GPU ray caster (CompareWithGPU).
template <class See>
void CompareEachCase(
  Peers& p, const SceneSetup& s, const BlendCase* first, const BlendCase* last, See see)
{
  for (const BlendCase* m = first; m != last; ++m)
  {
    p.SetBlendMode(m->Blend);
    p.Property->SetShade(m->Shade ? 1 : 0);
    for (bool parallel : { false, true })
    {
      Look(p, s, parallel);
      see(*m, parallel, CompareWithGPU(p));
    }
  }
}

}

//==============================================================================
// Volume output: composite, MIP, MinIP, additive, average and shaded composite, perspective and
// parallel, on the three scenes: ours (both modes) against VTK's GPU ray caster, and against the
// CPU ray caster for the modes it has (composite, MIP, MinIP). Where ours and VTK's differ by
// more than VTK's own 8-bit floor, the reference integrator says which is closer.
TEST(AgainstVTK, VolumeOutput)
{
  ASSERT_TRUE(HaveMRI());
  for (const std::string scene : { "wavelet", "marschner-lobb", "mri" })
  {
    Peers p(96, 96);
    ASSERT_TRUE(p.Window);
    const SceneSetup s = SetUpScene(p, scene);
    SetPeersPhong(p.Property.GetPointer());
    CompareEachCase(p, s, std::begin(BlendCases), std::end(BlendCases),
      [&](const BlendCase& m, bool parallel, const Comparison& c)
      {
        const vtkSmartPointer<vtkImageData>&gpu = c.GPU, &ours3d = c.Ours3D, &ours2d = c.Ours2D;
        const double e3 = c.E3, e2 = c.E2;
        const std::string label = scene + " " + m.Name + (parallel ? " parallel" : " perspective");
        std::cout << label << ": RMSE vs GPU ray caster: slice3d " << e3 << ", slice2d " << e2;
        const bool cpuMode = !m.Shade &&
          (m.Blend == vtkVolumeMapper::COMPOSITE_BLEND ||
            m.Blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ||
            m.Blend == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND);
        double cpuError = 0.0;
        if (cpuMode)
        {
          auto cpu = p.RenderWith("cpu");
          cpuError = RMSE(ours3d, cpu);
          std::cout << "; slice3d vs CPU ray caster " << cpuError << " (GPU vs CPU "
                    << RMSE(gpu, cpu) << ")";
        }
        const Measured& measured = LlvmpipeMeasured(label);
        double bound = m.Bound;
        if (!m.Shade)
        {
          // The reference integrator (unshaded modes): ours against the exact integral, within
          // 1.1x of what llvmpipe measures (3-30x closer than VTK's picture for slice3d, 1.06-15x
          // for slice2d); on other renderers at least closer than VTK's.
          p.Volume->SetMapper(p.Mapper);
          auto ref = p.Reference();
          const double r3 = RMSE(ours3d, ref), r2 = RMSE(ours2d, ref), rg = RMSE(gpu, ref);
          std::cout << "; vs the reference: slice3d " << r3 << ", slice2d " << r2 << ", GPU " << rg;
          EXPECT_LE(r3, MeasuredBound(measured.R3, rg))
            << label << ": slice3d vs the exact integral";
          EXPECT_LE(r2, MeasuredBound(measured.R2, rg))
            << label << ": slice2d vs the exact integral";
          if (scene == "mri" && m.Blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND)
          {
            // The MRI's MIP is the one case where VTK's own error (its samples 2 per voxel miss
            // the peaks of the sharp 4 mm volume: 8.3e-3..8.9e-3 from the exact MIP, ours 1.1e-3)
            // exceeds the 2/255 = 7.8e-3 the issue allows. On llvmpipe the measured difference
            // bounds it (below); elsewhere 1.25x VTK's own distance to the exact integral, which
            // ours, 8x closer to it, stays within unless it errs in a direction of its own.
            bound = std::max(bound, 1.25 * rg);
          }
        }
        std::cout << "\n";
        EXPECT_LE(e3, MeasuredBound(measured.E3, bound)) << label;
        EXPECT_LE(e2, MeasuredBound(measured.E2, bound)) << label;
        if (cpuMode)
        {
          // vtkFixedPointVolumeRayCastMapper: 15-bit fixed-point tables, its own ray start and
          // opacity correction, an image drawn back through a texture (TestRenderPeers measures
          // it against the reference at RMSE 0.0145): a wider bound.
          EXPECT_LE(cpuError, 0.03) << label;
        }
        if (!parallel)
        {
          WritePNG(ours3d, scene + "-" + m.Name + "-slice3d");
          WritePNG(gpu, scene + "-" + m.Name + "-gpu");
        }
      });
  }
}

//==============================================================================
// Isosurfaces: ours (both modes, root refinement inside each slab) against VTK's ray-cast
// isosurface and against the polygonal isosurface of the same value (vtkFlyingEdges3D ->
// vtkPolyDataMapper, the same colour, coefficients and headlight): silhouette IoU, depth
// difference and shaded-image difference; on Marschner-Lobb, the mean depth error against the
// analytic surface rho = 0.5 for ours and for VTK's ray caster.
namespace
{
// View depth (distance from the eye along the direction of projection) of a window depth z in
// [0, 1], for the camera's clipping range.
double ViewDepth(vtkCamera* camera, double z)
{
  const double n = camera->GetClippingRange()[0], f = camera->GetClippingRange()[1];
  const double ndc = 2.0 * z - 1.0;
  if (camera->GetParallelProjection())
  {
    return 0.5 * (ndc * (f - n) + (f + n));
  }
  return 2.0 * n * f / ((f + n) - ndc * (f - n));
}

// The view depth of the first crossing of f = 0 along the points at(t), t0 <= t <= t1 (the start
// is not a crossing), or +inf where there is none: marched in `steps` equal steps to the first
// change of sign, then bisected `halvings` times or until the bracket is `width` wide.
double FirstCrossingDepth(vtkCamera* camera, const std::function<void(double, double[3])>& at,
  const std::function<double(const double[3])>& f, double t0, double t1, int steps, int halvings,
  double width)
{
  double x[3];
  auto g = [&](double t)
  {
    at(t, x);
    return f(x);
  };
  double ta = t0, fa = g(t0);
  for (int s = 1; s <= steps; ++s)
  {
    const double tb = t0 + (t1 - t0) * s / steps, fb = g(tb);
    if ((fa >= 0.0) != (fb >= 0.0))
    {
      double lo = ta, hi = tb;
      for (int it = 0; it < halvings && hi - lo > width; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        ((g(mid) >= 0.0) == (fa >= 0.0) ? lo : hi) = mid;
      }
      at(0.5 * (lo + hi), x);
      double dop[3], eye[3];
      camera->GetDirectionOfProjection(dop);
      camera->GetPosition(eye);
      return (x[0] - eye[0]) * dop[0] + (x[1] - eye[1]) * dop[1] + (x[2] - eye[2]) * dop[2];
    }
    ta = tb;
    fa = fb;
  }
  return std::numeric_limits<double>::infinity();
}

// The view depth of the first crossing of rho = iso along pixel (i, j)'s ray inside [-1, 1]^3
// (the entry point is not a crossing), or +inf: marched in 4000 steps, then bisected.
double AnalyticDepth(vtkCamera* camera, int w, int h, int i, int j, double iso)
{
  double p[3], d[3];
  PixelRay(camera, w, h, i, j, p, d);
  vtkMath::Normalize(d);
  double t0 = 0.0, t1 = 1e30;
  for (int k = 0; k < 3; ++k)
  {
    if (std::abs(d[k]) < 1e-300)
    {
      if (p[k] < -1.0 || p[k] > 1.0)
      {
        return std::numeric_limits<double>::infinity();
      }
      continue;
    }
    const double ta = (-1.0 - p[k]) / d[k], tb = (1.0 - p[k]) / d[k];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  if (!(t1 > t0))
  {
    return std::numeric_limits<double>::infinity();
  }
  auto at = [&](double t, double x[3])
  {
    for (int k = 0; k < 3; ++k)
    {
      x[k] = p[k] + t * d[k];
    }
  };
  // 60 halvings (a bracket already of zero width stays as it is).
  return FirstCrossingDepth(
    camera, at, [&](const double x[3]) { return MarschnerLobb(x[0], x[1], x[2]) - iso; }, t0, t1,
    4000, 60, 0.0);
}

// The view depth of the first crossing of the image's own trilinear interpolant (point data, no
// direction matrix, the volume's matrix the identity) with `iso` along pixel (i, j)'s ray, or
// +inf: marched at a twentieth of a voxel from the box's entry, then bisected to 1e-12. This is
// the surface the mapper finds (its slabs bracket the crossing, then refine it), free of the
// sampling's own error, which AnalyticDepth's comparison adds.
double TrilinearDepth(
  vtkCamera* camera, vtkImageData* image, int w, int h, int i, int j, double iso)
{
  double sp[3], bounds[6], lo[3], hi[3];
  int dims[3];
  image->GetSpacing(sp);
  image->GetDimensions(dims);
  image->GetBounds(bounds);
  for (int k = 0; k < 3; ++k)
  {
    lo[k] = bounds[2 * k];
    hi[k] = bounds[2 * k + 1];
  }
  double entry[3], exit[3];
  if (!(Chord(camera, w, h, i, j, lo, hi, entry, exit) > 0.0))
  {
    return std::numeric_limits<double>::infinity();
  }
  vtkDataArray* values = image->GetPointData()->GetScalars();
  auto field = [&](const double x[3]) -> double
  {
    int c[3];
    double f[3];
    for (int k = 0; k < 3; ++k)
    {
      const double u = std::min(std::max((x[k] - lo[k]) / sp[k], 0.0), dims[k] - 1.0);
      c[k] = std::min(static_cast<int>(u), dims[k] - 2);
      f[k] = u - c[k];
    }
    double v = 0.0;
    for (int corner = 0; corner < 8; ++corner)
    {
      const int a = corner & 1, b = (corner >> 1) & 1, e = (corner >> 2) & 1;
      const double weight = (a ? f[0] : 1 - f[0]) * (b ? f[1] : 1 - f[1]) * (e ? f[2] : 1 - f[2]);
      v += weight *
        values->GetComponent(
          (c[0] + a) + dims[0] * ((c[1] + b) + static_cast<vtkIdType>(dims[1]) * (c[2] + e)), 0);
    }
    return v - iso;
  };
  const double length = std::sqrt(vtkMath::Distance2BetweenPoints(entry, exit));
  const int steps = std::max(1, static_cast<int>(std::ceil(20.0 * length / sp[0])));
  auto at = [&](double t, double x[3])
  {
    for (int k = 0; k < 3; ++k)
    {
      x[k] = entry[k] + t * (exit[k] - entry[k]);
    }
  };
  return FirstCrossingDepth(
    camera, at, field, 0.0, 1.0, steps, std::numeric_limits<int>::max(), 1e-12);
}

// The median of |a - b| over the pixels where both are finite (and how many).
double MedianDepthDifference(const std::vector<double>& a, const std::vector<double>& b, int* count)
{
  std::vector<double> d;
  for (size_t i = 0; i < a.size(); ++i)
  {
    if (std::isfinite(a[i]) && std::isfinite(b[i]))
    {
      d.push_back(std::abs(a[i] - b[i]));
    }
  }
  *count = static_cast<int>(d.size());
  if (d.empty())
  {
    return std::numeric_limits<double>::infinity();
  }
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

double IoU(vtkImageData* a, vtkImageData* b)
{
  int dims[3];
  a->GetDimensions(dims);
  int both = 0, either = 0;
  for (int j = 0; j < dims[1]; ++j)
  {
    for (int i = 0; i < dims[0]; ++i)
    {
      const bool x = Pixel(a, i, j, 3) > 0.5, y = Pixel(b, i, j, 3) > 0.5;
      both += x && y ? 1 : 0;
      either += x || y ? 1 : 0;
    }
  }
  return either ? static_cast<double>(both) / either : 1.0;
}

// Mean |a - b| over the pixels where both depths are finite (and how many).
double MeanDepthDifference(const std::vector<double>& a, const std::vector<double>& b, int* count)
{
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < a.size(); ++i)
  {
    if (std::isfinite(a[i]) && std::isfinite(b[i]))
    {
      sum += std::abs(a[i] - b[i]);
      ++n;
    }
  }
  if (count)
  {
    *count = n;
  }
  return n ? sum / n : 0.0;
}

// The window's depth buffer as view depths (+inf where nothing was drawn).
std::vector<double> WindowDepths(Peers& p)
{
  std::vector<float> z(static_cast<size_t>(p.W) * p.H);
  p.Window->GetZbufferData(0, 0, p.W - 1, p.H - 1, z.data());
  std::vector<double> depths(z.size());
  for (size_t i = 0; i < z.size(); ++i)
  {
    depths[i] = z[i] < 1.0f ? ViewDepth(p.Camera(), z[i]) : std::numeric_limits<double>::infinity();
  }
  return depths;
}

std::vector<double> OurDepths(vtkTextureSliceVolumeMapper* mapper)
{
  vtkDataArray* d = mapper->GetDepthResult()->GetPointData()->GetScalars();
  std::vector<double> depths(d ? d->GetNumberOfTuples() : 0);
  for (size_t i = 0; i < depths.size(); ++i)
  {
    depths[i] = d->GetComponent(static_cast<vtkIdType>(i), 0);
  }
  return depths;
}
}

// One of the scenes the isosurface and lighting tests take in turn (the parameter), in 96 x 96
// peers, and its scalar range; a test starts only when the peers have a window.
class AgainstVTKScene : public ::testing::TestWithParam<std::string>
{
protected:
  Peers p{ 96, 96 };
  const std::string scene = GetParam();
  SceneSetup s;
  double range[2];

  void SetUp() override
  {
    ASSERT_TRUE(p.Window);
    s = SetUpScene(p, scene);
    p.Image->GetPointData()->GetScalars()->GetRange(range);
  }
};

INSTANTIATE_TEST_SUITE_P(
  AgainstVTK, AgainstVTKScene, ::testing::Values("wavelet", "marschner-lobb"));

TEST_P(AgainstVTKScene, Isosurfaces)
{
  p.Opacity->RemoveAllPoints(); // opaque surfaces
  p.Opacity->AddPoint(range[0], 1.0);
  p.Opacity->AddPoint(range[1], 1.0);
  p.Property->GetIsoSurfaceValues()->SetValue(0, s.Iso);
  p.Property->ShadeOn();
  SetPeersPhong(p.Property.GetPointer());
  p.SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
  Look(p, s, false);

  auto ours3d = p.RenderWith("3d");
  const std::vector<double> depth3d = OurDepths(p.Mapper);
  auto ours2d = p.RenderWith("2d");
  const std::vector<double> depth2d = OurDepths(p.Ours2D);
  ASSERT_EQ(depth3d.size(), static_cast<size_t>(p.W * p.H));
  ASSERT_EQ(depth2d.size(), static_cast<size_t>(p.W * p.H));
  auto gpu = p.RenderWith("gpu");
  // VTK's ray-cast depth: RenderToImage keeps the first crossing's window depth.
  p.GPU->RenderToImageOn();
  p.Window->Render();
  vtkNew<vtkImageData> gpuDepthImage;
  p.GPU->GetDepthImage(gpuDepthImage);
  p.GPU->RenderToImageOff();
  std::vector<double> gpuDepth(static_cast<size_t>(p.W * p.H));
  for (size_t i = 0; i < gpuDepth.size(); ++i)
  {
    const double z =
      gpuDepthImage->GetPointData()->GetScalars()->GetComponent(static_cast<vtkIdType>(i), 0);
    gpuDepth[i] = z < 1.0 ? ViewDepth(p.Camera(), z) : std::numeric_limits<double>::infinity();
  }

  // The polygonal isosurface of the same value, coloured and lit alike.
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(p.Image);
  contour->SetValue(0, s.Iso);
  contour->ComputeNormalsOn();
  vtkNew<vtkPolyDataMapper> polyMapper;
  polyMapper->SetInputConnection(contour->GetOutputPort());
  polyMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> actor;
  actor->SetMapper(polyMapper);
  double rgb[3];
  p.Color->GetColor(s.Iso, rgb);
  actor->GetProperty()->SetColor(rgb);
  SetPeersPhong(actor->GetProperty());
  p.Renderer->RemoveVolume(p.Volume);
  p.Renderer->AddActor(actor);
  auto poly = lamina_test::RenderRGBA(p.Window);
  const std::vector<double> polyDepth = WindowDepths(p);
  p.Renderer->RemoveActor(actor);
  p.Renderer->AddVolume(p.Volume);

  int n3 = 0, n2 = 0, ng = 0;
  const double iou3 = IoU(ours3d, poly), iou2 = IoU(ours2d, poly), iouG = IoU(gpu, poly);
  const double dz3 = MeanDepthDifference(depth3d, polyDepth, &n3);
  const double dz2 = MeanDepthDifference(depth2d, polyDepth, &n2);
  const double dzG = MeanDepthDifference(gpuDepth, polyDepth, &ng);
  std::cout << scene << " isosurface " << s.Iso << ": IoU with the polygonal surface: slice3d "
            << iou3 << ", slice2d " << iou2 << ", GPU ray caster " << iouG
            << "; mean depth difference to it: slice3d " << dz3 << " (" << n3 << " px), slice2d "
            << dz2 << ", GPU " << dzG << "; shaded RMSE to it: slice3d " << RMSE(ours3d, poly)
            << ", slice2d " << RMSE(ours2d, poly) << ", GPU " << RMSE(gpu, poly)
            << "; slice3d vs GPU ray caster " << RMSE(ours3d, gpu) << "\n";
  // The issue: silhouette IoU >= 0.99 against the polygonal isosurface.
  EXPECT_GE(iou3, 0.99) << scene;
  EXPECT_GE(iou2, 0.99) << scene;
  // Depth within a quarter voxel of the polygonal surface on average (the polygonal one is
  // the piecewise-linear contour of the same samples, ours the trilinear interpolant's), and
  // closer to it than VTK's ray caster's first sample past the crossing.
  const double voxel = p.Image->GetSpacing()[0];
  EXPECT_LT(dz3, 0.25 * voxel) << scene;
  EXPECT_LT(dz2, 0.25 * voxel) << scene;
  EXPECT_LT(dz3, dzG) << scene;
  EXPECT_LT(dz2, dzG) << scene;
  // Shading: the same lights and coefficients; the differences are the normals (polygon
  // vertex normals interpolated across triangles against per-sample gradients: large on
  // Marschner-Lobb's ripples, a few voxels wide) and VTK's 8-bit output. Ours is no farther
  // from the polygonal picture than VTK's own ray caster.
  EXPECT_LT(RMSE(ours3d, poly), RMSE(gpu, poly)) << scene;
  EXPECT_LT(RMSE(ours2d, poly), RMSE(gpu, poly)) << scene;
  WritePNG(ours3d, scene + "-iso-slice3d");
  WritePNG(ours2d, scene + "-iso-slice2d");
  WritePNG(gpu, scene + "-iso-gpu");
  WritePNG(poly, scene + "-iso-polygonal");

  // Against the surface the slabs bracket, the trilinear interpolant's own: the median depth
  // error (a crossing a slab misses, where the ray enters and leaves the surface inside one
  // slab, is the sampling's; the median is the refinement's).
  {
    std::vector<double> exact(static_cast<size_t>(p.W * p.H));
    for (int j = 0; j < p.H; ++j)
    {
      for (int i = 0; i < p.W; ++i)
      {
        exact[j * p.W + i] = TrilinearDepth(p.Camera(), p.Image, p.W, p.H, i, j, s.Iso);
      }
    }
    int c3 = 0, c2 = 0;
    const double m3 = MedianDepthDifference(depth3d, exact, &c3);
    const double m2 = MedianDepthDifference(depth2d, exact, &c2);
    std::cout << scene << ": median depth error against the trilinear surface: slice3d " << m3
              << " (" << c3 << " px), slice2d " << m2 << " (" << c2 << " px); a voxel is " << voxel
              << "\n";
    EXPECT_GT(c3, p.W * p.H / 8) << scene;
    EXPECT_GT(c2, p.W * p.H / 8) << scene;
    // What llvmpipe measures (world units; reruns bit-identical): wavelet 4.69e-5 / 1.61e-4,
    // Marschner-Lobb 7.45e-6 / 1.11e-5 (slice3d / slice2d), 1.5e-4 .. 2.2e-4 voxels, the
    // refinement's float noise. 2x leaves room for another CPU's llvmpipe code; crossings left
    // unrefined (one secant step, mutation X4) measure 50x these (2.5e-3 / 9.2e-3, 3.7e-4 /
    // 5.7e-4). Another renderer's texture filtering (8-bit sub-texel weights) gets 1/100 voxel.
    const bool wavelet = scene == "wavelet";
    EXPECT_LE(m3, lamina_test::Bound(2.0 * (wavelet ? 4.69e-5 : 7.45e-6), 0.01 * voxel))
      << scene << ": slice3d";
    EXPECT_LE(m2, lamina_test::Bound(2.0 * (wavelet ? 1.61e-4 : 1.11e-5), 0.01 * voxel))
      << scene << ": slice2d";
  }

  if (scene == "marschner-lobb")
  {
    // Against the analytic surface: the mean depth error over the pixels all three find.
    std::vector<double> truth(static_cast<size_t>(p.W * p.H));
    for (int j = 0; j < p.H; ++j)
    {
      for (int i = 0; i < p.W; ++i)
      {
        truth[j * p.W + i] = AnalyticDepth(p.Camera(), p.W, p.H, i, j, s.Iso);
      }
    }
    std::vector<double> t3 = truth, t2 = truth, tg = truth;
    for (size_t i = 0; i < truth.size(); ++i)
    {
      const bool all =
        std::isfinite(depth3d[i]) && std::isfinite(depth2d[i]) && std::isfinite(gpuDepth[i]);
      if (!all)
      {
        t3[i] = std::numeric_limits<double>::infinity();
      }
    }
    int count = 0;
    const double e3 = MeanDepthDifference(depth3d, t3, &count);
    const double e2 = MeanDepthDifference(depth2d, t3, nullptr);
    const double eG = MeanDepthDifference(gpuDepth, t3, nullptr);
    std::cout << "marschner-lobb: mean depth error against the analytic surface over " << count
              << " pixels: slice3d " << e3 << ", slice2d " << e2 << ", GPU ray caster " << eG
              << " (world units; a voxel is " << voxel << ")\n";
    EXPECT_GT(count, p.W * p.H / 4);
    // VTK's ray caster takes the first sample past the crossing (no refinement): ours,
    // refined inside each slab, is closer to the true surface.
    EXPECT_LT(e3, eG);
    EXPECT_LT(e2, eG);
  }
}

//==============================================================================
// Gradient-magnitude opacity (unshaded and shaded) and lights other than the headlight (a
// directional scene light, then a positional spot light beside it): ours against VTK's GPU ray
// caster, composite, on the wavelet and Marschner-Lobb, within the composite bound 4/255. (The
// reference integrator has neither.) Ambient is 0 here: with scene lights VTK's ray caster adds
// the lights' ambient colours without the sample colour, a quirk of its own.
TEST_P(AgainstVTKScene, GradientOpacityAndLights)
{
  const double w = range[1] - range[0];
  vtkNew<vtkPiecewiseFunction> gradientOpacity;
  gradientOpacity->AddPoint(0.0, 0.0);
  gradientOpacity->AddPoint(0.05 * w, 0.3);
  gradientOpacity->AddPoint(0.2 * w, 1.0);
  p.Property->SetAmbient(0.0);
  p.Property->SetDiffuse(0.8);
  p.Property->SetSpecular(0.3);
  p.Property->SetSpecularPower(20.0);
  p.SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
  Look(p, s, false);
  auto compare = [&](const std::string& what)
  {
    const Comparison c = CompareWithGPU(p);
    const vtkSmartPointer<vtkImageData>&gpu = c.GPU, &ours3d = c.Ours3D, &ours2d = c.Ours2D;
    const double e3 = c.E3, e2 = c.E2;
    std::cout << scene << " " << what << ": RMSE vs GPU ray caster: slice3d " << e3 << ", slice2d "
              << e2 << "\n";
    const bool vtkPhongSpot = what == "spot-light" &&
      vtkTextureSliceVolumeMapper::GetVTKSpecularModel() ==
        vtkTextureSliceVolumeMapper::SPECULAR_PHONG;
    const Measured& measured =
      LlvmpipeMeasured(scene + " " + what + (vtkPhongSpot ? ", VTK's Phong" : ""));
    EXPECT_LE(e3, MeasuredBound(measured.E3, 4.0 / 255)) << scene << " " << what;
    EXPECT_LE(e2, MeasuredBound(measured.E2, 4.0 / 255)) << scene << " " << what;
    WritePNG(ours3d, scene + "-" + what + "-slice3d");
    WritePNG(ours2d, scene + "-" + what + "-slice2d");
    WritePNG(gpu, scene + "-" + what + "-gpu");
  };
  p.Property->SetGradientOpacity(gradientOpacity);
  compare("gradient-opacity");
  p.Property->ShadeOn();
  compare("gradient-opacity-shaded");
  p.Property->DisableGradientOpacityOn();
  // A directional scene light from the upper left, instead of the headlight.
  vtkNew<vtkLight> sun;
  sun->SetLightTypeToSceneLight();
  double position[3];
  p.Camera()->GetPosition(position);
  sun->SetPosition(position[0] - 2.0 * s.Distance, position[1] + s.Distance, position[2]);
  sun->SetFocalPoint(s.Focal[0], s.Focal[1], s.Focal[2]);
  sun->PositionalOff();
  p.Renderer->AutomaticLightCreationOff();
  p.Renderer->RemoveAllLights();
  p.Renderer->AddLight(sun);
  compare("scene-light");
  // Beside it, a positional spot light at the camera, aimed at the centre.
  vtkNew<vtkLight> spot;
  spot->SetLightTypeToSceneLight();
  spot->SetPosition(position);
  spot->SetFocalPoint(s.Focal[0], s.Focal[1], s.Focal[2]);
  spot->PositionalOn();
  spot->SetConeAngle(60.0);
  spot->SetIntensity(0.6);
  p.Renderer->AddLight(spot);
  compare("spot-light");
}

//==============================================================================
// ch2.nii.gz itself (181 x 217 x 181 at 1 mm, unsigned char; the tests above use it resampled to
// 4 mm so that the fp64 reference stays fast): composite, shaded composite and MIP, perspective
// and parallel, ours (both modes) against VTK's GPU ray caster at the same sample distance
// (0.5 mm): the bounds, composite 4/255 and MIP 2/255.
TEST(AgainstVTK, FullResolutionMRI)
{
  ASSERT_TRUE(HaveMRI());
  Peers p(128, 128);
  ASSERT_TRUE(p.Window);
  SceneSetup s{ "mri-full", { 0, 0, 0 }, 500.0, 120.0, 0.0 };
  SetUpMRI(p, s.Focal, 1.0); // the file's own 1 mm
  p.SetInput(p.Image);
  p.Property->SetAmbient(0.1);
  p.Property->SetDiffuse(0.7);
  p.Property->SetSpecular(0.2);
  CompareEachCase(p, s, BlendCases, BlendCases + 3,
    [&](const BlendCase& m, bool parallel, const Comparison& c)
    {
      const double e3 = c.E3, e2 = c.E2;
      const std::string label =
        std::string("ch2 full resolution ") + m.Name + (parallel ? " parallel" : " perspective");
      std::cout << label << ": RMSE vs GPU ray caster: slice3d " << e3 << ", slice2d " << e2
                << "\n";
      const Measured& measured = LlvmpipeMeasured(label);
      EXPECT_LE(e3, MeasuredBound(measured.E3, m.Bound)) << label;
      EXPECT_LE(e2, MeasuredBound(measured.E2, m.Bound)) << label;
      if (!parallel)
      {
        WritePNG(c.Ours3D, std::string("mri-full-") + m.Name + "-slice3d");
        WritePNG(c.GPU, std::string("mri-full-") + m.Name + "-gpu");
      }
    });
}

//==============================================================================
// Cropping region flags (vtkVolumeMapper::SetCroppingRegionFlags): the five presets and two
// masks of our own, on the wavelet and the MRI, composite and MIP, both modes, against VTK's GPU
// ray caster and against the reference integrator cropped the same way. The planes cut each
// axis at different fractions, so no region is a mirror of another.
namespace
{
struct CropCase
{
  const char* Name;
  int Flags;
};

const CropCase CropCases[] = {
  { "subvolume", VTK_CROP_SUBVOLUME }, { "fence", VTK_CROP_FENCE },
  { "inverted-fence", VTK_CROP_INVERTED_FENCE }, { "cross", VTK_CROP_CROSS },
  { "inverted-cross", VTK_CROP_INVERTED_CROSS },
  { "corners", (1 << 0) | (1 << 8) | (1 << 20) | (1 << 26) | (1 << 13) }, // four corners, centre
  { "below-x0", 0x1249249 },                                              // every region i = 0
};
}

TEST(AgainstVTK, CroppingRegionFlags)
{
  ASSERT_TRUE(HaveMRI());
  for (const std::string scene : { "wavelet", "mri" })
  {
    Peers p(96, 96);
    ASSERT_TRUE(p.Window);
    const SceneSetup s = SetUpScene(p, scene);
    const double* b = p.Image->GetBounds();
    const double f0[3] = { 0.3, 0.4, 0.35 }, f1[3] = { 0.65, 0.7, 0.6 };
    double planes[6];
    for (int a = 0; a < 3; ++a)
    {
      planes[2 * a] = b[2 * a] + f0[a] * (b[2 * a + 1] - b[2 * a]);
      planes[2 * a + 1] = b[2 * a] + f1[a] * (b[2 * a + 1] - b[2 * a]);
    }
    for (vtkVolumeMapper* m : std::initializer_list<vtkVolumeMapper*>{
           p.Mapper.GetPointer(), p.Ours2D.GetPointer(), p.GPU.GetPointer() })
    {
      m->CroppingOn();
      m->SetCroppingRegionPlanes(planes);
    }
    for (const CropCase& crop : CropCases)
    {
      for (int blend :
        { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND })
      {
        for (vtkVolumeMapper* m : std::initializer_list<vtkVolumeMapper*>{
               p.Mapper.GetPointer(), p.Ours2D.GetPointer(), p.GPU.GetPointer() })
        {
          m->SetCroppingRegionFlags(crop.Flags);
        }
        p.SetBlendMode(blend);
        Look(p, s, false);
        const Comparison c = CompareWithGPU(p);
        p.Volume->SetMapper(p.Mapper);
        auto integrator = p.ReferenceIntegrator();
        integrator->CroppingOn();
        integrator->SetCroppingRegionPlanes(planes);
        integrator->SetCroppingRegionFlags(crop.Flags);
        auto ref = RenderedReference(integrator.GetPointer());
        const double r3 = RMSE(c.Ours3D, ref), r2 = RMSE(c.Ours2D, ref), rg = RMSE(c.GPU, ref);
        const bool mip = blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND;
        const std::string label = scene + " " + crop.Name + (mip ? " mip" : " composite");
        std::cout << label << ": RMSE vs GPU ray caster: slice3d " << c.E3 << ", slice2d " << c.E2
                  << "; vs the reference: slice3d " << r3 << ", slice2d " << r2 << ", GPU " << rg
                  << "\n";
        const CroppingMeasured& measured = CroppingLlvmpipe(label);
        // The MRI's MIP: VTK's own error exceeds 2/255 (VolumeOutput), so 1.25x it elsewhere.
        const double bound =
          mip ? (scene == "mri" ? std::max(2.0 / 255, 1.25 * rg) : 2.0 / 255) : 4.0 / 255;
        EXPECT_LE(c.E3, MeasuredBound(measured.E3, bound)) << label;
        EXPECT_LE(c.E2, MeasuredBound(measured.E2, bound)) << label;
        EXPECT_LE(r3, MeasuredBound(measured.R3, rg)) << label << ": slice3d vs the exact integral";
        EXPECT_LE(r2, MeasuredBound(measured.R2, rg)) << label << ": slice2d vs the exact integral";
        const std::string name = crop.Name;
        if (scene == "mri" && !mip &&
          (name == "subvolume" || name == "inverted-fence" || name == "corners"))
        {
          // Bricks (both modes), and without empty-space skipping (view-aligned; early
          // termination is on in both): the same picture within the rounding of llvmpipe's
          // 8-bit filter weights, which bricks meet at other texture coordinates (measured up
          // to RMSE 1.5e-5; the unbricked MRI alone, Bricking.OneByteTexelsInBricksOfAnyWidth).
          for (vtkTextureSliceVolumeMapper* m : { p.Mapper.GetPointer(), p.Ours2D.GetPointer() })
          {
            m->SetMaxMemoryInBytes(60000);
          }
          const Comparison bricked = CompareWithGPU(p);
          const int bricks = p.Mapper->GetLastRenderStatistics()->GetNumberOfBricks();
          EXPECT_GT(bricks, 8) << label;
          const double b3 = RMSE(bricked.Ours3D, c.Ours3D), b2 = RMSE(bricked.Ours2D, c.Ours2D);
          EXPECT_LE(b3, lamina_test::Bound(3e-5, 1e-3)) << label << ": slice3d in bricks";
          EXPECT_LE(b2, lamina_test::Bound(3e-5, 1e-3)) << label << ": slice2d in bricks";
          for (vtkTextureSliceVolumeMapper* m : { p.Mapper.GetPointer(), p.Ours2D.GetPointer() })
          {
            m->SetMaxMemoryInBytes(vtkIdType(1) << 30);
          }
          p.Mapper->SetEmptySpaceSkipping(false);
          const double unskipped = RMSE(p.RenderWith("3d"), c.Ours3D);
          EXPECT_LE(unskipped, lamina_test::Bound(1e-6, 1e-4)) << label << ": without skipping";
          p.Mapper->SetEmptySpaceSkipping(true);
          std::cout << label << ": in " << bricks << " bricks, RMSE " << b3 << " (slice3d), " << b2
                    << " (slice2d) from one brick; without skipping " << unskipped << "\n";
        }
        if (scene == "wavelet" && mip)
        {
          // The sums, against the reference only: VTK's ray caster leaves the cropped part of the
          // volume's footprint opaque in these modes (alpha 1 where nothing is kept; the average
          // also differs in value, 0.026-0.064 RMSE).
          for (int sum :
            { vtkVolumeMapper::ADDITIVE_BLEND, vtkVolumeMapper::AVERAGE_INTENSITY_BLEND })
          {
            p.SetBlendMode(sum);
            auto ours3d = p.RenderWith("3d"), ours2d = p.RenderWith("2d");
            p.Volume->SetMapper(p.Mapper);
            auto sumIntegrator = p.ReferenceIntegrator();
            sumIntegrator->CroppingOn();
            sumIntegrator->SetCroppingRegionPlanes(planes);
            sumIntegrator->SetCroppingRegionFlags(crop.Flags);
            auto sumRef = RenderedReference(sumIntegrator.GetPointer());
            const double s3 = RMSE(ours3d, sumRef), s2 = RMSE(ours2d, sumRef);
            const std::string sumLabel = scene + " " + crop.Name +
              (sum == vtkVolumeMapper::ADDITIVE_BLEND ? " additive" : " average");
            std::cout << sumLabel << ": RMSE vs the reference: slice3d " << s3 << ", slice2d " << s2
                      << "\n";
            const CroppingMeasured& m = CroppingLlvmpipe(sumLabel);
            EXPECT_LE(s3, MeasuredBound(m.R3, 2e-3)) << sumLabel;
            EXPECT_LE(s2, MeasuredBound(m.R2, 4e-3)) << sumLabel;
          }
        }
        WritePNG(c.Ours3D, scene + "-crop-" + crop.Name + (mip ? "-mip" : "") + "-slice3d");
        WritePNG(c.GPU, scene + "-crop-" + crop.Name + (mip ? "-mip" : "") + "-gpu");
        WritePNG(ref, scene + "-crop-" + crop.Name + (mip ? "-mip" : "") + "-reference");
      }
    }
  }
}

//==============================================================================
// The slice blend mode (SLICE_BLEND with the property's SliceFunction, a vtkPlane): each pixel is
// the transfer function at the ray's crossing of the plane, premultiplied, without opacity
// correction. Against that closed form (the crossing computed here, the field interpolated
// trilinearly by vtkImageInterpolator) and against VTK's GPU ray caster, both modes, on the
// wavelet and the MRI, an oblique plane and one along a voxel plane.
TEST(AgainstVTK, SliceBlend)
{
  ASSERT_TRUE(HaveMRI());
  for (const std::string scene : { "wavelet", "mri" })
  {
    Peers p(96, 96);
    ASSERT_TRUE(p.Window);
    const SceneSetup s = SetUpScene(p, scene);
    double c[3];
    p.Image->GetCenter(c);
    const double* sp = p.Image->GetSpacing();
    const struct
    {
      const char* Name;
      double Origin[3], Normal[3];
    } planes[] = {
      { "oblique", { c[0] + 2.3 * sp[0], c[1] - 1.1 * sp[1], c[2] + 3.7 * sp[2] },
        { 0.3, 0.5, 0.8 } },
      { "voxel-plane", { c[0], c[1], c[2] + 0.0 }, { 0.0, 0.0, 1.0 } },
    };
    vtkNew<vtkImageInterpolator> field;
    field->SetInterpolationModeToLinear();
    field->Initialize(p.Image);
    vtkColorTransferFunction* colour = p.Property->GetRGBTransferFunction(0);
    vtkPiecewiseFunction* opacity = p.Property->GetScalarOpacity(0);
    for (const auto& plane : planes)
    {
      vtkNew<vtkPlane> function;
      function->SetOrigin(plane.Origin);
      function->SetNormal(plane.Normal);
      p.Property->SetSliceFunction(function);
      p.SetBlendMode(vtkVolumeMapper::SLICE_BLEND);
      Look(p, s, false);
      const Comparison cmp = CompareWithGPU(p);
      // The closed form, pixel by pixel.
      auto exact = vtkSmartPointer<vtkImageData>::New();
      exact->DeepCopy(cmp.Ours3D);
      vtkDataArray* out = exact->GetPointData()->GetScalars();
      double n[3] = { plane.Normal[0], plane.Normal[1], plane.Normal[2] };
      vtkMath::Normalize(n);
      const double* b = p.Image->GetBounds();
      int inside = 0;
      for (int j = 0; j < p.H; ++j)
      {
        for (int i = 0; i < p.W; ++i)
        {
          double o[3], d[3], x[3], rgba[4] = { 0, 0, 0, 0 };
          PixelRay(p.Camera(), p.W, p.H, i, j, o, d);
          const double t =
            (vtkMath::Dot(plane.Origin, n) - vtkMath::Dot(o, n)) / vtkMath::Dot(d, n);
          for (int k = 0; k < 3; ++k)
          {
            x[k] = o[k] + t * d[k];
          }
          if (x[0] >= b[0] && x[0] <= b[1] && x[1] >= b[2] && x[1] <= b[3] && x[2] >= b[4] &&
            x[2] <= b[5])
          {
            const double v = field->Interpolate(x[0], x[1], x[2], 0);
            colour->GetColor(v, rgba);
            rgba[3] = opacity->GetValue(v);
            for (int k = 0; k < 3; ++k)
            {
              rgba[k] *= rgba[3];
            }
            ++inside;
          }
          out->SetTuple(j * p.W + i, rgba);
        }
      }
      const double x3 = RMSE(cmp.Ours3D, exact), x2 = RMSE(cmp.Ours2D, exact),
                   xg = RMSE(cmp.GPU, exact);
      const std::string label = scene + " slice " + plane.Name;
      std::cout << label << ": RMSE vs GPU ray caster: slice3d " << cmp.E3 << ", slice2d " << cmp.E2
                << "; vs the closed form: slice3d " << x3 << ", slice2d " << x2 << ", GPU " << xg
                << " (" << inside << " pixels on the plane)\n";
      EXPECT_GT(inside, p.W * p.H / 8) << label;
      const Measured& measured = LlvmpipeMeasured(label);
      // VTK's own slice is farther from the closed form than 4/255 on the wavelet's interior (a
      // bias, red and opacity low): the bound is then 1.25x VTK's own distance to it.
      const double bound = std::max(4.0 / 255, 1.25 * xg);
      EXPECT_LE(cmp.E3, MeasuredBound(measured.E3, bound)) << label;
      EXPECT_LE(cmp.E2, MeasuredBound(measured.E2, bound)) << label;
      EXPECT_LE(x3, MeasuredBound(measured.R3, 1e-3)) << label << ": slice3d vs the closed form";
      EXPECT_LE(x2, MeasuredBound(measured.R2, 1e-3)) << label << ": slice2d vs the closed form";
      WritePNG(cmp.Ours3D, scene + "-slice-" + plane.Name + "-slice3d");
      WritePNG(cmp.GPU, scene + "-slice-" + plane.Name + "-gpu");
    }
  }
}

//==============================================================================
// A volume one sample thick (point data with a dimension of 1): drawn as VTK's ray caster draws
// it, one sample per ray where the ray crosses the volume's plane, its opacity for one sample
// distance (the slice spacing) whatever the angle. Against that closed form (the crossing, the
// field interpolated in the plane by vtkImageInterpolator), composite and MIP, both modes, thin
// along z and along x, two views; and against VTK's GPU ray caster at the same sample distance.
TEST(AgainstVTK, OneSampleThick)
{
  for (int thin : { 2, 0 })
  {
    Peers p(64, 64);
    ASSERT_TRUE(p.Window);
    vtkNew<vtkRTAnalyticSource> source;
    source->SetWholeExtent(
      thin == 0 ? 0 : -15, thin == 0 ? 0 : 16, -15, 16, thin == 2 ? 0 : -15, thin == 2 ? 0 : 16);
    source->Update();
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->DeepCopy(source->GetOutput());
    p.SetInput(image);
    double range[2];
    image->GetPointData()->GetScalars()->GetRange(range);
    p.Color->AddRGBPoint(range[0], 0.1, 0.2, 0.9);
    p.Color->AddRGBPoint(range[1], 0.9, 0.1, 0.1);
    p.Opacity->AddPoint(range[0], 0.1);
    p.Opacity->AddPoint(range[1], 0.9);
    p.Property->SetScalarOpacityUnitDistance(1.0);
    const double e = 0.5; // the slice spacing (2 per voxel) over the unit distance
    vtkNew<vtkImageInterpolator> field;
    field->SetInterpolationModeToLinear();
    field->Initialize(image);
    const double* b = image->GetBounds();
    double c[3];
    image->GetCenter(c);
    for (int blend : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND })
    {
      p.SetBlendMode(blend);
      for (double elevation : { 10.0, 50.0 })
      {
        const double el = elevation * Pi / 180, az = 20 * Pi / 180;
        double dir[3] = { -std::sin(az) * std::cos(el), -std::sin(el),
          -std::cos(az) * std::cos(el) };
        if (thin == 0)
        {
          std::swap(dir[0], dir[2]); // look at the plane x = 0 from its side
        }
        Aim(p.Camera(), c, dir, 90.0, false, 30.0);
        const Comparison cmp = CompareWithGPU(p);
        auto exact = vtkSmartPointer<vtkImageData>::New();
        exact->DeepCopy(cmp.Ours3D);
        vtkDataArray* out = exact->GetPointData()->GetScalars();
        int inside = 0;
        for (int j = 0; j < p.H; ++j)
        {
          for (int i = 0; i < p.W; ++i)
          {
            double o[3], d[3], x[3], rgba[4] = { 0, 0, 0, 0 };
            PixelRay(p.Camera(), p.W, p.H, i, j, o, d);
            const double t = (b[2 * thin] - o[thin]) / d[thin];
            bool in = true;
            for (int k = 0; k < 3; ++k)
            {
              x[k] = k == thin ? b[2 * thin] : o[k] + t * d[k];
              in = in && x[k] >= b[2 * k] && x[k] <= b[2 * k + 1];
            }
            if (in)
            {
              const double v = field->Interpolate(x[0], x[1], x[2], 0);
              const double alpha = p.Opacity->GetValue(v);
              const double a =
                blend == vtkVolumeMapper::COMPOSITE_BLEND ? 1.0 - std::pow(1.0 - alpha, e) : alpha;
              p.Color->GetColor(v, rgba);
              for (int k = 0; k < 3; ++k)
              {
                rgba[k] *= a;
              }
              rgba[3] = a;
              ++inside;
            }
            out->SetTuple(j * p.W + i, rgba);
          }
        }
        const double x3 = RMSE(cmp.Ours3D, exact), x2 = RMSE(cmp.Ours2D, exact),
                     xg = RMSE(cmp.GPU, exact);
        const std::string label = std::string(thin == 2 ? "thin z " : "thin x ") +
          (blend == vtkVolumeMapper::COMPOSITE_BLEND ? "composite" : "mip") + " elevation " +
          std::to_string(static_cast<int>(elevation));
        std::cout << label << ": RMSE vs the closed form: slice3d " << x3 << ", slice2d " << x2
                  << ", GPU " << xg << "; vs GPU ray caster: slice3d " << cmp.E3 << ", slice2d "
                  << cmp.E2 << " (" << inside << " pixels on the plane)\n";
        EXPECT_GT(inside, p.W * p.H / 8) << label;
        // Float rounding (measured up to 9e-7): 1e-5 on llvmpipe, 1e-3 elsewhere.
        EXPECT_LE(x3, lamina_test::Bound(1e-5, 1e-3)) << label;
        EXPECT_LE(x2, lamina_test::Bound(1e-5, 1e-3)) << label;
        // VTK's own picture of a volume one sample thick is farther from the closed form than
        // the suite's 4/255 (2/255 MIP): the bound is then 1.25x VTK's own distance to it.
        const double bound =
          std::max(blend == vtkVolumeMapper::COMPOSITE_BLEND ? 4.0 / 255 : 2.0 / 255, 1.25 * xg);
        EXPECT_LE(cmp.E3, bound) << label;
        EXPECT_LE(cmp.E2, bound) << label;
        WritePNG(cmp.Ours3D,
          "thin-" + std::to_string(thin) + "-" + std::to_string(blend) + "-" +
            std::to_string(static_cast<int>(elevation)) + "-slice3d");
        WritePNG(cmp.GPU,
          "thin-" + std::to_string(thin) + "-" + std::to_string(blend) + "-" +
            std::to_string(static_cast<int>(elevation)) + "-gpu");
      }
    }
  }
}

//==============================================================================
// Masks (vtkGPUVolumeRayCastMapper's SetMaskInput): a binary mask (a ball off the volume's
// centre: composite and MIP) and a label map (labels 0-3 by the sample's place: label 1 its own
// colour, label 2 its own opacity, label 3 both; blend factors 1 and 0.5, composite), on the
// wavelet and the MRI, both modes, against VTK's GPU ray caster with the same mask and against
// the reference integrator with it. VTK 9.1 does not correct label opacities for its sample
// distance: the label maps are compared with it at a sample distance of one unit distance.
namespace
{
vtkSmartPointer<vtkImageData> MaskLike(
  vtkImageData* image, const std::function<int(int, int, int, const int*)>& label)
{
  int dims[3];
  image->GetDimensions(dims);
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->SetDimensions(dims);
  vtkNew<vtkUnsignedCharArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  vtkIdType n = 0;
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        values->SetValue(n++, static_cast<unsigned char>(label(i, j, k, dims)));
      }
    }
  }
  mask->GetPointData()->SetScalars(values);
  return mask;
}

// A label map of the image's samples: label 1 on its upper half along x, 2 above 0.6 along y,
// 3 where both.
vtkSmartPointer<vtkImageData> FourLabels(vtkImageData* image)
{
  return MaskLike(image,
    [](int i, int j, int, const int* n)
    { return (i > n[0] / 2 ? 1 : 0) + (j > 0.6 * n[1] ? 2 : 0); });
}

// The labels' functions over the data's range: label 1 red (the property's opacity), 2 faint
// (the property's colour), 3 green and dense.
void SetLabelFunctions(vtkVolumeProperty* property, const double range[2])
{
  const double r0 = range[0], w = range[1] - range[0];
  vtkNew<vtkColorTransferFunction> red, green;
  red->AddRGBPoint(r0, 0.9, 0.1, 0.1);
  red->AddRGBPoint(r0 + w, 1.0, 0.9, 0.2);
  green->AddRGBPoint(r0, 0.1, 0.8, 0.2);
  green->AddRGBPoint(r0 + w, 0.6, 1.0, 0.6);
  vtkNew<vtkPiecewiseFunction> faint, dense;
  faint->AddPoint(r0, 0.02);
  faint->AddPoint(r0 + w, 0.02);
  dense->AddPoint(r0, 0.0);
  dense->AddPoint(r0 + 0.4 * w, 0.0);
  dense->AddPoint(r0 + w, 0.6);
  property->SetLabelColor(1, red);
  property->SetLabelScalarOpacity(2, faint);
  property->SetLabelColor(3, green);
  property->SetLabelScalarOpacity(3, dense);
}

// What llvmpipe measures (TEST Masks), as Measured.
const Measured& MaskLlvmpipe(const std::string& label)
{
  static const std::map<std::string, Measured> table = {
    { "wavelet binary composite", { 0.00312, 0.00323, 0.0004783, 0.0008939 } },
    { "wavelet binary mip", { 0.003272, 0.003272, 1.948e-05, 2.443e-05 } },
    { "wavelet label-map 1 composite", { 0.005468, 0.005472, 0.0001272, 0.0002006 } },
    { "wavelet label-map 0.5 composite", { 0.004564, 0.004572, 9.394e-05, 0.0001568 } },
    { "mri binary composite", { 0.002672, 0.003062, 0.0006002, 0.00187 } },
    { "mri binary mip", { 0.004041, 0.003786, 0.0005241, 0.0008472 } },
    { "mri label-map 1 composite", { 0.007324, 0.007557, 0.001114, 0.003116 } },
    { "mri label-map 0.5 composite", { 0.005577, 0.005775, 0.0007588, 0.002492 } },
  };
  return FindMeasured(table, label);
}
}

TEST(AgainstVTK, Masks)
{
  ASSERT_TRUE(HaveMRI());
  for (const std::string scene : { "wavelet", "mri" })
  {
    Peers p(96, 96);
    ASSERT_TRUE(p.Window);
    const SceneSetup s = SetUpScene(p, scene);
    auto ball = MaskLike(p.Image,
      [](int i, int j, int k, const int* n)
      {
        const double x = (i - 0.4 * n[0]) / n[0], y = (j - 0.5 * n[1]) / n[1],
                     z = (k - 0.55 * n[2]) / n[2];
        return x * x + y * y + z * z < 0.12 ? 1 : 0;
      });
    auto labels = FourLabels(p.Image);
    SetLabelFunctions(p.Property, p.Image->GetScalarRange());
    const float fine = p.GPU->GetSampleDistance();
    struct MaskCase
    {
      const char* Name;
      vtkImageData* Mask;
      int Type;
      double Factor;
      int Blend;
    };
    const MaskCase cases[] = {
      { "binary", ball, 0, 1.0, vtkVolumeMapper::COMPOSITE_BLEND },
      { "binary", ball, 0, 1.0, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND },
      { "label-map 1", labels, 1, 1.0, vtkVolumeMapper::COMPOSITE_BLEND },
      { "label-map 0.5", labels, 1, 0.5, vtkVolumeMapper::COMPOSITE_BLEND },
    };
    for (const MaskCase& mc : cases)
    {
      for (vtkTextureSliceVolumeMapper* m : { p.Mapper.GetPointer(), p.Ours2D.GetPointer() })
      {
        m->SetMaskInput(mc.Mask);
        m->SetMaskType(mc.Type);
        m->SetMaskBlendFactor(static_cast<float>(mc.Factor));
      }
      p.GPU->SetMaskInput(mc.Mask);
      p.GPU->SetMaskType(mc.Type);
      p.GPU->SetMaskBlendFactor(static_cast<float>(mc.Factor));
      // VTK 9.1's ray caster makes its label tables only when the property changed since its
      // last set-up: switched from a binary mask to a label map it would read a null table.
      p.Property->Modified();
      p.GPU->SetSampleDistance(
        mc.Type == 1 ? static_cast<float>(p.Property->GetScalarOpacityUnitDistance()) : fine);
      p.SetBlendMode(mc.Blend);
      Look(p, s, false);
      const Comparison c = CompareWithGPU(p);
      p.Volume->SetMapper(p.Mapper);
      auto integrator = p.ReferenceIntegrator();
      integrator->SetMaskInput(mc.Mask);
      integrator->SetMaskType(mc.Type);
      integrator->SetMaskBlendFactor(mc.Factor);
      auto ref = RenderedReference(integrator.GetPointer());
      p.Mapper->SetMaskInput(nullptr);
      const double unmasked = RMSE(p.RenderWith("3d"), c.Ours3D);
      p.Mapper->SetMaskInput(mc.Mask);
      const double r3 = RMSE(c.Ours3D, ref), r2 = RMSE(c.Ours2D, ref), rg = RMSE(c.GPU, ref);
      const bool mip = mc.Blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND;
      const std::string label = scene + " " + mc.Name + (mip ? " mip" : " composite");
      std::cout << label << ": RMSE vs GPU ray caster: slice3d " << c.E3 << ", slice2d " << c.E2
                << "; vs the reference: slice3d " << r3 << ", slice2d " << r2 << ", GPU " << rg
                << "; the mask moves slice3d by " << unmasked << "\n";
      const Measured& measured = MaskLlvmpipe(label);
      const double bound =
        mip ? (scene == "mri" ? std::max(2.0 / 255, 1.25 * rg) : 2.0 / 255) : 4.0 / 255;
      EXPECT_LE(c.E3, MeasuredBound(measured.E3, bound)) << label;
      EXPECT_LE(c.E2, MeasuredBound(measured.E2, bound)) << label;
      EXPECT_LE(r3, MeasuredBound(measured.R3, rg)) << label << ": slice3d vs the exact integral";
      EXPECT_LE(r2, MeasuredBound(measured.R2, rg)) << label << ": slice2d vs the exact integral";
      EXPECT_GT(unmasked, 10.0 * r3) << label << ": the mask changes the picture";
      std::string file = scene + "-mask-" + mc.Name + (mip ? "-mip" : "");
      std::replace(file.begin(), file.end(), ' ', '-');
      WritePNG(c.Ours3D, file + "-slice3d");
      WritePNG(c.GPU, file + "-gpu");
      WritePNG(ref, file + "-reference");
    }
    for (vtkTextureSliceVolumeMapper* m : { p.Mapper.GetPointer(), p.Ours2D.GetPointer() })
    {
      m->SetMaskInput(nullptr);
    }
    p.GPU->SetMaskInput(nullptr);
  }
}

// A label map's gradient opacity (vtkVolumeProperty::SetLabelGradientOpacity): labelled samples
// weighted by their label's function of the gradient magnitude, the unlabelled ones by the 1D
// table's, as VTK's ray caster weighs them; against it at a sample distance of one unit
// distance (its label opacities are not corrected for the sample distance). The reference
// integrator takes no gradient opacity.
TEST(AgainstVTK, LabelGradientOpacity)
{
  ASSERT_TRUE(HaveMRI());
  // Measured on llvmpipe (slice3d, slice2d).
  const std::map<std::string, std::pair<double, double>> measured = {
    { "wavelet", { 0.006292, 0.006232 } },
    { "mri", { 0.007079, 0.007315 } },
  };
  for (const std::string scene : { "wavelet", "mri" })
  {
    Peers p(96, 96);
    ASSERT_TRUE(p.Window);
    const SceneSetup s = SetUpScene(p, scene);
    auto labels = FourLabels(p.Image);
    const double* range = p.Image->GetScalarRange();
    SetLabelFunctions(p.Property, range);
    for (vtkTextureSliceVolumeMapper* m : { p.Mapper.GetPointer(), p.Ours2D.GetPointer() })
    {
      m->SetMaskInput(labels);
      m->SetMaskTypeToLabelMap();
    }
    p.GPU->SetMaskInput(labels);
    p.GPU->SetMaskTypeToLabelMap();
    p.GPU->SetSampleDistance(static_cast<float>(p.Property->GetScalarOpacityUnitDistance()));
    Look(p, s, false);
    p.Volume->SetMapper(p.Mapper);
    auto without = p.RenderWith("3d");
    // Label 1 seen where its gradient is steep, label 3 where it is gentle (gradient magnitude
    // per mean spacing over a quarter of the range, as VTK's table spans it).
    const double q = 0.25 * (range[1] - range[0]);
    vtkNew<vtkPiecewiseFunction> steep, gentle;
    steep->AddPoint(0.0, 0.0);
    steep->AddPoint(0.2 * q, 1.0);
    gentle->AddPoint(0.0, 1.0);
    gentle->AddPoint(0.3 * q, 0.1);
    p.Property->SetLabelGradientOpacity(1, steep);
    p.Property->SetLabelGradientOpacity(3, gentle);
    p.Property->Modified();
    const Comparison c = CompareWithGPU(p);
    p.Volume->SetMapper(p.Mapper);
    const double moved = RMSE(without, c.Ours3D);
    std::cout << scene << " label gradient opacity: RMSE vs GPU ray caster: slice3d " << c.E3
              << ", slice2d " << c.E2 << "; the labels' gradient opacity moves slice3d by " << moved
              << "\n";
    const auto& m = measured.at(scene);
    EXPECT_LE(c.E3, MeasuredBound(m.first, 4.0 / 255)) << scene;
    EXPECT_LE(c.E2, MeasuredBound(m.second, 4.0 / 255)) << scene;
    EXPECT_GT(moved, 3.0 * c.E3) << scene << ": the labels' gradient opacity is drawn";
    WritePNG(c.Ours3D, scene + "-label-gradient-opacity-slice3d");
    WritePNG(c.GPU, scene + "-label-gradient-opacity-gpu");
  }
}

//==============================================================================
// A 2D transfer function (vtkVolumeProperty TF_2D: RGBA over the scalar and the gradient
// magnitude, as VTK's ray caster reads it): opacity rising with both, colour turning with the
// gradient, on the wavelet and the MRI, unshaded and shaded, both modes, against VTK's GPU ray
// caster at a sample distance of one unit distance (VTK 9.1 does not correct 2D opacities for
// its sample distance; Lamina does, as for 1D functions). The reference integrator takes no 2D
// function.
namespace
{
const Measured& Transfer2DLlvmpipe(const std::string& label)
{
  static const std::map<std::string, Measured> table = {
    { "wavelet 2d", { 0.003583, 0.00348, 0, 0 } },
    { "wavelet 2d shaded", { 0.003055, 0.003027, 0, 0 } },
    { "mri 2d", { 0.01167, 0.01145, 0, 0 } },
    { "mri 2d shaded", { 0.01103, 0.0109, 0, 0 } },
  };
  return FindMeasured(table, label);
}
}

TEST(AgainstVTK, TransferFunction2D)
{
  ASSERT_TRUE(HaveMRI());
  for (const std::string scene : { "wavelet", "mri" })
  {
    Peers p(96, 96);
    ASSERT_TRUE(p.Window);
    const SceneSetup s = SetUpScene(p, scene);
    const int w = 128, h = 64;
    vtkNew<vtkImageData> tf;
    tf->SetDimensions(w, h, 1);
    vtkNew<vtkFloatArray> rgba;
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(w * h);
    for (int j = 0; j < h; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        const double x = (i + 0.5) / w, y = (j + 0.5) / h;
        const double a = std::max(0.0, x - 0.3) / 0.7 * (0.15 + 0.85 * y) * 0.5;
        const float v[4] = { static_cast<float>(0.2 + 0.7 * y), static_cast<float>(0.3 + 0.4 * x),
          static_cast<float>(0.9 - 0.6 * y), static_cast<float>(a) };
        rgba->SetTypedTuple(j * w + i, v);
      }
    }
    tf->GetPointData()->SetScalars(rgba);
    p.Property->SetTransferFunction2D(tf);
    p.Property->SetTransferFunctionMode(vtkVolumeProperty::TF_2D);
    p.GPU->SetSampleDistance(static_cast<float>(p.Property->GetScalarOpacityUnitDistance()));
    for (bool shade : { false, true })
    {
      p.Property->SetShade(shade ? 1 : 0);
      Look(p, s, false);
      const Comparison c = CompareWithGPU(p);
      p.Property->SetTransferFunctionMode(vtkVolumeProperty::TF_1D);
      const double oneD = RMSE(p.RenderWith("3d"), c.Ours3D);
      p.Property->SetTransferFunctionMode(vtkVolumeProperty::TF_2D);
      const std::string label = scene + " 2d" + (shade ? " shaded" : "");
      std::cout << label << ": RMSE vs GPU ray caster: slice3d " << c.E3 << ", slice2d " << c.E2
                << "; the 1D functions' picture is " << oneD << " from it\n";
      const Measured& measured = Transfer2DLlvmpipe(label);
      EXPECT_LE(c.E3, MeasuredBound(measured.E3, 4.0 / 255)) << label;
      EXPECT_LE(c.E2, MeasuredBound(measured.E2, 4.0 / 255)) << label;
      EXPECT_GT(oneD, 10.0 * std::max(c.E3, c.E2)) << label << ": the 2D function is drawn";
      std::string file = scene + "-transfer2d" + (shade ? "-shaded" : "");
      WritePNG(c.Ours3D, file + "-slice3d");
      WritePNG(c.Ours2D, file + "-slice2d");
      WritePNG(c.GPU, file + "-gpu");
    }
  }
}

//==============================================================================
// Shading and gradient opacity of multi-component data, as VTK 9.1's GPU ray caster does them:
// two independent components (the wavelet and a blob field), each with its own colour, opacity
// and lighting coefficients, shaded, then with gradient opacity on component 0 (VTK weighs each
// component's opacity by every component's gradient-opacity table at its own gradient); two
// dependent components (colour of the wavelet, opacity of the blobs) and unsigned char RGBA,
// shaded with component 0's gradient and coefficients. Both modes against VTK's GPU ray caster
// at 2 samples per voxel (no reference: it does not shade multi-component data).
namespace
{
const Measured& MultiShadingLlvmpipe(const std::string& label)
{
  static const std::map<std::string, Measured> table = {
    { "independent shaded", { 0.004112, 0.004162, 0, 0 } },
    { "independent shaded gradient-opacity", { 0.002785, 0.002813, 0, 0 } },
    { "dependent-two shaded gradient-opacity", { 0.001667, 0.00164, 0, 0 } },
    // Unsigned char RGBA: VTK 9.1 reads the opacity channel's s/255 in a table over its finite
    // range, as ours does now (0.034 before, without it).
    { "dependent-rgba shaded", { 6.15e-4, 6.51e-4, 0, 0 } },
    { "dependent-rgba unshaded", { 4.25e-4, 4.54e-4, 0, 0 } },
  };
  return FindMeasured(table, label);
}
}

TEST(AgainstVTK, MultiComponentShading)
{
  Peers p(96, 96);
  ASSERT_TRUE(p.Window);
  const int n = 32;
  auto field = [&](int type, int comps, const std::function<void(int, int, int, double*)>& f)
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(n, n, n);
    vtkSmartPointer<vtkDataArray> a;
    a.TakeReference(vtkDataArray::CreateDataArray(type));
    a->SetNumberOfComponents(comps);
    a->SetNumberOfTuples(n * n * n);
    double v[4];
    for (int k = 0, id = 0; k < n; ++k)
    {
      for (int j = 0; j < n; ++j)
      {
        for (int i = 0; i < n; ++i, ++id)
        {
          f(i, j, k, v);
          a->SetTuple(id, v);
        }
      }
    }
    image->GetPointData()->SetScalars(a);
    return image;
  };
  auto wavelet = [&](int i, int j, int k)
  {
    const double x = (i - 15.5) / 6.0, y = (j - 15.5) / 7.0, z = (k - 15.5) / 5.0;
    return 0.5 +
      0.5 * std::sin(1.3 * x + 0.4 * y) * std::cos(0.9 * y - 0.7 * z) *
      std::exp(-0.05 * (x * x + y * y + z * z));
  };
  auto blobs = [&](int i, int j, int k)
  {
    auto g = [&](double cx, double cy, double cz, double s)
    {
      const double dx = i - cx, dy = j - cy, dz = k - cz;
      return std::exp(-(dx * dx + dy * dy + dz * dz) / (2 * s * s));
    };
    return g(11, 13, 15, 5) + 0.8 * g(21, 18, 16, 4);
  };
  vtkNew<vtkColorTransferFunction> c0, c1;
  c0->AddRGBPoint(0.0, 0.1, 0.2, 0.9);
  c0->AddRGBPoint(1.0, 0.9, 0.9, 0.3);
  c1->AddRGBPoint(0.0, 0.9, 0.3, 0.1);
  c1->AddRGBPoint(1.0, 1.0, 1.0, 0.8);
  vtkNew<vtkPiecewiseFunction> o0, o1, go;
  o0->AddPoint(0.0, 0.0);
  o0->AddPoint(0.45, 0.0);
  o0->AddPoint(1.0, 0.3);
  o1->AddPoint(0.0, 0.0);
  o1->AddPoint(0.3, 0.0);
  o1->AddPoint(1.0, 0.4);
  go->AddPoint(0.0, 0.1);
  go->AddPoint(0.05, 1.0);
  go->AddPoint(1.0, 1.0);
  vtkVolumeProperty* prop = p.Property;
  prop->SetInterpolationTypeToLinear();
  prop->ShadeOn();
  const double k0[4] = { 0.2, 0.7, 0.3, 12.0 }, k1[4] = { 0.4, 0.5, 0.6, 30.0 };
  for (int c = 0; c < 2; ++c)
  {
    const double* k = c == 0 ? k0 : k1;
    prop->SetColor(c, c == 0 ? c0.GetPointer() : c1.GetPointer());
    prop->SetScalarOpacity(c, c == 0 ? o0.GetPointer() : o1.GetPointer());
    prop->SetScalarOpacityUnitDistance(c, 1.0);
    prop->SetAmbient(c, k[0]);
    prop->SetDiffuse(c, k[1]);
    prop->SetSpecular(c, k[2]);
    prop->SetSpecularPower(c, k[3]);
    prop->SetShade(c, 1);
  }
  const double focal[3] = { 15.5, 15.5, 15.5 };
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  auto two = field(VTK_FLOAT, 2,
    [&](int i, int j, int k, double* v)
    {
      v[0] = wavelet(i, j, k);
      v[1] = blobs(i, j, k);
    });
  auto rgba = field(VTK_UNSIGNED_CHAR, 4,
    [&](int i, int j, int k, double* v)
    {
      v[0] = 255 * wavelet(i, j, k);
      v[1] = 128 + 100 * std::sin(0.2 * i);
      v[2] = 255 * (1.0 - wavelet(i, j, k));
      v[3] = std::min(255.0, 200 * blobs(i, j, k));
    });
  struct Case
  {
    const char* Name;
    vtkImageData* Image;
    bool Independent, GradientOpacity;
    bool Shaded = true;
  };
  const Case cases[] = {
    { "independent shaded", two, true, false },
    { "independent shaded gradient-opacity", two, true, true },
    { "dependent-two shaded gradient-opacity", two, false, true },
    { "dependent-rgba shaded", rgba, false, false },
    { "dependent-rgba unshaded", rgba, false, false, false },
  };
  for (const Case& mc : cases)
  {
    p.SetInput(mc.Image);
    prop->SetIndependentComponents(mc.Independent ? 1 : 0);
    if (mc.Image == rgba)
    {
      o0->RemoveAllPoints();
      o0->AddPoint(0.0, 0.0);
      o0->AddPoint(60.0, 0.0);
      o0->AddPoint(255.0, 0.35);
      prop->SetScalarOpacity(3, o0);
      prop->SetScalarOpacityUnitDistance(3, 1.0);
    }
    prop->SetGradientOpacity(0, mc.GradientOpacity ? go.GetPointer() : nullptr);
    prop->SetDisableGradientOpacity(0, mc.GradientOpacity ? 0 : 1);
    prop->SetShade(mc.Shaded ? 1 : 0);
    Aim(p.Camera(), focal, dir, 90.0, false, 30.0);
    const Comparison c = CompareWithGPU(p);
    // Unshaded, the same scene is another picture.
    prop->ShadeOff();
    prop->SetDisableGradientOpacity(0, 1);
    const double flat = RMSE(p.RenderWith("3d"), c.Ours3D);
    prop->SetShade(mc.Shaded ? 1 : 0);
    prop->SetDisableGradientOpacity(0, mc.GradientOpacity ? 0 : 1);
    const std::string label = mc.Name;
    std::cout << label << ": RMSE vs GPU ray caster: slice3d " << c.E3 << ", slice2d " << c.E2
              << "; unshaded it is " << flat << " from it\n";
    const Measured& measured = MultiShadingLlvmpipe(label);
    EXPECT_LE(c.E3, MeasuredBound(measured.E3, 4.0 / 255)) << label;
    EXPECT_LE(c.E2, MeasuredBound(measured.E2, 4.0 / 255)) << label;
    if (mc.Shaded)
    {
      EXPECT_GT(flat, 0.01) << label << ": the shading is drawn";
    }
    std::string file = std::string("multi-") + mc.Name;
    std::replace(file.begin(), file.end(), ' ', '-');
    WritePNG(c.Ours3D, file + "-slice3d");
    WritePNG(c.GPU, file + "-gpu");
  }
}
