# A VTK application that uses Lamina from its installed package, as any consumer would:
#   cmake -S Examples/Embedding -B build-embedding -DCMAKE_PREFIX_PATH=/path/to/lamina/prefix
cmake_minimum_required(VERSION 3.16)
project(LaminaEmbedding LANGUAGES C CXX)

# Debian's VTK 9.1 exports VTK::mpi: find MPI before VTK (LaminaConfig.cmake does so too).
find_package(MPI COMPONENTS C)
find_package(Lamina REQUIRED)
find_package(VTK REQUIRED COMPONENTS RenderingOpenGL2 ImagingCore)

add_executable(lamina-embedding lamina-embedding.cxx)
target_link_libraries(lamina-embedding PRIVATE Lamina::VolumeSlicing
  VTK::RenderingOpenGL2 VTK::ImagingCore)
vtk_module_autoinit(TARGETS lamina-embedding MODULES VTK::RenderingOpenGL2)
