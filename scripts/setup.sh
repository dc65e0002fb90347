#!/usr/bin/env bash
# Lamina's set-up from nothing: installs the Debian packages the project needs (only those
# missing), then configures and builds into build/. Idempotent; a second run only re-checks
# packages (a few dpkg queries) and lets ninja find nothing to do.
#   LAMINA_BUILD_DIR  build folder (default: build, beside this script's parent)
#   LAMINA_BUILD_TYPE CMake build type (default: Release)
#   LAMINA_SETUP_BUILD 0: install the packages only (the sanitizer and fuzz scripts' use)
#   LAMINA_PARAVIEW   0: skip the ParaView plugin flavour (scripts/setup-paraview.sh, which
#                     unpacks ParaView 5.11 into a private prefix and builds build-paraview/)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAMINA_BUILD_DIR:-$root/build}"

packages=(
  # toolchain
  cmake ninja-build g++ pkg-config libgtest-dev
  # the fuzz harness: clang with libFuzzer and the sanitizer runtimes
  clang
  # VTK 9.1 (Debian's build is for X; it exports VTK::mpi, so MPI comes with it)
  libvtk9-dev
  # headless OpenGL: Mesa's llvmpipe through EGL, and an X server for the X route
  libegl-dev libegl-mesa0 libgl1-mesa-dri libx11-dev xvfb xauth
  # images, JSON, and a real MRI volume for tests and the benchmark
  libopenimageio-dev nlohmann-json3-dev mricron-data
  # the Python package: VTK's Python (python3-vtk9 comes with libvtk9-dev) and Python's headers
  python3-dev python3-vtk9
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

if [ "${LAMINA_SETUP_BUILD:-1}" = 0 ]; then
  exit 0
fi
if [ ! -f "$build/build.ninja" ]; then
  # Debian's python3, whose dist-packages hold VTK's vtkmodules (a pyenv python3 may come first
  # on PATH and has no VTK).
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${LAMINA_BUILD_TYPE:-Release}" \
    -DPython3_EXECUTABLE=/usr/bin/python3
fi
cmake --build "$build" -j "$(nproc)"
if [ "${LAMINA_PARAVIEW:-1}" != 0 ]; then
  "$root/scripts/setup-paraview.sh"
fi
