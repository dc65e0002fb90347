// lamina-render: renders a volume file (or the built-in default scene) with Lamina's slicing
// mappers, VTK's two ray casters set up for a fair comparison, or the fp64 reference
// integrator, and writes the image. See RenderUsage() for the options.
#include "LaminaRenderOptions.h"
#include "LaminaScene.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkGenericOpenGLRenderWindow.h"
#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkImageData.h"
#include "vtkImageShrink3D.h"
#include "vtkLaminaImageCompare.h"
#include "vtkLaminaImageIO.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkVolumeReferenceIntegrator.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace
{
constexpr int ExitBadInput = 2;
constexpr int ExitRenderFailure = 1;

int Fail(int code, const std::string& message)
{
  std::cerr << "lamina-render: " << message << "\n";
  return code;
}

int BlendMode(const std::string& name)
{
  if (name == "mip")
  {
    return vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND;
  }
  if (name == "minip")
  {
    return vtkVolumeMapper::MINIMUM_INTENSITY_BLEND;
  }
  if (name == "average")
  {
    return vtkVolumeMapper::AVERAGE_INTENSITY_BLEND;
  }
  if (name == "additive")
  {
    return vtkVolumeMapper::ADDITIVE_BLEND;
  }
  if (name == "isosurface")
  {
    return vtkVolumeMapper::ISOSURFACE_BLEND;
  }
  return vtkVolumeMapper::COMPOSITE_BLEND;
}

bool HasImageExtension(const std::string& path)
{
  std::string lower(path);
  std::transform(lower.begin(), lower.end(), lower.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* ext : { ".png", ".exr", ".tif", ".tiff" })
  {
    const std::string e(ext);
    if (lower.size() > e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0)
    {
      return true;
    }
  }
  return false;
}

// The renderer's premultiplied RGBA (over a transparent black background) composited over the
// user's background: rgb + bg * (1 - a), alpha kept.
vtkSmartPointer<vtkImageData> Composite(
  vtkDataArray* rgba, int width, int height, double scale, const double background[3])
{
  vtkNew<vtkFloatArray> out;
  out->SetName("RGBA");
  out->SetNumberOfComponents(4);
  out->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
  for (vtkIdType i = 0; i < out->GetNumberOfTuples(); ++i)
  {
    const double a = rgba->GetComponent(i, 3) * scale;
    for (int c = 0; c < 3; ++c)
    {
      out->SetComponent(i, c, rgba->GetComponent(i, c) * scale + background[c] * (1.0 - a));
    }
    out->SetComponent(i, 3, a);
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->GetPointData()->SetScalars(out);
  return image;
}

// The first n components of an image's scalars (an RGBA picture against an RGB reference).
vtkSmartPointer<vtkImageData> FirstComponents(vtkImageData* image, int n)
{
  vtkDataArray* in = image->GetPointData()->GetScalars();
  if (in->GetNumberOfComponents() == n)
  {
    return image;
  }
  vtkNew<vtkFloatArray> out;
  out->SetNumberOfComponents(n);
  out->SetNumberOfTuples(in->GetNumberOfTuples());
  for (vtkIdType i = 0; i < in->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < n; ++c)
    {
      out->SetComponent(i, c, in->GetComponent(i, c));
    }
  }
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->CopyStructure(image);
  copy->GetPointData()->SetScalars(out);
  return copy;
}

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}
}

