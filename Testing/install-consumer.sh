#!/usr/bin/env bash
# The installed package, consumed from outside: install the build tree into a fresh prefix,
# configure and build Examples/Embedding against it alone, run the program headless (EGL, no
# DISPLAY) and check it wrote its image.
#   install-consumer.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" source="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
test -f "$work/prefix/lib/cmake/Lamina/LaminaConfig.cmake"
cmake -S "$source/Examples/Embedding" -B "$work/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release
cmake --build "$work/build"
env -u DISPLAY LAMINA_WINDOW=egl "$work/build/lamina-embedding" "$work/embedding.png"
test -s "$work/embedding.png"
echo "install consumer: OK"
