/**
 * @class   vtkVolumeReferenceIntegrator
 * @brief   fp64 ground truth of the emission-absorption volume rendering integral.
 *
 * vtkVolumeReferenceIntegrator renders a scalar field the way vtkGPUVolumeRayCastMapper
 * interprets a vtkVolumeProperty, but evaluates the continuous integral along each pixel's ray
 * in double precision instead of sampling it, so that other renderers can be measured against
 * it. The transfer functions are evaluated directly with vtkPiecewiseFunction::GetValue and
 * vtkColorTransferFunction::GetColor (never through a lookup table); each thread works on its
 * own deep copy of them.
 *
 * Rays: one per pixel centre, NDC ((i+0.5)/w*2-1, (j+0.5)/h*2-1), unprojected at NDC z = -1
 * and z = +1 through the inverse of Camera->GetCompositeProjectionTransformMatrix(w/h, -1, 1);
 * the ray runs from the near to the far clipping plane (parallel and perspective cameras).
 * World coordinates go to model coordinates through the inverse of the volume matrix, and model
 * (physical) coordinates to continuous structured indices through the image's origin, spacing
 * and direction matrix.
 *
 * Field and interpolation (every used component is interpolated on its own):
 * - point data: the volume spans the point bounds; linear = trilinear between points, nearest =
 *   the closest point.
 * - cell data: values at cell centres, the volume spans the cell (point) bounds; nearest = the
 *   cell containing the sample, linear = trilinear between cell centres, clamped to the border
 *   centres (constant in the outer half cell).
 * - an implicit function f over an axis-aligned box given in model coordinates (world
 *   coordinates with the default identity volume matrix): scalar = f->FunctionValue(x); the
 *   interpolation type is ignored. f must be safe to evaluate from several threads.
 * Non-finite values (NaN, +-Inf) are transparent: a trilinear cell with a non-finite corner, a
 * nearest sample with a non-finite value, an implicit sample that is not finite contribute
 * nothing (and no iso crossing is detected across them). No NaN ever reaches the output.
 *
 * Integration. The ray is split where the interpolant changes its polynomial form: at cell
 * boundaries (trilinear; along a ray inside one cell the field is an exact cubic polynomial,
 * which the integrator uses in closed form) or where the nearest sample changes (nearest; the
 * field is then constant and every piece is integrated exactly). Each cubic piece is split
 * further at the exact parameter where the scalar crosses a transfer-function node (and the
 * midpoint of a segment whose midpoint/sharpness is not the default, and the ends of the
 * AverageIPScalarRange), found by safeguarded Newton on monotone intervals of the cubic, so the
 * integrand is smooth on every sub-piece. Sub-pieces are cut into sub-steps no longer than the
 * step size; each sub-step uses 8-point Gauss-Legendre quadrature for the optical depth
 * (order 16) and 8-point Gauss-Legendre collocation (the exact integral of the interpolating
 * polynomial of mu) for the optical depth at the quadrature nodes. Emission is written as
 * cbar*(1 - exp(-tau)) + int (c - cbar) mu T, so a constant colour is integrated exactly in the
 * transmittance; sub-steps with varying colour are halved while mu*length > 1. For an implicit
 * field the sub-steps are uniform along the ray and transfer-function nodes are located by
 * bisection between the sub-step ends (a node crossed twice inside one sub-step is not split).
 * A ray stops once its transmittance is below 1e-15.
 *
 * Blend modes (the continuous limit of VTK 9.1's GPU ray caster, with s^ = (s - r0)/(r1 - r0)
 * the scalar normalised over the ScalarRange [r0, r1] (by default the finite range of component
 * 0 of the input scalars), as the GPU mapper's texture normalisation does):
 * - COMPOSITE_BLEND: opacity alpha(s) from the scalar opacity function is per
 *   ScalarOpacityUnitDistance u, so mu(s) = -ln(1 - alpha(s))/u, c(s) from the RGB (or, for one
 *   colour channel, gray) function; RGB = int c mu T ds, A = 1 - T_total with
 *   T(s) = exp(-int_0^s mu). Where alpha reaches 1 over an interval the ray becomes opaque
 *   there: the remaining transmittance is deposited with the colour at that point.
 * - MAXIMUM_INTENSITY_BLEND / MINIMUM_INTENSITY_BLEND: the maximum / minimum of the scalar over
 *   the ray's interval inside the volume (exact for trilinear: cubic extrema; for an implicit
 *   field: the best sample refined by golden-section search), output (c*alpha, alpha) with c
 *   and alpha from the transfer functions at that scalar (no opacity correction).
 * - AVERAGE_INTENSITY_BLEND: v = int_{s in R} alpha(s) s^ dt / int_{s in R} dt over the parts
 *   of the ray inside the volume where s lies in R = AverageIPScalarRange (closed); output
 *   (v, v, v, 1) with v clamped to [0, 1]; transparent when no part of the ray is in R.
 * - ADDITIVE_BLEND: v = (1/u) int alpha(s) s^ dt over the ray inside the volume, i.e. the GPU
 *   mapper's sum of alpha*s^ over samples spaced u apart (its opacity-corrected sum
 *   sum alpha*(d/u)*s^ for any sample distance d); output (v, v, v, 1) with v clamped to [0, 1]
 *   wherever the ray meets the volume (its kept part under a region of interest or cropping),
 *   transparent elsewhere. (VTK's GPU ray caster, cropping, leaves alpha 1 over the whole
 *   volume's footprint: it only skips the cropped samples.)
 * - ISOSURFACE_BLEND: iso values from vtkVolumeProperty::GetIsoSurfaceValues() (sorted). Each
 *   crossing of an iso value v along the ray (a change of s >= v; located by root refinement
 *   on the cubic or by bisection, never by snapping to samples) is composited front to back
 *   (OVER) with colour c(v) and opacity alpha(v) (no opacity correction); the ray stops when
 *   opaque. The entry point is not a crossing.
 * Multi-component image data (2 to 4 components, COMPOSITE_BLEND only; any other blend mode
 * with more than one component is an error), as VTK 9.1's GPU ray caster in its continuous
 * limit, with the vtkVolumeProperty of the input:
 * - independent components (GetIndependentComponents(), the default): component i has its own
 *   colour (RGB or gray, GetColorChannels(i)), scalar opacity alpha_i, unit distance u_i and
 *   weight w_i (GetComponentWeight(i)). With mu_i = -ln(1 - alpha_i(s_i))/u_i: emission
 *   E = sum_{w_i>0} w_i mu_i c_i(s_i), extinction mu_eff = sum_{w_i>0} mu_i^2 / sum_j w_j mu_j
 *   (0 where the denominator is 0); RGB = int E T ds, A = 1 - T, T = exp(-int mu_eff). A
 *   component of weight 0 is not seen at all. Where alpha_i reaches 1 for a component of
 *   positive weight the ray becomes opaque, depositing the limit of E/mu_eff there:
 *   sum_opaque w_i c_i * sum_opaque w_i / (number of opaque components).
 * - dependent components (IndependentComponents off): 2 components: colour function 0 at s0,
 *   opacity function 0 at s1, unit distance u_0; 4 components (unsigned char only): colour
 *   (s0, s1, s2)/255, opacity function 0 at r0 + (r1 - r0) s3/255 ([r0, r1]
 *   the finite range of s3: VTK 9.1's GPU ray caster reads the opacity channel's s3/255 in a
 *   table spanning that range), unit distance u_0. 3 dependent components, or
 *   4 of another type, are an error. Non-finite values make a dependent sample transparent;
 *   for independent data only the non-finite component is transparent.
 * Shading (vtkVolumeProperty::ShadeOn, COMPOSITE_BLEND and ISOSURFACE_BLEND, one-component image
 * data; VTK 9.1's GPU ray caster shades no other blend mode and neither does this class):
 * Blinn-Phong (or Phong: SetSpecularModel) in world space with the lights of SetLights(), applied
 * per sample to the colour c(s) of the transfer function before it is weighted by opacity (the
 * opacity is unchanged):
 *   c' = clamp(ka c + kd c sum_l a_l Id_l (N.L_l)+ + ks sum_l a_l Is_l ((N.H_l)+)^p, 0, 1)
 * or, Phong, with ((N.H_l)+)^p replaced by (max(R_l.V, 0))^p where (N.L_l)+ > 0 (0 elsewhere),
 * R_l = 2 (N.L_l) N - L_l the direction to the light mirrored about N (VTK 9.2's and 9.3's
 * headlight term; their other lights' differ where two-sided lighting flips N.L),
 * with ka, kd, ks, p = GetAmbient/Diffuse/Specular/SpecularPower(0), Id_l and Is_l the light's
 * diffuse and specular colours times its intensity, H_l = normalize(L_l + V), V the unit vector
 * from the sample back along the ray (towards the eye), L_l the unit vector towards the light:
 * V itself for a headlight (a light at the eye), (position - focal point) normalised for a
 * directional light (camera lights are placed with the camera's light transform, scene lights
 * with their own transform), normalize(position - x) for a positional light, which also has
 * a_l = 1 / (k0 + k1 d + k2 d^2) and, if its cone angle is <= 90 degrees, a spot factor
 * (D.(-L_l))^exponent inside the cone and 0 outside (a_l = 1 for the others; D below). (z)+ is |z|
 * with TwoSidedLighting on, max(z, 0) with it off. N is the unit gradient of the field as VTK's ray
 * caster takes it, by central differences of the interpolated field (trilinear or nearest, as
 * the property says; positions outside the volume clamped to it, as a clamp-to-edge texture):
 * g_i = (f(x + h_i e_i) - f(x - h_i e_i)) / (2 h_i) along each index axis i, with half-width
 * h_i = n_i / (n_i - 1) samples for n_i samples (points, or cells for cell data) along the axis
 * (VTK 9.1's in_cellStep of 1 / (n_i - 1) texture units) unless GradientStep says otherwise;
 * the world gradient is M^-T g, M the index-to-world matrix (spacing, direction, volume
 * matrix). Where it is 0 (or a stencil value is not finite) N = 0: only the ambient term
 * remains. The ray is split where the shaded colour has a kink: at the planes where a stencil
 * point crosses a cell (or nearest-sample) boundary, exactly where N.L or N.H changes sign for a
 * headlight or directional light (a cubic along each piece), and, by bisection between sign
 * changes on 9 points of each sub-step (and around the extrema between them), where N.L or N.H
 * changes sign for a positional light, at its cone's edge and where c' reaches the clamp.
 * Sub-steps are halved while the normal (or the direction to a positional light) turns by more
 * than 0.5 / sqrt(max(1, p)) over them (near a critical point of the field the normal swings
 * round over a short distance). ISOSURFACE_BLEND shades c(v) at each crossing.
 * Where VTK 9.1's ray caster departs from this (vtkVolumeShaderComposer.h, ComputeLighting-
 * Declaration), the reference keeps the reading of its single-headlight path (one headlight of
 * intensity 1) for every light: its other paths (any other set of lights) drop the colour from
 * the ambient term (ka times the sum of the lights' ambient colours, black by default), keep
 * only the last light's specular term, and build H from a mirrored sample position (directional
 * lights) or from the direction the light travels (positional lights); the single-headlight path
 * evaluates L = V once per ray at the volume's entry point, towards the camera's position, which
 * is the ray's direction only for a perspective camera (the reference: -ray direction for both
 * projections). D above is the light's unit direction (focal point - position).
 * Output: ImageSize[0] x ImageSize[1] x 1 image with one 4-component vtkDoubleArray "RGBA":
 * premultiplied RGBA over a transparent background, row 0 at the bottom.
 *
 * Supports: vtkImageData of any scalar type with point or cell scalars, origin, spacing and
 * direction matrix; a volume (prop) matrix; parallel and perspective cameras; nearest and
 * linear interpolation; the blend modes above; one component, or 2 to 4 components (independent,
 * or dependent 2-component / unsigned char RGBA) with COMPOSITE_BLEND; shading of one-component
 * image data (COMPOSITE_BLEND, ISOSURFACE_BLEND) with headlights, camera lights and scene
 * lights, directional or positional (spot).
 * Does not support: shading of multi-component data or of an implicit field (an error),
 * gradient opacity, 2D transfer functions (an error), multi-component data in other blend modes,
 * label maps of multi-component data or in blend modes other than COMPOSITE_BLEND (an error),
 * clipping planes, depth buffers or opaque geometry, jittering, SLICE_BLEND,
 * vtkColorTransferFunction::Discretize (the result stays exact but the step-halving accuracy
 * criterion assumes continuous transfer functions).
 *
 * Threads: vtkSMPTools over image rows; every pixel is computed independently in a fixed
 * order, so results are bit-identical across runs and thread counts.
 *
 * @sa vtkGPUVolumeRayCastMapper vtkVolumeProperty
 */

