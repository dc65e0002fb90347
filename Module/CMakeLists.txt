# The one module, Lamina::VolumeSlicing, built from the sources in Filters/ (CPU only, no GL) and
# Rendering/ (GL only). Its descriptor is ../vtk.module, linked here as vtk.module.

set(lamina_filters_classes
  vtkAxisAlignedSliceGeometry
  vtkBoxSliceGeometry
  vtkLabelMapTransferTable
  vtkLaminaImageCompare
  vtkLaminaImageIO
  vtkMarschnerLobbSource
  vtkMultiVolumeReferenceIntegrator
  vtkRegionOfInterestSurface
  vtkScalarTextureEncoder
  vtkSliceCountEstimator
  vtkSliceGeometry
  vtkTetrahedralSliceGeometry
  vtkTransferFunctionAdaptor
  vtkViewAlignedSliceGeometry
  vtkVolumeBrickLayout
  vtkVolumeReferenceIntegrator)

set(lamina_rendering_classes
  vtkEGLHeadlessRenderWindow
  vtkHeadlessRenderWindowFactory
  vtkTextureSliceBrickCache
  vtkTextureSliceMultiVolume
  vtkTextureSliceRenderStatistics
  vtkTextureSliceVolumeMapper)

# The mapper's private parts (Rendering/, not installed, not wrapped): a header and a source each.
set(lamina_rendering_private_classes
  vtkTextureSliceChordPass
  vtkTextureSliceCompositePass
  vtkTextureSliceFrame
  vtkTextureSliceFramePlan
  vtkTextureSliceGL
  vtkTextureSliceHelperErrors
  vtkTextureSliceMask
  vtkTextureSliceMultiVolumePass
  vtkTextureSliceOutputPass
  vtkTextureSliceProxyGeometry
  vtkTextureSliceRegionPass
  vtkTextureSliceShaders
  vtkTextureSliceShading
  vtkTextureSliceTables
  vtkTextureSliceTerminationPass
  vtkTextureSliceThickSlabs
  vtkTextureSliceVolumeInput)

# Shaders are .glsl files embedded as C strings at build time (never GLSL built up in C++).
set(lamina_shaders
  vtkTextureSliceChordFS
  vtkTextureSliceComponents
  vtkTextureSliceCropClamp
  vtkTextureSliceCutSort
  vtkTextureSliceFS
  vtkTextureSliceMultiFS
  vtkTextureSliceOccluderFS
  vtkTextureSliceOccluderVS
  vtkTextureSliceOpacity
  vtkTextureSlicePeelFS
  vtkTextureSliceGradients
  vtkTextureSliceIsosurface
  vtkTextureSliceMaskPieces
  vtkTextureSlicePixelRay
  vtkTextureSliceRegionClamp
  vtkTextureSliceRegionFS
  vtkTextureSliceRegionVS
  vtkTextureSliceResolveFS
  vtkTextureSliceResolveVS
  vtkTextureSliceTableLookup
  vtkTextureSliceTerminateFS
  vtkTextureSliceVS)

set(lamina_sources)
set(lamina_headers)
foreach (class IN LISTS lamina_filters_classes)
  list(APPEND lamina_sources "${PROJECT_SOURCE_DIR}/Filters/${class}.cxx")
  list(APPEND lamina_headers "${PROJECT_SOURCE_DIR}/Filters/${class}.h")
endforeach ()
foreach (class IN LISTS lamina_rendering_classes)
  list(APPEND lamina_sources "${PROJECT_SOURCE_DIR}/Rendering/${class}.cxx")
  list(APPEND lamina_headers "${PROJECT_SOURCE_DIR}/Rendering/${class}.h")
endforeach ()

# Private parts of the classes above (no class to wrap, nothing installed): the slice
# geometries' shared checks and the axis-aligned one's quads, the reference integrators' pieces,
# the slice-count estimator's rays.
list(APPEND lamina_sources
  "${PROJECT_SOURCE_DIR}/Filters/vtkAxisAlignedSliceQuads.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkSliceGeometryPrivate.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceClassifier.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferencePixelRays.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceQuadrature.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceRayWalker.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceRayWalkerImplicit.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceRayWalkerShaded.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceRayWalkerSteps.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceScene.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceSetUp.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceShading.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkSliceCountEstimatorRays.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/vtkVolumeMaskPrivate.cxx")

set(lamina_private_headers
  "${PROJECT_SOURCE_DIR}/Filters/vtkAxisAlignedSliceGeometryPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkEmissionAbsorptionPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceClassifierPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferencePixelRaysPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceQuadraturePrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceRayWalkerPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceScenePrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceSetUpPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkReferenceShadingPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkSliceCountEstimatorPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkSliceGeometryPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkSpecularModelPrivate.h"
  "${PROJECT_SOURCE_DIR}/Filters/vtkVolumeMaskPrivate.h")
foreach (class IN LISTS lamina_rendering_private_classes)
  list(APPEND lamina_sources "${PROJECT_SOURCE_DIR}/Rendering/${class}.cxx")
  list(APPEND lamina_private_headers "${PROJECT_SOURCE_DIR}/Rendering/${class}.h")
endforeach ()
# The composite pass's brick loops (vtkTextureSliceCompositePass.h declares them).
list(APPEND lamina_sources "${PROJECT_SOURCE_DIR}/Rendering/vtkTextureSliceCompositeBricks.cxx")
list(APPEND lamina_sources "${PROJECT_SOURCE_DIR}/Rendering/vtkTextureSliceMultiVolumeTerms.cxx")
list(APPEND lamina_sources "${PROJECT_SOURCE_DIR}/Rendering/vtkTextureSliceMultiVolumeBricks.cxx")
foreach (shader IN LISTS lamina_shaders)
  vtk_encode_string(
    INPUT         "${PROJECT_SOURCE_DIR}/Rendering/shaders/${shader}.glsl"
    NAME          "${shader}"
    HEADER_OUTPUT shader_header
    SOURCE_OUTPUT shader_source)
  list(APPEND lamina_sources "${shader_source}")
  list(APPEND lamina_private_headers "${shader_header}")
endforeach ()

vtk_module_add_module(Lamina::VolumeSlicing
  SOURCES ${lamina_sources}
  HEADERS ${lamina_headers}
  PRIVATE_HEADERS ${lamina_private_headers})

vtk_module_include(Lamina::VolumeSlicing
  PUBLIC
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/Filters>"
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/Rendering>")
vtk_module_compile_options(Lamina::VolumeSlicing PRIVATE ${lamina_warning_flags})
vtk_module_definitions(Lamina::VolumeSlicing PRIVATE
  LAMINA_VTK_SPECULAR_MODEL=${lamina_vtk_specular_model})
# EGL for the headless window; Xlib to ask whether DISPLAY answers; OpenImageIO for image files (both private: no public header
# includes them, so consumers of the installed package need neither).
vtk_module_link(Lamina::VolumeSlicing PRIVATE OpenGL::EGL X11::X11 PkgConfig::LaminaOIIO)
