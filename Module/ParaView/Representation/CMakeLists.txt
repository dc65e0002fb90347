# Lamina::SliceRepresentation: ParaView's image volume representation with Lamina's mapper.
vtk_module_add_module(Lamina::SliceRepresentation
  CLASSES vtkTextureSliceVolumeRepresentation)
vtk_module_compile_options(Lamina::SliceRepresentation PRIVATE ${lamina_warning_flags})
