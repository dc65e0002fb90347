#!/usr/bin/env bash
# Proof by mutation (issue 21, item 10): in a scratch git worktree of HEAD, with one build of its
# own, introduce deliberate defects one at a time and show that the test suite fails for each.
# The unmutated baseline runs first and must pass (else the table would mean nothing). For each
# mutation: apply it (an exact-text edit that must match, and must change the file), rebuild, run
# the CPU tests and the GL tests through EGL (ctest -L cpu, -L egl; not the Xvfb duplicates, not
# the Python or ParaView ones), record the ctest names that failed, revert the file. Prints the
# table (mutation -> tests that failed) and writes it as Markdown. A mutation no test catches
# makes the script exit 1 (after the table); an unmutated baseline that fails, or a bad argument,
# exits 2; a mutation that no longer applies (the code changed), or that does not build, exits 3.
# docs/mutation-testing.md has the mutations, a run's table and what it showed.
#
#   scripts/mutation-test.sh [ID ...]   only these mutations (IDs as in the table; default all)
#   LAMINA_MUTATION_DIR   the scratch worktree (default /tmp/lamina-mutation); its build is in
#                         build/ inside it. An existing worktree of this repository is reused
#                         (moved to HEAD, its build kept: no full rebuild).
#   LAMINA_MUTATION_OUT   where the logs and the table go (default /tmp/lamina-mutation-results):
#                         table.md, baseline.log, <ID>.log (ctest's output), <ID>.failures.txt
#                         (the failing GoogleTest cases and their assertions).
#   LAMINA_MUTATION_KEEP  1: keep the worktree at the end (default: remove it)
#   LAMINA_MUTATION_NICE  niceness added to the build and the tests (default 10)
#   LAMINA_MUTATION_JOBS  ctest -j and ninja -j (default 2)
# Run it with nice on a shared machine. It takes a full build once (3-10 min on 2 shared cores;
# none when a kept worktree is reused), then 1.5-3.5 min for the baseline and for each mutation
# (a rebuild of what the edit touched, then the tests): about 45 min in all.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
wt="${LAMINA_MUTATION_DIR:-/tmp/lamina-mutation}"
out="${LAMINA_MUTATION_OUT:-/tmp/lamina-mutation-results}"
jobs="${LAMINA_MUTATION_JOBS:-2}"
nice_cmd=(nice -n "${LAMINA_MUTATION_NICE:-10}")
build="$wt/build"
start_time=$(date +%s)

log() { printf 'mutation-test: %s\n' "$*" >&2; }
die() { log "$*"; exit "${2:-3}"; }

# ---------------------------------------------------------------------------------------------
# The mutations. Each is a function m_<ID> that edits files of the worktree with `mutate`; the
# descriptions go into the table.
ids=()
declare -A what
declare -A where
add() { ids+=("$1"); what[$1]="$2"; where[$1]="$3"; }

FS=Rendering/shaders/vtkTextureSliceFS.glsl
GRAD=Rendering/shaders/vtkTextureSliceGradients.glsl
CROP=Rendering/shaders/vtkTextureSliceCropClamp.glsl
MASK=Rendering/vtkTextureSliceMask.cxx
MASKGLSL=Rendering/shaders/vtkTextureSliceMaskPieces.glsl

# mutate FILE OLD NEW [COUNT]: replace the exact text OLD (which must occur COUNT times, default
# 1) by NEW in the worktree's FILE. Fails loudly when the code no longer matches.
mutate()
{
  if ! python3 - "$wt/$1" "$2" "$3" "${4:-1}" <<'EOF'
import sys
path, old, new, count = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
with open(path) as f:
    text = f.read()
found = text.count(old)
if found != count:
    sys.exit("mutation-test: %s: expected %d occurrence(s) of %r, found %d: the code changed, "
             "update the mutation" % (path, count, old, found))
with open(path, "w") as f:
    f.write(text.replace(old, new))
EOF
  then
    die "the mutation no longer applies"
  fi
}

add M1 "Opacity-correction exponent scaled by 1.002 (correctOpacity, both modes)" "$FS"
m_M1() { mutate "$FS" 'float x = e * (a < 1e-3' 'float x = 1.002 * e * (a < 1e-3'; }

