#!/usr/bin/env bash
# Whole-WLTC co-simulation time of this checkout against a build of another
# commit, interleaved in one run (master/BENCHMARKS.md, "Against an older
# build"):
#
#   bash master/benches/against_rev.sh REV [ROUNDS]
#
# REV is built in a git worktree under ${TMPDIR:-/tmp}/dht-against-REV (its
# dht-master and its FMUs, kept for the next call); this checkout's
# dht-master and FMUs are built into target/ and a temporary folder. Each
# round runs, one after the other, `dht-master run --no-csv` of REV (its
# default plant), of this checkout with `--plant-params ideal` and with the
# default (realistic) plant, all with the coordinated controller; the
# figure is the "co-simulation wall time" dht-master prints (the stepping
# loop, without loading, initialization and evaluation). Printed: best and
# median of the rounds and their ratios to REV's.
set -euo pipefail

rev=${1:?usage: against_rev.sh REV [ROUNDS]}
rounds=${2:-7}
root=$(git rev-parse --show-toplevel)
base=${TMPDIR:-/tmp}
old="$base/dht-against-$(git -C "$root" rev-parse --short "$rev")"

if [ ! -x "$old/target/release/dht-master" ] || [ ! -f "$old/dist/DhtPlant.fmu" ]; then
    echo "building $rev in $old ..." >&2
    [ -d "$old" ] || git -C "$root" worktree add -q --detach "$old" "$rev"
    (cd "$old" && CARGO_TARGET_DIR="$old/target" cargo build --release -q -p master 2>/dev/null \
        || CARGO_TARGET_DIR="$old/target" cargo build --release -q -p dht-master)
    (cd "$old" && CARGO_TARGET_DIR="$old/target" cargo run --release -q -p packaging -- --out-dir "$old/dist" >/dev/null)
fi
new=$(mktemp -d "$base/dht-against-new.XXXXXX")
trap 'rm -rf "$new"' EXIT
echo "building this checkout ..." >&2
(cd "$root" && cargo build --release -q -p master && cargo run --release -q -p packaging -- --out-dir "$new/dist" >/dev/null)

cosim() { # binary dist extra-args...: the printed co-simulation wall time [s]
    local bin=$1 dist=$2
    shift 2
    "$bin" run --no-csv --plant "$dist/DhtPlant.fmu" --controller "$dist/DhtCoordinatedController.fmu" "$@" \
        --out "$new/out" --name run 2>&1 | sed -n 's/.*co-simulation wall time: \([0-9.]*\) s.*/\1/p'
}

echo "rounds: $rounds (load average before: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
for i in $(seq "$rounds"); do
    echo "old $(cosim "$old/target/release/dht-master" "$old/dist")"
    echo "ideal $(cosim "$root/target/release/dht-master" "$new/dist" --plant-params ideal)"
    echo "realistic $(cosim "$root/target/release/dht-master" "$new/dist")"
done | python3 -c '
import statistics, sys
t = {}
for line in sys.stdin:
    k, v = line.split()
    t.setdefault(k, []).append(float(v))
best = {k: min(v) for k, v in t.items()}
med = {k: statistics.median(v) for k, v in t.items()}
print(f"| build | best [s] | median [s] | best / {sys.argv[1]} | median / {sys.argv[1]} |")
print("| --- | ---: | ---: | ---: | ---: |")
for k, name in (("old", sys.argv[1] + " (its default plant)"), ("ideal", "this checkout, ideal preset"),
                ("realistic", "this checkout, realistic (default)")):
    rb, rm = best[k] / best["old"], med[k] / med["old"]
    print(f"| {name} | {best[k]:.3f} | {med[k]:.3f} | {rb:.2f}x | {rm:.2f}x |")
' "$rev"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg); rounds: $rounds" >&2
