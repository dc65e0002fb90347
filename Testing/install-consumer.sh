#!/usr/bin/env bash
# The installed package, consumed from outside: install the build tree into a fresh prefix,
# configure and build Examples/Embedding against it alone, run the program headless (EGL, no
# DISPLAY) and check it wrote its image; the same for the Python example against the installed
# lamina package.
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
# The Python package, when built (LAMINA_WRAP_PYTHON): the Python twin of the example, from the
# installed prefix alone (Debian's python3, the package on PYTHONPATH).
site="$work/prefix/lib/python3/dist-packages"
if [ -d "$site/lamina" ]; then
  env -u DISPLAY LAMINA_WINDOW=egl PYTHONPATH="$site" /usr/bin/python3 \
    "$source/Examples/Python/lamina_embedding.py" "$work/embedding-python.png"
  test -s "$work/embedding-python.png"
fi
echo "install consumer: OK"
