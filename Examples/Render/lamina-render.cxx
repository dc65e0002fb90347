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

// The options that only conflict with each other (before anything is read).
int CheckOptions(const lamina::RenderOptions& opt, int blend)
{
  if (!HasImageExtension(opt.Output))
  {
    return Fail(ExitBadInput, "-o '" + opt.Output + "': expected a .png, .exr, .tif or .tiff file");
  }
  if (opt.Mapper == "cpu-raycast" &&
    (blend == vtkVolumeMapper::ISOSURFACE_BLEND ||
      blend == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND))
  {
    return Fail(ExitBadInput,
      "--blend " + opt.Blend +
        ": vtkFixedPointVolumeRayCastMapper does not support it (use gpu-raycast or reference)");
  }
  if (!opt.Region.empty() && (opt.Mapper == "gpu-raycast" || opt.Mapper == "cpu-raycast"))
  {
    return Fail(ExitBadInput,
      "--region: VTK's ray casters take no region of interest (use slice3d, slice2d or "
      "reference), not " +
        opt.Mapper);
  }
  if (!opt.Mask.empty() && opt.Mapper == "cpu-raycast")
  {
    return Fail(ExitBadInput,
      "--mask: vtkFixedPointVolumeRayCastMapper takes no mask (use "
      "slice3d, slice2d, gpu-raycast or reference)");
  }
  if (opt.PreIntegration && opt.Mapper != "slice3d" && opt.Mapper != "slice2d")
  {
    return Fail(ExitBadInput,
      "--preintegration: only the slicing mappers (slice3d, slice2d) pre-integrate, not " +
        opt.Mapper);
  }
  return 0;
}

// The volume to render: the file (or the default scene), shrunk, and its finite scalar range.
struct InputVolume
{
  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkDataSet> Region; // --region, or none
  vtkSmartPointer<vtkImageData> Mask; // --mask, or none
  std::string Name;
  double Range[2];          // component 0's finite range
  int Components = 1;       // of the scalars
  double Ranges[4][2] = {}; // each component's finite range
  bool Dependent = false;   // --components dependent, of multi-component data
};

int ShrinkVolume(const lamina::RenderOptions& opt, InputVolume& in)
{
  int before[3];
  in.Image->GetDimensions(before);
  const int smallest = std::min(before[0], std::min(before[1], before[2]));
  if (opt.Shrink > smallest)
  {
    return Fail(ExitBadInput,
      "--shrink " + std::to_string(opt.Shrink) + ": input '" + in.Name + "' has only " +
        std::to_string(smallest) + " points along an axis");
  }
  vtkNew<vtkImageShrink3D> shrink;
  shrink->SetInputData(in.Image);
  shrink->SetShrinkFactors(opt.Shrink, opt.Shrink, opt.Shrink);
  shrink->AveragingOn();
  shrink->Update();
  in.Image = vtkSmartPointer<vtkImageData>::New();
  in.Image->ShallowCopy(shrink->GetOutput());
  return 0;
}

// --mask: a volume file of the input's dimensions (after --shrink, which takes every Nth
// sample of the mask), its first component's point scalars.
int ReadMask(const lamina::RenderOptions& opt, InputVolume& in)
{
  std::string error;
  vtkSmartPointer<vtkImageData> mask = lamina::ReadVolume(opt.Mask, error);
  if (!mask)
  {
    return Fail(ExitBadInput, "--mask: " + error);
  }
  if (opt.Shrink > 1)
  {
    vtkNew<vtkImageShrink3D> shrink;
    shrink->SetInputData(mask);
    shrink->SetShrinkFactors(opt.Shrink, opt.Shrink, opt.Shrink);
    shrink->AveragingOff();
    shrink->Update();
    mask = vtkSmartPointer<vtkImageData>::New();
    mask->ShallowCopy(shrink->GetOutput());
  }
  int md[3], vd[3];
  mask->GetDimensions(md);
  in.Image->GetDimensions(vd);
  if (md[0] != vd[0] || md[1] != vd[1] || md[2] != vd[2] || !mask->GetPointData()->GetScalars())
  {
    return Fail(ExitBadInput,
      "--mask '" + opt.Mask + "': " + std::to_string(md[0]) + " x " + std::to_string(md[1]) +
        " x " + std::to_string(md[2]) + " point samples, the volume has " + std::to_string(vd[0]) +
        " x " + std::to_string(vd[1]) + " x " + std::to_string(vd[2]) +
        " (a mask has one value per volume sample)");
  }
  in.Mask = mask;
  return 0;
}

