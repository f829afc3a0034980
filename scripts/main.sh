#!/usr/bin/env bash
# The project's main job (README): build the three FMUs into dist/, set up the
# Python harness in .venv, co-simulate the plant with both controllers over
# the whole WLTC class 3b, print the comparison table with the paper's
# figures and write results/ (CSV, metrics.json, plots/*.png).
# Arguments are passed on to `dht-harness compare` (see --help).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

echo "==> packaging the release FMUs into dist/"
cargo run --release -p packaging

source scripts/setup-venv.sh

echo "==> WLTC class 3b: baseline vs coordinated"
exec "$PYTHON" -m dht_harness compare "$@"
