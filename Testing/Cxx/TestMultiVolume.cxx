// Several volumes in one scene (vtkTextureSliceMultiVolume, the mapper's input ports) against
// vtkMultiVolumeReferenceIntegrator, the integral of both media together; the reference itself
// against vtkVolumeReferenceIntegrator's closed form for one volume; what two separate vtkVolumes
// give (VTK's GPU ray caster, and this mapper twice): one volume pasted over the other; the
// bounds; bad input.
#define LAMINA_TEST_PREFIX "multivolume"
#include "LaminaMapperTestScene.h"
#include "LaminaTestRegions.h"
#include "vtkColorTransferFunction.h"
#include "vtkCubeSource.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkMultiVolume.h"
#include "vtkMultiVolumeReferenceIntegrator.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceMultiVolume.h"
#include "vtkTransform.h"
#include "vtkTransformPolyDataFilter.h"
#include "vtkVolumeProperty.h"

#include <functional>

namespace
{
// A Gaussian blob, 24^3 points, spacing 1.2, its own origin.
vtkSmartPointer<vtkImageData> Blob()
{
  auto image = lamina_test::MakeField(24, "blob",
    [](int i, int j, int k)
    {
      const double x = i - 11.5, y = j - 11.5, z = k - 11.5;
      return std::exp(-(x * x + y * y + z * z) / 40.0);
    });
  image->SetSpacing(1.2, 1.2, 1.2);
  image->SetOrigin(-13.8, -13.8, -13.8);
  return image;
}

struct TwoVolumes
{
  vtkSmartPointer<vtkImageData> Wave = Wavelet();
  vtkSmartPointer<vtkImageData> Blob = ::Blob();
  vtkNew<vtkVolumeProperty> WaveProperty, BlobProperty;
  vtkNew<vtkVolume> WaveVolume, BlobVolume;
  vtkNew<vtkTransform> BlobPlace;

  TwoVolumes()
  {
    vtkNew<vtkColorTransferFunction> c0, c1;
    vtkNew<vtkPiecewiseFunction> o0, o1;
    c0->AddRGBPoint(37.0, 0.2, 0.3, 1.0);
    c0->AddRGBPoint(277.0, 0.3, 0.9, 1.0);
    o0->AddPoint(37.0, 0.0);
    o0->AddPoint(277.0, 0.12);
    c1->AddRGBPoint(0.0, 1.0, 0.6, 0.1);
    c1->AddRGBPoint(1.0, 1.0, 0.1, 0.0);
    o1->AddPoint(0.0, 0.0);
    o1->AddPoint(0.2, 0.0);
    o1->AddPoint(1.0, 0.5);
    for (auto* p : { WaveProperty.GetPointer(), BlobProperty.GetPointer() })
    {
      p->SetInterpolationTypeToLinear();
      p->SetScalarOpacityUnitDistance(1.0);
    }
    WaveProperty->SetColor(c0);
    WaveProperty->SetScalarOpacity(o0);
    BlobProperty->SetColor(c1);
    BlobProperty->SetScalarOpacity(o1);
    WaveVolume->SetProperty(WaveProperty);
    BlobVolume->SetProperty(BlobProperty);
    // The blob turned and moved so that it overlaps the wavelet's upper corner.
    BlobPlace->Translate(6.0, 4.0, 3.0);
    BlobPlace->RotateZ(25.0);
    BlobPlace->RotateX(-15.0);
    BlobVolume->SetUserTransform(BlobPlace);
  }

  // The scene's mapper on both images in `multi` (with the blob's volume or without it).
  void Show(Scene& scene, vtkTextureSliceMultiVolume* multi, bool withBlob)
  {
    scene.Renderer->RemoveVolume(scene.Volume);
    scene.Mapper->SetInputData(0, Wave);
    scene.Mapper->SetInputData(1, Blob);
    scene.Mapper->SetSlicesPerVoxel(2.0);
    multi->SetMapper(scene.Mapper);
    multi->SetVolume(WaveVolume, 0);
    if (withBlob)
    {
      multi->SetVolume(BlobVolume, 1);
    }
    scene.Renderer->AddVolume(multi);
  }

  // The reference integrator of both media as the volumes stand, for `camera` and a w x h image
  // (the tests add regions of interest to it).
  vtkSmartPointer<vtkMultiVolumeReferenceIntegrator> Integrator(vtkCamera* camera, int w, int h)
  {
    auto ref = vtkSmartPointer<vtkMultiVolumeReferenceIntegrator>::New();
    ref->AddVolume(Wave, WaveProperty, WaveVolume->GetMatrix());
    ref->AddVolume(Blob, BlobProperty, BlobVolume->GetMatrix());
    ref->SetCamera(camera);
    ref->SetImageSize(w, h);
    return ref;
  }

  vtkSmartPointer<vtkImageData> Reference(vtkCamera* camera, int w, int h)
  {
    return RenderedReference(this->Integrator(camera, w, h).GetPointer());
  }

  // The scene's camera looking along `dir` at both volumes (centre (2, 1.5, 1), 80 units away,
  // 30 degrees), its clipping range reset to them.
  static void Look(Scene& scene, const double dir[3])
  {
    const double centre[3] = { 2.0, 1.5, 1.0 };
    Aim(scene.Camera(), centre, dir, 80.0, false, 30.0);
    scene.Renderer->ResetCameraClippingRange();
  }
};

// VTK's GPU ray caster at a fixed half-voxel sample distance, unjittered.
void FixedSampling(vtkGPUVolumeRayCastMapper* g)
{
  g->SetAutoAdjustSampleDistances(0);
  g->SetLockSampleDistanceToInputSpacing(0);
  g->SetUseJittering(0);
  g->SetSampleDistance(0.5f);
}

// VTK's GPU ray caster drawing each of the two volumes alone in `blend` (unjittered, a
// quarter-voxel sample distance; `setUp` then sees mapper i, 0 the wavelet's, 1 the blob's), the
// pictures added, each channel clamped to 1; `shown` (the several-volume prop) is out of the
// renderer meanwhile.
vtkSmartPointer<vtkImageData> VTKEachAloneAdded(Scene& scene, TwoVolumes& two, vtkVolume* shown,
  int blend, const std::function<void(int, vtkGPUVolumeRayCastMapper*)>& setUp = {})
{
  scene.Renderer->RemoveVolume(shown);
  vtkSmartPointer<vtkImageData> pictures[2];
  vtkImageData* images[2] = { two.Wave, two.Blob };
  vtkVolumeProperty* properties[2] = { two.WaveProperty, two.BlobProperty };
  for (int i = 0; i < 2; ++i)
  {
    vtkNew<vtkGPUVolumeRayCastMapper> gpu;
    vtkNew<vtkVolume> alone;
    FixedSampling(gpu);
    gpu->SetSampleDistance(0.25f);
    gpu->SetBlendMode(blend);
    gpu->SetInputData(images[i]);
    if (setUp)
    {
      setUp(i, gpu);
    }
    alone->SetMapper(gpu);
    alone->SetProperty(properties[i]);
    if (i == 1)
    {
      alone->SetUserTransform(two.BlobPlace);
    }
    scene.Renderer->AddVolume(alone);
    pictures[i] = lamina_test::RenderRGBA(scene.Window);
    scene.Renderer->RemoveVolume(alone);
  }
  scene.Renderer->AddVolume(shown);
  vtkDataArray* sum = pictures[0]->GetPointData()->GetScalars();
  vtkDataArray* other = pictures[1]->GetPointData()->GetScalars();
  for (vtkIdType t = 0; t < sum->GetNumberOfTuples(); ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      sum->SetComponent(t, c, std::min(1.0, sum->GetComponent(t, c) + other->GetComponent(t, c)));
    }
  }
  return pictures[0];
}