// Multi-component data: what --components and the other options ask of it.
int CheckComponents(const lamina::RenderOptions& opt, vtkDataArray* scalars, InputVolume& in)
{
  if (in.Components == 1)
  {
    return 0;
  }
  const std::string what = "input '" + in.Name + "' (" + std::to_string(in.Components) + " " +
    scalars->GetDataTypeAsString() + " components)";
  in.Dependent = opt.Components == "dependent";
  if (in.Dependent && in.Components != 2 &&
    !(in.Components == 4 && scalars->GetDataType() == VTK_UNSIGNED_CHAR))
  {
    return Fail(ExitBadInput,
      "--components dependent: " + what +
        ": dependent components are 2 (colour of the first, opacity of the second) or 4 "
        "unsigned char (RGBA)");
  }
  const bool slicesOrReference = opt.Mapper != "gpu-raycast" && opt.Mapper != "cpu-raycast";
  if (opt.Blend != "composite" && slicesOrReference)
  {
    return Fail(ExitBadInput,
      "--blend " + opt.Blend + ": " + what + " is drawn in composite blending only by " +
        opt.Mapper + " (VTK's ray casters take it in other blend modes)");
  }
  if (opt.Shade && opt.Mapper == "reference")
  {
    return Fail(ExitBadInput,
      "--shade: the reference integrator does not shade multi-component data (" + what + ")");
  }
  if (opt.PreIntegration)
  {
    return Fail(ExitBadInput, "--preintegration: " + what + " is not pre-integrated");
  }
  return 0;
}

int ReadInput(const lamina::RenderOptions& opt, InputVolume& in)
{
  std::string error;
  in.Name = opt.Input;
  if (opt.Input.empty())
  {
    in.Image = lamina::MakeDefaultVolume();
    in.Name = "default:wavelet-64";
  }
  else if (!(in.Image = lamina::ReadVolume(opt.Input, error)))
  {
    return Fail(ExitBadInput, error);
  }
  if (opt.Shrink > 1)
  {
    if (const int code = ShrinkVolume(opt, in))
    {
      return code;
    }
  }
  if (!opt.Region.empty() && !(in.Region = lamina::ReadRegion(opt.Region, error)))
  {
    return Fail(ExitBadInput, error);
  }
  if (!opt.Mask.empty())
  {
    if (const int code = ReadMask(opt, in))
    {
      return code;
    }
  }
  vtkDataArray* scalars = in.Image->GetPointData()->GetScalars();
  if (!scalars)
  {
    scalars = in.Image->GetCellData()->GetScalars();
  }
  in.Components = scalars->GetNumberOfComponents();
  if (in.Components > 4)
  {
    return Fail(ExitBadInput,
      "input '" + in.Name + "': " + std::to_string(in.Components) +
        " scalar components; at most 4 are rendered");
  }
  for (int c = 0; c < in.Components; ++c)
  {
    double* range = in.Ranges[c];
    scalars->GetFiniteRange(range, c);
    if (!(range[0] <= range[1]))
    {
      return Fail(ExitBadInput,
        "input '" + in.Name + "': no finite scalar value" +
          (in.Components > 1 ? " in component " + std::to_string(c) : std::string()));
    }
    if (range[0] == range[1])
    {
      range[1] = range[0] + 1.0;
    }
  }
  std::copy(in.Ranges[0], in.Ranges[0] + 2, in.Range);
  return CheckComponents(opt, scalars, in);
}

