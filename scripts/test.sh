#!/usr/bin/env bash
# Set up (scripts/setup.sh), then run every test: CPU tests, GL tests through both headless
# routes (EGL with no DISPLAY, and Xvfb), and the installed-package consumer test.
# Extra arguments go to ctest (e.g. -L cpu, -R Reference).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
ctest --test-dir "${LAMINA_BUILD_DIR:-$root/build}" --output-on-failure -j 2 "$@"
