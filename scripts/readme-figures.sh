#!/usr/bin/env bash
# Regenerates every figure the READMEs quote from the current FMUs, so that
# none is typed by hand:
#   1. scripts/main.sh: builds dist/, runs both controllers over the whole
#      WLTC class 3b on the plant's realistic default and writes
#      results/summary.md; its whole-cycle table and the paper's table go
#      between the "BEGIN generated" / "END generated" markers of README.md,
#      and results/plots/paper_event_comparison.png and
#      DhtCoordinatedController_overview.png to docs/img/;
#   2. dht-harness ssp --check 620 --check-from 590: its table goes between
#      the markers of python-harness/README.md.
# Arguments are passed on to scripts/main.sh. Review the diff and commit.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/main.sh "$@"
source scripts/setup-venv.sh
ssp_table="$("$PYTHON" -m dht_harness -q ssp --out "${TMPDIR:-/tmp}/dht-readme-figures.ssp" \
    --check 620 --check-from 590 | sed -n '/^|/,$p')"
cp results/plots/paper_event_comparison.png results/plots/DhtCoordinatedController_overview.png docs/img/

SSP_TABLE="$ssp_table" "$PYTHON" - <<'EOF'
import os
import re

def sections(md):
    """{heading: table} of results/summary.md."""
    out = {}
    for block in re.split(r"^## ", md, flags=re.M)[1:]:
        head, _, body = block.partition("\n")
        out[head.strip()] = "\n".join(line for line in body.splitlines() if line.startswith("|"))
    return out

def splice(path, generated):
    text = open(path).read()
    pat = re.compile(r"(<!-- BEGIN generated: [^>]*-->\n).*?(<!-- END generated -->)", re.S)
    if not pat.search(text):
        raise SystemExit(f"{path}: no BEGIN/END generated markers")
    text = pat.sub(lambda m: m.group(1) + generated.strip() + "\n" + m.group(2), text, count=1)
    with open(path, "w") as fh:
        fh.write(text)
    print(f"updated {path}")

s = sections(open("results/summary.md").read())
paper = next(v for k, v in s.items() if k.startswith("The paper's"))
whole = next(v for k, v in s.items() if k.startswith("Whole cycle"))
splice("README.md", f"{paper}\n\nWhole cycle, both controllers:\n\n{whole}\n")
splice("python-harness/README.md", os.environ["SSP_TABLE"])
EOF
