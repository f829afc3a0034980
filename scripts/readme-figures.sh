#!/usr/bin/env bash
# Regenerates every figure the READMEs quote from the current FMUs, so that
# none is typed by hand:
#   1. scripts/main.sh: builds dist/, runs both controllers over the whole
#      WLTC class 3b on the plant's realistic default and writes
#      results/summary.md; the paper's table goes between the
#      "BEGIN generated" / "END generated" markers "headline" of README.md,
#      it and the whole-cycle table between the first markers of
#      docs/results.md, its whole-drive table between those of the key
#      "whole drive" there,
#      and results/plots/paper_event_comparison.png and
#      DhtCoordinatedController_overview.png to docs/img/;
#   2. dht-harness ssp --check 620 --check-from 590: its table goes between
#      the markers of python-harness/README.md;
#   3. the figure studies on dht-harness study (the packaged FMUs, native engine):
#      studies/{presets,profiles,latency,damping}.toml and the Monte-Carlo
#      studies/montecarlo-wltc.toml (400 whole-cycle runs); each study's
#      OUT/summary.md goes between the markers of the same key in
#      docs/results.md;
#   4. studies/sensitivity.toml (Morris, 200 tasks): the ranking of the
#      factors for jerk and slip work per controller goes between the
#      README's markers of the key "sensitivity";
#   5. the browser test of report.html (python-harness/tests/
#      test_report_browser.py, headless Chromium) writes its screenshots
#      docs/img/report-{run,compare,study,calibrate}.png.
# Arguments are passed on to scripts/main.sh. Review the diff and commit.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/main.sh "$@"
source scripts/setup-venv.sh
ssp_table="$("$PYTHON" -m dht_harness -q ssp --out "${TMPDIR:-/tmp}/dht-readme-figures.ssp" \
    --check 620 --check-from 590 | sed -n '/^|/,$p')"
cp results/plots/paper_event_comparison.png results/plots/DhtCoordinatedController_overview.png docs/img/

report_dir="$(mktemp -d)"
trap 'rm -rf "$report_dir"' EXIT
for study in presets profiles latency damping montecarlo-wltc; do
    "$PYTHON" -m dht_harness -q study "studies/$study.toml" --out "$report_dir/$study"
done

"$PYTHON" -m dht_harness -q study studies/sensitivity.toml --out results/sensitivity
DHT_SCREENSHOTS=docs/img DHT_REQUIRE_BROWSER=1 "$PYTHON" -m pytest -q python-harness/tests/test_report_browser.py

REPORT_DIR="$report_dir" SSP_TABLE="$ssp_table" "$PYTHON" - <<'EOF'
import os
import re

def sections(md):
    """{heading: table} of results/summary.md."""
    out = {}
    for block in re.split(r"^## ", md, flags=re.M)[1:]:
        head, _, body = block.partition("\n")
        out[head.strip()] = "\n".join(line for line in body.splitlines() if line.startswith("|"))
    return out

def splice(path, generated, key=""):
    """Replace the block between the first BEGIN marker whose text starts
    with `key` and the END marker after it."""
    text = open(path).read()
    pat = re.compile(r"(<!-- BEGIN generated: " + re.escape(key) + r"[^>]*-->\n).*?(<!-- END generated -->)", re.S)
    if not pat.search(text):
        raise SystemExit(f"{path}: no BEGIN/END generated markers for {key!r}")
    text = pat.sub(lambda m: m.group(1) + generated.strip() + "\n" + m.group(2), text, count=1)
    with open(path, "w") as fh:
        fh.write(text)
    print(f"updated {path} ({key or 'first block'})")

s = sections(open("results/summary.md").read())
paper = next(v for k, v in s.items() if k.startswith("The paper's"))
whole = next(v for k, v in s.items() if k.startswith("Whole cycle"))
# without the wall-time row: it varies from run to run, the README's table does not
whole = "\n".join(line for line in whole.splitlines() if "wall time" not in line)
splice("README.md", paper, "headline")
splice("docs/results.md", f"{paper}\n\nWhole cycle, both controllers:\n\n{whole}\n", "scripts/readme-figures.sh")
drive = next(v for k, v in s.items() if k.startswith("Whole drive"))
splice("docs/results.md", drive, "whole drive")
splice("python-harness/README.md", os.environ["SSP_TABLE"])
rd = os.environ["REPORT_DIR"]
for study in ("presets", "profiles", "latency", "damping", "montecarlo-wltc"):
    with open(os.path.join(rd, study, "summary.md")) as fh:
        splice("docs/results.md", fh.read(), study)
import json
from dht_harness.study.sensitivity import ranking_markdown
with open("results/sensitivity/study.json") as fh:
    splice("README.md", ranking_markdown(json.load(fh)["sensitivity"]), "sensitivity")
EOF