// The appearance: the transfer functions (--tf or the default, each component's over its own
// range), interpolation, shading, the unit distance, iso values. Multi-component data:
// independent components each with their own functions (the colour map's i-th or its first),
// weight 1; dependent ones through component 0's functions (2 components: colour at the first,
// opacity at the second, the default over their own ranges; RGBA: the opacity at the fourth).
int SetUpProperty(
  const lamina::RenderOptions& opt, const InputVolume& in, vtkVolumeProperty* property)
{
  property->SetIndependentComponents(in.Dependent ? 0 : 1);
  const int functions = in.Dependent ? 1 : in.Components;
  for (int c = 0; c < functions; ++c)
  {
    std::string error;
    if (opt.TransferFunction.empty())
    {
      // Dependent data: colour over the first component's range, opacity over the last's.
      lamina::SetDefaultTransferFunction(property, in.Ranges[c], c);
      if (in.Dependent)
      {
        property->SetScalarOpacity(0, lamina::DefaultOpacity(in.Ranges[in.Components - 1]));
      }
    }
    else if (!lamina::ReadParaViewColorMap(opt.TransferFunction, property, error, c))
    {
      return Fail(ExitBadInput, error);
    }
    property->SetShade(c, opt.Shade ? 1 : 0);
    property->SetScalarOpacityUnitDistance(c, opt.OpacityUnitDistance);
  }
  if (opt.Interpolation == "nearest")
  {
    property->SetInterpolationTypeToNearest();
  }
  else
  {
    property->SetInterpolationTypeToLinear();
  }
  for (size_t i = 0; i < opt.IsoValues.size(); ++i)
  {
    property->GetIsoSurfaceValues()->SetValue(static_cast<int>(i), opt.IsoValues[i]);
  }
  return 0;
}

// The ray casters' sample distance: --sample-distance, or the smallest spacing over the slices
// per voxel.
double SampleDistance(const lamina::RenderOptions& opt, vtkImageData* image)
{
  double spacing[3];
  image->GetSpacing(spacing);
  const double minSpacing =
    std::min({ std::fabs(spacing[0]), std::fabs(spacing[1]), std::fabs(spacing[2]) });
  const double slicesPerVoxel = opt.SlicesPerVoxel > 0.0 ? opt.SlicesPerVoxel : 1.0;
  return opt.SampleDistance > 0.0 ? opt.SampleDistance : minSpacing / slicesPerVoxel;
}

// The window at the image size with one renderer over a transparent black background: a headless
// one for the GL mappers, an unrendered one for the reference integrator.
int MakeWindow(const lamina::RenderOptions& opt, bool useGL,
  vtkSmartPointer<vtkRenderWindow>& window, vtkSmartPointer<vtkRenderer>& renderer)
{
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
  renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(0.0, 0.0, 0.0);
  renderer->SetBackgroundAlpha(0.0);
  window->AddRenderer(renderer);
  return 0;
}

// --mapper's mapper, set up for a fair comparison (fixed sample distances, no jittering).
vtkSmartPointer<vtkVolumeMapper> MakeMapper(const lamina::RenderOptions& opt, double sampleDistance)
{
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
    return gpu;
  }
  if (opt.Mapper == "slice3d" || opt.Mapper == "slice2d")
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
    if (opt.Slabs > 0)
    {
      slicer->SetSlabsPerPolygon(opt.Slabs);
    }
    slicer->SetProfileFrameParts(opt.Profile);
    if (opt.MaxMemory > 0)
    {
      slicer->SetMaxMemoryInBytes(opt.MaxMemory);
    }
    return slicer;
  }
  if (opt.Mapper == "cpu-raycast")
  {
    auto cpu = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
    cpu->SetAutoAdjustSampleDistances(0);
    cpu->SetLockSampleDistanceToInputSpacing(0);
    cpu->SetSampleDistance(static_cast<float>(sampleDistance));
    cpu->SetInteractiveSampleDistance(static_cast<float>(sampleDistance));
    cpu->SetImageSampleDistance(1.0f);
    return cpu;
  }
  // The reference integrator is not a vtkVolumeMapper; this one only carries the bounds.
  return vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
}

