#!/usr/bin/env bash
# The project's main job (README): build the three FMUs into dist/, set up the
# Python harness in .venv, co-simulate the plant with both controllers over
# the whole WLTC class 3b, print the tables (both controllers side by side and
# the paper's figures), write results/ (summary.md, metrics.json, a CSV per
# controller every 0.1 s, the report figures, the FMU logs) and
# dist/DhtSystem.ssp. Arguments are passed on to `dht-harness compare` (see
# its --help), for example --plant-params ideal (the README's tables).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

echo "==> packaging the release FMUs into dist/"
cargo run --release -p packaging

source scripts/setup-venv.sh

echo "==> WLTC class 3b: baseline vs coordinated"
"$PYTHON" -m dht_harness compare "$@"

echo "==> dist/DhtSystem.ssp: plant + coordinated controller + drive cycle for fmpy.ssp.simulate_ssp"
"$PYTHON" -m dht_harness -q ssp
