#!/usr/bin/env bash
# Runs the calibration of README.md ("Studies and calibration") and writes its figure:
#   1. dht-harness study studies/baseline-front.toml --out results/baseline-front
#      (the baseline's crank pressure x lock rate on the calibration's scenarios);
#   2. dht-harness calibrate studies/calibrate.toml --out results/calibrate
#      --compare-front results/baseline-front/results.csv (NSGA-II, the chosen point, held out);
#   3. dht-harness front ...: the baseline's non-dominated points against the calibration front
#      (results/calibrate/front-comparison.md);
#   4. results/calibrate/front.png to docs/img/calibration_front.png.
# Needs dist/ (cargo run --release -p packaging) and, for the native engine, target/release/dht-master
# (cargo build --release -p dht-master). Arguments go to both dht-harness commands (e.g. --workers 2).
# Review the diff and commit.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/setup-venv.sh
h() { "$PYTHON" -m dht_harness "$@"; }

h study studies/baseline-front.toml --out results/baseline-front "$@"
h calibrate studies/calibrate.toml --out results/calibrate --compare-front results/baseline-front/results.csv "$@"
h front results/baseline-front/results.csv --calibration results/calibrate/front.csv \
    | tee results/calibrate/front-comparison.md
mkdir -p docs/img
cp results/calibrate/front.png docs/img/calibration_front.png
