#!/usr/bin/env bash
# The main job of tpsmooth on bundled examples; run by `make demo`.
# Until the smoothers land (issues 3 and 5) the main job is reading a CAM
# program, reporting its passes, and writing it back out in every format.
set -euo pipefail
TPSMOOTH=${1:-build/bin/tpsmooth}
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=${DEMO_OUT:-build/demo}
mkdir -p "$OUT"

echo "== tpsmooth info examples/programs/01_contour_2d.ngc"
"$TPSMOOTH" info "$HERE/programs/01_contour_2d.ngc"
echo
echo "== tpsmooth convert: G-code -> JSON, DXF, CSV, and back to G-code (LinuxCNC G5)"
"$TPSMOOTH" convert "$HERE/programs/01_contour_2d.ngc" "$OUT/contour.json"
"$TPSMOOTH" convert "$HERE/programs/01_contour_2d.ngc" "$OUT/contour.dxf"
"$TPSMOOTH" convert "$HERE/programs/01_contour_2d.ngc" "$OUT/contour.csv"
"$TPSMOOTH" convert "$OUT/contour.json" "$OUT/contour-g5.ngc"
echo
echo "== tpsmooth eval (first 4 of 11 samples)"
"$TPSMOOTH" eval "$OUT/contour.json" --samples 11 | head -5
echo
echo "Demo output is in $OUT/"
