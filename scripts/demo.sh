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
# The defaults (README): whole-body least squares to the optimum from the previous frame, the
# published rhythm where the shoulder is underdetermined, the markers cleaned first.
SOLVE=(solve "$TRIAL" --model "$SUBJECT"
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
