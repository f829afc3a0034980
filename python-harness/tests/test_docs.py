"""The documentation: self-contained (no document cites a file outside the repository), the
generated blocks present, and the examples that can run, run."""

import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))


def markdown_files():
    try:
        out = subprocess.run(
            ["git", "-C", str(ROOT), "ls-files", "*.md"], capture_output=True, text=True, check=True
        ).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / p for p in out]


def test_no_document_cites_design_md():
    """The design notes live in docs/design.md; no document cites a design file outside the repository."""
    outside = "DESIGN" + ".md"
    offenders = [str(p.relative_to(ROOT)) for p in markdown_files() if outside in p.read_text(encoding="utf-8")]
    assert offenders == []
    assert (ROOT / "docs" / "design.md").is_file()


def test_relative_links_of_the_readmes_resolve():
    for p in [
        ROOT / "README.md",
        ROOT / "python-harness" / "README.md",
        ROOT / "docs" / "design.md",
        ROOT / "docs" / "interface.md",
        ROOT / "docs" / "results.md",
    ]:
        for target in re.findall(r"\]\(([^)#]+)\)", p.read_text(encoding="utf-8")):
            if "://" in target:
                continue
            assert (p.parent / target).exists(), f"{p.relative_to(ROOT)}: link {target} does not resolve"


@pytest.mark.parametrize(
    "readme,needle",
    [
        ("README.md", "paper baseline (Fig. 13)"),
        ("docs/results.md", "paper baseline (Fig. 13)"),
        ("python-harness/README.md", "fmpy.ssp.simulate_ssp from 0 s"),
    ],
)
def test_generated_blocks_are_filled(readme, needle):
    text = (ROOT / readme).read_text(encoding="utf-8")
    m = re.search(r"<!-- BEGIN generated: [^>]*-->\n(.*?)<!-- END generated -->", text, re.S)
    assert m, f"{readme}: no generated block"
    assert needle in m.group(1), f"{readme}: run scripts/readme-figures.sh"


def test_sensitivity_block_ranks_both_controllers():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    m = re.search(r"<!-- BEGIN generated: sensitivity [^>]*-->\n(.*?)<!-- END generated -->", text, re.S)
    assert m, "README.md: no sensitivity block (scripts/readme-figures.sh)"
    rows = [r for r in m.group(1).splitlines() if r.startswith("| Dht")]
    for ctrl in ("DhtBaselineController", "DhtCoordinatedController"):
        for metric in ("max_abs_jerk", "slip_work_J"):
            row = next((r for r in rows if r.startswith(f"| {ctrl} ") and f" {metric} " in r), None)
            assert row, f"no ranking of {metric} for {ctrl}"
            assert all(f in row for f in ("plant.m", "plant.mu_d", "plant.tau_clutch", "plant.J_e"))
    for img in ("run", "compare", "study", "calibrate"):
        assert f"docs/img/report-{img}.png" in text and (ROOT / "docs" / "img" / f"report-{img}.png").is_file()


@pytest.mark.cosim
def test_the_parameter_set_example_of_the_harness_readme_runs(tmp_path, monkeypatch):
    plant, ctrl, cycle = DIST / "DhtPlant.fmu", DIST / "DhtCoordinatedController.fmu", DIST / "DhtDriveCycle.fmu"
    if not (plant.is_file() and ctrl.is_file() and cycle.is_file()):
        if os.environ.get("DHT_REQUIRE_FMUS") == "1":
            pytest.fail(f"FMUs absent from {DIST}")
        pytest.skip(f"FMUs absent from {DIST}")
    from dht_harness import ssp

    (tmp_path / "dist").mkdir()
    ssp.write_ssp(str(plant), str(ctrl), str(tmp_path / "dist" / "DhtSystem.ssp"), cycle_fmu=str(cycle))
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "wltc_class3b.csv").write_bytes((ROOT / "data" / "wltc_class3b.csv").read_bytes())
    text = (ROOT / "python-harness" / "README.md").read_text(encoding="utf-8")
    block = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "parameter_set=" in b)
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(block, "python-harness/README.md", "exec"), scope)
    res = scope["res"]
    assert len(res) >= 3000 and res["plant.v_veh"].max() > 0.5