// VTK's ResetCamera on the volume, then azimuth, elevation, zoom.
void PlaceCamera(const lamina::RenderOptions& opt, vtkRenderer* renderer)
{
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetParallelProjection(opt.Parallel ? 1 : 0);
  renderer->ResetCamera();
  camera->Azimuth(opt.Azimuth);
  camera->Elevation(opt.Elevation);
  camera->OrthogonalizeViewUp();
  camera->Zoom(opt.Zoom);
  renderer->ResetCameraClippingRange();
}

// What a render gives: the picture over the background, the frame times and the statistics.
struct RenderResult
{
  vtkSmartPointer<vtkImageData> Picture;
  std::vector<double> FrameTimes;
  nlohmann::json Stats;
};

// The slicing mapper's statistics of its last render (those of its slicing mode).
void SlicerStatistics(vtkTextureSliceRenderStatistics* s, bool axisAligned, nlohmann::json& stats)
{
  stats.update(nlohmann::json{ { "slices_drawn", s->GetSlicesDrawn() },
    { "polygons_drawn", s->GetPolygonsDrawn() }, { "slice_spacing", s->GetSliceSpacing() },
    { "slices_per_voxel", s->GetSlicesPerVoxel() }, { "slices_chosen", s->GetSlicesChosen() },
    { "slices_estimated", s->GetSlicesEstimated() }, { "estimated_error", s->GetEstimatedError() },
    { "accumulation_bits", s->GetAccumulationBits() }, { "gpu_time_s", s->GetGPUTimeSeconds() },
    { "extinction_table_used", s->GetExtinctionTableUsed() },
    { "texture_bytes_uploaded", s->GetTextureBytesUploaded() },
    { "volume_texture_bytes", s->GetVolumeTextureBytes() } });
  if (s->GetPartsProfiled())
  {
    nlohmann::json parts;
    for (int p = 0; p < vtkTextureSliceRenderStatistics::NUMBER_OF_PARTS; ++p)
    {
      parts[vtkTextureSliceRenderStatistics::GetPartName(p)] = s->GetPartSeconds(p);
    }
    stats["part_seconds"] = parts;
    stats["fragments_shaded"] = s->GetFragmentsShaded();
  }
  if (axisAligned)
  {
    stats.update(nlohmann::json{ { "major_axis", s->GetMajorAxis() },
      { "stacks_drawn", s->GetStacksDrawn() }, { "stacks_uploaded", s->GetStacksUploaded() },
      { "second_stack_weight", s->GetSecondStackWeight() } });
  }
  else
  {
    stats.update(nlohmann::json{ { "bricks", s->GetNumberOfBricks() },
      { "bricks_drawn", s->GetBricksDrawn() }, { "bricks_uploaded", s->GetBricksUploaded() },
      { "bricks_evicted", s->GetBricksEvicted() }, { "regions_drawn", s->GetRegionsDrawn() },
      { "blocks", s->GetNumberOfBlocks() }, { "visible_blocks", s->GetVisibleBlocks() } });
  }
}

