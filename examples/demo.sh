#!/usr/bin/env bash
# The main job of tpsmooth on bundled examples; run by `make demo`.
set -euo pipefail
TPSMOOTH=${1:-build/bin/tpsmooth}
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=${DEMO_OUT:-build/demo}
mkdir -p "$OUT"

echo "== tpsmooth smooth: the noisy line (test case 5) inside R = 0.25 mm, the paper's method"
"$TPSMOOTH" smooth "$HERE/cases/case5-line.json" -o "$OUT/case5-line-paper.json" --tolerance 0.25 --method paper
echo
echo "== the same with the optimizing method"
"$TPSMOOTH" smooth "$HERE/cases/case5-line.json" -o "$OUT/case5-line-optimal.json" --tolerance 0.25 --method optimal
echo
echo "== a CAM program: the noisy cam contour examples/programs/04_noisy_contour_2d.ngc inside R = 0.05 mm"
echo "   of the programmed G1 polyline (optimal method, written as LinuxCNC G5)"
"$TPSMOOTH" smooth "$HERE/programs/04_noisy_contour_2d.ngc" -o "$OUT/04_noisy_contour_2d-smoothed.ngc" \
    --tolerance 0.05 | tee "$OUT/04_noisy_contour_2d.txt"
saved=$(grep -E '^ *time ' "$OUT/04_noisy_contour_2d.txt" | tail -1 | sed -E 's/.*\(saved ([^)]*)\).*/\1/')
echo "-> machining time saved on 04_noisy_contour_2d.ngc: $saved"
echo
echo "== tpsmooth bench: the paper's experiment on the five test cases (Tables 1 and 2)"
"$TPSMOOTH" bench --json "$OUT/bench.json"
echo
echo "Demo output is in $OUT/"