add M2a "View-aligned slices at their slab's front, not its centre (slab [d - s, d] for [d - s/2, d + s/2])" "$FS"
m_M2a()
{
  mutate "$FS" \
'  lower = max(d - 0.5 * sliceSpacing, chord.x);
  upper = d + sliceSpacing > nearLimit ? chord.y : min(d + 0.5 * sliceSpacing, chord.y);
' \
'  lower = max(d - sliceSpacing, chord.x); // MUTATION: the slab behind the slice
  upper = d + sliceSpacing > nearLimit ? chord.y : min(d, chord.y);
'
}

add M2b "Axis-aligned quads at their slab's front, not its centre (slab moved half a spacing away from the eye)" "$FS"
m_M2b()
{
  mutate "$FS" \
'  lower = max(d - 0.5 * sliceSpacing, chord.x);
  upper = min(d + 0.5 * sliceSpacing, chord.y);
' \
'  float frontShift = cosine < 0.0 ? -0.5 * sliceSpacing : 0.5 * sliceSpacing; // MUTATION
  lower = max(d - 0.5 * sliceSpacing + frontShift, chord.x);
  upper = min(d + 0.5 * sliceSpacing + frontShift, chord.y);
'
}

add M3 "Last slab of each chord dropped (the slab at the chord's exit discarded, both modes)" "$FS"
m_M3()
{
  mutate "$FS" \
'  return lower < upper;
}
' \
'  if (cosine < 0.0 ? lower <= chord.x : upper >= chord.y)
  {
    return false; // MUTATION: the slab nearest the chord exit contributes nothing
  }
  return lower < upper;
}
'
}

add M4 "Gradient sign flipped (gradientAt: g *= -0.5 * texelToValue)" "$GRAD"
m_M4() { mutate "$GRAD" '  g *= 0.5 * texelToValue;' '  g *= -0.5 * texelToValue; // MUTATION'; }

add M5a "Brick ghost layer one texel less on every side (GetBrickTexels)" Filters/vtkVolumeBrickLayout.cxx
m_M5a()
{
  mutate Filters/vtkVolumeBrickLayout.cxx 'first[a] = std::max(0, first[a] - ghost);' \
    'first[a] = std::max(0, first[a] - ghost + 1); // MUTATION'
  mutate Filters/vtkVolumeBrickLayout.cxx 'last[a] = std::min(texels - 1, last[a] + ghost);' \
    'last[a] = std::min(texels - 1, last[a] + ghost - 1); // MUTATION'
}

add M5b "Brick texture coordinates offset by one texel (view-aligned texShift per brick; every view-aligned draw, one brick or many)" Rendering/vtkTextureSliceCompositeBricks.cxx
m_M5b()
{
  mutate Rendering/vtkTextureSliceCompositeBricks.cxx \
    'brickShift[a] = static_cast<float>(((cellData ? 0.0 : 0.5) - first[a]) / brickDims[a]);' \
    'brickShift[a] = static_cast<float>(((cellData ? 0.0 : 0.5) - first[a] + 1.0) / brickDims[a]); // MUTATION'
}

add M6 "Pre-integration table indexed back/front swapped (both 2D lookups)" "$FS"
m_M6()
{
  mutate "$FS" 'texture(preIntegratedTable, vec2(sFront, v) * valueToPreTable.x' \
    'texture(preIntegratedTable, vec2(v, sFront) * valueToPreTable.x'
  mutate "$FS" 'texture(preIntegratedTable, vec2(v, sBack) * valueToPreTable.x' \
    'texture(preIntegratedTable, vec2(sBack, v) * valueToPreTable.x'
}

add M7 "MIP/MinIP sampled 6 times a slab instead of 8 (extremeSamples)" "$FS"
m_M7() { mutate "$FS" 'const int extremeSamples = 8;' 'const int extremeSamples = 6; // MUTATION'; }

add X1 "Axis-aligned per-pixel distance Δ/|d·n| replaced by Δ" "$FS"
m_X1()
{
  mutate "$FS" \
'  float segment = (upper - lower) / max(abs(cosine), 1e-6);
' \
'#ifdef LAMINA_AXIS_ALIGNED
  float segment = upper - lower; // MUTATION: not divided by |cosine|
#else
  float segment = (upper - lower) / max(abs(cosine), 1e-6);
#endif
'
}

