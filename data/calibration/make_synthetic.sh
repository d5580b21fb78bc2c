#!/usr/bin/env bash
# Regenerates the SYNTHETIC calibration data sets in this folder from known
# parameters plus noise (each file's '#' header repeats the true values and
# the command). None of these files is a measurement.
# Run from the repository root:
#   data/calibration/make_synthetic.sh                       # uses build/bin/fiberdem calibrate
#   CAL="build-calib/bin/fiberdem-calibrate" data/calibration/make_synthetic.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
read -r -a CAL <<< "${CAL:-build/bin/fiberdem calibrate}"
D=data/calibration
# Paper Section 4 / Fig. 5: two crossed 20 mm rubber cords (r = 10 mm), E = 6.35 MPa, nu = 0.3.
CORD=(--radius 0.01 --youngs 6.35e6 --poisson 0.3 --max-overlap 3e-3 --points 30)
"${CAL[@]}" synth kappa --kappa 2.5 "${CORD[@]}" --noise 0.05 --seed 1 \
  --out $D/kappa_crossed_90deg_synthetic.csv
"${CAL[@]}" synth kappa --kappa 2.5 "${CORD[@]}" --angle 45 --noise 0.05 --seed 2 \
  --out $D/kappa_skewed_45deg_synthetic.csv
"${CAL[@]}" synth kappa --kappa 2.5 "${CORD[@]}" --noise 0.05 --seed 3 --outliers 0.1 \
  --outlier-factor 3 --no-std --out $D/kappa_crossed_outliers_synthetic.csv
# Eq. 16 curve (no kappa): lets `calibrate kappa --fit-modulus` separate kappa and E_c.
"${CAL[@]}" synth kappa --sphere "${CORD[@]}" --noise 0.05 --seed 4 \
  --out $D/hertz_hemispheres_synthetic.csv
# End-to-end impacts of two Table 1 fiber elements (defaults), beta_c = 0.016.
"${CAL[@]}" synth damping --beta 0.016 --speed-min 0.05 --speed-max 1.0 --points 20 \
  --noise 0.002 --seed 5 --out $D/restitution_synthetic.csv
# Cantilever ring-down from the fiberdem simulator (Table 1 fiber, 11 nodes, dt = half the
# critical estimate), beta_b = 0.0335, 20 first-mode periods. Takes about 1 s.
"${CAL[@]}" synth bond-damping --beta 0.0335 --tip-speed 0.05 --periods 20 --points 400 \
  --noise 2e-6 --seed 6 --out $D/ring_down_synthetic.csv
