#!/usr/bin/env bash
# The project's test command (README and .ci/run call this script):
#   1. build the release cdylibs and package dist/*.fmu,
#   2. check the committed modelDescription/ copies against the code,
#   3. run every Rust test of the workspace in release mode,
#   4. run the Python tests (FMPy validation and co-simulation of dist/*.fmu).
# Python: $PYTHON if set, else .venv-ci/bin/python or .venv/bin/python at the
# repository root, else python3 (it needs fmpy, numpy and pytest).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [[ -z "${PYTHON:-}" ]]; then
    for candidate in .venv-ci/bin/python .venv/bin/python; do
        if [[ -x "$candidate" ]]; then PYTHON="$candidate"; break; fi
    done
fi
PYTHON="${PYTHON:-python3}"

step() { printf '\n==> %s\n' "$*"; }

step "packaging the release FMUs into dist/"
cargo run --release -p packaging

step "checking modelDescription/ against the code"
cargo run --release -p packaging -- --check

step "cargo test --workspace --release"
cargo test --workspace --release

step "pytest python-harness/tests ($PYTHON)"
DHT_REQUIRE_FMUS=1 "$PYTHON" -m pytest python-harness/tests "$@"
