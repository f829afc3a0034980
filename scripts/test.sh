#!/usr/bin/env bash
# The project's test command (README and .ci/run call this script):
#   0. name the missing system packages (scripts/system-packages.sh; it
#      installs none, .ci/run does),
#   1. build the release cdylibs and package dist/*.fmu,
#   2. check the committed modelDescription/ copies against the code, the
#      formatting of the Rust sources (cargo fmt --all --check) and the lints
#      (cargo clippy --workspace --all-targets -- -D warnings: any finding fails),
#      and the Python harness's lints and formatting (ruff check, ruff format
#      --check on python-harness: src, tests, benchmarks; configuration in
#      python-harness/pyproject.toml; any finding fails),
#   3. run every Rust test of the workspace in release mode,
#   4. run a short valgrind memory check of the FMUs (scripts/memcheck.sh),
#   5. run the Python tests (FMPy validation and co-simulation of dist/*.fmu).
# DHT_CARGO_TEST_ARGS replaces `--workspace` in step 3 (for example
# "-p fmi-layer -p packaging" to test a few crates). Arguments go to pytest.
# Python: $PYTHON if set, else the venv of scripts/setup-venv.sh (.venv at the
# repository root, created with the harness and its test extras if missing; its
# dht_eval extension, crate eval/python, rebuilt from this checkout by setuptools-rust).
# The extension is a workspace member: steps 2 and 3 format, lint and build it
# with the rest (PyO3's extension-module feature: no libpython needed).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# the system packages the tests need (scripts/system-packages.sh); this
# script installs none: .ci/run does, elsewhere install what it names
source scripts/system-packages.sh
if ((${#DHT_MISSING_PACKAGES[@]})); then
    echo "==> warning: missing system packages: ${DHT_MISSING_PACKAGES[*]} (sudo apt-get install ${DHT_MISSING_PACKAGES[*]}); the steps that need them fail or skip, each saying why" >&2
fi
source scripts/setup-venv.sh

step() { printf '\n==> %s\n' "$*"; }

step "packaging the release FMUs into dist/"
cargo run --release -p packaging

step "checking modelDescription/ against the code"
cargo run --release -p packaging -- --check

step "cargo fmt --all --check (rustfmt.toml)"
cargo fmt --all --check

step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "ruff check and ruff format --check python-harness (python-harness/pyproject.toml)"
"$PYTHON" -m ruff check python-harness
"$PYTHON" -m ruff format --check python-harness

read -r -a cargo_test_args <<<"${DHT_CARGO_TEST_ARGS:---workspace}"
step "cargo test ${cargo_test_args[*]} --release"
cargo test "${cargo_test_args[@]}" --release

step "memory check under valgrind (short run: scripts/memcheck.sh 200)"
scripts/memcheck.sh 200

step "pytest python-harness/tests ($PYTHON)"
DHT_REQUIRE_FMUS=1 "$PYTHON" -m pytest python-harness/tests "$@"