// VTK's own several-volume path: a vtkMultiVolume with the GPU ray caster on both inputs
// (unjittered, half-voxel sample distance), cut by `planes` (or none); `shown` out of the
// renderer meanwhile.
vtkSmartPointer<vtkImageData> VTKMultiVolume(
  Scene& scene, TwoVolumes& two, vtkVolume* shown, vtkPlaneCollection* planes)
{
  scene.Renderer->RemoveVolume(shown);
  vtkNew<vtkGPUVolumeRayCastMapper> gpuMulti;
  FixedSampling(gpuMulti);
  gpuMulti->SetInputDataObject(0, two.Wave);
  gpuMulti->SetInputDataObject(1, two.Blob);
  gpuMulti->SetClippingPlanes(planes);
  vtkNew<vtkMultiVolume> vtkMulti;
  vtkMulti->SetMapper(gpuMulti);
  vtkNew<vtkVolume> m0, m1;
  m0->SetProperty(two.WaveProperty);
  m1->SetProperty(two.BlobProperty);
  m1->SetUserTransform(two.BlobPlace);
  vtkMulti->SetVolume(m0, 0);
  vtkMulti->SetVolume(m1, 1);
  scene.Renderer->AddVolume(vtkMulti);
  auto picture = lamina_test::RenderRGBA(scene.Window);
  scene.Renderer->RemoveVolume(vtkMulti);
  scene.Renderer->AddVolume(shown);
  return picture;
}

// The two slicing modes, in the order the tests' measured pairs give them.
const int SlicingModes[2] = { vtkTextureSliceVolumeMapper::VIEW_ALIGNED,
  vtkTextureSliceVolumeMapper::AXIS_ALIGNED };
const char* const ModeNames[2] = { "view-aligned", "axis-aligned" };

double Rmse(vtkImageData* a, vtkImageData* b)
{
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(a, b, nullptr));
  return cmp->GetRMSE();
}

// A W x H scene and the two volumes; a test starts only when the scene has a window.
template <int W_, int H_>
class TwoVolumeScene : public ::testing::Test
{
protected:
  static constexpr int W = W_, H = H_;
  Scene scene{ W, H };
  TwoVolumes two;

  void SetUp() override { ASSERT_TRUE(scene.Window); }

  // A copy of the scene's picture looking at both volumes (TwoVolumes::Look) along
  // (-0.5, -0.35, -0.8).
  vtkSmartPointer<vtkImageData> LookAndRender()
  {
    const double dir[3] = { -0.5, -0.35, -0.8 };
    TwoVolumes::Look(scene, dir);
    return scene.RenderCopy();
  }
};

// The same with the scene's mapper on both images through `multi` (TwoVolumes::Show), the blob's
// volume in it or not.
template <int W_, int H_, bool WithBlob>
class TwoVolumesShown : public TwoVolumeScene<W_, H_>
{
protected:
  vtkNew<vtkTextureSliceMultiVolume> multi;

  void SetUp() override
  {
    TwoVolumeScene<W_, H_>::SetUp();
    this->two.Show(this->scene, multi, WithBlob);
  }
};

using MultiVolume = TwoVolumeScene<64, 64>;
using MultiVolumeShown = TwoVolumesShown<96, 96, true>;
using MultiVolumeBlobMissing = TwoVolumesShown<48, 48, false>;
}

// The quadrature reference against the closed form on one volume.
TEST_F(MultiVolume, ReferenceMatchesTheClosedFormForOneVolume)
{
  scene.SetInput(two.Wave);
  scene.Volume->SetProperty(two.WaveProperty);
  const double centre[3] = { 0.5, 0.5, 0.5 }, dir[3] = { -0.5, -0.35, -0.8 };
  Aim(scene.Camera(), centre, dir, 70.0, false, 30.0);
  scene.Renderer->ResetCameraClippingRange();
  vtkNew<vtkVolumeReferenceIntegrator> exact;
  exact->SetInputData(two.Wave);
  exact->SetVolumeProperty(two.WaveProperty);
  exact->SetCamera(scene.Camera());
  exact->SetImageSize(64, 64);
  ASSERT_EQ(exact->Render(), 1);
  vtkNew<vtkMultiVolumeReferenceIntegrator> quadrature;
  quadrature->AddVolume(two.Wave, two.WaveProperty, nullptr);
  quadrature->SetCamera(scene.Camera());
  quadrature->SetImageSize(64, 64);
  ASSERT_EQ(quadrature->Render(), 1);
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(quadrature->GetOutput(), exact->GetOutput(), nullptr));
  std::cout << "quadrature vs closed form: RMSE " << cmp->GetRMSE() << ", max "
            << cmp->GetMaxAbsError() << "\n";
  // Two CPU integrators in double (no GL: one bound on every machine), their outputs in float:
  // measured RMSE 4.7e-8 and max 2.5e-7 (egl and xvfb alike), the quadrature's step and the
  // float rounding of the outputs; 3.2x (were 2e-5 and 2e-4).
  EXPECT_LT(cmp->GetRMSE(), 1.5e-7);
  EXPECT_LT(cmp->GetMaxAbsError(), 8e-7);
}

