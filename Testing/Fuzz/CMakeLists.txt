# The fuzz harness: the library built with -fsanitize=fuzzer-no-link,address,undefined (the root
# CMakeLists with LAMINA_FUZZ), the harness linked with libFuzzer's main.
add_executable(lamina-fuzz-volume FuzzVolume.cxx
  "${PROJECT_SOURCE_DIR}/Examples/Render/LaminaScene.cxx"
  "${PROJECT_SOURCE_DIR}/Examples/Render/LaminaVolumeChecks.cxx"
  "${PROJECT_SOURCE_DIR}/Examples/Render/LaminaVolumeHeaders.cxx"
  "${PROJECT_SOURCE_DIR}/Examples/Render/LaminaVolumeXML.cxx"
  "${PROJECT_SOURCE_DIR}/Examples/Render/LaminaVolumes.cxx")
target_include_directories(lamina-fuzz-volume PRIVATE "${PROJECT_SOURCE_DIR}/Examples/Render"
  "${PROJECT_SOURCE_DIR}/Testing/Cxx")
target_link_libraries(lamina-fuzz-volume PRIVATE Lamina::VolumeSlicing nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::IOImage VTK::IOXML VTK::IOXMLParser VTK::IOLegacy VTK::ImagingSources
  VTK::ImagingCore VTK::zlib VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume)
target_compile_options(lamina-fuzz-volume PRIVATE -fsanitize=fuzzer)
target_link_options(lamina-fuzz-volume PRIVATE -fsanitize=fuzzer)
vtk_module_autoinit(TARGETS lamina-fuzz-volume
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
