#!/usr/bin/env bash
# The ParaView plugin flavour's set-up (run by setup.sh after the standalone build).
#
# Debian's python3-paraview conflicts with python3-vtk9, which libvtk9-dev (the standalone
# flavour) needs, so apt cannot install both flavours. ParaView 5.11's three packages (paraview,
# paraview-dev, python3-paraview) are therefore downloaded and unpacked with dpkg -x into a
# private prefix, LAMINA_PARAVIEW_PREFIX (default build-paraview-prefix/ beside build/); apt
# installs only their dependencies, none of which conflicts. pvbatch then runs from that prefix
# with LD_LIBRARY_PATH and PYTHONPATH pointed into it (the tests set both). The plugin is
# configured against that prefix's ParaView_DIR and built into LAMINA_PARAVIEW_BUILD_DIR
# (default build-paraview/). Idempotent: a second run finds the prefix unpacked and ninja with
# nothing to do.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAMINA_BUILD_DIR:-$root/build}"
pv_build="${LAMINA_PARAVIEW_BUILD_DIR:-$root/build-paraview}"
prefix="${LAMINA_PARAVIEW_PREFIX:-$root/build-paraview-prefix}"
pv_packages=(paraview paraview-dev python3-paraview)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

# 1. ParaView's packages, unpacked into the prefix (once per version).
version="$(apt-cache policy paraview | awk '/Candidate:/ { print $2 }')"
if [ -z "$version" ] || [ "$version" = "(none)" ]; then
  echo "setup-paraview: apt knows no 'paraview' package (Debian 12 has 5.11)" >&2
  exit 1
fi
stamp="$prefix/.lamina-unpacked-$version"
if [ ! -f "$stamp" ]; then
  echo "setup-paraview: unpacking ParaView $version into $prefix"
  rm -rf "$prefix"
  mkdir -p "$prefix/debs"
  (cd "$prefix/debs" && apt-get download -qq "${pv_packages[@]/%/=$version}" 2>/dev/null) || {
    "${sudo_cmd[@]}" apt-get update -qq
    (cd "$prefix/debs" && apt-get download -qq "${pv_packages[@]/%/=$version}")
  }
  for deb in "$prefix"/debs/*.deb; do
    dpkg -x "$deb" "$prefix"
  done
  touch "$stamp"
fi

# 2. Their dependencies (from the packages' own Depends, first alternative, versions dropped),
#    plus mpiexec, Xvfb (Debian's ParaView renders through GLX) and numpy for the test script.
mapfile -t deps < <(for deb in "$prefix"/debs/*.deb; do dpkg-deb -f "$deb" Depends; done |
  tr ',' '\n' | sed 's/|.*//; s/(.*)//; s/:any//; s/ //g' | grep -v -x -e '' \
    -e paraview -e python3-paraview | sort -u)
deps+=(openmpi-bin xvfb xauth python3-numpy)
# apt's own simulation says what is missing (some of the names are virtual: tclsh); it fails
# when apt does not know a package yet (no apt-get update on this machine so far).
plan="$(apt-get -s install --no-install-recommends "${deps[@]}" 2>/dev/null)" || plan="Inst ?"
if grep -q '^Inst ' <<<"$plan"; then
  echo "setup-paraview: installing ParaView's dependencies"
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${deps[@]}" >/dev/null
fi

# 3. The plugin, against the prefix's ParaView (and the VTK 9.2 inside it).
pv_dir="$(dirname "$(find "$prefix/usr/lib" -name paraview-config.cmake -print -quit)")"
if [ ! -f "$pv_build/build.ninja" ]; then
  cmake -S "$root" -B "$pv_build" -G Ninja -DCMAKE_BUILD_TYPE="${LAMINA_BUILD_TYPE:-Release}" \
    -DLAMINA_PARAVIEW=ON -DParaView_DIR="$pv_dir" -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DLAMINA_STANDALONE_RENDER="$build/bin/lamina-render"
fi
cmake --build "$pv_build" -j "$(nproc)"