TEST_F(MultiVolumeShown, TwoOverlappingVolumesMatchTheReference)
{
  // The bounds: both volumes' boxes in the world.
  const double* b = multi->GetBounds();
  EXPECT_NEAR(b[0], -15.0, 1e-9);
  EXPECT_GT(b[1], 16.0) << "the moved blob reaches past the wavelet";
  auto ours = LookAndRender();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  EXPECT_EQ(scene.Stats()->GetNumberOfVolumes(), 2);
  auto ref = two.Reference(scene.Camera(), W, H);
  WritePNG(ours, "two");
  WritePNG(ref, "two-ref");
  const double error = Rmse(ours, ref);

  // Each volume alone against the reference of both: the overlap matters.
  vtkNew<vtkMultiVolumeReferenceIntegrator> waveOnly;
  waveOnly->AddVolume(two.Wave, two.WaveProperty, nullptr);
  waveOnly->SetCamera(scene.Camera());
  waveOnly->SetImageSize(W, H);
  ASSERT_EQ(waveOnly->Render(), 1);
  const double withoutBlob = Rmse(waveOnly->GetOutput(), ref);

  // Two separate vtkVolumes in VTK's GPU ray caster (and in this mapper): each drawn whole, one
  // over the other.
  scene.Renderer->RemoveVolume(multi);
  vtkNew<vtkGPUVolumeRayCastMapper> gpu0, gpu1;
  vtkNew<vtkTextureSliceVolumeMapper> own0, own1;
  FixedSampling(gpu0);
  FixedSampling(gpu1);
  gpu0->SetInputData(two.Wave);
  gpu1->SetInputData(two.Blob);
  own0->SetInputData(two.Wave);
  own1->SetInputData(two.Blob);
  own0->SetSlicesPerVoxel(2.0);
  own1->SetSlicesPerVoxel(2.0);
  vtkNew<vtkVolume> v0, v1;
  v0->SetProperty(two.WaveProperty);
  v1->SetProperty(two.BlobProperty);
  v1->SetUserTransform(two.BlobPlace);
  scene.Renderer->AddVolume(v0);
  scene.Renderer->AddVolume(v1);
  auto separately = [&](vtkVolumeMapper* m0, vtkVolumeMapper* m1, const std::string& name)
  {
    v0->SetMapper(m0);
    v1->SetMapper(m1);
    auto image = lamina_test::RenderRGBA(scene.Window);
    WritePNG(image, name);
    return Rmse(image, ref);
  };
  const double gpuSeparate = separately(gpu0, gpu1, "two-gpu-separate");
  const double ownSeparate = separately(own0, own1, "two-slices-separate");

  // VTK's own several-volume path, an independent peer: a vtkMultiVolume with the GPU ray
  // caster on both inputs (ports 0 and 1), which composites overlapping volumes sample by
  // sample as the reference does, at 2 samples per voxel (8-bit window, its own sampling).
  scene.Renderer->RemoveVolume(v0);
  scene.Renderer->RemoveVolume(v1);
  auto vtkPicture = VTKMultiVolume(scene, two, multi, nullptr);
  WritePNG(vtkPicture, "two-gpu-multivolume");
  const double gpuMultiError = Rmse(vtkPicture, ref), oursVsVTK = Rmse(ours, vtkPicture);
  std::cout << "vtkMultiVolume with VTK's GPU ray caster: RMSE against the reference "
            << gpuMultiError << ", against this mapper's picture " << oursVsVTK << "\n";
  // Measured on llvmpipe: VTK's several-volume picture is 0.0252 from the reference of both and
  // 0.0252 from ours, far more than its 8-bit floor: it is denser than the exact integral along
  // the wavelet's upper edge (alpha 0.235 against 0.109 at pixel 61, 84), whatever its sample
  // distance (0.0248 at 0.1, 0.0258 at 1), while its single-volume pictures agree with ours to
  // 2e-3 (TestAgainstVTK). The difference is VTK 9.1's several-volume path; asserted as measured
  // (1.1x on llvmpipe, 0.04 elsewhere) so that a change of ours or of it shows, and still far
  // closer than two separate volumes pasted one over the other.
  EXPECT_LE(gpuMultiError, lamina_test::Bound(1.1 * 0.02518, 0.04));
  EXPECT_LE(oursVsVTK, lamina_test::Bound(1.1 * 0.02519, 0.04));
  EXPECT_GT(gpuSeparate, 3.0 * oursVsVTK) << "VTK's own several-volume picture is nearer ours";
  std::cout << "two overlapping volumes, RMSE against the reference of both: vtkMultiVolume "
            << "with this mapper " << error << "; two separate vtkVolumes: VTK's GPU ray caster "
            << gpuSeparate << ", this mapper " << ownSeparate << "; the wavelet alone "
            << withoutBlob << "\n";
  // Issue 11: within 3e-3 of the reference of both. Measured 6.7e-5 (egl and xvfb alike): the
  // view-aligned mode's own error at 2 slices per voxel; 3x.
  EXPECT_LE(error, lamina_test::Bound(2e-4, 3e-3)) << "the reference of both";
  EXPECT_GT(withoutBlob, 10.0 * error);
  EXPECT_GT(gpuSeparate, 3.0 * error) << "separate volumes paste one over the other";
  EXPECT_GT(ownSeparate, 3.0 * error);

  // The axis-aligned mode: slices normal to the world axis nearest the view (z here), each
  // volume from its own stack (the blob's turned: its planes cross the slices).
  scene.Mapper->SetSlicingModeToAxisAligned();
  auto stacked = LookAndRender();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  EXPECT_EQ(scene.Stats()->GetMajorAxis(), 2);
  WritePNG(stacked, "two-axis");
  const double stackedError = Rmse(stacked, ref), stackedVsVTK = Rmse(stacked, vtkPicture);
  std::cout << "axis-aligned: RMSE against the reference " << stackedError << ", against VTK's "
            << "vtkMultiVolume " << stackedVsVTK << "\n";
  // Measured on llvmpipe (egl and xvfb alike) 1.20e-4 (a ray crosses the slices up to 1/cos
  // apart: longer slabs than the view-aligned mode's) and 0.0252; 1.1x, elsewhere as above.
  EXPECT_LE(stackedError, lamina_test::Bound(1.1 * 1.20e-4, 3e-3)) << "the reference of both";
  EXPECT_LE(stackedVsVTK, lamina_test::Bound(1.1 * 0.02520, 0.04));
  EXPECT_GT(withoutBlob, 10.0 * stackedError);
}

// Composite against VTK's GPU ray caster within the suite's 4/255: VTK 9.1's own vtkMultiVolume
// is itself 0.025 from the exact integral (TwoOverlappingVolumesMatchTheReference), so the
// volumes are set apart, the blob beside the wavelet with no pixel of the one's picture over the
// other's, where the composite of both is each volume's picture alone, added: VTK draws each
// alone. Both slicing modes; the reference of both as well.
TEST_F(MultiVolumeShown, CompositeApartAgainstVTKEachAlone)
{
  // The view direction d and u, perpendicular to it; the blob 58 units along u from the wavelet.
  const double dir[3] = { -0.5, -0.35, -0.8 }, u[3] = { 0.848, 0.0, -0.53 };
  two.BlobPlace->Identity();
  two.BlobPlace->Translate(58.0 * u[0], 58.0 * u[1], 58.0 * u[2]);
  two.BlobPlace->RotateZ(25.0);
  two.BlobPlace->RotateX(-15.0);
  const double centre[3] = { 29.0 * u[0], 29.0 * u[1], 29.0 * u[2] };
  Aim(scene.Camera(), centre, dir, 220.0, false, 30.0);
  scene.Renderer->ResetCameraClippingRange();
  auto ref = two.Reference(scene.Camera(), W, H);
  auto vtkPicture = VTKEachAloneAdded(scene, two, multi, vtkVolumeMapper::COMPOSITE_BLEND);
  WritePNG(vtkPicture, "apart-gpu");
  WritePNG(ref, "apart-ref");
  const double vtkError = Rmse(vtkPicture, ref);
  // Measured on llvmpipe (egl and xvfb alike), view- then axis-aligned: against the reference
  // 2.49e-5 / 5.07e-5, against VTK 8.30e-4 / 8.28e-4 (VTK's against the reference 8.32e-4).
  const double refMeasured[2] = { 2.49e-5, 5.07e-5 }, vtkMeasured[2] = { 8.30e-4, 8.28e-4 };
  for (int m = 0; m < 2; ++m)
  {
    SCOPED_TRACE(ModeNames[m]);
    scene.Mapper->SetSlicingMode(SlicingModes[m]);
    auto ours = scene.RenderCopy();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    WritePNG(ours, std::string("apart") + (m ? "-axis" : ""));
    const double error = Rmse(ours, ref), vsVTK = Rmse(ours, vtkPicture);
    std::cout << "two volumes apart, composite, " << ModeNames[m] << ": RMSE against the reference "
              << error << ", against VTK's pictures of each alone " << vsVTK
              << " (VTK's against the reference " << vtkError << ")\n";
    EXPECT_LE(error, lamina_test::Bound(1.1 * refMeasured[m], 3e-3));
    EXPECT_LE(vsVTK, lamina_test::Bound(1.1 * vtkMeasured[m], 4.0 / 255.0));
    EXPECT_LE(vsVTK, 4.0 / 255.0);
  }
  scene.Mapper->SetSlicingModeToViewAligned();
}

