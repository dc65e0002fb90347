cmake_minimum_required(VERSION 3.16)
project(Lamina VERSION 0.1.0 DESCRIPTION "Texture-slicing volume rendering for VTK" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
include(CTest)

# A shared library keeps EGL, X11 and OpenImageIO private: consumers need none of them.
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(LAMINA_BUILD_EXAMPLES "Build lamina-render and the embedding example" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer for the library, the examples and the tests
# (scripts/sanitize.sh builds with it and runs the CPU and EGL tests).
option(LAMINA_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(LAMINA_FUZZ "Build the libFuzzer harness (clang; implies the sanitizers)" OFF)
if (LAMINA_FUZZ)
  if (NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LAMINA_FUZZ needs clang (CXX=clang++)")
  endif ()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(LAMINA_SANITIZE ON)
endif ()
if (LAMINA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif ()

# The flavour (the VTK 9.1 module, or the ParaView plugin against ParaView 5.11's own VTK 9.2) is
# chosen here and every difference between the two is settled in cmake/LaminaFlavour.cmake.
option(LAMINA_PARAVIEW
  "Build the ParaView plugin flavour: the same module, against ParaView 5.11's own VTK 9.2, with the Slice Volume representation"
  OFF)
option(LAMINA_OSMESA
  "Build against a VTK 9.3 built with OSMesa (scripts/setup-osmesa.sh): the module, examples and tests, rendering through vtkOSOpenGLRenderWindow"
  OFF)
if (LAMINA_OSMESA AND LAMINA_PARAVIEW)
  message(FATAL_ERROR "LAMINA_OSMESA and LAMINA_PARAVIEW are two flavours: choose one")
endif ()
# Python: the module wrapped by VTK's own wrapper as the package `lamina` (Wrapping/Python); the
# OSMesa flavour's VTK is built without Python.
if (LAMINA_OSMESA)
  set(LAMINA_WRAP_PYTHON OFF CACHE BOOL "Wrap the module for the VTK's Python (import lamina)")
endif ()
option(LAMINA_WRAP_PYTHON "Wrap the module for the VTK's Python (import lamina)" ON)
include(cmake/LaminaFlavour.cmake)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
# Debian's OpenImageIOConfig.cmake names files other packages own (OpenCV headers, the
# command-line tools); its pkg-config file is clean.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LaminaOIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.2)
find_package(X11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(lamina_warning_flags -Wall -Wextra -Wnon-virtual-dtor $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)

if (LAMINA_PARAVIEW)
  # paraview_add_plugin (Module/ParaView/CMakeLists.txt) scans and builds Lamina::VolumeSlicing
  # from the same vtk.module, beside the representation's module, and wraps both for ParaView's
  # client-server layer.
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Module/ParaView/paraview.plugin"
    PROVIDES_PLUGINS  lamina_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS              ${lamina_plugins}
    TARGET               lamina_paraview_plugins
    RUNTIME_DESTINATION  "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION  "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
    PLUGINS_FILE_NAME    "lamina.plugins.xml")
  if (LAMINA_WRAP_PYTHON)
    add_subdirectory(Wrapping/Python)
  endif ()
  if (BUILD_TESTING)
    add_subdirectory(Testing/ParaView)
  endif ()
  return()
endif ()

# vtk_module_build adds a module's folder relative to the top source folder, and CMake will not
# add the root as its own subfolder: Module/vtk.module is a link to the one descriptor at the root.
vtk_module_scan(
  MODULE_FILES        "${CMAKE_CURRENT_SOURCE_DIR}/Module/vtk.module"
  REQUEST_MODULES     Lamina::VolumeSlicing
  PROVIDES_MODULES    lamina_modules
  ENABLE_TESTS        OFF)

vtk_module_build(
  MODULES             ${lamina_modules}
  INSTALL_EXPORT      Lamina
  PACKAGE             Lamina
  VERSION             "${PROJECT_VERSION}"
  SOVERSION           0
  # VTK 9.1 insists on relative destinations.
  ARCHIVE_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/lamina"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/Lamina"
  HIERARCHY_DESTINATION "${CMAKE_INSTALL_LIBDIR}/vtk/hierarchy/Lamina")

include(CMakePackageConfigHelpers)
configure_package_config_file(Module/LaminaConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/LaminaConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/Lamina")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/LaminaConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/LaminaConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/LaminaConfigVersion.cmake"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/Lamina")

if (LAMINA_WRAP_PYTHON)
  add_subdirectory(Wrapping/Python)
endif ()
if (LAMINA_BUILD_EXAMPLES)
  add_subdirectory(Examples)
endif ()
if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
# The libFuzzer harness (clang only; scripts/fuzz.sh builds and runs it).
if (LAMINA_FUZZ)
  add_subdirectory(Testing/Fuzz)
endif ()
