#!/usr/bin/env bash
# The fuzz harness (Testing/Fuzz/FuzzVolume.cxx): builds build-fuzz with clang, libFuzzer,
# ASan and UBSan, and runs it for LAMINA_FUZZ_SECONDS (default 60) on a copy of the seed corpus
# Testing/Fuzz/corpus, through EGL. A crash, a sanitizer report or a leak fails the run and
# leaves the input in build-fuzz/artifacts/; so does a read that renders data the file does not
# hold (the harness's CheckRead).
#
# LAMINA_FUZZ_SEED=N is what CI runs: libFuzzer's seed N, at most LAMINA_FUZZ_RUNS inputs
# (default 30000), from the seed corpus alone in a fresh folder, the same start on every machine
# (not bit-reproducible: the coverage an input reaches varies a little run to run, so later
# mutations drift). Without it the run explores: a random seed, and the corpus build-fuzz/corpus
# grown by earlier runs. What a run finds goes into Testing/Fuzz/corpus with its fix, so that
# every later run replays it first.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/mesa-driver.sh
. "$root/scripts/mesa-driver.sh"
LAMINA_SETUP_BUILD=0 "$root/scripts/setup.sh" # the packages only (clang among them)
build="${LAMINA_FUZZ_BUILD_DIR:-$root/build-fuzz}"
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLAMINA_FUZZ=ON -DBUILD_TESTING=OFF -DLAMINA_BUILD_EXAMPLES=OFF -DLAMINA_WRAP_PYTHON=OFF
fi
cmake --build "$build" -j "$(nproc)" --target lamina-fuzz-volume
args=(-max_total_time="${LAMINA_FUZZ_SECONDS:-60}")
if [ -n "${LAMINA_FUZZ_SEED:-}" ]; then
  corpus="$(mktemp -d)"
  trap 'rm -rf "$corpus"' EXIT
  args+=(-seed="$LAMINA_FUZZ_SEED" -runs="${LAMINA_FUZZ_RUNS:-30000}")
else
  corpus="$build/corpus"
fi
mkdir -p "$corpus" "$build/artifacts"
cp -n "$root"/Testing/Fuzz/corpus/* "$corpus"/ 2>/dev/null || true
# Leak detection on (libFuzzer checks every input that allocated more than it freed), with
# Mesa's driver preloaded as in scripts/sanitize.sh: kept mapped, its process-lifetime
# allocations stay reachable instead of leaking from an unloaded "unknown module".
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:verify_asan_link_order=0"
export LSAN_OPTIONS="suppressions=$root/Testing/Sanitizers/lsan.supp:print_suppressions=0"
driver="$(lamina_mesa_driver)"
export LD_PRELOAD="$driver"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
env -u DISPLAY LAMINA_WINDOW=egl "$build/bin/lamina-fuzz-volume" \
  "${args[@]}" -timeout=30 -max_len=65536 -rss_limit_mb=4096 \
  -artifact_prefix="$build/artifacts/" "$corpus"
