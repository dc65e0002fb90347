# The one place where Lamina's three flavours differ.
#
#   standalone (default)      Debian's VTK 9.1 (libvtk9-dev): the module, lamina-render, the
#                             benchmark, the C++ tests and the installed package.
#   LAMINA_PARAVIEW=ON        ParaView 5.11 (found through ParaView_DIR) and the VTK 9.2 it bundles:
#                             the same module from the same vtk.module and sources, in a plugin
#                             with the vtkTextureSliceVolumeRepresentation; pvbatch tests.
#   LAMINA_OSMESA=ON          VTK 9.3 built with OSMesa and without X (found through VTK_DIR;
#                             scripts/setup-osmesa.sh builds it): the standalone flavour's module,
#                             examples and C++ tests, rendering through vtkOSOpenGLRenderWindow
#                             (the tests' `osmesa` route); no Python wrapping.
#
# The VTKs take the same vtk.module keys and the module's sources compile unchanged against
# all three, so what differs is only which packages are found and which components are asked
# for. Sets lamina_vtk_components (the components find_package(VTK) was asked for) and
# lamina_gl_routes (the window routes the GL tests run through).

# Debian's VTK 9.1 and ParaView's VTK both export VTK::mpi: MPI must be found before VTK or
# configuration fails.
find_package(MPI COMPONENTS C)

# Python wrapping (LAMINA_WRAP_PYTHON): VTK's imported Python targets link Python3::Module, which
# must be found in this (the top) directory's scope, before VTK; Python3_EXECUTABLE must be the
# interpreter the VTK's Python modules were built for (Debian's /usr/bin/python3).
set(lamina_python_vtk_components)
if (LAMINA_WRAP_PYTHON)
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(lamina_python_vtk_components WrappingPythonCore)
endif ()

# What the module itself links (vtk.module's DEPENDS and PRIVATE_DEPENDS).
set(lamina_module_vtk_components
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonMisc CommonTransforms
  RenderingCore RenderingOpenGL2 RenderingVolume ImagingCore opengl glew)

if (LAMINA_PARAVIEW)
  # Only the components the plugin needs: asking for all of ParaView would also ask for its Qt
  # client's development packages.
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingViews RemotingServerManager)
  if (NOT ParaView_VERSION VERSION_LESS 5.12)
    message(WARNING "Lamina's plugin flavour is built and tested against ParaView 5.11; found ${ParaView_VERSION}")
  endif ()
  set(lamina_vtk_components ${lamina_module_vtk_components} RenderingVolumeOpenGL2
    ${lamina_python_vtk_components})
  find_package(VTK 9.2 REQUIRED COMPONENTS ${lamina_vtk_components})
  if (NOT DEFINED PARAVIEW_PLUGIN_SUBDIR)
    set(PARAVIEW_PLUGIN_SUBDIR "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins")
  endif ()
  message(STATUS "Lamina: ParaView plugin flavour, ParaView ${ParaView_VERSION}, VTK ${VTK_VERSION}")
  set(lamina_gl_routes xvfb)
else ()
  # The examples and tests need readers, sources and the context-2D stack besides (zlib and
  # IOXMLParser: lamina-render checks compressed data and XML headers itself).
  set(lamina_vtk_components ${lamina_module_vtk_components}
    RenderingVolumeOpenGL2 IOImage IOXML IOXMLParser IOLegacy zlib ImagingSources FiltersCore
    FiltersGeneral
    FiltersSources
    ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2 RenderingFreeType
    InteractionStyle ${lamina_python_vtk_components})
  if (LAMINA_OSMESA)
    find_package(VTK 9.3 REQUIRED COMPONENTS ${lamina_vtk_components})
    # The configure header says how that VTK was built (VTK's CMake package does not).
    find_file(lamina_vtk_gl_configure vtkRenderingOpenGLConfigure.h
      PATHS "${VTK_PREFIX_PATH}/include" "${VTK_DIR}/../../../include"
      PATH_SUFFIXES vtk-${VTK_MAJOR_VERSION}.${VTK_MINOR_VERSION} NO_DEFAULT_PATH)
    if (NOT lamina_vtk_gl_configure)
      message(FATAL_ERROR "LAMINA_OSMESA: vtkRenderingOpenGLConfigure.h not found under ${VTK_PREFIX_PATH}")
    endif ()
    file(STRINGS "${lamina_vtk_gl_configure}" lamina_vtk_osmesa REGEX "^#define VTK_OPENGL_HAS_OSMESA")
    if (NOT lamina_vtk_osmesa)
      message(FATAL_ERROR "LAMINA_OSMESA: the VTK at ${VTK_DIR} was built without OSMesa")
    endif ()
    # Where the OSMesa flavour's tests find OSMesa and its GLEW (setup-osmesa.sh's private
    # prefixes; LD_LIBRARY_PATH in each osmesa test).
    set(LAMINA_OSMESA_LIBRARY_PATH "" CACHE STRING
      "Folders (colon-separated) holding libOSMesa and the GLEW built for it")
    set(lamina_gl_routes osmesa)
    message(STATUS "Lamina: VTK module flavour with OSMesa, VTK ${VTK_VERSION}")
  else ()
    find_package(VTK 9.1 REQUIRED COMPONENTS ${lamina_vtk_components})
    set(lamina_gl_routes egl xvfb)
    message(STATUS "Lamina: VTK module flavour, VTK ${VTK_VERSION}")
  endif ()
endif ()

# VTK's GPU ray caster's specular term (vtkVolumeShaderComposer.h), which Lamina's mappers and
# reference integrators take by default (vtkSpecularModelPrivate.h): Blinn-Phong's N.H in VTK
# 9.1, Phong's R.V in ParaView 5.11's VTK 9.2 and in VTK 9.3 (read in their shader source).
if (VTK_VERSION VERSION_LESS 9.2)
  set(lamina_vtk_specular_model 0)
else ()
  set(lamina_vtk_specular_model 1)
endif ()
