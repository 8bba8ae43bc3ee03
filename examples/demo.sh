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
echo "   of the programmed G1 polyline, judged by a model of LinuxCNC 2.9's planner (written as G1)"
"$TPSMOOTH" smooth "$HERE/programs/04_noisy_contour_2d.ngc" -o "$OUT/04_noisy_contour_2d-smoothed.ngc" \
    --tolerance 0.05 | tee "$OUT/04_noisy_contour_2d.txt"
echo "-> at its F1800 the feed, not the path, sets the time; the same contour at F24000:"
sed 's/F1800/F24000/' "$HERE/programs/04_noisy_contour_2d.ngc" > "$OUT/04_noisy_contour_2d-f24000.ngc"
"$TPSMOOTH" smooth "$OUT/04_noisy_contour_2d-f24000.ngc" -o "$OUT/04_noisy_contour_2d-f24000-smoothed.ngc" \
    --tolerance 0.05 | tee "$OUT/04_noisy_contour_2d-f24000.txt"
saved=$(grep -E '^program on LinuxCNC' "$OUT/04_noisy_contour_2d-f24000.txt" | sed -E 's/.*\(saved ([^)]*)\).*/\1/')
echo "-> machining time saved on LinuxCNC at F24000: $saved"
echo
echo "== tpsmooth bench: the paper's experiment on the five test cases (Tables 1 and 2)"
"$TPSMOOTH" bench --json "$OUT/bench.json"
echo
echo "Demo output is in $OUT/"
