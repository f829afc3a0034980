#!/usr/bin/env bash
# Memory check of the five FMUs under valgrind: runs the lifecycle example
# (tests/examples/lifecycle.rs: instantiate/setup/init/step/get state/
# serialize/deserialize/reset/free cycles of DhtPassthrough, DhtPlant,
# DhtCoordinatedController, DhtBaselineController, DhtDriveCycle) under
# memcheck and fails on any definite or indirect leak and on any invalid
# access.
#
#   scripts/memcheck.sh            # CI: 200 cycles per FMU (a few minutes)
#   scripts/memcheck.sh 5000       # long run (about 25x longer)
#
# The release build has debug info (workspace profile debug = 1), which
# valgrind needs for readable stacks. valgrind: /usr/bin/valgrind here; on a
# fresh machine `apt-get install -y valgrind`. The FMUs are taken from
# dist/ (or $DHT_DIST), packaged first if missing; the pass-through FMU is
# the workspace cdylib. Suppressions (only of code that is not ours):
# scripts/valgrind.supp.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cycles="${1:-200}"
command -v valgrind >/dev/null || { echo "valgrind not found (apt-get install -y valgrind)" >&2; exit 2; }

cargo build --release -p tests --example lifecycle -p tests-passthrough-fmu
target="${CARGO_TARGET_DIR:-target}"
exe="$target/release/examples/lifecycle"
export DHT_TESTS_PASSTHROUGH_FMU_SO="$PWD/$target/release/libtests_passthrough_fmu.so"
[[ "$target" = /* ]] && export DHT_TESTS_PASSTHROUGH_FMU_SO="$target/release/libtests_passthrough_fmu.so"
# Package the FMUs once outside valgrind if they are missing.
"$exe" 1 >/dev/null

log="$(mktemp "${TMPDIR:-/tmp}/memcheck.XXXXXX.log")"
set +e
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=1 \
    --suppressions=scripts/valgrind.supp --num-callers=30 \
    --log-file="$log" "$exe" "$cycles"
status=$?
set -e
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|Invalid|uninitialised" "$log" || true
echo "valgrind log: $log"
if [[ $status -ne 0 ]]; then
    echo "memcheck FAILED (exit $status)" >&2
    exit 1
fi
echo "memcheck OK: $cycles cycles per FMU, no definite/indirect leak, no invalid access"
