#!/usr/bin/env bash
# The four cases of the seed renderer's figure, rendered with Lamina's axis-aligned mode
# (lamina-render --mapper slice2d): nearest / linear interpolation, 1 / 8 quads per voxel
# plane, on a coarse MRI (ch2bet.nii.gz shrunk 4-fold to 45 x 54 x 45, so the planes show).
# Writes docs/slice2d-{nearest,linear}-{1,8}.png (run from the repository root after
# scripts/setup.sh). Usage: Examples/Render/slice2d-figure.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-docs}"
render="${LAMINA_RENDER:-build/bin/lamina-render}"
volume=/usr/share/mricron/templates/ch2bet.nii.gz
mkdir -p "$out"
for interpolation in nearest linear; do
  for spv in 1 8; do
    "$render" --mapper slice2d --size 256x256 --shrink 4 --zoom 1.6 --azimuth 40 \
      --elevation -60 --interpolation "$interpolation" --slices-per-voxel "$spv" \
      "$volume" -o "$out/slice2d-$interpolation-$spv.png"
    echo "$out/slice2d-$interpolation-$spv.png"
  done
done