// Several volumes in the other blend modes share no medium: each volume's picture as drawn
// alone, the pictures added (VTK's independent components in these modes, every weight 1),
// against the reference (each volume integrated exactly alone, added) and against VTK's GPU ray
// caster drawing each volume alone in the same mode, its pictures added (VTK 9.1's own
// vtkMultiVolume composites whatever the blend mode). Opacities chosen per mode so that each
// picture carries both volumes: peaks of 0.9 (minimum intensity: falling with the scalar),
// additive 0.03 so that its sums stay under 1.
TEST_F(MultiVolumeShown, OtherBlendModesAddEachVolumesPicture)
{
  struct Mode
  {
    int Blend;
    const char* Name;
    double Peak;
    bool Falling;
    // RMSE on llvmpipe against the reference and VTK, view-aligned then axis-aligned.
    double RefMeasured[2], VTKMeasured[2];
  };
  const Mode modes[] = {
    { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, "mip", 0.9, false, { 2.42e-4, 3.23e-4 },
      { 2.15e-3, 2.12e-3 } },
    { vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, "minip", 0.9, true, { 3.67e-4, 4.70e-4 },
      { 3.73e-3, 3.64e-3 } },
    { vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, "average", 0.9, false, { 7.39e-5, 1.63e-4 },
      { 1.30e-3, 1.30e-3 } },
    { vtkVolumeMapper::ADDITIVE_BLEND, "additive", 0.03, false, { 3.87e-5, 6.54e-5 },
      { 1.17e-3, 1.18e-3 } },
  };
  for (const Mode& mode : modes)
  {
    SCOPED_TRACE(mode.Name);
    auto ramp = [&](vtkVolumeProperty* p, double x0, double x1)
    {
      vtkPiecewiseFunction* o = p->GetScalarOpacity();
      o->RemoveAllPoints();
      o->AddPoint(x0, mode.Falling ? mode.Peak : 0.0);
      o->AddPoint(x1, mode.Falling ? 0.0 : mode.Peak);
    };
    ramp(two.WaveProperty, 37.0, 277.0);
    ramp(two.BlobProperty, 0.0, 1.0);
    scene.Mapper->SetBlendMode(mode.Blend);
    vtkSmartPointer<vtkImageData> ours[2];
    for (int m = 0; m < 2; ++m)
    {
      scene.Mapper->SetSlicingMode(SlicingModes[m]);
      ours[m] = LookAndRender();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      EXPECT_EQ(scene.Stats()->GetNumberOfVolumes(), 2);
    }
    scene.Mapper->SetSlicingModeToViewAligned();
    auto integrator = two.Integrator(scene.Camera(), W, H);
    integrator->SetBlendMode(mode.Blend);
    integrator->SetAverageIPScalarRange(scene.Mapper->GetAverageIPScalarRange());
    auto ref = RenderedReference(integrator.GetPointer());
    vtkNew<vtkMultiVolumeReferenceIntegrator> waveOnly;
    waveOnly->AddVolume(two.Wave, two.WaveProperty, nullptr);
    waveOnly->SetCamera(scene.Camera());
    waveOnly->SetImageSize(W, H);
    waveOnly->SetBlendMode(mode.Blend);
    auto waveRef = RenderedReference(waveOnly.GetPointer());

    auto vtkPicture = VTKEachAloneAdded(scene, two, multi, mode.Blend);
    const std::string name = std::string("two-") + mode.Name;
    WritePNG(ref, name + "-ref");
    WritePNG(vtkPicture, name + "-gpu");
    const double vtkError = Rmse(vtkPicture, ref), withoutBlob = Rmse(waveRef, ref);
    for (int m = 0; m < 2; ++m)
    {
      SCOPED_TRACE(ModeNames[m]);
      WritePNG(ours[m], name + (m ? "-axis" : ""));
      const double error = Rmse(ours[m], ref), vsVTK = Rmse(ours[m], vtkPicture);
      std::cout << mode.Name << ", two volumes, " << ModeNames[m] << ": RMSE against the reference "
                << error << ", against VTK's pictures added " << vsVTK
                << " (VTK's against the reference " << vtkError << "; the wavelet alone "
                << withoutBlob << ")\n";
      // Bounded at 1.1x as measured on llvmpipe (egl and xvfb alike); elsewhere by the suite's
      // bounds against VTK (maximum and minimum intensity 2/255, the others 4/255) and 3e-3
      // against the reference. Each mode's own error at 2 slices per voxel against the
      // reference; VTK's 8-bit pictures and its own sampling against VTK.
      const double vtkBound = mode.Blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ||
          mode.Blend == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND
        ? 2.0 / 255.0
        : 4.0 / 255.0;
      EXPECT_LE(error, lamina_test::Bound(1.1 * mode.RefMeasured[m], 3e-3)) << "the reference";
      EXPECT_LE(vsVTK, lamina_test::Bound(1.1 * mode.VTKMeasured[m], vtkBound)) << "VTK's pictures";
      EXPECT_LE(vsVTK, vtkBound);
      EXPECT_GT(withoutBlob, 10.0 * error) << "the blob matters";
    }
  }
}

// The axis-aligned mode's slices are normal to the world axis nearest the view, whichever it is
// (the blob's stack then holds the planes of its own index axis nearest that axis), in
// perspective and parallel projection, with linear and nearest interpolation: against the
// reference of both.
TEST_F(MultiVolumeShown, AxisAlignedSlicesFollowTheView)
{
  scene.Mapper->SetSlicingModeToAxisAligned();
  struct View
  {
    double Dir[3];
    bool Parallel, Nearest;
    int Axis;
    double Measured; // RMSE on llvmpipe
  };
  const View views[] = {
    { { -0.9, -0.3, -0.3 }, false, false, 0, 8.83e-5 },
    { { -0.3, -0.9, -0.35 }, false, false, 1, 9.55e-5 },
    { { 0.35, 0.3, 0.9 }, false, false, 2, 6.60e-5 },
    { { -0.5, -0.35, -0.8 }, true, false, 2, 8.35e-5 },
    { { -0.3, -0.9, -0.35 }, false, true, 1, 3.19e-3 },
  };
  for (const View& view : views)
  {
    SCOPED_TRACE(std::to_string(view.Axis) + (view.Parallel ? " parallel" : "") +
      (view.Nearest ? " nearest" : ""));
    for (vtkVolumeProperty* p : { two.WaveProperty.GetPointer(), two.BlobProperty.GetPointer() })
    {
      p->SetInterpolationType(view.Nearest ? VTK_NEAREST_INTERPOLATION : VTK_LINEAR_INTERPOLATION);
    }
    TwoVolumes::Look(scene, view.Dir);
    if (view.Parallel)
    {
      scene.Camera()->SetParallelProjection(true);
      scene.Camera()->SetParallelScale(22.0);
    }
    auto ours = scene.RenderCopy();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    EXPECT_EQ(scene.Stats()->GetMajorAxis(), view.Axis);
    auto ref = two.Reference(scene.Camera(), W, H);
    const double error = Rmse(ours, ref);
    WritePNG(ours, "two-view-axis" + std::to_string(view.Axis));
    std::cout << "axis-aligned, slices normal to axis " << view.Axis
              << (view.Parallel ? ", parallel" : "") << (view.Nearest ? ", nearest" : "")
              << ": RMSE against the reference " << error << "\n";
    // Bounded at 1.1x as measured on llvmpipe (egl and xvfb alike), elsewhere 3e-3 (linear) or
    // twice as measured (nearest: each slab holds its sample's cell over cell faces, an error of
    // first order in the spacing, 1.5e-3 at 4 slices per voxel; view-aligned 1.7e-3 here).
    EXPECT_LE(
      error, lamina_test::Bound(1.1 * view.Measured, view.Nearest ? 2.0 * view.Measured : 3e-3));
  }
  scene.Camera()->SetParallelProjection(false);
}

