#!/usr/bin/env bash
# Runs the calibration of README.md ("Studies and calibration") and writes its figure:
#   1. dht-harness study studies/baseline-front.toml --out results/baseline-front
#      (the baseline's crank pressure x lock rate on the calibration's scenarios);
#   2. dht-harness calibrate studies/calibrate.toml --out results/calibrate
#      --compare-front results/baseline-front/results.csv (NSGA-II, the chosen point, held out);
#   3. dht-harness front ...: the baseline's non-dominated points against the calibration front
#      (results/calibrate/front-comparison.md);
#   4. results/calibrate/front.png to docs/img/calibration_front.png, and the calibration's summary, the
#      held-out table and the front comparison into README.md (between the markers
#      "BEGIN generated: calibration" and the END marker after them).
# Needs dist/ (cargo run --release -p packaging) and, for the native engine, target/release/dht-master
# (cargo build --release -p master). Arguments go to both dht-harness commands (e.g. --workers 2).
# Review the diff and commit.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/setup-venv.sh
h() { "$PYTHON" -m dht_harness "$@"; }

# a fresh run each time (the README quotes its task counts and times, not a cache's)
rm -rf results/baseline-front results/calibrate && mkdir -p results/calibrate
h study studies/baseline-front.toml --out results/baseline-front "$@"
h calibrate studies/calibrate.toml --out results/calibrate --compare-front results/baseline-front/results.csv "$@" \
    | tee results/calibrate/summary.txt
h front results/baseline-front/results.csv --calibration results/calibrate/front.csv \
    | tee results/calibrate/front-comparison.md
mkdir -p docs/img
cp results/calibrate/front.png docs/img/calibration_front.png
"$PYTHON" - <<'PY'
import re

summary = [ln.strip() for ln in open("results/calibrate/summary.txt") if ln.startswith(("calibrate ", "  worst", "  chosen"))]
heldout = open("results/calibrate/heldout.md").read().strip()
front = open("results/calibrate/front-comparison.md").read().strip()
block = "```text\n" + "\n".join(summary) + "\n```\n\nHeld out:\n\n" + heldout + "\n\nThe baseline's sweep against the front:\n\n" + front
text = open("README.md").read()
pat = re.compile(r"(<!-- BEGIN generated: calibration[^>]*-->\n).*?(<!-- END generated -->)", re.S)
if not pat.search(text):
    raise SystemExit("README.md: no 'BEGIN generated: calibration' block")
open("README.md", "w").write(pat.sub(lambda m: m.group(1) + block + "\n" + m.group(2), text, count=1))
print("updated README.md (calibration)")
PY
