#!/usr/bin/env bash
# The project's main job (README): build the three FMUs into dist/, set up the
# Python harness in .venv, co-simulate the plant with both controllers over
# the whole WLTC class 3b, print the comparison table with the paper's
# figures and write results/ (CSV, metrics.json, plots/*.png).
# Arguments are passed on to `dht-harness compare` (see --help).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

VENV="${DHT_VENV:-.venv}"
PY="${PYTHON_BOOTSTRAP:-python3}"

echo "==> packaging the release FMUs into dist/"
cargo run --release -p packaging

if [[ ! -x "$VENV/bin/dht-harness" ]]; then
    echo "==> setting up the Python harness in $VENV"
    [[ -x "$VENV/bin/python" ]] || "$PY" -m venv "$VENV"
    "$VENV/bin/python" -m pip install --disable-pip-version-check --quiet -e 'python-harness[test]'
fi

echo "==> WLTC class 3b: baseline vs coordinated"
exec "$VENV/bin/dht-harness" compare "$@"