// The slicing mapper's float image over the background (the background alone when nothing was in
// view and the mapper kept no image).
vtkSmartPointer<vtkImageData> SlicerPicture(
  const lamina::RenderOptions& opt, vtkImageData* floatImage)
{
  int fd[3] = { 0, 0, 0 };
  floatImage->GetDimensions(fd);
  if (fd[0] == opt.Width && fd[1] == opt.Height && floatImage->GetPointData()->GetScalars())
  {
    return Composite(
      floatImage->GetPointData()->GetScalars(), opt.Width, opt.Height, 1.0, opt.Background);
  }
  vtkNew<vtkFloatArray> empty;
  empty->SetNumberOfComponents(4);
  empty->SetNumberOfTuples(static_cast<vtkIdType>(opt.Width) * opt.Height);
  empty->FillValue(0.0f);
  return Composite(empty, opt.Width, opt.Height, 1.0, opt.Background);
}

// --frames renders through the window; the picture from the slicing mapper's float image or the
// window's pixels.
int RenderGL(const lamina::RenderOptions& opt, vtkRenderWindow* window, vtkVolumeMapper* mapper,
  RenderResult& out)
{
  for (int f = 0; f < opt.Frames; ++f)
  {
    const auto t0 = std::chrono::steady_clock::now();
    window->Render();
    window->WaitForCompletion();
    out.FrameTimes.push_back(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (auto* slicer = vtkTextureSliceVolumeMapper::SafeDownCast(mapper))
  {
    vtkTextureSliceRenderStatistics* s = slicer->GetLastRenderStatistics();
    if (!s->GetRendered())
    {
      return Fail(ExitRenderFailure, "the slicing mapper did not render (see the message above)");
    }
    SlicerStatistics(s, opt.Mapper == "slice2d", out.Stats);
    out.Picture = SlicerPicture(opt, slicer->GetFloatResult());
  }
  else
  {
    vtkSmartPointer<vtkImageData> window8 = vtkHeadlessRenderWindowFactory::CaptureRGBA(window);
    out.Picture =
      Composite(window8->GetPointData()->GetScalars(), opt.Width, opt.Height, 1.0, opt.Background);
  }
  out.Stats["window"] = vtkHeadlessRenderWindowFactory::DescribeRenderWindow(window);
  return 0;
}

// --frames renders of the fp64 reference integrator from the renderer's camera.
int RenderReference(const lamina::RenderOptions& opt, vtkImageData* image, vtkDataSet* region,
  vtkImageData* mask, vtkVolumeProperty* property, vtkVolume* volume, vtkCamera* camera, int blend,
  RenderResult& out)
{
  vtkNew<vtkVolumeReferenceIntegrator> reference;
  reference->SetInputData(image);
  reference->SetVolumeProperty(property);
  reference->SetVolumeMatrix(volume->GetMatrix());
  reference->SetCamera(camera);
  reference->SetImageSize(opt.Width, opt.Height);
  reference->SetBlendMode(blend);
  reference->SetRegionOfInterest(region);
  reference->SetMaskInput(mask);
  for (int f = 0; f < opt.Frames; ++f)
  {
    const auto t0 = std::chrono::steady_clock::now();
    if (!reference->Render())
    {
      return Fail(ExitRenderFailure, "the reference integrator failed (see the message above)");
    }
    out.FrameTimes.push_back(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  out.Picture = Composite(reference->GetOutput()->GetPointData()->GetScalars(), opt.Width,
    opt.Height, 1.0, opt.Background);
  out.Stats["reference_samples"] = reference->GetNumberOfSamples();
  out.Stats["window"] = "none";
  return 0;
}

// The written picture against --compare's image (e.g. --mapper reference -o ref.exr): RMSE and
// the largest error into the statistics, and on stdout without --stats.
int CompareWithReference(const lamina::RenderOptions& opt, vtkLaminaImageIO* io,
  vtkImageData* picture, nlohmann::json& stats)
{
  vtkSmartPointer<vtkImageData> reference = io->ReadImage(opt.Compare.c_str());
  if (!reference)
  {
    return Fail(ExitBadInput, "--compare '" + opt.Compare + "': " + io->GetLastErrorMessage());
  }
  vtkNew<vtkLaminaImageCompare> compare;
  compare->GlobalWarningDisplayOff();
  // The float picture as written to a .exr/.tif (before a .png's 8-bit rounding).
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
    !compare->Compare(FirstComponents(picture, components), FirstComponents(reference, components),
      nullptr, 0, components - 1))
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
  return 0;
}

// --stats: the render's statistics with the scene's description, as JSON on stdout.
void PrintStatistics(const lamina::RenderOptions& opt, const InputVolume& in, double sampleDistance,
  RenderResult& result)
{
  int dims[3];
  in.Image->GetDimensions(dims);
  nlohmann::json& stats = result.Stats;
  stats["mapper"] = opt.Mapper;
  stats["input"] = in.Name;
  if (!opt.Mask.empty())
  {
    stats["mask"] = opt.Mask;
  }
  if (!opt.Region.empty())
  {
    stats["region"] = opt.Region;
  }
  stats["output"] = opt.Output;
  stats["dimensions"] = { dims[0], dims[1], dims[2] };
  stats["scalar_range"] = { in.Range[0], in.Range[1] };
  stats["components"] = in.Components;
  if (in.Components > 1)
  {
    stats["independent_components"] = !in.Dependent;
  }
  stats["image_size"] = { opt.Width, opt.Height };
  stats["blend"] = opt.Blend;
  stats["interpolation"] = opt.Interpolation;
  stats["sample_distance"] = sampleDistance;
  stats["frames"] = opt.Frames;
  stats["frame_times_s"] = result.FrameTimes;
  stats["median_frame_time_s"] = Median(result.FrameTimes);
  std::cout << stats.dump(2) << "\n";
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
  const int blend = BlendMode(opt.Blend);
  if (const int code = CheckOptions(opt, blend))
  {
    return code;
  }
  InputVolume in;
  if (const int code = ReadInput(opt, in))
  {
    return code;
  }
  vtkNew<vtkVolumeProperty> property;
  if (const int code = SetUpProperty(opt, in, property))
  {
    return code;
  }
  const double sampleDistance = SampleDistance(opt, in.Image);

  // The scene and its camera.
  const bool useGL = opt.Mapper != "reference";
  vtkSmartPointer<vtkRenderWindow> window;
  vtkSmartPointer<vtkRenderer> renderer;
  if (const int code = MakeWindow(opt, useGL, window, renderer))
  {
    return code;
  }
  vtkNew<vtkVolume> volume;
  volume->SetProperty(property);
  vtkSmartPointer<vtkVolumeMapper> mapper = MakeMapper(opt, sampleDistance);
  mapper->SetInputData(in.Image);
  mapper->SetBlendMode(blend);
  if (auto* slicer = vtkTextureSliceVolumeMapper::SafeDownCast(mapper))
  {
    slicer->SetRegionOfInterest(in.Region);
    slicer->SetMaskInput(in.Mask);
  }
  if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
  {
    gpu->SetMaskInput(in.Mask);
  }
  volume->SetMapper(mapper);
  renderer->AddVolume(volume);
  PlaceCamera(opt, renderer);

  RenderResult result;
  const int rendered = useGL ? RenderGL(opt, window, mapper, result)
                             : RenderReference(opt, in.Image, in.Region, in.Mask, property, volume,
                                 renderer->GetActiveCamera(), blend, result);
  if (rendered != 0)
  {
    return rendered;
  }
  vtkNew<vtkLaminaImageIO> io;
  if (!io->WriteImage(result.Picture, opt.Output.c_str()))
  {
    return Fail(ExitBadInput, std::string("-o: ") + io->GetLastErrorMessage());
  }
  if (!opt.Compare.empty())
  {
    if (const int code = CompareWithReference(opt, io, result.Picture, result.Stats))
    {
      return code;
    }
  }
  if (opt.Stats)
  {
    PrintStatistics(opt, in, sampleDistance, result);
  }
  return 0;
}
