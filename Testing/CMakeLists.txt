# Lamina's tests. Labels: `cpu` (no GL context needed), `gl` (renders; registered once per
# headless route of the flavour, lamina_gl_routes: `egl` with no DISPLAY at all and `xvfb` under
# a private Xvfb server, or in the OSMesa flavour `osmesa`), `install` (the installed package
# consumed from outside).
find_package(GTest REQUIRED)
if ("xvfb" IN_LIST lamina_gl_routes)
  find_program(LAMINA_XVFB_RUN xvfb-run REQUIRED)
endif ()
# The headless route of the tests that run through one only: EGL, or the OSMesa flavour's.
list(GET lamina_gl_routes 0 lamina_headless_route)

# lamina_route_command(ROUTE VAR): in VAR the command prefix that runs a program on ROUTE.
function (lamina_route_command route var)
  if (route STREQUAL "egl")
    set(command env -u DISPLAY LAMINA_WINDOW=egl)
  elseif (route STREQUAL "osmesa")
    set(command env -u DISPLAY LAMINA_WINDOW=osmesa "LD_LIBRARY_PATH=${LAMINA_OSMESA_LIBRARY_PATH}")
  elseif (route STREQUAL "xvfb")
    set(command ${LAMINA_XVFB_RUN} -a -s "-screen 0 1280x1024x24 -noreset" env LAMINA_WINDOW=x)
  else ()
    message(FATAL_ERROR "unknown route ${route}")
  endif ()
  set(${var} ${command} PARENT_SCOPE)
endfunction ()

# lamina_add_route_test(NAME ROUTE COMMAND...): test gl.NAME.ROUTE, labelled gl and ROUTE.
function (lamina_add_route_test name route)
  lamina_route_command(${route} prefix)
  add_test(NAME gl.${name}.${route} COMMAND ${prefix} ${ARGN})
  set_tests_properties(gl.${name}.${route} PROPERTIES LABELS "gl;${route}")
  if (route STREQUAL "xvfb")
    # xvfb-run -a races for a free display number: one Xvfb test at a time.
    set_tests_properties(gl.${name}.${route} PROPERTIES RESOURCE_LOCK xvfb)
  endif ()
endfunction ()

set(lamina_test_output "${CMAKE_CURRENT_BINARY_DIR}/Output")
file(MAKE_DIRECTORY "${lamina_test_output}")

add_library(LaminaTestUtilities STATIC Cxx/LaminaTestUtilities.cxx)
target_link_libraries(LaminaTestUtilities PUBLIC Lamina::VolumeSlicing VTK::CommonCore
  VTK::RenderingCore VTK::RenderingOpenGL2)
target_compile_options(LaminaTestUtilities PRIVATE ${lamina_warning_flags})