// Bricks: volumes that do not fit MaxMemoryInBytes together are each drawn in bricks (a cache of
// an equal share of the budget, too small for the frame's bricks: the LRU cache evicts and
// uploads again within the frame), each slice cut into pieces by the bricks of both volumes.
// The picture against the one-texture picture and the reference of both, both slicing modes,
// composite, maximum intensity and pre-integrated.
TEST_F(MultiVolumeShown, BricksDrawAsOneTexture)
{
  const vtkIdType whole = 4 * (two.Wave->GetNumberOfPoints() + two.Blob->GetNumberOfPoints());
  struct Case
  {
    const char* Name;
    int Blend;
    bool Pre;
    double SameMeasured[2], RefMeasured[2]; // RMSE on llvmpipe, view- then axis-aligned
  };
  const Case cases[] = {
    { "composite", vtkVolumeMapper::COMPOSITE_BLEND, false, { 7.39e-8, 7.26e-8 },
      { 6.71e-5, 1.20e-4 } },
    { "mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false, { 4.31e-8, 5.39e-8 },
      { 3.83e-5, 5.01e-5 } },
    { "pre", vtkVolumeMapper::COMPOSITE_BLEND, true, { 8.21e-8, 8.07e-8 }, { 4.03e-5, 6.15e-5 } },
  };
  for (const Case& c : cases)
  {
    scene.Mapper->SetBlendMode(c.Blend);
    scene.Mapper->SetPreIntegration(c.Pre);
    for (int m = 0; m < 2; ++m)
    {
      SCOPED_TRACE(std::string(c.Name) + ", " + ModeNames[m]);
      scene.Mapper->SetSlicingMode(SlicingModes[m]);
      scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
      auto one = LookAndRender();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      EXPECT_EQ(scene.Stats()->GetNumberOfBricks(), 0);
      scene.Mapper->SetMaxMemoryInBytes(whole / 2);
      auto bricked = LookAndRender();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      const int bricks = scene.Stats()->GetNumberOfBricks();
      EXPECT_GT(bricks, 4) << "both volumes in bricks";
      EXPECT_GT(scene.Stats()->GetPolygonsDrawn(), scene.Stats()->GetSlicesDrawn())
        << "slices in pieces";
      EXPECT_GT(scene.Stats()->GetBricksEvicted(), 0) << "the budget holds less than the frame";
      auto integrator = two.Integrator(scene.Camera(), W, H);
      integrator->SetBlendMode(c.Blend);
      auto ref = RenderedReference(integrator.GetPointer());
      const double same = Rmse(bricked, one), error = Rmse(bricked, ref);
      const double oneError = Rmse(one, ref);
      WritePNG(bricked, std::string("two-bricks-") + c.Name + (m ? "-axis" : ""));
      std::cout << c.Name << ", " << ModeNames[m] << ", " << bricks << " bricks, "
                << scene.Stats()->GetPolygonsDrawn() << " pieces of "
                << scene.Stats()->GetSlicesDrawn() << " slices, "
                << scene.Stats()->GetBricksUploaded() << " uploads: RMSE against one texture "
                << same << ", against the reference " << error << " (one texture " << oneError
                << ")\n";
      // Bounded at 1.1x as measured on llvmpipe (egl and xvfb alike); elsewhere the bricks'
      // float rounding (1e-5) and 3e-3 against the reference. The bricks hold the same texels and
      // each pixel's slab is drawn once, so the pictures differ by rounding only.
      EXPECT_LE(same, lamina_test::Bound(1.1 * c.SameMeasured[m], 1e-5));
      EXPECT_LE(error, lamina_test::Bound(1.1 * c.RefMeasured[m], 3e-3));
    }
  }
  scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
  scene.Mapper->SetPreIntegration(false);
  scene.Mapper->SetSlicingModeToViewAligned();
}