add X2 "Early-termination threshold ignored (fixed 0.99 in the termination pass)" Rendering/shaders/vtkTextureSliceTerminateFS.glsl
m_X2()
{
  mutate Rendering/shaders/vtkTextureSliceTerminateFS.glsl \
    'if (texture(accumulation, texCoord).a < threshold)' \
    'if (texture(accumulation, texCoord).a < 0.99) // MUTATION: threshold ignored'
}

add X3 "Premultiplied colour not rescaled to the corrected opacity (overSegment ratio = 1)" "$FS"
m_X3() { mutate "$FS" '  float ratio = c.a > 1e-7 ? a / c.a : e;' '  float ratio = 1.0; // MUTATION'; }

add X4 "Isosurface crossings not refined (isoRefinements 6 -> 0: one secant step)" "$FS"
m_X4() { mutate "$FS" 'const int isoRefinements = 6;' 'const int isoRefinements = 0; // MUTATION'; }

add X5 "Gradient mirrored along the first index axis (d/di negated: a wrong direction, not only a sign)" "$GRAD"
m_X5() { mutate "$GRAD" '  g *= 0.5 * texelToValue;' '  g.x = -g.x; // MUTATION
  g *= 0.5 * texelToValue;'; }

add X6 "Extinction-table optical depth scaled by 1.002 (composite slabs of one component, both modes)" "$FS"
m_X6() { mutate "$FS" 'float x = -c.a * (segment / unitDistance);' 'float x = -1.002 * c.a * (segment / unitDistance); // MUTATION'; }

add X7 "Cropping regions indexed with x and z swapped (cropWeights reversed in the cropping variant)" "$CROP"
m_X7() { mutate "$CROP" 'int region = int(dot(index, cropWeights) + 0.5);' 'int region = int(dot(index.zyx, cropWeights) + 0.5); // MUTATION'; }

add X8 "Slice blend sampled half a slice spacing off the plane (the crossing moved along the ray)" "$FS"
m_X8() { mutate "$FS" '  tPlane = dot(slicePlaneOrigin - positionMC, slicePlaneNormal) / rate;' '  tPlane = dot(slicePlaneOrigin - positionMC, slicePlaneNormal) / rate + 0.5 * sliceSpacing; // MUTATION'; }

add X9 "Mask cells half a voxel off (the mask's texel coordinates without the nearest sample's half)" "$MASK"
m_X9() { mutate "$MASK" '    shift[a] = static_cast<float>(frame.Box[2 * a] - extent[2 * a] + (plan.CellData ? 0.0 : 0.5));' '    shift[a] = static_cast<float>(frame.Box[2 * a] - extent[2 * a]); // MUTATION'; }

add X10 "Label-map pieces composited back to front (the slab's pieces in the wrong order)" "$MASKGLSL"
m_X10() { mutate "$MASKGLSL" '    int p = cosine > 0.0 ? i : n - 1 - i; // front to back along the ray' '    int p = cosine > 0.0 ? n - 1 - i : i; // MUTATION'; }

RESOLVE=Rendering/shaders/vtkTextureSliceResolveFS.glsl
COMPOSITE=Rendering/vtkTextureSliceCompositePass.cxx
MULTITERMS=Rendering/vtkTextureSliceMultiVolumeTerms.cxx

add X11 "Several volumes in the other blend modes: only volume 0's picture resolved" "$RESOLVE"
m_X11() { mutate "$RESOLVE" '    if (i >= numberOfVolumes)' '    if (i >= 1) // MUTATION'; }

add X12 "Dependent RGBA's opacity read at s (VTK 9.1's reading over the channel's range dropped)" "$COMPOSITE"
m_X12() { mutate "$COMPOSITE" '      aShift = r[0];' '      aShift = 0.0; aScale = 1.0; // MUTATION'; }

add X13 "A label map's gradient opacity not applied (labelled pieces weighted 1)" "$MASKGLSL"
m_X13() { mutate "$MASKGLSL" '    piece *= label == 0 ? goFactor
                        :' '    piece *= label == 0 ? goFactor : 1.0 + 0.0 * // MUTATION
                        '; }

add X14 "Several volumes: the cropping of volume 0 ignored" "$MULTITERMS"
m_X14() { mutate "$MULTITERMS" '  f.Cropped = mapper->GetCropping() && f.Volumes[0]->Port == 0;' '  f.Cropped = false; // MUTATION'; }

MULTIFS=Rendering/shaders/vtkTextureSliceMultiFS.glsl

add X15 "Several volumes, axis-aligned: a stack sampled at its lower plane (no interpolation between planes)" "$MULTIFS"
m_X15() { mutate "$MULTIFS" '  return mix(near0, volumeTexel(i, vec3(coord.xy, min(p0 + 1.0, last))), pc - p0);' '  return near0; // MUTATION'; }

add X16 "Several volumes in bricks: a pixel kept by every piece that covers it (the ownership test dropped)" "$MULTIFS"
m_X16() { mutate "$MULTIFS" '  if (!ownsPixel(d))' '  if (false && !ownsPixel(d)) // MUTATION'; }

add X17 "Phong's specular: R built from |N.L| (as VTK 9.3's scene lights build it), not mirrored about N" "$GRAD"
m_X17() { mutate "$GRAD" '                                         : dot(2.0 * nDotL * n - toLight, viewer);' '                                         : dot(2.0 * abs(nDotL) * n - toLight, viewer); // MUTATION'; }

# ---------------------------------------------------------------------------------------------
selected=("$@")
if [ ${#selected[@]} -eq 0 ]; then selected=("${ids[@]}"); fi
for id in "${selected[@]}"; do
  [ -n "${what[$id]+x}" ] || die "unknown mutation $id (known: ${ids[*]})" 2
done

# The worktree of HEAD, and its build.
head=$(git -C "$root" rev-parse HEAD)
git -C "$root" worktree prune
common() { git -C "$1" rev-parse --path-format=absolute --git-common-dir 2>/dev/null || true; }
if [ -e "$wt/.git" ] && [ "$(common "$wt")" = "$(common "$root")" ]; then
  log "reusing the worktree $wt (moved to $head)"
  git -C "$wt" checkout -q --force --detach "$head"
elif [ -e "$wt" ]; then
  die "$wt exists and is not a worktree of $root: remove it or set LAMINA_MUTATION_DIR" 2
else
  git -C "$root" worktree add -q --detach "$wt" "$head"
fi
cleanup()
{
  # Whatever happens, no mutation stays in the worktree.
  git -C "$wt" checkout -q -- . 2>/dev/null || true
  if [ "${LAMINA_MUTATION_KEEP:-0}" != 1 ]; then
    git -C "$root" worktree remove --force "$wt" 2>/dev/null || true
  fi
}
trap cleanup EXIT
git -C "$wt" diff --quiet || die "the worktree $wt is not clean"

LAMINA_SETUP_BUILD=0 "$wt/scripts/setup.sh" # the packages only (a few dpkg queries when present)
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$wt" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DPython3_EXECUTABLE=/usr/bin/python3 -DLAMINA_WRAP_PYTHON=OFF >/dev/null
fi
mkdir -p "$out"

# run_suite NAME: build, then the CPU and EGL tests; sets `failed` to the failing ctest names.
run_suite()
{
  local name=$1
  if ! "${nice_cmd[@]}" cmake --build "$build" -j "$jobs" >"$out/$name.build.log" 2>&1; then
    tail -30 "$out/$name.build.log" >&2
    die "$name: the build failed (see $out/$name.build.log): a mutation must build"
  fi
  local t0=$(date +%s)
  set +e
  "${nice_cmd[@]}" ctest --test-dir "$build" -j "$jobs" -L '^(cpu|egl)$' \
    -E '^python\.|paraview|\.xvfb$' --timeout 900 --output-on-failure >"$out/$name.log" 2>&1
  local rc=$?
  set -e
  local summary
  summary=$(grep -E 'tests passed|No tests were found' "$out/$name.log" || true)
  # ctest's list after "The following tests FAILED:", e.g. "  24 - gl.TestAgainstVTK.egl (Failed)".
  failed=$(sed -n '/The following tests FAILED:/,$p' "$out/$name.log" |
    sed -nE 's/^[[:space:]]*[0-9]+ - ([^ ]+) .*/\1/p' | sort -u | paste -sd ' ' -)
  if [ $rc -ne 0 ] && [ -z "$failed" ]; then
    tail -20 "$out/$name.log" >&2
    die "$name: ctest failed (rc $rc) without naming a failed test (see $out/$name.log)"
  fi
  # For the record: each failed assertion on one line (where, what, the message's first line),
  # then the GoogleTest cases that failed.
  awk -v prefix="$wt/" '
    function flush() { if (where != "") print where " " body; where = ""; body = ""; n = 0 }
    {
      if (match($0, /[^ ]+:[0-9]+: Failure$/)) {
        flush(); where = substr($0, RSTART, RLENGTH - 9)
        if ((i = index(where, prefix)) > 0) where = substr(where, i + length(prefix))
        next
      }
      if (where != "") {
        if ($0 == "" || $0 ~ /^\[/ || n >= 2) flush()
        else { line = $0; sub(/^ +/, "", line); body = body (n ? " | " : "") line; n++; next }
      }
      if ($0 ~ /^\[  FAILED  \] [A-Za-z]/) {
        sub(/ \([0-9]+ ms\)$/, ""); if (!seen[$0]++) cases = cases $0 "\n"
      }
    }
    END { flush(); printf "%s", cases }' "$out/$name.log" >"$out/$name.failures.txt"
  log "$name: $summary ($(($(date +%s) - t0)) s of tests)${failed:+; failed: $failed}"
}

log "commit $head; worktree $wt; results in $out"
run_suite baseline
if [ -n "$failed" ]; then
  die "the unmutated baseline fails ($failed): fix that first, the table would mean nothing" 2
fi

declare -A caught
uncaught=()
for id in "${selected[@]}"; do
  t0=$(date +%s)
  log "$id: ${what[$id]}"
  "m_$id"
  if git -C "$wt" diff --quiet; then
    die "$id: the edit changed nothing"
  fi
  git -C "$wt" diff >"$out/$id.diff"
  run_suite "$id"
  git -C "$wt" checkout -q -- .
  git -C "$wt" diff --quiet || die "$id: the worktree did not revert"
  caught[$id]="$failed"
  if [ -z "$failed" ]; then uncaught+=("$id"); fi
  log "$id: $(($(date +%s) - t0)) s in all"
done
# Rebuild the clean tree so that a kept worktree's build matches its sources.
if [ "${LAMINA_MUTATION_KEEP:-0}" = 1 ]; then
  "${nice_cmd[@]}" cmake --build "$build" -j "$jobs" >/dev/null
fi

# The table: stdout (plain) and Markdown.
elapsed=$(($(date +%s) - start_time))
{
  echo "Mutation testing of commit $head ($(date -u +%Y-%m-%d), $(($elapsed / 60)) min $(($elapsed % 60)) s in all)."
  echo "Tests run per mutation: ctest -L cpu and -L egl (no Xvfb duplicates, no Python or ParaView)."
  echo
  echo "| ID | Mutation | File | Tests that failed |"
  echo "|---|---|---|---|"
  for id in "${selected[@]}"; do
    tests="${caught[$id]}"
    if [ -z "$tests" ]; then
      tests="**none: not caught**"
    else
      tests=$(printf '%s' "$tests" | sed -E 's/([^ ]+)/`\1`/g; s/ /, /g')
    fi
    echo "| $id | ${what[$id]//|/\\|} | \`${where[$id]}\` | $tests |"
  done
} >"$out/table.md"
echo
printf '%-4s  %-60s  %s\n' ID MUTATION "TESTS THAT FAILED"
for id in "${selected[@]}"; do
  printf '%-4s  %-60.60s  %s\n' "$id" "${what[$id]}" "${caught[$id]:-NONE (not caught)}"
done
echo
log "table: $out/table.md; total $elapsed s"
if [ ${#uncaught[@]} -gt 0 ]; then
  log "NOT CAUGHT by any test: ${uncaught[*]}"
  exit 1
fi
