#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: builds build-sanitize (LAMINA_SANITIZE=ON) and
# runs the CPU tests and the GL tests through EGL under them, all with leak detection; any report
# fails the run (UBSan halts on the first). LeakSanitizer's suppressions
# (Testing/Sanitizers/lsan.supp) name what is not ours and why. Extra arguments go to ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/mesa-driver.sh
. "$root/scripts/mesa-driver.sh"
LAMINA_SETUP_BUILD=0 "$root/scripts/setup.sh" # the packages only
build="${LAMINA_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
if [ ! -f "$build/build.ninja" ]; then
  # No Python wrapping: a sanitized extension module cannot load into Debian's (unsanitized)
  # python3; the Python suites run in the normal build.
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLAMINA_SANITIZE=ON \
    -DLAMINA_WRAP_PYTHON=OFF
fi
cmake --build "$build" -j "$(nproc)"
export LSAN_OPTIONS="suppressions=$root/Testing/Sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The CPU tests with leak detection. (The installed-package test builds an uninstrumented
# consumer: left to the plain run.)
ASAN_OPTIONS="detect_leaks=1:halt_on_error=1" \
  ctest --test-dir "$build" --output-on-failure -j 2 -L cpu -E "install|ImageIO" "$@"
# The image tests with the slow unwinder: LSan must see through OpenImageIO and libpng (built
# without frame pointers) to match the PNG reader's suppression.
ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:fast_unwind_on_malloc=0" \
  ctest --test-dir "$build" --output-on-failure -R "cpu.TestImageIO" "$@"
# The GL tests (EGL) with leak detection too. Mesa unloads its driver when the last context
# goes, and LSan would then see the driver's process-lifetime allocations as leaks from an
# "unknown module": the driver is preloaded (LD_PRELOAD), so it stays mapped and its globals keep
# them reachable (ASan's runtime then is not first in the library list, which it only warns of).
# The bench smoke test runs in the plain suite.
driver="$(lamina_mesa_driver)"
ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:verify_asan_link_order=0" LD_PRELOAD="$driver" \
  ctest --test-dir "$build" --output-on-failure -j 2 -L egl -E "Bench" "$@"