// A volume beyond GL's texture size: a rod of 2100 x 4 x 4 points (above llvmpipe's 2048, a 3D
// texture's edge and a stack's layers) through the wavelet, drawn in bricks beside the wavelet's
// one texture within the default budget (nothing evicted), both slicing modes, against the
// reference of both.
TEST_F(MultiVolumeShown, AVolumeBeyondOneTextureIsBricked)
{
  scene.Render();
  const int limit =
    vtkTextureObject::GetMaximumTextureSize3D(vtkOpenGLRenderWindow::SafeDownCast(scene.Window));
  const int length = 2100;
  if (limit >= length)
  {
    GTEST_SKIP() << "GL_MAX_3D_TEXTURE_SIZE " << limit << " holds the rod in one texture";
  }
  vtkNew<vtkImageData> rod;
  rod->SetDimensions(length, 4, 4);
  rod->SetSpacing(0.02, 1.0, 1.0);
  rod->SetOrigin(-20.0, -2.0, 2.5);
  vtkNew<vtkFloatArray> values;
  values->SetName("rod");
  values->SetNumberOfTuples(rod->GetNumberOfPoints());
  for (vtkIdType id = 0; id < rod->GetNumberOfPoints(); ++id)
  {
    const int i = static_cast<int>(id % length), j = static_cast<int>(id / length % 4);
    values->SetValue(id, static_cast<float>(0.5 + 0.5 * std::sin(i / 90.0) * (j + 1) / 4.0));
  }
  rod->GetPointData()->SetScalars(values);
  vtkNew<vtkVolumeProperty> rodProperty;
  vtkNew<vtkColorTransferFunction> colour;
  colour->AddRGBPoint(0.0, 0.1, 0.9, 0.2);
  colour->AddRGBPoint(1.0, 0.9, 0.9, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(1.0, 0.5);
  rodProperty->SetColor(colour);
  rodProperty->SetScalarOpacity(opacity);
  rodProperty->SetInterpolationTypeToLinear();
  vtkNew<vtkVolume> rodVolume;
  rodVolume->SetProperty(rodProperty);
  scene.Mapper->SetInputData(1, rod);
  multi->SetVolume(rodVolume, 1);
  // The slices 0.25 apart (the rod's finest edge, 0.02, over 0.08): 4 per wavelet voxel.
  scene.Mapper->SetSlicesPerVoxel(0.08);
  // The reference of both, and of the wavelet alone (the rod must matter), for the tests' view.
  const double dir[3] = { -0.5, -0.35, -0.8 };
  TwoVolumes::Look(scene, dir);
  vtkNew<vtkMultiVolumeReferenceIntegrator> ref;
  ref->AddVolume(two.Wave, two.WaveProperty, two.WaveVolume->GetMatrix());
  ref->AddVolume(rod, rodProperty, rodVolume->GetMatrix());
  ref->SetCamera(scene.Camera());
  ref->SetImageSize(W, H);
  auto exact = RenderedReference(ref.GetPointer());
  WritePNG(exact, "rod-ref");
  vtkNew<vtkMultiVolumeReferenceIntegrator> waveOnly;
  waveOnly->AddVolume(two.Wave, two.WaveProperty, nullptr);
  waveOnly->SetCamera(scene.Camera());
  waveOnly->SetImageSize(W, H);
  const double rodMatters = Rmse(RenderedReference(waveOnly.GetPointer()), exact);
  // Measured on llvmpipe (egl and xvfb alike), view- then axis-aligned: 2.27e-5 and 4.57e-5 (4
  // slices per wavelet voxel); 1.1x, elsewhere 3e-3.
  const double measured[2] = { 2.27e-5, 4.57e-5 };
  for (int m = 0; m < 2; ++m)
  {
    SCOPED_TRACE(ModeNames[m]);
    scene.Mapper->SetSlicingMode(SlicingModes[m]);
    auto ours = LookAndRender();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    const int bricks = scene.Stats()->GetNumberOfBricks();
    EXPECT_GE(bricks, 2) << "the rod in bricks";
    EXPECT_EQ(scene.Stats()->GetBricksEvicted(), 0) << "the budget holds them all";
    const double error = Rmse(ours, exact);
    WritePNG(ours, std::string("rod") + (m ? "-axis" : ""));
    std::cout << ModeNames[m] << ": the rod in " << bricks << " bricks, "
              << scene.Stats()->GetPolygonsDrawn() << " pieces of "
              << scene.Stats()->GetSlicesDrawn() << " slices: RMSE against the reference " << error
              << " (without the rod " << rodMatters << ")\n";
    EXPECT_LE(error, lamina_test::Bound(1.1 * measured[m], 3e-3));
    EXPECT_GT(rodMatters, 10.0 * error) << "the rod matters";
  }
  scene.Mapper->SetSlicingModeToViewAligned();
}

// The camera inside both volumes (a 60-degree view from 12 units off their overlap, the near
// plane 0.5 away): the near plane cuts the slices (view-aligned: parallel to them; axis-aligned:
// across them, each ray's slab before it reaching to the chord's end), both modes against the
// reference of both.
TEST_F(MultiVolumeShown, CameraInsideBothVolumes)
{
  // Measured on llvmpipe (egl and xvfb alike), view- then axis-aligned; 1.1x, elsewhere 3e-3.
  const double measured[2] = { 3.30e-4, 6.54e-4 };
  const double focal[3] = { 2.0, 1.5, 1.0 }, dir[3] = { -0.5, -0.35, -0.8 };
  Aim(scene.Camera(), focal, dir, 12.0, false, 60.0);
  scene.Camera()->SetClippingRange(0.5, 200.0);
  auto ref = two.Reference(scene.Camera(), W, H);
  WritePNG(ref, "inside-ref");
  for (int m = 0; m < 2; ++m)
  {
    SCOPED_TRACE(ModeNames[m]);
    scene.Mapper->SetSlicingMode(SlicingModes[m]);
    auto ours = scene.RenderCopy();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    const double error = Rmse(ours, ref);
    WritePNG(ours, std::string("inside") + (m ? "-axis" : ""));
    std::cout << "the camera inside both volumes, " << ModeNames[m]
              << ": RMSE against the reference " << error << "\n";
    EXPECT_LE(error, lamina_test::Bound(1.1 * measured[m], 3e-3));
  }
  scene.Mapper->SetSlicingModeToViewAligned();
}

// The several-volume reference crops volume 0 as the one-volume reference's closed form does.
TEST_F(MultiVolume, ReferenceCropsAsTheClosedForm)
{
  const double centre[3] = { 0.5, 0.5, 0.5 }, dir[3] = { -0.5, -0.35, -0.8 };
  Aim(scene.Camera(), centre, dir, 70.0, false, 30.0);
  scene.Renderer->ResetCameraClippingRange();
  const double planes[6] = { -4.0, 6.0, -5.0, 5.0, -3.0, 7.0 };
  vtkNew<vtkVolumeReferenceIntegrator> exact;
  exact->SetInputData(two.Wave);
  exact->SetVolumeProperty(two.WaveProperty);
  exact->SetCamera(scene.Camera());
  exact->SetImageSize(64, 64);
  exact->CroppingOn();
  exact->SetCroppingRegionPlanes(planes);
  exact->SetCroppingRegionFlags(VTK_CROP_FENCE);
  ASSERT_EQ(exact->Render(), 1);
  // The quadrature of the wavelet alone, cropped as the closed form or not.
  auto quadrature = [&](bool crop)
  {
    vtkNew<vtkMultiVolumeReferenceIntegrator> q;
    q->AddVolume(two.Wave, two.WaveProperty, nullptr);
    q->SetCamera(scene.Camera());
    q->SetImageSize(64, 64);
    q->SetCropping(crop);
    q->SetCroppingRegionPlanes(planes);
    q->SetCroppingRegionFlags(VTK_CROP_FENCE);
    return RenderedReference(q.GetPointer());
  };
  auto cropped = quadrature(true), uncropped = quadrature(false);
  const double error = Rmse(cropped, exact->GetOutput());
  const double whole = Rmse(uncropped, exact->GetOutput());
  std::cout << "cropped quadrature vs closed form: RMSE " << error << " (uncropped " << whole
            << ")\n";
  // Two CPU integrators in double, as the uncropped comparison above (4.7e-8 there).
  EXPECT_LT(error, 1.5e-7);
  EXPECT_GT(whole, 0.01);
}

// Clipping planes cut every volume (world coordinates); cropping cuts the volume of port 0 (in
// its data coordinates, as for one volume). Against the reference (the clipping planes as a
// region of interest of each volume: the kept box in its own data coordinates; the cropping
// through its own) and VTK's GPU ray caster (maximum intensity: each volume alone, added;
// composite with the planes: VTK's own vtkMultiVolume, which takes clipping planes and not
// cropping).
TEST_F(MultiVolumeShown, ClippingPlanesAndCroppingCutThem)
{
  // Kept: x <= 8 and z <= 4 (world).
  vtkNew<vtkPlane> px, pz;
  px->SetOrigin(8.0, 0.0, 0.0);
  px->SetNormal(-1.0, 0.0, 0.0);
  pz->SetOrigin(0.0, 0.0, 4.0);
  pz->SetNormal(0.0, 0.0, -1.0);
  vtkNew<vtkPlaneCollection> planes;
  planes->AddItem(px);
  planes->AddItem(pz);
  auto keptBox = [&](vtkVolume* volume)
  {
    vtkNew<vtkCubeSource> box;
    box->SetBounds(-100, 8, -100, 100, -100, 4);
    vtkNew<vtkTransformPolyDataFilter> toData;
    vtkNew<vtkTransform> inverse;
    inverse->SetMatrix(volume->GetMatrix());
    inverse->Inverse();
    toData->SetTransform(inverse);
    toData->SetInputConnection(box->GetOutputPort());
    toData->Update();
    return vtkSmartPointer<vtkPolyData>(toData->GetOutput());
  };
  auto waveBox = keptBox(two.WaveVolume);
  auto blobBox = keptBox(two.BlobVolume);
  const double cropPlanes[6] = { -4.0, 6.0, -5.0, 5.0, -3.0, 7.0 };
  struct Case
  {
    const char* Name;
    int Blend;
    bool Clip, Crop;
    // RMSE on llvmpipe, view-aligned then axis-aligned; VTK's 0: not compared.
    double RefMeasured[2], VTKMeasured[2];
  };
  const Case cases[] = {
    { "clip", vtkVolumeMapper::COMPOSITE_BLEND, true, false, { 7.24e-5, 1.37e-4 },
      { 1.571e-2, 1.572e-2 } },
    { "clip-mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, true, false, { 1.10e-4, 1.28e-4 },
      { 2.34e-3, 2.34e-3 } },
    { "crop", vtkVolumeMapper::COMPOSITE_BLEND, false, true, { 8.19e-5, 1.72e-4 }, { 0, 0 } },
    { "crop-mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false, true, { 3.97e-5, 5.03e-5 },
      { 3.43e-3, 3.43e-3 } },
    { "clip-crop", vtkVolumeMapper::COMPOSITE_BLEND, true, true, { 7.89e-5, 1.49e-4 }, { 0, 0 } },
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    scene.Mapper->SetBlendMode(c.Blend);
    scene.Mapper->SetClippingPlanes(
      c.Clip ? planes.GetPointer() : static_cast<vtkPlaneCollection*>(nullptr));
    scene.Mapper->SetCropping(c.Crop);
    scene.Mapper->SetCroppingRegionPlanes(cropPlanes);
    scene.Mapper->SetCroppingRegionFlags(VTK_CROP_CROSS);
    vtkSmartPointer<vtkImageData> ours[2];
    for (int m = 0; m < 2; ++m)
    {
      scene.Mapper->SetSlicingMode(SlicingModes[m]);
      ours[m] = LookAndRender();
      ASSERT_TRUE(scene.Stats()->GetRendered());
    }
    scene.Mapper->SetSlicingModeToViewAligned();
    auto integrator = two.Integrator(scene.Camera(), W, H);
    integrator->SetBlendMode(c.Blend);
    if (c.Clip)
    {
      integrator->SetRegionOfInterest(0, waveBox);
      integrator->SetRegionOfInterest(1, blobBox);
    }
    integrator->SetCropping(c.Crop);
    integrator->SetCroppingRegionPlanes(cropPlanes);
    integrator->SetCroppingRegionFlags(VTK_CROP_CROSS);
    auto ref = RenderedReference(integrator.GetPointer());
    auto whole = two.Integrator(scene.Camera(), W, H);
    whole->SetBlendMode(c.Blend);
    auto uncut = RenderedReference(whole.GetPointer());
    const std::string name = std::string("two-") + c.Name;
    WritePNG(ref, name + "-ref");
    const double cut = Rmse(uncut, ref);
    vtkSmartPointer<vtkImageData> vtkPicture;
    double vtkError = -1.0;
    if (c.Blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND)
    {
      vtkPicture = VTKEachAloneAdded(scene, two, multi, c.Blend,
        [&](int i, vtkGPUVolumeRayCastMapper* gpu)
        {
          gpu->SetClippingPlanes(c.Clip ? planes.GetPointer() : nullptr);
          gpu->SetCropping(c.Crop && i == 0);
          gpu->SetCroppingRegionPlanes(cropPlanes);
          gpu->SetCroppingRegionFlags(VTK_CROP_CROSS);
        });
      WritePNG(vtkPicture, name + "-gpu");
      vtkError = Rmse(vtkPicture, ref);
    }
    else if (!c.Crop)
    {
      // VTK's own several-volume path takes the clipping planes (not cropping).
      vtkPicture = VTKMultiVolume(scene, two, multi, planes);
      WritePNG(vtkPicture, name + "-gpu");
      vtkError = Rmse(vtkPicture, ref);
    }
    for (int m = 0; m < 2; ++m)
    {
      SCOPED_TRACE(ModeNames[m]);
      WritePNG(ours[m], name + (m ? "-axis" : ""));
      const double error = Rmse(ours[m], ref);
      const double vsVTK = vtkPicture ? Rmse(ours[m], vtkPicture) : -1.0;
      std::cout << c.Name << ", two volumes, " << ModeNames[m] << ": RMSE against the reference "
                << error << " (the uncut reference " << cut << "); against VTK " << vsVTK
                << " (VTK's against the reference " << vtkError << ")\n";
      EXPECT_GT(cut, 10.0 * error) << "the cut matters";
      // Bounded at 1.1x as measured on llvmpipe (egl and xvfb alike), 3e-3 elsewhere.
      EXPECT_LE(error, lamina_test::Bound(1.1 * c.RefMeasured[m], 3e-3)) << "the reference";
      if (vsVTK >= 0.0)
      {
        // Maximum intensity within the suite's 2/255 of VTK; composite as VTK 9.1's
        // several-volume path measured (0.025 from the reference without planes,
        // TwoOverlappingVolumes...).
        EXPECT_LE(vsVTK, lamina_test::Bound(1.1 * c.VTKMeasured[m], c.Blend ? 2.0 / 255.0 : 0.04));
        EXPECT_LE(vsVTK, c.Blend ? 2.0 / 255.0 : 0.04);
      }
    }
  }
  scene.Mapper->SetClippingPlanes(static_cast<vtkPlaneCollection*>(nullptr));
  scene.Mapper->SetCropping(false);
}

// Pre-integration (composite): each volume's slab pre-integrated as one volume's is, the media
// adding up as without it. With a narrow opacity peak on each volume (where post-classified
// slabs miss what lies between their samples), at half a slice and one slice per voxel: against
// the reference of both, and better than post-classification at the same slices.
TEST_F(MultiVolumeShown, PreIntegrationOfEachVolume)
{
  auto peak = [](vtkVolumeProperty* p, double at, double width, double height)
  {
    vtkPiecewiseFunction* o = p->GetScalarOpacity();
    o->RemoveAllPoints();
    o->AddPoint(at - width, 0.0);
    o->AddPoint(at, height);
    o->AddPoint(at + width, 0.0);
  };
  peak(two.WaveProperty, 200.0, 8.0, 0.6);
  peak(two.BlobProperty, 0.5, 0.03, 0.8);
  // Measured on llvmpipe (egl and xvfb alike): view-aligned pre-integrated 1.60e-2 and 4.97e-3,
  // post-classified 0.101 and 0.047; axis-aligned pre-integrated 2.12e-2 and 7.21e-3,
  // post-classified 0.118 and 0.063.
  const double rates[2] = { 0.5, 1.0 };
  const double measured[2][2] = { { 1.60e-2, 4.97e-3 }, { 2.12e-2, 7.21e-3 } };
  for (int m = 0; m < 2; ++m)
  {
    SCOPED_TRACE(ModeNames[m]);
    scene.Mapper->SetSlicingMode(SlicingModes[m]);
    for (int k = 0; k < 2; ++k)
    {
      const double slices = rates[k];
      scene.Mapper->SetSlicesPerVoxel(slices);
      scene.Mapper->SetPreIntegration(false);
      auto post = LookAndRender();
      auto ref = two.Reference(scene.Camera(), W, H);
      scene.Mapper->SetPreIntegration(true);
      auto pre = LookAndRender();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      const double preError = Rmse(pre, ref), postError = Rmse(post, ref);
      WritePNG(pre, std::string("two-preintegrated") + (m ? "-axis" : ""));
      WritePNG(ref, "two-peaks-ref");
      std::cout << ModeNames[m] << ", " << slices << " slices per voxel, narrow peaks: "
                << "pre-integrated " << preError << ", post-classified " << postError
                << " from the reference\n";
      EXPECT_LE(preError, lamina_test::Bound(1.1 * measured[m][k], 2.0 * measured[m][k]));
      EXPECT_LT(3.0 * preError, postError) << "pre-integration finds the peaks between samples";
    }
  }
  scene.Mapper->SetSlicingModeToViewAligned();
  scene.Mapper->SetPreIntegration(false);
}

// The automatic slice count (SetSlicesPerVoxel(0)): each volume's estimate for the target,
// the finest of them drawn; the picture against the reference of both within the target.
TEST_F(MultiVolumeShown, AutomaticSliceCountMeetsTheTarget)
{
  scene.Mapper->SetSlicesPerVoxel(0.0);
  // Measured on llvmpipe: view-aligned 0.417 and 0.833 slices per voxel (of the wavelet's finest
  // edge), RMSE 1.68e-3 and 3.92e-4; axis-aligned 0.417 and 1.25, RMSE 2.51e-3 and 4.39e-4.
  const double targets[2] = { 4e-3, 1e-3 };
  const double measured[2][2] = { { 1.68e-3, 3.92e-4 }, { 2.51e-3, 4.39e-4 } };
  for (int m = 0; m < 2; ++m)
  {
    SCOPED_TRACE(ModeNames[m]);
    scene.Mapper->SetSlicingMode(SlicingModes[m]);
    double slices[2] = { 0.0, 0.0 };
    for (int k = 0; k < 2; ++k)
    {
      const double target = targets[k];
      scene.Mapper->SetTargetError(target);
      auto ours = LookAndRender();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      EXPECT_TRUE(scene.Stats()->GetSlicesChosen());
      const double chosen = scene.Stats()->GetSlicesPerVoxel();
      const double error = Rmse(ours, two.Reference(scene.Camera(), W, H));
      std::cout << ModeNames[m] << ", target " << target << ": " << chosen
                << " slices per voxel, estimated " << scene.Stats()->GetEstimatedError()
                << ", RMSE against the reference " << error << "\n";
      EXPECT_LE(error, target);
      EXPECT_LE(error, lamina_test::Bound(1.1 * measured[m][k], target));
      slices[k] = chosen;
    }
    EXPECT_GT(slices[1], slices[0]) << "the finer target takes more slices";
  }
  scene.Mapper->SetSlicingModeToViewAligned();
  scene.Mapper->SetBlendModeToMaximumIntensity();
  LookAndRender();
  EXPECT_FALSE(scene.Stats()->GetSlicesChosen()) << "composite only";
  EXPECT_EQ(scene.Stats()->GetSlicesPerVoxel(), 1.0);
}

// The one-volume and the several-volume paths share no state: a mapper that draws one volume,
// then both volumes through a vtkTextureSliceMultiVolume, then the one volume again, uploads
// neither volume bytes nor tables for that last frame, and draws it bit for bit as the first.
TEST_F(MultiVolume, OneVolumeFrameAfterSeveralUploadsNothing)
{
  scene.Volume->SetProperty(two.WaveProperty);
  scene.SetInput(two.Wave);
  scene.Mapper->SetSlicesPerVoxel(2.0);
  auto first = LookAndRender();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  ASSERT_GT(scene.Stats()->GetVolumeBytesUploaded(), 0) << "the first frame uploads the volume";
  ASSERT_GT(scene.Stats()->GetTransferFunctionBytesUploaded(), 0);

  // The props are hidden and shown, not removed: a prop removed from a renderer releases its
  // mapper's graphics resources (vtkViewport::RemoveViewProp), which would upload again anyway.
  vtkNew<vtkTextureSliceMultiVolume> multi;
  scene.Mapper->SetInputData(1, two.Blob);
  multi->SetMapper(scene.Mapper);
  multi->SetVolume(two.WaveVolume, 0);
  multi->SetVolume(two.BlobVolume, 1);
  scene.Volume->VisibilityOff();
  scene.Renderer->AddVolume(multi);
  scene.Render();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  ASSERT_EQ(scene.Stats()->GetNumberOfVolumes(), 2);
  ASSERT_GT(scene.Stats()->GetVolumeBytesUploaded(), 0) << "the several-volume frame uploads";

  multi->VisibilityOff();
  scene.Mapper->RemoveAllInputConnections(1);
  scene.Volume->VisibilityOn();
  auto again = scene.RenderCopy();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  EXPECT_EQ(scene.Stats()->GetNumberOfVolumes(), 1);
  EXPECT_EQ(scene.Stats()->GetVolumeBytesUploaded(), 0)
    << "the several-volume frame left the one-volume path's textures as they were";
  EXPECT_EQ(scene.Stats()->GetBricksUploaded(), 0);
  EXPECT_EQ(scene.Stats()->GetTransferFunctionBytesUploaded(), 0) << "and its tables";
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(again, first, nullptr));
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.0) << "the same picture, bit for bit";
}

