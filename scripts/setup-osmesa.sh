#!/usr/bin/env bash
# The third flavour's set-up: VTK 9.3 (Debian 13's, from its own source package) built with
# OSMesa and no X, and Lamina built against it (issue 25).
#
# Debian 12's VTK 9.1 cannot give OSMesa (it is built for X, and its glvnd dispatch ignores an
# OSMesa context), so VTK 9.3 is built here:
#   1. the sources: vtk9 9.3.0+dfsg1 and glew 2.2.0 from Debian trixie's source index, read
#      through a private apt list (the system's apt sources and lists are left as they are),
#      each tarball checked against the SHA-256 the .dsc gives, and Debian's own patch series
#      for VTK applied as its package build applies it;
#   2. OSMesa: Debian 12's libosmesa6 and libosmesa6-dev (and the libglapi-mesa of the same
#      version, which libOSMesa needs) unpacked with dpkg -x into a private prefix, so that the
#      system's Mesa (the EGL and X flavours' llvmpipe, whose pictures the baselines hold) is not
#      upgraded by installing them;
#   3. GLEW for OSMesa (`make SYSTEM=linux-osmesa`): Debian's libGLEW is built for GLX, and
#      against it VTK 9.3's vtkOSOpenGLRenderWindow stops with "Missing GL version";
#   4. the smallest VTK 9.3 that serves Lamina, its tests and its examples (OSMesa on, X off,
#      the +dfsg tarball's removed libraries from Debian's -dev packages), installed into
#      $LAMINA_CACHE (default ~/.cache/lamina) under a folder keyed by the tarball's checksum and
#      the configure options: a second run finds it complete and builds nothing;
#   5. Lamina against that VTK, into LAMINA_OSMESA_BUILD_DIR (default build-osmesa/).
# Prints the VTK build's time when it builds one. Needs what scripts/setup.sh installs (Debian's
# -dev packages of VTK 9.1's third-party libraries, cmake, ninja).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache="${LAMINA_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/lamina}"
os_build="${LAMINA_OSMESA_BUILD_DIR:-$root/build-osmesa}"
jobs="${LAMINA_JOBS:-$(nproc)}"
vtk_version=9.3.0+dfsg1-4
glew_version=2.2.0-4
arch_dir=/usr/lib/x86_64-linux-gnu
log() { echo "setup-osmesa: $*"; }
die() {
  echo "setup-osmesa: $*" >&2
  exit 1
}

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

# 1. The sources, through a private apt list of trixie's source index (signed by Debian's
#    archive keys, which Debian 12's keyring holds).
apt_dir="$cache/apt-trixie"
src="$cache/src"
mkdir -p "$apt_dir/lists/partial" "$src"
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian trixie main" \
  >"$apt_dir/sources.list"
apt_opts=(-o "Dir::Etc::SourceList=$apt_dir/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
  -o "Dir::State::Lists=$apt_dir/lists" -o "APT::Get::List-Cleanup=0")
