#!/usr/bin/env bash
# Set up (scripts/setup.sh), then run every test of both flavours: the standalone flavour's CPU
# tests, GL tests through both headless routes (EGL with no DISPLAY, and Xvfb) and the
# installed-package consumer test; then the ParaView plugin flavour's pvbatch tests (one process
# against the standalone lamina-render, and mpiexec -n 2 / -n 3). LAMINA_PARAVIEW=0 skips the
# plugin flavour. Extra arguments go to both ctest runs (e.g. -R Reference).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
ctest --test-dir "${LAMINA_BUILD_DIR:-$root/build}" --output-on-failure -j 2 "$@"
if [ "${LAMINA_PARAVIEW:-1}" != 0 ]; then
  # The full run must find the plugin's tests; a filtered one (-R ...) may match none of them.
  no_tests=error
  if [ $# -gt 0 ]; then no_tests=ignore; fi
  ctest --test-dir "${LAMINA_PARAVIEW_BUILD_DIR:-$root/build-paraview}" --output-on-failure -j 2 \
    --no-tests="$no_tests" "$@"
fi