// A region of interest cuts the volume of port 0 (the wavelet, less the octant towards the
// camera); the blob stays whole and shows through the cut.
TEST_F(MultiVolumeShown, RegionCutsTheFirstVolume)
{
  const double lo[3] = { -15.0, -15.0, -15.0 }, hi[3] = { 17.0, 17.0, 17.0 };
  auto cutAway = lamina_test::CutAwayTets(lo, hi);
  scene.Mapper->SetRegionOfInterest(cutAway);
  auto ours = LookAndRender();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  EXPECT_GE(scene.Stats()->GetRegionLayers(), 2);
  auto ref = two.Integrator(scene.Camera(), W, H);
  ref->SetRegionOfInterest(0, cutAway);
  ASSERT_EQ(ref->Render(), 1);
  WritePNG(ours, "two-cut");
  WritePNG(ref->GetOutput(), "two-cut-ref");
  const double error = Rmse(ours, ref->GetOutput());
  const double uncut = Rmse(two.Reference(scene.Camera(), W, H), ref->GetOutput());
  std::cout << "two volumes, the first cut by a region: RMSE " << error
            << " (the uncut scene differs by " << uncut << ")\n";
  // Measured 7.0e-5 (egl and xvfb alike), as without the region; 2.9x.
  EXPECT_LE(error, lamina_test::Bound(2e-4, 3e-3));
  EXPECT_GT(uncut, 10.0 * error);
}