# apt's downloads into folders its _apt user cannot enter: as the caller (apt warns otherwise).
apt_as_caller=(-o "APT::Sandbox::User=$(id -un)")
# The tarball of `package` at `version` whose name matches `kind` (\.orig\.tar: the upstream
# sources; \.debian\.tar: Debian's patches), checked against the .dsc's SHA-256; prints its path.
fetch_source() {
  local package=$1 version=$2 kind=${3:-'\.orig\.tar'} dsc tarball sum
  dsc="$src/${package}_${version}.dsc"
  if [ ! -f "$dsc" ]; then
    if ! ls "$apt_dir"/lists/*trixie*Sources* >/dev/null 2>&1; then
      apt-get "${apt_opts[@]}" "${apt_as_caller[@]}" update -qq >/dev/null ||
        die "apt could not read trixie's source index"
    fi
    (cd "$src" && apt-get "${apt_opts[@]}" "${apt_as_caller[@]}" source --download-only -qq \
      "$package=$version" >/dev/null) ||
      [ -f "$dsc" ] || die "apt could not fetch the source of $package $version"
  fi
  # The tarball's line in the .dsc's Checksums-Sha256 section.
  read -r sum _ tarball < <(sed -n '/^Checksums-Sha256:/,/^[A-Z]/p' "$dsc" | grep "$kind" | head -n 1)
  [ -n "${tarball:-}" ] || die "$dsc names no tarball matching $kind"
  [ -f "$src/$tarball" ] || die "$src/$tarball is missing (apt fetched the .dsc only)"
  echo "$sum  $src/$tarball" | sha256sum --check --quiet - >&2 ||
    die "$src/$tarball does not match the SHA-256 in $dsc"
  echo "$src/$tarball"
}
vtk_tarball="$(fetch_source vtk9 "$vtk_version")"
# Debian's patch series for it (among them the fix for Debian 12's expat, which since its
# security update refuses the raw appended data of VTK's own XML files: bugs.debian.org/1064762).
vtk_debian_tarball="$(fetch_source vtk9 "$vtk_version" '\.debian\.tar')"
glew_tarball="$(fetch_source glew "$glew_version")"

# 2. OSMesa, unpacked privately (the candidate version of Debian 12's Mesa).
mesa_version="$(apt-cache policy libosmesa6 | awk '/Candidate:/ { print $2 }')"
[ -n "$mesa_version" ] && [ "$mesa_version" != "(none)" ] || {
  "${sudo_cmd[@]}" apt-get update -qq
  mesa_version="$(apt-cache policy libosmesa6 | awk '/Candidate:/ { print $2 }')"
}
mesa="$cache/osmesa-$mesa_version"
if [ ! -f "$mesa/.lamina-unpacked" ]; then
  log "unpacking OSMesa $mesa_version into $mesa"
  rm -rf "$mesa"
  mkdir -p "$mesa/debs"
  (cd "$mesa/debs" &&
    apt-get "${apt_as_caller[@]}" download -qq "libosmesa6=$mesa_version" \
      "libosmesa6-dev=$mesa_version" "libglapi-mesa=$mesa_version")
  for deb in "$mesa"/debs/*.deb; do
    dpkg -x "$deb" "$mesa"
  done
  touch "$mesa/.lamina-unpacked"
fi
osmesa_lib="$mesa$arch_dir/libOSMesa.so"
[ -e "$osmesa_lib" ] && [ -f "$mesa/usr/include/GL/osmesa.h" ] || die "OSMesa's files are missing in $mesa"

# 3. GLEW for OSMesa.
glew="$cache/glew-osmesa-$glew_version"
if [ ! -f "$glew/.lamina-built" ]; then
  log "building GLEW $glew_version for OSMesa"
  rm -rf "$glew"
  mkdir -p "$glew/src"
  tar -xJf "$glew_tarball" -C "$glew/src" --strip-components=1
  make -C "$glew/src" -j "$jobs" SYSTEM=linux-osmesa glew.lib.shared \
    INCLUDE="-Iinclude -I$mesa/usr/include" LDFLAGS.EXTRA="-L$mesa$arch_dir" \
    >"$glew/build.log" 2>&1 || die "GLEW's build failed (see $glew/build.log)"
  mkdir -p "$glew/lib"
  cp -a "$glew"/src/lib/libGLEW.so* "$glew/lib/"
  touch "$glew/.lamina-built"
fi
glew_lib="$glew/lib/libGLEW.so"
[ -e "$glew_lib" ] || die "GLEW's library is missing in $glew"

# 4. VTK 9.3: the modules Lamina's module, tests, examples and benchmark ask for
#    (cmake/LaminaFlavour.cmake) and what they need; the removed third-party libraries external.
vtk_modules=(CommonCore CommonDataModel CommonExecutionModel CommonMath CommonMisc
  CommonTransforms RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2
  ImagingCore IOImage IOXML IOXMLParser IOLegacy ImagingSources FiltersCore FiltersGeneral
  FiltersSources ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2
  RenderingFreeType InteractionStyle)
external=(zlib png jpeg tiff expat freetype lz4 lzma doubleconversion utf8 eigen glew)
vtk_options=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DVTK_BUILD_TESTING=OFF
  -DVTK_BUILD_EXAMPLES=OFF -DVTK_BUILD_DOCUMENTATION=OFF -DVTK_WRAP_PYTHON=OFF
  -DVTK_ENABLE_WRAPPING=OFF -DVTK_BUILD_ALL_MODULES=OFF -DVTK_ENABLE_REMOTE_MODULES=OFF
  -DVTK_GROUP_ENABLE_Imaging=DONT_WANT -DVTK_GROUP_ENABLE_MPI=DONT_WANT
  -DVTK_GROUP_ENABLE_Qt=DONT_WANT -DVTK_GROUP_ENABLE_Rendering=DONT_WANT
  -DVTK_GROUP_ENABLE_StandAlone=DONT_WANT -DVTK_GROUP_ENABLE_Views=DONT_WANT
  -DVTK_SMP_IMPLEMENTATION_TYPE=Sequential
  -DVTK_USE_X=OFF -DVTK_OPENGL_HAS_OSMESA=ON -DVTK_OPENGL_HAS_EGL=OFF
  -DVTK_DEFAULT_RENDER_WINDOW_OFFSCREEN=ON)
for m in "${vtk_modules[@]}"; do vtk_options+=("-DVTK_MODULE_ENABLE_VTK_$m=YES"); done
for e in "${external[@]}"; do vtk_options+=("-DVTK_MODULE_USE_EXTERNAL_VTK_$e=ON"); done
key="$(printf '%s\n' "$(sha256sum "$vtk_tarball" | cut -d' ' -f1)" \
  "$(sha256sum "$vtk_debian_tarball" | cut -d' ' -f1)" "$mesa_version" "$glew_version" \
  "${vtk_options[@]}" | sha256sum | cut -c1-12)"
vtk_prefix="$cache/vtk-9.3.0-osmesa-$key"
if [ ! -f "$vtk_prefix/.lamina-complete" ]; then
  log "building VTK 9.3 with OSMesa into $vtk_prefix (about 40 minutes on 2 cores)"
  work="$cache/vtk-build-$key"
  rm -rf "$work" "$vtk_prefix"
  mkdir -p "$work"
  tar -xJf "$vtk_tarball" -C "$work"
  # Debian's patches, in its series' order, as its own package build applies them.
  mkdir -p "$work/debian-src"
  tar -xJf "$vtk_debian_tarball" -C "$work/debian-src"
  while read -r patch_name _; do
    case "$patch_name" in '' | '#'*) continue ;; esac
    patch -d "$work/VTK-9.3.0" -p1 -s <"$work/debian-src/debian/patches/$patch_name" ||
      die "Debian's patch $patch_name does not apply"
  done <"$work/debian-src/debian/patches/series"
  t0=$(date +%s)
  cmake -S "$work/VTK-9.3.0" -B "$work/build" -G Ninja -Wno-dev \
    -DCMAKE_INSTALL_PREFIX="$vtk_prefix" "${vtk_options[@]}" \
    -DOSMESA_INCLUDE_DIR="$mesa/usr/include" -DOSMESA_LIBRARY="$osmesa_lib" \
    -DGLEW_INCLUDE_DIR="$glew/src/include" -DGLEW_LIBRARY="$glew_lib" \
    -DCMAKE_INSTALL_RPATH="$vtk_prefix/lib;$glew/lib;$mesa$arch_dir" >"$work/configure.log" ||
    die "VTK's configure failed (see $work/configure.log)"
  cmake --build "$work/build" -j "$jobs" >"$work/build.log" 2>&1 ||
    die "VTK's build failed (see $work/build.log)"
  cmake --install "$work/build" >/dev/null
  log "VTK 9.3 built in $(($(date +%s) - t0)) s"
  # The build's step times, kept for measuring what the build spends its time on.
  cp "$work/build/.ninja_log" "$vtk_prefix/lamina-vtk-build.ninja_log"
  rm -rf "$work"
  touch "$vtk_prefix/.lamina-complete"
fi
vtk_dir="$(dirname "$(find "$vtk_prefix" -name vtk-config.cmake -print -quit)")"

# 5. Lamina against it.
if [ ! -f "$os_build/build.ninja" ]; then
  cmake -S "$root" -B "$os_build" -G Ninja -DCMAKE_BUILD_TYPE="${LAMINA_BUILD_TYPE:-Release}" \
    -DLAMINA_OSMESA=ON -DVTK_DIR="$vtk_dir" -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DOSMESA_INCLUDE_DIR="$mesa/usr/include" -DOSMESA_LIBRARY="$osmesa_lib" \
    -DGLEW_INCLUDE_DIR="$glew/src/include" -DGLEW_LIBRARY="$glew_lib" \
    -DLAMINA_OSMESA_LIBRARY_PATH="$mesa$arch_dir:$glew/lib"
fi
cmake --build "$os_build" -j "$jobs"
