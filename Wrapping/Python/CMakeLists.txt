# Python wrapping of Lamina::VolumeSlicing (VTK's own wrapper generator, vtk_module_wrap_python)
# as the package `lamina`, next to the `vtkmodules` of the VTK it is built against: Debian's
# python3-vtk9 in the standalone flavour, ParaView's own in the plugin flavour (pvpython and
# pvbatch). The interpreter must be the one that VTK's Python modules were built for: Debian's
# /usr/bin/python3 (scripts/setup.sh passes it; a pyenv python3 first on PATH has no VTK).
#
# Build tree: ${CMAKE_BINARY_DIR}/${LAMINA_PYTHON_SITE}/lamina (PYTHONPATH=that site folder);
# installed to ${CMAKE_INSTALL_PREFIX}/${LAMINA_PYTHON_SITE}/lamina.

# Python3 and VTK's WrappingPythonCore are found in cmake/LaminaFlavour.cmake (the top scope).
if (NOT COMMAND vtk_module_wrap_python)
  include(vtkModuleWrapPython)
endif ()
if (NOT TARGET VTK::WrapPython)
  message(FATAL_ERROR "Lamina's Python wrapping needs VTK's wrapper (VTK::WrapPython): "
    "build with -DLAMINA_WRAP_PYTHON=OFF, or against a VTK with Python")
endif ()

set(LAMINA_PYTHON_SITE "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
  "Where the lamina package goes, relative to the build folder and the install prefix")

# The plugin flavour also wraps the representation's module, so that ParaView's Python types the
# client-side object of a "Slice Volume" display as vtkTextureSliceVolumeRepresentation.
set(lamina_python_modules Lamina::VolumeSlicing)
if (LAMINA_PARAVIEW)
  list(APPEND lamina_python_modules Lamina::SliceRepresentation)
endif ()
vtk_module_wrap_python(
  MODULES             ${lamina_python_modules}
  TARGET              Lamina::Python
  WRAPPED_MODULES     lamina_python_wrapped
  PYTHON_PACKAGE      lamina
  MODULE_DESTINATION  "${LAMINA_PYTHON_SITE}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/Lamina"
  INSTALL_HEADERS     OFF
  BUILD_STATIC        OFF)
foreach (module IN LISTS lamina_python_modules)
  if (NOT module IN_LIST lamina_python_wrapped)
    message(FATAL_ERROR "vtk_module_wrap_python did not wrap ${module}")
  endif ()
endforeach ()

# The package's own file beside the wrapped module (its version filled in).
set(LAMINA_VERSION "${PROJECT_VERSION}")
set(lamina_python_init "${CMAKE_BINARY_DIR}/${LAMINA_PYTHON_SITE}/lamina/__init__.py")
configure_file(lamina/__init__.py "${lamina_python_init}" @ONLY)
install(FILES "${lamina_python_init}" DESTINATION "${LAMINA_PYTHON_SITE}/lamina" COMPONENT python)

# Where the tests find the package (and the wrapped module its library).
set(LAMINA_PYTHON_BUILD_SITE "${CMAKE_BINARY_DIR}/${LAMINA_PYTHON_SITE}" PARENT_SCOPE)
set(LAMINA_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" PARENT_SCOPE)