int main(int argc, char* argv[])
{
  lamina::RenderOptions opt;
  std::string error;
  if (!lamina::ParseRenderOptions(argc, argv, opt, error))
  {
    return Fail(ExitBadInput, error);
  }
  if (opt.Help)
  {
    std::cout << lamina::RenderUsage();
    return 0;
  }
  if (!HasImageExtension(opt.Output))
  {
    return Fail(ExitBadInput, "-o '" + opt.Output + "': expected a .png, .exr, .tif or .tiff file");
  }
  const int blend = BlendMode(opt.Blend);
  if (opt.Mapper == "cpu-raycast" &&
    (blend == vtkVolumeMapper::ISOSURFACE_BLEND ||
      blend == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND))
  {
    return Fail(ExitBadInput,
      "--blend " + opt.Blend +
        ": vtkFixedPointVolumeRayCastMapper does not support it (use gpu-raycast or reference)");
  }
  if (opt.PreIntegration && opt.Mapper != "slice3d" && opt.Mapper != "slice2d")
  {
    return Fail(ExitBadInput,
      "--preintegration: only the slicing mappers (slice3d, slice2d) pre-integrate, not " +
        opt.Mapper);
  }

  // The volume.
  vtkSmartPointer<vtkImageData> image;
  std::string inputName = opt.Input;
  if (opt.Input.empty())
  {
    image = lamina::MakeDefaultVolume();
    inputName = "default:wavelet-64";
  }
  else if (!(image = lamina::ReadVolume(opt.Input, error)))
  {
    return Fail(ExitBadInput, error);
  }
  if (opt.Shrink > 1)
  {
    int before[3];
    image->GetDimensions(before);
    const int smallest = std::min(before[0], std::min(before[1], before[2]));
    if (opt.Shrink > smallest)
    {
      return Fail(ExitBadInput,
        "--shrink " + std::to_string(opt.Shrink) + ": input '" + inputName + "' has only " +
          std::to_string(smallest) + " points along an axis");
    }
    vtkNew<vtkImageShrink3D> shrink;
    shrink->SetInputData(image);
    shrink->SetShrinkFactors(opt.Shrink, opt.Shrink, opt.Shrink);
    shrink->AveragingOn();
    shrink->Update();
    image = vtkSmartPointer<vtkImageData>::New();
    image->ShallowCopy(shrink->GetOutput());
  }
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars)
  {
    scalars = image->GetCellData()->GetScalars();
  }
  double range[2];
  scalars->GetFiniteRange(range, 0);
  if (!(range[0] <= range[1]))
  {
    return Fail(ExitBadInput, "input '" + inputName + "': no finite scalar value");
  }
  if (range[0] == range[1])
  {
    range[1] = range[0] + 1.0;
  }

  // The appearance.
  vtkNew<vtkVolumeProperty> property;
  if (opt.TransferFunction.empty())
  {
    lamina::SetDefaultTransferFunction(property, range);
  }
  else if (!lamina::ReadParaViewColorMap(opt.TransferFunction, property, error))
  {
    return Fail(ExitBadInput, error);
  }
  if (opt.Interpolation == "nearest")
  {
    property->SetInterpolationTypeToNearest();
  }
  else
  {
    property->SetInterpolationTypeToLinear();
  }
  property->SetShade(opt.Shade ? 1 : 0);
  // The transfer function is the first component's: the others get no weight.
  for (int c = 1; c < VTK_MAX_VRCOMP; ++c)
  {
    property->SetComponentWeight(c, 0.0);
  }
  property->SetScalarOpacityUnitDistance(opt.OpacityUnitDistance);
  for (size_t i = 0; i < opt.IsoValues.size(); ++i)
  {
    property->GetIsoSurfaceValues()->SetValue(static_cast<int>(i), opt.IsoValues[i]);
  }

  double spacing[3];
  image->GetSpacing(spacing);
  const double minSpacing =
    std::min({ std::fabs(spacing[0]), std::fabs(spacing[1]), std::fabs(spacing[2]) });
  const double slicesPerVoxel = opt.SlicesPerVoxel > 0.0 ? opt.SlicesPerVoxel : 1.0;
  const double sampleDistance =
    opt.SampleDistance > 0.0 ? opt.SampleDistance : minSpacing / slicesPerVoxel;

  // The scene and its camera: VTK's ResetCamera on the volume, then azimuth, elevation, zoom.
  const bool useGL = opt.Mapper != "reference";
  vtkSmartPointer<vtkRenderWindow> window;
  if (useGL)
  {
    if (vtkHeadlessRenderWindowFactory::ResolveRoute() < 0)
    {
      return Fail(ExitBadInput, "LAMINA_WINDOW: expected auto, x or egl");
    }
    window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
    if (!window)
    {
      return Fail(ExitRenderFailure, "no render window could be created (see the message above)");
    }
  }
  else
  {
    // Never rendered: it only gives the renderer the image's aspect, so that ResetCamera places
    // the camera exactly as it does for the GL mappers.
    window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  }
  window->SetSize(opt.Width, opt.Height);
  window->SetAlphaBitPlanes(1);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.0, 0.0, 0.0);
  renderer->SetBackgroundAlpha(0.0);
  window->AddRenderer(renderer);

  vtkNew<vtkVolume> volume;
  volume->SetProperty(property);
  vtkSmartPointer<vtkVolumeMapper> mapper;
  if (opt.Mapper == "gpu-raycast")
  {
    auto gpu = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    gpu->SetAutoAdjustSampleDistances(0);
    gpu->SetLockSampleDistanceToInputSpacing(0);
    gpu->SetUseJittering(0);
    gpu->SetSampleDistance(static_cast<float>(sampleDistance));
    if (opt.MaxMemory > 0)
    {
      gpu->SetMaxMemoryInBytes(opt.MaxMemory);
    }
    mapper = gpu;
  }
  else if (opt.Mapper == "slice3d" || opt.Mapper == "slice2d")
  {
    auto slicer = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
    if (opt.Mapper == "slice2d")
    {
      slicer->SetSlicingModeToAxisAligned();
      slicer->SetStackBlendBand(opt.StackBlendBand);
    }
    else
    {
      slicer->SetSlicingModeToViewAligned();
    }
    slicer->SetSlicesPerVoxel(opt.SlicesPerVoxel);
    slicer->SetPreIntegration(opt.PreIntegration);
    slicer->KeepFloatResultOn(); // the float image, before it meets the 8-bit window
    slicer->SetEmptySpaceSkipping(!opt.NoSkipping);
    if (opt.MaxMemory > 0)
    {
      slicer->SetMaxMemoryInBytes(opt.MaxMemory);
    }
    mapper = slicer;
  }
  else if (opt.Mapper == "cpu-raycast")
  {
    auto cpu = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
    cpu->SetAutoAdjustSampleDistances(0);
    cpu->SetLockSampleDistanceToInputSpacing(0);
    cpu->SetSampleDistance(static_cast<float>(sampleDistance));
    cpu->SetInteractiveSampleDistance(static_cast<float>(sampleDistance));
    cpu->SetImageSampleDistance(1.0f);
    mapper = cpu;
  }
  else
  {
    // The reference integrator is not a vtkVolumeMapper; this one only carries the bounds.
    mapper = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
  }
  mapper->SetInputData(image);
  mapper->SetBlendMode(blend);
  volume->SetMapper(mapper);
  renderer->AddVolume(volume);

  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetParallelProjection(opt.Parallel ? 1 : 0);
  renderer->ResetCamera();
  camera->Azimuth(opt.Azimuth);
  camera->Elevation(opt.Elevation);
  camera->OrthogonalizeViewUp();
  camera->Zoom(opt.Zoom);
  renderer->ResetCameraClippingRange();

  std::vector<double> frameTimes;
  vtkSmartPointer<vtkImageData> result;
  nlohmann::json stats;
  if (useGL)
  {
    for (int f = 0; f < opt.Frames; ++f)
    {
      const auto t0 = std::chrono::steady_clock::now();
      window->Render();
      window->WaitForCompletion();
      frameTimes.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    auto* slicer = vtkTextureSliceVolumeMapper::SafeDownCast(mapper);
    if (slicer)
    {
      vtkTextureSliceRenderStatistics* s = slicer->GetLastRenderStatistics();
      vtkImageData* floatImage = slicer->GetFloatResult();
      if (!s->GetRendered())
      {
        return Fail(ExitRenderFailure, "the slicing mapper did not render (see the message above)");
      }
      stats["slices_drawn"] = s->GetSlicesDrawn();
      stats["slice_spacing"] = s->GetSliceSpacing();
      stats["slices_per_voxel"] = s->GetSlicesPerVoxel();
      stats["slices_chosen"] = s->GetSlicesChosen();
      stats["slices_estimated"] = s->GetSlicesEstimated();
      stats["estimated_error"] = s->GetEstimatedError();
      stats["accumulation_bits"] = s->GetAccumulationBits();
      stats["gpu_time_s"] = s->GetGPUTimeSeconds();
      stats["texture_bytes_uploaded"] = s->GetTextureBytesUploaded();
      stats["volume_texture_bytes"] = s->GetVolumeTextureBytes();
      if (opt.Mapper == "slice2d")
      {
        stats["major_axis"] = s->GetMajorAxis();
        stats["stacks_drawn"] = s->GetStacksDrawn();
        stats["stacks_uploaded"] = s->GetStacksUploaded();
        stats["second_stack_weight"] = s->GetSecondStackWeight();
      }
      else
      {
        stats["bricks"] = s->GetNumberOfBricks();
        stats["bricks_drawn"] = s->GetBricksDrawn();
        stats["bricks_uploaded"] = s->GetBricksUploaded();
        stats["bricks_evicted"] = s->GetBricksEvicted();
        stats["regions_drawn"] = s->GetRegionsDrawn();
        stats["blocks"] = s->GetNumberOfBlocks();
        stats["visible_blocks"] = s->GetVisibleBlocks();
      }
      int fd[3] = { 0, 0, 0 };
      floatImage->GetDimensions(fd);
      if (fd[0] == opt.Width && fd[1] == opt.Height && floatImage->GetPointData()->GetScalars())
      {
        result = Composite(
          floatImage->GetPointData()->GetScalars(), opt.Width, opt.Height, 1.0, opt.Background);
      }
      else
      {
        // Nothing in view: the mapper kept no image; the picture is the background.
        vtkNew<vtkFloatArray> empty;
        empty->SetNumberOfComponents(4);
        empty->SetNumberOfTuples(static_cast<vtkIdType>(opt.Width) * opt.Height);
        empty->FillValue(0.0f);
        result = Composite(empty, opt.Width, opt.Height, 1.0, opt.Background);
      }
    }
    else
    {
      vtkSmartPointer<vtkImageData> window8 = vtkHeadlessRenderWindowFactory::CaptureRGBA(window);
      result = Composite(
        window8->GetPointData()->GetScalars(), opt.Width, opt.Height, 1.0, opt.Background);
    }
    stats["window"] = vtkHeadlessRenderWindowFactory::DescribeRenderWindow(window);
  }
  else
  {
    vtkNew<vtkVolumeReferenceIntegrator> reference;
    reference->SetInputData(image);
    reference->SetVolumeProperty(property);
    reference->SetVolumeMatrix(volume->GetMatrix());
    reference->SetCamera(camera);
    reference->SetImageSize(opt.Width, opt.Height);
    reference->SetBlendMode(blend);
    for (int f = 0; f < opt.Frames; ++f)
    {
      const auto t0 = std::chrono::steady_clock::now();
      if (!reference->Render())
      {
        return Fail(ExitRenderFailure, "the reference integrator failed (see the message above)");
      }
      frameTimes.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    result = Composite(reference->GetOutput()->GetPointData()->GetScalars(), opt.Width, opt.Height,
      1.0, opt.Background);
    stats["reference_samples"] = reference->GetNumberOfSamples();
    stats["window"] = "none";
  }

  vtkNew<vtkLaminaImageIO> io;
  if (!io->WriteImage(result, opt.Output.c_str()))
  {
    return Fail(ExitBadInput, std::string("-o: ") + io->GetLastErrorMessage());
  }

  if (!opt.Compare.empty())
  {
    // The written picture against a reference image (e.g. --mapper reference -o ref.exr).
    vtkSmartPointer<vtkImageData> reference = io->ReadImage(opt.Compare.c_str());
    if (!reference)
    {
      return Fail(ExitBadInput, "--compare '" + opt.Compare + "': " + io->GetLastErrorMessage());
    }
    vtkNew<vtkLaminaImageCompare> compare;
    compare->GlobalWarningDisplayOff();
    // The float picture as written to a .exr/.tif (before a .png's 8-bit rounding).
    vtkImageData* picture = result;
    int a[3] = { 0, 0, 0 }, b[3] = { 0, 0, 0 };
    if (picture)
    {
      picture->GetDimensions(a);
    }
    reference->GetDimensions(b);
    const int components = picture && picture->GetPointData()->GetScalars()
      ? std::min(picture->GetPointData()->GetScalars()->GetNumberOfComponents(),
          reference->GetPointData()->GetScalars()->GetNumberOfComponents())
      : 0;
    // The components both have: an 8-bit RGB reference (a .png written over the same
    // background) against the picture's colour over the background.
    if (!picture || a[0] != b[0] || a[1] != b[1] || components < 1 ||
      !compare->Compare(FirstComponents(picture, components),
        FirstComponents(reference, components), nullptr, 0, components - 1))
    {
      return Fail(ExitBadInput,
        "--compare '" + opt.Compare + "': a " + std::to_string(b[0]) + "x" + std::to_string(b[1]) +
          " image that cannot be compared with the " + std::to_string(opt.Width) + "x" +
          std::to_string(opt.Height) + " output");
    }
    stats["compare"] = { { "file", opt.Compare }, { "rmse", compare->GetRMSE() },
      { "max_abs_error", compare->GetMaxAbsError() }, { "components", components } };
    if (!opt.Stats)
    {
      std::cout << "rmse " << compare->GetRMSE() << " max " << compare->GetMaxAbsError() << "\n";
    }
  }

  if (opt.Stats)
  {
    int dims[3];
    image->GetDimensions(dims);
    stats["mapper"] = opt.Mapper;
    stats["input"] = inputName;
    stats["output"] = opt.Output;
    stats["dimensions"] = { dims[0], dims[1], dims[2] };
    stats["scalar_range"] = { range[0], range[1] };
    stats["image_size"] = { opt.Width, opt.Height };
    stats["blend"] = opt.Blend;
    stats["interpolation"] = opt.Interpolation;
    stats["sample_distance"] = sampleDistance;
    stats["frames"] = opt.Frames;
    stats["frame_times_s"] = frameTimes;
    stats["median_frame_time_s"] = Median(frameTimes);
    std::cout << stats.dump(2) << "\n";
  }
  return 0;
}