#ifndef vtkVolumeReferenceIntegrator_h
#define vtkVolumeReferenceIntegrator_h

#include "LaminaVolumeSlicingModule.h" // For export macro
#include "vtkCamera.h"                 // for the smart-pointer Set/Get macros
#include "vtkDataSet.h"                // for the smart-pointer Set/Get macros
#include "vtkImageData.h"              // for the smart-pointer Set/Get macros
#include "vtkLightCollection.h"        // for the smart-pointer Set/Get macros
#include "vtkMatrix4x4.h"              // for the smart-pointer Set/Get macros
#include "vtkNew.h"                    // For vtkNew
#include "vtkObject.h"
#include "vtkSmartPointer.h"   // For vtkSmartPointer
#include "vtkVolumeProperty.h" // for the smart-pointer Set/Get macros

class vtkRegionOfInterestSurface;
class vtkImplicitFunction;

class LAMINAVOLUMESLICING_EXPORT vtkVolumeReferenceIntegrator : public vtkObject
{
public:
  static vtkVolumeReferenceIntegrator* New();
  vtkTypeMacro(vtkVolumeReferenceIntegrator, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Set/Get the image data to render. Setting an image clears the implicit field. Default:
   * nullptr.
   */
  void SetInputData(vtkImageData* input);
  vtkImageData* GetInput();
  ///@}

  ///@{
  /**
   * Set/Get which scalars are rendered, as vtkAbstractMapper::ScalarMode:
   * VTK_SCALAR_MODE_DEFAULT (point scalars if there are any, else cell scalars),
   * VTK_SCALAR_MODE_USE_POINT_DATA or VTK_SCALAR_MODE_USE_CELL_DATA (the active scalars).
   * Other modes are reported as an error by Render(). Default: VTK_SCALAR_MODE_DEFAULT.
   */
  vtkSetMacro(ScalarMode, int);
  vtkGetMacro(ScalarMode, int);
  ///@}

  ///@{
  /**
   * Set an analytic field instead of image data: scalar = f->FunctionValue(x) over the box
   * bounds = (xmin, xmax, ymin, ymax, zmin, zmax) in model coordinates (world coordinates with
   * the default identity volume matrix). Setting a field clears the image input; passing
   * nullptr clears the field. Default: none.
   */
  void SetImplicitField(vtkImplicitFunction* f, const double bounds[6]);
  vtkImplicitFunction* GetImplicitField();
  vtkGetVector6Macro(ImplicitFieldBounds, double);
  ///@}

  ///@{
  /**
   * Set/Get the volume property: colour (RGB or gray), scalar opacity,
   * ScalarOpacityUnitDistance, interpolation type (nearest / linear) and iso values of
   * component 0; for multi-component data also IndependentComponents and, per component, the
   * functions, unit distances and ComponentWeight (see the class description). Default: nullptr
   * (Render() reports an error).
   */
  vtkSetSmartPointerMacro(VolumeProperty, vtkVolumeProperty);
  vtkGetSmartPointerMacro(VolumeProperty, vtkVolumeProperty);
  ///@}

  ///@{
  /**
   * Set/Get the volume (prop) matrix, model -> world, e.g. vtkVolume::GetMatrix(). The matrix
   * is referenced, not copied: later changes to it are seen by the next Render(). Default:
   * nullptr, meaning identity.
   */
  vtkSetSmartPointerMacro(VolumeMatrix, vtkMatrix4x4);
  vtkGetSmartPointerMacro(VolumeMatrix, vtkMatrix4x4);
  ///@}

  ///@{
  /**
   * Set/Get a region of interest (vtkRegionOfInterestSurface's input: a vtkUnstructuredGrid of
   * tetrahedra or a closed vtkPolyData, in model coordinates): each ray is integrated over the
   * parts of it inside the region only, one after the other in depth (the iso blend finds no
   * crossing where a ray enters a part). Default: nullptr (the whole volume). A region
   * vtkRegionOfInterestSurface rejects is an error of Render().
   */
  vtkSetSmartPointerMacro(RegionOfInterest, vtkDataSet);
  vtkGetSmartPointerMacro(RegionOfInterest, vtkDataSet);
  ///@}

  ///@{
  /**
   * Cropping as vtkVolumeMapper defines it: the planes x0 x1 y0 y1 z0 z1 (the data's physical
   * coordinates) split the volume into 27 regions, region i + 3j + 9k (i, j, k along x, y, z: 0
   * below the lower plane, 1 between the planes, 2 above) kept where bit i + 3j + 9k of the flags
   * is set (VTK_CROP_SUBVOLUME, FENCE, CROSS and their inverses, or any mask). Each ray is
   * integrated over its parts in kept regions only (split exactly at the planes, one after the
   * other in depth, as a region of interest's parts; with a region of interest, the parts in
   * both). The planes go to index space through the input's physical-to-index map (for a
   * direction matrix that is not axis-aligned, the index box of the two corners). Not for an
   * implicit field (an error). Default: off; planes 0 1 0 1 0 1; flags VTK_CROP_SUBVOLUME.
   */
  vtkSetMacro(Cropping, vtkTypeBool);
  vtkGetMacro(Cropping, vtkTypeBool);
  vtkBooleanMacro(Cropping, vtkTypeBool);
  vtkSetVector6Macro(CroppingRegionPlanes, double);
  vtkGetVector6Macro(CroppingRegionPlanes, double);
  vtkSetMacro(CroppingRegionFlags, int);
  vtkGetMacro(CroppingRegionFlags, int);
  ///@}

  ///@{
  /**
   * A mask as vtkGPUVolumeRayCastMapper takes one (SetMaskInput): a vtkImageData of one value
   * per volume sample (point scalars for point data, cell scalars for cell data, one component,
   * the same dimensions; taken sample for sample, its origin and spacing unused), each value
   * holding over its nearest-sample cell. Binary (MaskType 0, the default): each ray is
   * integrated over its parts where the mask is > 0 only (split exactly where it crosses a cell
   * face, as cropping's parts; every blend mode). Label map (MaskType 1, COMPOSITE_BLEND of one
   * component): the values are labels (integers 0 to 65535), and a sample takes its label's
   * functions (vtkLabelMapTransferTable: label 0 the property's, label l its
   * GetLabelColor(l) / GetLabelScalarOpacity(l), mixed with the property's by MaskBlendFactor),
   * its opacity corrected for the step as any other (VTK 9.1's ray caster leaves it
   * uncorrected). Default: no mask.
   */
  vtkSetSmartPointerMacro(MaskInput, vtkImageData);
  vtkGetSmartPointerMacro(MaskInput, vtkImageData);
  vtkSetClampMacro(MaskType, int, 0, 1);
  vtkGetMacro(MaskType, int);
  vtkSetClampMacro(MaskBlendFactor, double, 0.0, 1.0);
  vtkGetMacro(MaskBlendFactor, double);
  ///@}

  ///@{
  /**
   * Set/Get the camera. Default: nullptr (Render() reports an error).
   */
  vtkSetSmartPointerMacro(Camera, vtkCamera);
  vtkGetSmartPointerMacro(Camera, vtkCamera);
  ///@}

  ///@{
  /**
   * Set/Get the lights that shade the volume when its property has Shade on (see the class
   * description), e.g. vtkRenderer::GetLights() after the renderer has rendered once (it makes
   * its headlight then). The collection is referenced, not copied, and read by Render() with
   * this object's Camera: headlights sit at the camera, camera lights follow it, lights that are
   * switched off are skipped. Default: nullptr, meaning the light a vtkRenderer creates when it
   * has none: one white headlight of intensity 1. An empty collection leaves only the ambient
   * term.
   */
  vtkSetSmartPointerMacro(Lights, vtkLightCollection);
  vtkGetSmartPointerMacro(Lights, vtkLightCollection);
  ///@}

  ///@{
  /**
   * Set/Get two-sided lighting, as vtkRenderer::SetTwoSidedLighting: on, a gradient facing
   * away from a light is lit as if it faced it (|N.L| and |N.H|). Default: 1 (as vtkRenderer).
   */
  vtkSetMacro(TwoSidedLighting, vtkTypeBool);
  vtkGetMacro(TwoSidedLighting, vtkTypeBool);
  vtkBooleanMacro(TwoSidedLighting, vtkTypeBool);
  ///@}

  /// The specular term of shading (vtkTextureSliceVolumeMapper::SpecularModels' values).
  enum SpecularModels
  {
    SPECULAR_BLINN_PHONG = 0, ///< ((N.H)+)^p
    SPECULAR_PHONG = 1,       ///< (max(R.V, 0))^p where (N.L)+ > 0
  };

  ///@{
  /**
   * Set/Get the specular term (see the class description). Default: that of the GPU ray caster
   * of the VTK Lamina was built against, as vtkTextureSliceVolumeMapper's default: Blinn-Phong
   * in VTK 9.1, Phong in ParaView 5.11's VTK 9.2 and in VTK 9.3.
   */
  vtkSetClampMacro(SpecularModel, int, SPECULAR_BLINN_PHONG, SPECULAR_PHONG);
  vtkGetMacro(SpecularModel, int);
  void SetSpecularModelToBlinnPhong() { this->SetSpecularModel(SPECULAR_BLINN_PHONG); }
  void SetSpecularModelToPhong() { this->SetSpecularModel(SPECULAR_PHONG); }
  ///@}

  ///@{
  /**
   * Set/Get the half-width of the gradient's central differences, in samples (voxels) along
   * each index axis. 0 selects VTK 9.1's GPU ray caster's: n / (n - 1) samples for n samples
   * along the axis; 1 is one voxel (vtkTextureSliceVolumeMapper's). Negative or NaN values
   * are reported as an error by Render() when shading. Default: 0.
   */
  vtkSetMacro(GradientStep, double);
  vtkGetMacro(GradientStep, double);
  ///@}

  ///@{
  /**
   * Set/Get the output image size in pixels (width, height). Default: 64 x 64.
   */
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  ///@{
  /**
   * Set/Get the blend mode, one of vtkVolumeMapper::COMPOSITE_BLEND, MAXIMUM_INTENSITY_BLEND,
   * MINIMUM_INTENSITY_BLEND, AVERAGE_INTENSITY_BLEND, ADDITIVE_BLEND, ISOSURFACE_BLEND.
   * Default: COMPOSITE_BLEND.
   */
  vtkSetMacro(BlendMode, int);
  vtkGetMacro(BlendMode, int);
  ///@}

  ///@{
  /**
   * Set/Get the world-space quadrature step: the longest sub-step of the 8-point rule along
   * the ray. 0 selects it automatically: for image data half the shortest world-space voxel
   * edge, for an implicit field 1/128 of the shortest world-space box edge. Negative or NaN
   * values are reported as an error by Render(). Default: 0.
   */
  vtkSetMacro(StepSize, double);
  vtkGetMacro(StepSize, double);
  ///@}

  /**
   * The step the last successful Render() used (StepSize, or the automatic step). 0 before the
   * first render.
   */
  vtkGetMacro(LastStepSize, double);

  ///@{
  /**
   * Set/Get the scalar range counted by AVERAGE_INTENSITY_BLEND (closed interval), as
   * vtkVolumeMapper::SetAverageIPScalarRange. Default: (VTK_FLOAT_MIN, VTK_FLOAT_MAX).
   */
  vtkSetVector2Macro(AverageIPScalarRange, double);
  vtkGetVector2Macro(AverageIPScalarRange, double);
  ///@}

  ///@{
  /**
   * Set/Get the range [r0, r1] that normalises scalars, s^ = (s - r0)/(r1 - r0), in the
   * AVERAGE_INTENSITY_BLEND and ADDITIVE_BLEND modes (the GPU mapper normalises over the data
   * range). An empty range (r0 > r1) selects the finite range of component 0 of the input
   * scalars; an implicit field has no data range, so it must be set for those modes. A range of
   * zero width gives s^ = 0. Default: (0, -1), i.e. automatic.
   */
  vtkSetVector2Macro(ScalarRange, double);
  vtkGetVector2Macro(ScalarRange, double);
  ///@}

  /**
   * Render the image. Returns 1 on success. On bad input (no input or field, no property, no
   * camera, image size <= 0, no scalars or a wrong number of them, more than 4 components,
   * several components with a blend mode other than COMPOSITE_BLEND, 3 dependent components or
   * 4 dependent components that are not unsigned char, an empty volume, spacing
   * 0 / negative / NaN, a singular direction, volume or camera matrix, an unsupported blend or
   * scalar mode, a bad step or unit distance; when shading: multi-component data, an implicit
   * field, a bad GradientStep) it reports the problem with vtkErrorMacro,
   * returns 0 and leaves the output untouched.
   */
  int Render();

  /**
   * The image of the last successful Render(): ImageSize[0] x ImageSize[1] x 1, point scalars
   * "RGBA" (vtkDoubleArray, 4 components, premultiplied, row 0 at the bottom). Empty before
   * the first render. Owned by this object.
   */
  vtkImageData* GetOutput();

  /**
   * Number of scalar samples (field evaluations followed by a transfer-function
   * classification) taken by the last successful Render().
   */
  vtkGetMacro(NumberOfSamples, vtkIdType);

protected:
  vtkVolumeReferenceIntegrator();
  ~vtkVolumeReferenceIntegrator() override;

  vtkSmartPointer<vtkImageData> Input;
  vtkSmartPointer<vtkImplicitFunction> ImplicitField;
  double ImplicitFieldBounds[6];
  int ScalarMode;
  vtkSmartPointer<vtkVolumeProperty> VolumeProperty;
  vtkSmartPointer<vtkMatrix4x4> VolumeMatrix;
  vtkSmartPointer<vtkCamera> Camera;
  vtkSmartPointer<vtkDataSet> RegionOfInterest;
  vtkSmartPointer<vtkRegionOfInterestSurface> RegionSurface;
  vtkTypeBool Cropping = 0;
  double CroppingRegionPlanes[6] = { 0, 1, 0, 1, 0, 1 };
  int CroppingRegionFlags = 0x2000; // VTK_CROP_SUBVOLUME
  vtkSmartPointer<vtkImageData> MaskInput;
  int MaskType = 0;
  double MaskBlendFactor = 1.0;
  vtkSmartPointer<vtkLightCollection> Lights;
  vtkTypeBool TwoSidedLighting;
  int SpecularModel;
  double GradientStep;
  int ImageSize[2];
  int BlendMode;
  double StepSize;
  double LastStepSize;
  double AverageIPScalarRange[2];
  double ScalarRange[2];
  vtkIdType NumberOfSamples;
  vtkNew<vtkImageData> Output;

private:
  vtkVolumeReferenceIntegrator(const vtkVolumeReferenceIntegrator&) = delete;
  void operator=(const vtkVolumeReferenceIntegrator&) = delete;
};

#endif
