#!/usr/bin/env bash
# Run time against error on the default scene (VTK's wavelet, 64^3, 512^2, azimuth 30,
# elevation 20, perspective): for each mapper (slice2d, slice3d, gpu-raycast), slices (samples)
# per voxel and interpolation, the median frame time of --frames 6 (one upload frame, five
# camera-still frames) and the RMSE and max error against the fp64 reference integrator with the
# same interpolation, all in one run on one machine. Prints a Markdown table.
# Usage: scripts/benchmark.sh [SPV...]   (default: 1 8)
set -euo pipefail
cd "$(dirname "$0")/.."
render="${LAMINA_RENDER:-build/bin/lamina-render}"
[ -x "$render" ] || { echo "build first: scripts/setup.sh" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rates=("$@")
[ ${#rates[@]} -gt 0 ] || rates=(1 8)
view=(--size 512x512 --azimuth 30 --elevation 20)
field() { sed -n "s/^ *\"$1\": \([-0-9.e+]*\),\{0,1\}$/\1/p" "$2" | head -1; }
echo "machine: $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
echo
echo "| mapper | per voxel | interpolation | median frame s | GPU s | RMSE | max error |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for interpolation in nearest linear; do
  "$render" --mapper reference "${view[@]}" --interpolation "$interpolation" \
    --slices-per-voxel 4 -o "$work/ref-$interpolation.exr"
  for spv in "${rates[@]}"; do
    for mapper in slice2d slice3d gpu-raycast; do
      json="$work/$mapper-$spv-$interpolation.json"
      "$render" --mapper "$mapper" "${view[@]}" --interpolation "$interpolation" \
        --slices-per-voxel "$spv" --frames 6 --stats --compare "$work/ref-$interpolation.exr" \
        -o "$work/$mapper.exr" > "$json"
      gpu="$(field gpu_time_s "$json")"
      printf '| %s | %s | %s | %.3f | %s | %.2e | %.2e |\n' "$mapper" "$spv" "$interpolation" \
        "$(field median_frame_time_s "$json")" "${gpu:+$(printf '%.3f' "$gpu")}" \
        "$(field rmse "$json")" "$(field max_abs_error "$json")"
    done
  done
done
