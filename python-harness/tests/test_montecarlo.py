"""Robustness of the E-to-H switch at 606.85 s against plant parameter spread: the project's Monte-Carlo
(studies/montecarlo-wltc.toml: nine plant factors, the same draws for both controllers, the controllers at
their nominal calibration) with its first 60 draws, evaluated on the paper's window 590..620 s, run by
``dht-harness study`` on the packaged FMUs.

Requirements: the coordinated controller never stalls the engine, completes at least 97 % of the switches
(the others abort to electric drive) and in at least 97 % of the paired draws completes with a smaller max
|jerk| than the baseline's; the baseline completes without stalls. The share below the paper's vehicle
test (7.54 m/s^3) is reported. summary.md holds the same counts as results.csv.

Needs the FMUs in dist/ (skipped when absent, failed with DHT_REQUIRE_FMUS=1); about a minute on two cores.
"""

import csv
from pathlib import Path

import pytest

from dht_harness import cli

ROOT = Path(__file__).resolve().parents[2]
DRAWS = 60
MIN_FRACTION_COMPLETE = 0.97
MIN_FRACTION_BELOW_BASELINE = 0.97


@pytest.fixture(scope="module")
def study(tmp_path_factory, dist_fmus):
    """The shipped Monte-Carlo's specification with fewer draws on the paper's window; its results."""
    text = (ROOT / "studies" / "montecarlo-wltc.toml").read_text()
    for old, new in (("n = 200\n", f"n = {DRAWS}\n"), ('plant_params = "realistic"\n', None)):
        assert text.count(old) == 1, old  # the shipped spec still reads as this test expects
        if new is None:
            new = old + 'window = "590:620"\n'
        text = text.replace(old, new)
    tmp = tmp_path_factory.mktemp("mc")
    spec = tmp / "mc.toml"
    spec.write_text(text)
    out = tmp / "out"
    assert cli.main(["study", str(spec), "--out", str(out), "-q", "--dashboard-address", "127.0.0.1:0"]) == 0
    with open(out / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    return rows, (out / "summary.md").read_text()


def by_controller(rows, name):
    rs = {int(r["sample"]): r for r in rows if r["controller"] == name}
    assert sorted(rs) == list(range(1, DRAWS + 1)) and all(r["status"] == "ok" for r in rs.values())
    return rs


def jerk(r):
    return float(r["event_max_abs_jerk"]) if r["event_complete"] == "true" else None


def test_coordinated_robust_to_parameter_spread(study):
    rows, _ = study
    c, b = by_controller(rows, "DhtCoordinatedController"), by_controller(rows, "DhtBaselineController")
    # the same draws for both controllers
    assert all(c[k]["start_values_json"] == b[k]["start_values_json"] for k in c)
    stalled = [k for k, r in c.items() if int(r["engine_stalls"]) != 0]
    assert not stalled, f"the engine stalled in draws {stalled}"
    incomplete = [k for k, r in c.items() if r["event_complete"] != "true"]
    print(f"coordinated: {DRAWS - len(incomplete)} of {DRAWS} switches complete; incomplete draws {incomplete}")
    assert 1 - len(incomplete) / DRAWS >= MIN_FRACTION_COMPLETE
    below = sum(1 for k in c if jerk(c[k]) is not None and jerk(b[k]) is not None and jerk(c[k]) < jerk(b[k]))
    under_test = sum(1 for r in c.values() if jerk(r) is not None and jerk(r) < 7.54)
    print(f"coordinated: below the baseline in {below} of {DRAWS} paired draws, below 7.54 m/s^3 in {under_test}")
    assert below / DRAWS >= MIN_FRACTION_BELOW_BASELINE


def test_baseline_completes_without_stalls(study):
    rows, _ = study
    b = by_controller(rows, "DhtBaselineController")
    assert all(int(r["engine_stalls"]) == 0 and r["event_complete"] == "true" for r in b.values())


def test_summary_counts_the_rows(study):
    rows, summary = study
    for name in ("DhtCoordinatedController", "DhtBaselineController"):
        rs = by_controller(rows, name)
        done = sum(1 for r in rs.values() if r["event_complete"] == "true")
        line = next(x for x in summary.splitlines() if x.startswith(f"| {name} |"))
        assert line.split(" | ")[1:3] == [str(DRAWS), str(done)], line
