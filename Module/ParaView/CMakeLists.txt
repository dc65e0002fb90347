# The ParaView plugin: Lamina::VolumeSlicing from the one descriptor at the root (the same module
# and sources as the standalone flavour) and Lamina::SliceRepresentation (the representation),
# both wrapped for ParaView's client-server layer, with the server-manager XML that adds the
# "Slice Volume" representation type to image data.
paraview_add_plugin(LaminaSlicing
  VERSION            "${PROJECT_VERSION}"
  REQUIRED_ON_SERVER
  MODULES            Lamina::VolumeSlicing Lamina::SliceRepresentation
  MODULE_FILES       "${PROJECT_SOURCE_DIR}/Module/vtk.module"
                     "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML LaminaSliceVolume.xml
  # The XML's <Documentation> is the property documentation; the Qt help pages generated from
  # it would need Qt's development tools, which a pvbatch/pvserver build does not.
  XML_DOCUMENTATION  OFF)
