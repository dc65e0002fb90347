# lamina-render (the CLI) and the embedding example.

# The volumes the examples build (Render/LaminaVolumes.h): the tests' scenes use them too.
add_library(LaminaExampleVolumes STATIC Render/LaminaVolumes.cxx)
target_include_directories(LaminaExampleVolumes PUBLIC Render)
target_link_libraries(LaminaExampleVolumes PUBLIC VTK::CommonCore VTK::CommonDataModel
  VTK::CommonExecutionModel PRIVATE VTK::IOImage VTK::ImagingCore)
target_compile_options(LaminaExampleVolumes PRIVATE ${lamina_warning_flags})

add_executable(lamina-render
  Render/lamina-render.cxx
  Render/LaminaRenderOptions.cxx
  Render/LaminaScene.cxx
  Render/LaminaVolumeChecks.cxx
  Render/LaminaVolumeHeaders.cxx
  Render/LaminaVolumeXML.cxx)
target_link_libraries(lamina-render PRIVATE LaminaExampleVolumes Lamina::VolumeSlicing
  nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::IOImage VTK::IOXML VTK::IOXMLParser VTK::IOLegacy VTK::ImagingSources
  VTK::zlib
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume)
target_compile_options(lamina-render PRIVATE ${lamina_warning_flags})
vtk_module_autoinit(TARGETS lamina-render
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
install(TARGETS lamina-render RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# One picture of the same scene through every mapper (docs/validation.md's side-by-side figure).
add_executable(lamina-side-by-side Render/lamina-side-by-side.cxx
  Render/LaminaExampleArguments.cxx)
target_link_libraries(lamina-side-by-side PRIVATE Lamina::VolumeSlicing VTK::CommonCore
  VTK::FiltersCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume)
target_compile_options(lamina-side-by-side PRIVATE ${lamina_warning_flags})
vtk_module_autoinit(TARGETS lamina-side-by-side
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

# lamina-bench: run time against error beside VTK's ray casters (run on demand, never timed in
# ctest; a smoke test runs --tiny).
add_executable(lamina-bench
  Bench/lamina-bench.cxx
  Bench/BenchCommon.cxx
  Bench/BenchOptions.cxx
  Bench/BenchPlot.cxx
  Bench/BenchRegions.cxx
  Bench/BenchReport.cxx
  Bench/BenchRoofline.cxx
  Bench/BenchScenes.cxx
  Bench/BenchSkipping.cxx
  Bench/BenchSweep.cxx)
target_link_libraries(lamina-bench PRIVATE LaminaExampleVolumes Lamina::VolumeSlicing
  nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::IOImage VTK::ImagingSources VTK::FiltersSources VTK::ChartsCore
  VTK::ViewsContext2D
  VTK::RenderingContext2D VTK::RenderingContextOpenGL2 VTK::RenderingFreeType
  VTK::InteractionStyle VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume
  VTK::opengl)
target_compile_options(lamina-bench PRIVATE ${lamina_warning_flags})
vtk_module_autoinit(TARGETS lamina-bench
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingContextOpenGL2
    VTK::RenderingFreeType VTK::InteractionStyle)
install(TARGETS lamina-bench RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# Volumizer's scene model: a volume cut by a tetrahedral region, a second overlapping volume.
add_executable(lamina-scene Render/lamina-scene.cxx Render/LaminaExampleArguments.cxx)
target_link_libraries(lamina-scene PRIVATE LaminaExampleVolumes Lamina::VolumeSlicing
  VTK::CommonCore VTK::CommonTransforms VTK::FiltersCore VTK::FiltersGeneral VTK::IOImage
  VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume)
target_compile_options(lamina-scene PRIVATE ${lamina_warning_flags})
vtk_module_autoinit(TARGETS lamina-scene MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
