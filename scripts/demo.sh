#!/usr/bin/env bash
# make demo: describe the bundled model and sample trial, solve the trial, say where the results are.
set -euo pipefail
BUILD=${1:-build}
cd "$(dirname "$0")/.."
RAMENO="$BUILD/bin/rameno"
MODEL=data/models/rameno-humanoid.x3d
TRIAL=data/trials/synthetic/ABD.tsv
OUT=out/demo-ABD

echo "== rameno info $MODEL"
"$RAMENO" info "$MODEL"
echo
echo "== rameno info $TRIAL"
"$RAMENO" info "$TRIAL"
echo
SUBJECT=data/trials/synthetic/ABD.subject.x3d
[ -f "$SUBJECT" ] || SUBJECT=$MODEL
# The recommended shoulder settings (README): one SC-AC-GH chain on the humerus markers, damped
# least squares from the previous frame, the published rhythm as a secondary task.
SOLVE=(solve "$TRIAL" --model "$SUBJECT" --markers thesis --chains data/chains/sc-ac-gh.json
       --solver dls --start previous --rhythm 0.2
       --format all --reduce-rotation 0.5 --reduce-position 0.001 -o "$OUT")
echo "== rameno ${SOLVE[*]}"
"$RAMENO" "${SOLVE[@]}"
echo
echo "== rameno view $OUT"
"$RAMENO" view "$OUT"
echo
cat <<EOF
Results are in $OUT/:
  angles.csv     joint angles, degrees (shoulder in the anatomical DOFs of docs/SHOULDER.md)
  residuals.csv  marker errors per frame, mm (OpenSim-style), iterations per chain
  summary.json   convergence, marker error, scapula realism, errors against the simulator's truth
  motion.mot     the angles for OpenSim;  motion.bvh for Blender and other animation tools
  motion.x3d / motion.wrl  the animated H-Anim humanoid (X3D / VRML97), scapula landmarks shown
  sites.csv      every model Site per frame in the trial's lab axes, metres
  view.html      open in a browser: skeleton, markers, scapula, timeline and plots
EOF