// A translucent plane through both volumes, with VTK's dual depth peeling for volumes: the
// reference of both media in front of the plane, the plane, the reference behind it.
TEST_F(MultiVolumeShown, TranslucentPlaneBetweenThem)
{
  const double z0 = 4.0, alpha = 0.35, green[3] = { 0.2, 0.9, 0.3 };
  scene.Renderer->AddActor(FlatPlane(z0, alpha, green));
  const double dir[3] = { -0.35, -0.3, -0.9 };
  TwoVolumes::Look(scene, dir);
  auto half = [&](double zLow, double zHigh)
  {
    vtkNew<vtkCubeSource> box;
    box->SetBounds(-100, 100, -100, 100, zLow, zHigh);
    box->Update();
    auto ref = two.Integrator(scene.Camera(), W, H);
    ref->SetRegionOfInterest(0, box->GetOutput());
    // The blob's region in its own data coordinates: the world box through its inverse matrix.
    vtkNew<vtkTransformPolyDataFilter> toBlob;
    vtkNew<vtkTransform> inverse;
    inverse->SetMatrix(two.BlobVolume->GetMatrix());
    inverse->Inverse();
    toBlob->SetTransform(inverse);
    toBlob->SetInputConnection(box->GetOutputPort());
    toBlob->Update();
    ref->SetRegionOfInterest(1, toBlob->GetOutput());
    return RenderedReference(ref.GetPointer());
  };
  auto ref = OverPlane(half(z0, 100.0), half(-100.0, z0), alpha, green);
  scene.Renderer->SetUseDepthPeeling(1);
  scene.Renderer->SetUseDepthPeelingForVolumes(1);
  scene.Renderer->SetMaximumNumberOfPeels(8);
  scene.Renderer->SetOcclusionRatio(0.0);
  auto peeled = lamina_test::RenderRGBA(scene.Window);
  EXPECT_NE(scene.Stats()->GetPeelingStage(), 0);
  EXPECT_EQ(scene.Stats()->GetNumberOfVolumes(), 2);
  WritePNG(peeled, "two-plane");
  WritePNG(ref, "two-plane-ref");
  scene.Renderer->SetUseDepthPeeling(0);
  auto pasted = lamina_test::RenderRGBA(scene.Window);
  const double error = Rmse(peeled, ref), wrong = Rmse(pasted, ref);
  std::cout << "two volumes and a translucent plane: depth peeling " << error << ", without "
            << wrong << "\n";
  // Dual depth peeling composites through 8-bit targets: measured 1.63e-3 (egl and xvfb alike),
  // a few 1/255 steps; 2.5x.
  EXPECT_LT(error, lamina_test::Bound(4e-3, 6e-3));
  EXPECT_GT(wrong, 3.0 * error);
}

TEST_F(MultiVolumeBlobMissing, BadInput)
{
  const double centre[3] = { 0.5, 0.5, 0.5 }, dir[3] = { -0.5, -0.35, -0.8 };
  Aim(scene.Camera(), centre, dir, 80.0, false, 30.0);
  lamina_test::ErrorObserver errors(scene.Mapper);
  lamina_test::ErrorObserver multiErrors(multi);
  scene.Render();
  EXPECT_NE(errors.Message.find("Input port 1 has no vtkVolume"), std::string::npos)
    << errors.Message;
  EXPECT_FALSE(scene.Stats()->GetRendered());
  multi->SetVolume(two.BlobVolume, 1);
  scene.Mapper->SetBlendModeToIsoSurface();
  scene.Render();
  EXPECT_NE(errors.Message.find("not in blend mode 5"), std::string::npos) << errors.Message;
  EXPECT_FALSE(scene.Stats()->GetRendered());
  scene.Mapper->SetBlendModeToComposite();
  scene.Mapper->SetMaxMemoryInBytes(2000);
  scene.Render();
  EXPECT_NE(errors.Message.find("Input port 0 (32 x 32 x 32) cannot be drawn in bricks of 1000"),
    std::string::npos)
    << errors.Message;
  EXPECT_FALSE(scene.Stats()->GetRendered());
  scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
  {
    // A mask is not applied to several volumes: said once, and the volumes drawn.
    lamina_test::CaptureVTKOutput capture;
    scene.Mapper->SetMaskInput(two.Wave);
    scene.Render();
    scene.Render();
    EXPECT_TRUE(scene.Stats()->GetRendered());
    const std::string text = capture.Text();
    const size_t first = text.find("not applied to several volumes");
    EXPECT_NE(first, std::string::npos) << text;
    EXPECT_EQ(text.find("not applied to several volumes", first + 1), std::string::npos) << "once";
    scene.Mapper->SetMaskInput(nullptr);
  }
  const int before = errors.Count;
  for (int mode = 0; mode < 2; ++mode)
  {
    scene.Mapper->SetSlicingMode(mode == 0 ? vtkTextureSliceVolumeMapper::VIEW_ALIGNED
                                           : vtkTextureSliceVolumeMapper::AXIS_ALIGNED);
    scene.Render();
    EXPECT_TRUE(scene.Stats()->GetRendered());
    EXPECT_EQ(errors.Count, before);
  }
}
