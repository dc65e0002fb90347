#!/usr/bin/env bash
# The third flavour's tests (issue 25): set up (scripts/setup-osmesa.sh: VTK 9.3 with OSMesa,
# built once and cached, and Lamina against it in build-osmesa/), then its CPU tests and every
# GL test through vtkOSOpenGLRenderWindow (the `osmesa` label). Extra arguments go to ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup-osmesa.sh"
ctest --test-dir "${LAMINA_OSMESA_BUILD_DIR:-$root/build-osmesa}" --output-on-failure -j 2 "$@"