function (lamina_test_executable name)
  add_executable(${name} Cxx/${name}.cxx)
  # LaminaExampleVolumes: the examples' volumes (Examples/Render/LaminaVolumes.h), which the
  # tests' scenes share.
  target_link_libraries(${name} PRIVATE LaminaTestUtilities LaminaExampleVolumes
    Lamina::VolumeSlicing VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume
    VTK::ImagingCore VTK::ImagingSources VTK::FiltersSources VTK::CommonMisc GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${lamina_warning_flags})
  vtk_module_autoinit(TARGETS ${name} MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
endfunction ()

# A test that needs no GL context.
function (lamina_add_cpu_test name)
  lamina_test_executable(${name})
  add_test(NAME cpu.${name} COMMAND ${name})
  set_tests_properties(cpu.${name} PROPERTIES LABELS "cpu"
    ENVIRONMENT "LAMINA_TEST_OUTPUT=${lamina_test_output}")
endfunction ()

# A test that renders: once per route (EGL with DISPLAY removed; under its own Xvfb, which must
# not reset when its last client leaves: the window factory's probe is a client too; OSMesa).
function (lamina_add_gl_test name)
  if (NOT TARGET ${name})
    lamina_test_executable(${name})
  endif ()
  foreach (route IN LISTS lamina_gl_routes)
    lamina_add_route_test(${name} ${route} env LAMINA_TEST_OUTPUT=${lamina_test_output}
      $<TARGET_FILE:${name}> ${ARGN})
  endforeach ()
endfunction ()

lamina_add_gl_test(TestHeadlessWindow)

lamina_add_cpu_test(TestReferenceIntegrator)
lamina_add_cpu_test(TestScalarTextureEncoder)
lamina_add_cpu_test(TestMarschnerLobbSource)
lamina_add_cpu_test(TestTransferFunctionAdaptor)
lamina_add_cpu_test(TestAxisAlignedSliceGeometry)
lamina_add_cpu_test(TestViewAlignedSliceGeometry)
lamina_add_cpu_test(TestVolumeBrickLayout)
lamina_add_cpu_test(TestSliceCountEstimator)
lamina_add_cpu_test(TestTetrahedralSliceGeometry)
lamina_add_cpu_test(TestRegionOfInterestSurface)
target_link_libraries(TestRegionOfInterestSurface PRIVATE VTK::FiltersCore VTK::FiltersGeneral)
lamina_add_cpu_test(TestImageIO)
# Reads PNGs with OpenImageIO directly, to check orientation independently of vtkLaminaImageIO.
target_link_libraries(TestImageIO PRIVATE PkgConfig::LaminaOIIO)
target_compile_definitions(TestImageIO PRIVATE LAMINA_TEST_WITH_OIIO)

# The installed package consumed by an out-of-tree project (Examples/Embedding), through EGL
# (and Python): the standalone flavour's.
if (lamina_headless_route STREQUAL "egl")
  add_test(NAME install.EmbeddingConsumer
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/install-consumer.sh" "${PROJECT_BINARY_DIR}"
      "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/install-consumer")
  set_tests_properties(install.EmbeddingConsumer PROPERTIES LABELS "install;gl" TIMEOUT 600)
endif ()

# The Python package (Wrapping/Python), tested from Debian's python3 with unittest.
if (LAMINA_WRAP_PYTHON)
  add_subdirectory(Python)
endif ()

# lamina-render end to end (reference mapper: no GL context needed).
lamina_add_cpu_test(TestRenderCLI)
target_link_libraries(TestRenderCLI PRIVATE nlohmann_json::nlohmann_json VTK::IOImage VTK::IOXML
  VTK::FiltersSources VTK::IOLegacy)
set_property(TEST cpu.TestRenderCLI APPEND PROPERTY ENVIRONMENT
  "LAMINA_RENDER=$<TARGET_FILE:lamina-render>")

# lamina-render's GL mappers against its reference mapper, through both headless routes.
lamina_test_executable(TestRenderPeers)
lamina_add_gl_test(TestRenderPeers)
target_link_libraries(TestRenderPeers PRIVATE nlohmann_json::nlohmann_json VTK::FiltersGeneral
  VTK::FiltersSources VTK::IOXML)
foreach (route IN LISTS lamina_gl_routes)
  set_property(TEST gl.TestRenderPeers.${route} APPEND PROPERTY ENVIRONMENT
    "LAMINA_RENDER=$<TARGET_FILE:lamina-render>")
endforeach ()
lamina_test_executable(TestTextureSliceMapper)
lamina_add_gl_test(TestTextureSliceMapper)
target_link_libraries(TestTextureSliceMapper PRIVATE VTK::IOImage VTK::opengl)
lamina_test_executable(TestAxisAlignedMapper)
lamina_add_gl_test(TestAxisAlignedMapper)
target_link_libraries(TestAxisAlignedMapper PRIVATE VTK::IOImage VTK::opengl)
# ACCURACY.md's catalog items 3, 6 and 8 (opacity-correction invariance, associated colour,
# perspective), both slicing modes.
lamina_add_gl_test(TestAccuracyCatalog)
target_link_libraries(TestAccuracyCatalog PRIVATE VTK::IOImage VTK::opengl)
lamina_test_executable(TestAgainstVTK)
lamina_add_gl_test(TestAgainstVTK)
target_link_libraries(TestAgainstVTK PRIVATE VTK::IOImage VTK::opengl VTK::FiltersCore)
lamina_test_executable(TestBaselines)
lamina_add_gl_test(TestBaselines)
target_link_libraries(TestBaselines PRIVATE VTK::IOImage VTK::opengl)
target_compile_definitions(TestBaselines PRIVATE
  "LAMINA_BASELINE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/Baseline\"")
# Rewrites Testing/Baseline from this build (EGL, or OSMesa): an explicit command, never part of a test run.
lamina_route_command(${lamina_headless_route} lamina_baseline_route)
add_custom_target(lamina-update-baselines
  COMMAND ${lamina_baseline_route} LAMINA_TEST_OUTPUT=${lamina_test_output}
    $<TARGET_FILE:TestBaselines> --update-baselines
  DEPENDS TestBaselines USES_TERMINAL)
# The side-by-side example renders every mapper in one window (exit code 1 if one fails).
lamina_add_route_test(example.SideBySide ${lamina_headless_route}
  $<TARGET_FILE:lamina-side-by-side> -o ${lamina_test_output}/side-by-side.png --size 128)
# Volumizer's scene (issue 11): the MRI cut by a tetrahedral region with a second volume.
lamina_add_route_test(example.Scene ${lamina_headless_route}
  $<TARGET_FILE:lamina-scene> -o ${lamina_test_output}/scene.png --size 128)
lamina_test_executable(TestBenchOutputs)
target_link_libraries(TestBenchOutputs PRIVATE nlohmann_json::nlohmann_json)
lamina_add_route_test(TestBenchOutputs ${lamina_headless_route}
  env LAMINA_TEST_OUTPUT=${lamina_test_output} LAMINA_BENCH=$<TARGET_FILE:lamina-bench>
    $<TARGET_FILE:TestBenchOutputs>)
# The stress suite (ACCURACY.md 15-23): its own label, run in CI with the rest.
lamina_add_gl_test(TestStress)
target_link_libraries(TestStress PRIVATE VTK::IOImage VTK::opengl)
foreach (route IN LISTS lamina_gl_routes)
  set_property(TEST gl.TestStress.${route} APPEND PROPERTY LABELS stress)
endforeach ()
# Pre-integration: order of convergence, Marschner-Lobb with a narrow peak.
lamina_add_gl_test(TestPreIntegration)
target_link_libraries(TestPreIntegration PRIVATE VTK::IOImage VTK::opengl)
# Translucent geometry inside a volume through VTK's dual depth peeling (issue 11).
lamina_add_gl_test(TestTranslucentGeometry)
target_link_libraries(TestTranslucentGeometry PRIVATE VTK::IOImage VTK::FiltersSources)
# Several volumes in one scene against the reference of both media together (issue 11).
lamina_add_gl_test(TestMultiVolume)
target_link_libraries(TestMultiVolume PRIVATE VTK::IOImage VTK::CommonTransforms VTK::FiltersGeneral
  VTK::FiltersSources)
# Regions of interest against the reference integrator restricted to the region (issue 11).
lamina_add_gl_test(TestRegionOfInterest)
target_link_libraries(TestRegionOfInterest PRIVATE VTK::IOImage VTK::FiltersCore VTK::FiltersGeneral)
# Bricking, empty-space skipping, nothing-to-draw frames, no redundant uploads, interaction.
lamina_add_gl_test(TestBricking)
target_link_libraries(TestBricking PRIVATE VTK::IOImage)
# Thick slabs: the picture of separate slices, every blend and path (issue 23).
lamina_add_gl_test(TestThickSlabs)
target_link_libraries(TestThickSlabs PRIVATE VTK::IOImage VTK::FiltersSources)
# Shaded pictures against the fp64 reference's shading, both modes (issue 21).
lamina_add_gl_test(TestShadedReference)
target_link_libraries(TestShadedReference PRIVATE VTK::IOImage)
