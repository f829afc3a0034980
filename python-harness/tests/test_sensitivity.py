"""Sensitivity studies (method = "morris" / "sobol", SALib): the designs' sizes, the indices on a known
function, a Morris study of the FMUs end to end (sensitivity.csv, study.json, report.html), and bad
specifications refused with exit 2 before anything is written.
"""

import csv
import json
import math

import numpy as np
import pytest

from dht_harness import cli, study as st
from dht_harness.study import sensitivity


def spec(tmp_path, samples: str, plant: str = "", name: str = "s.toml"):
    f = tmp_path / name
    f.write_text(
        f'name = "sens"\n{plant}controllers = ["baseline", "coordinated"]\nengine = "fmpy"\n'
        '[[scenarios]]\nname = "paper-event"\nwindow = "590:620"\n' + samples
    )
    return f


FACTORS = (
    '[samples.parameters]\n"plant.m" = { min = 1750.0, max = 2050.0 }\n"plant.mu_d" = { factor = [0.9, 1.1] }\n'
    '"plant.J_e" = { min = 0.13, max = 0.18 }\n'
)


def test_design_sizes_and_ranges(tmp_path, dist_fmus):
    s = st.load(str(spec(tmp_path, '[samples]\nmethod = "morris"\nn = 5\nseed = 3\n' + FACTORS)))
    assert len(s.samples) == 5 * (3 + 1) and len(s.tasks) == 2 * 20
    assert all(1750.0 <= x["plant.m"] <= 2050.0 and 0.9 <= x["plant.mu_d"] <= 1.1 for x in s.samples)
    # Morris on a grid of 4 levels: every value one of 4
    assert len({x["plant.m"] for x in s.samples}) == 4
    s = st.load(str(spec(tmp_path, '[samples]\nmethod = "sobol"\nn = 8\n' + FACTORS)))
    assert len(s.samples) == 8 * (3 + 2)
    again = st.load(str(spec(tmp_path, '[samples]\nmethod = "sobol"\nn = 8\n' + FACTORS)))
    assert again.samples == s.samples  # seeded


def _rows(x, f, controller="c", scenario="s"):
    return [
        {"controller": controller, "scenario": scenario, "sample": i + 1, "status": "ok", **f(row)}
        for i, row in enumerate(x)
    ]


def test_indices_rank_a_known_function():
    names, ranges = ["a", "b", "c"], [(0.0, 1.0), (0.0, 1.0), (0.0, 1.0)]

    def f(r):
        # jerk: a matters most, c a little, b not at all; slip work: b only
        return {
            "event_max_abs_jerk": 10 * r[0] + 1 * r[2],
            "event_slip_work_J": 5 * r[1] ** 2,
            "event_switch_time_s": 1.0 + 0 * r[0],
        }

    opts = sensitivity.options("w", "morris", {"n": 20, "seed": 1})
    x = sensitivity.sample("morris", names, ranges, opts)
    block = sensitivity.analyze("morris", names, ranges, opts, x, _rows(x, f))
    assert block["ranking"]["c"]["max_abs_jerk"] == ["a", "c", "b"]
    assert block["ranking"]["c"]["slip_work_J"][0] == "b"
    mu = {(r["metric"], r["factor"]): r["mu_star"] for r in block["indices"]}
    assert mu["max_abs_jerk", "a"] == pytest.approx(10.0, rel=1e-6)  # linear: the effect over the range
    assert mu["max_abs_jerk", "b"] == pytest.approx(0.0, abs=1e-9)
    opts = sensitivity.options("w", "sobol", {"n": 256, "seed": 1})
    x = sensitivity.sample("sobol", names, ranges, opts)
    block = sensitivity.analyze("sobol", names, ranges, opts, x, _rows(x, f))
    st_ = {(r["metric"], r["factor"]): r["ST"] for r in block["indices"]}
    # variance shares of 10a + c: 100 / 101 and 1 / 101
    assert st_["max_abs_jerk", "a"] == pytest.approx(100 / 101, abs=0.05)
    assert st_["max_abs_jerk", "c"] == pytest.approx(1 / 101, abs=0.02)
    assert block["ranking"]["c"]["slip_work_J"][0] == "b"
    assert "switch_time_s" not in block["ranking"]["c"] and "no variance" in block["note"]


def test_failed_task_leaves_its_metric_out():
    names, ranges = ["a", "b"], [(0.0, 1.0), (0.0, 1.0)]
    opts = sensitivity.options("w", "morris", {"n": 4})
    x = sensitivity.sample("morris", names, ranges, opts)
    rows = _rows(x, lambda r: {"event_max_abs_jerk": r[0], "event_slip_work_J": r[1], "event_switch_time_s": 1.0})
    rows[3]["status"] = "failed"
    block = sensitivity.analyze("morris", names, ranges, opts, x, rows)
    assert not block["indices"] and len(block["skipped"]) == 3
    assert "1 of 12 task(s) without a value" in block["note"]


@pytest.mark.parametrize(
    "samples, message",
    [
        ('method = "sobol"\nn = 6\n', "n = 6: Sobol's base sample must be a power of two"),
        ('method = "sobol"\nn = 1\n', "n = 1: must be a whole number >= 2"),
        ('method = "morris"\nn = 0\n', "n = 0: must be a whole number >= 1"),
        ('method = "morris"\nn = 4\nlevels = 5\n', "levels = 5: Morris needs an even number"),
        ('method = "morris"\nn = 4\nrows = []\n', "unknown key"),
        ('method = "morris"\nn = 4\n[samples.parameters]\n"plant.m" = [1700.0, 1800.0]\n', "morris takes"),
    ],
)
def test_bad_sensitivity_spec_exit_2_nothing_written(tmp_path, capsys, dist_fmus, samples, message):
    params = "" if "[samples.parameters]" in samples else FACTORS
    f = spec(tmp_path, "[samples]\n" + samples + params)
    out = tmp_path / "out"
    assert cli.main(["study", str(f), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err, err
    assert not out.exists()


def test_morris_study_end_to_end(tmp_path, capsys, dist_fmus):
    f = spec(
        tmp_path,
        '[samples]\nmethod = "morris"\nn = 2\nseed = 1\n[samples.parameters]\n'
        '"plant.m" = { min = 1750.0, max = 2050.0 }\n"plant.mu_d" = { factor = [0.9, 1.1] }\n',
    )
    out = tmp_path / "out"
    assert (
        cli.main(["-q", "study", str(f), "--out", str(out), "--workers", "2", "--dashboard-address", "127.0.0.1:0"])
        == 0
    )
    with open(out / "sensitivity.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["controller", "scenario", "metric", "factor", "mu_star", "mu_star_conf", "sigma", "mu"]
    # 2 controllers x 3 metrics x 2 factors
    assert len(rows) == 12
    assert {r["controller"] for r in rows} == {"DhtBaselineController", "DhtCoordinatedController"}
    assert all(math.isfinite(float(r["mu_star"])) and float(r["mu_star"]) >= 0 for r in rows)
    doc = json.loads((out / "study.json").read_text())
    sens = doc["sensitivity"]
    assert sens["method"] == "morris" and len(sens["indices"]) == 12
    assert set(sens["ranking"]["DhtBaselineController"]["max_abs_jerk"]) == {"plant.m", "plant.mu_d"}
    # mu* from the results by hand for one factor: the trajectories of 3 samples each change one factor
    with open(out / "results.csv", newline="") as fh:
        res = [r for r in csv.DictReader(fh) if r["controller"] == "DhtBaselineController"]
    res.sort(key=lambda r: int(r["sample"]))
    effects = []
    for k in range(2):
        traj = res[3 * k : 3 * k + 3]
        for a, b in zip(traj, traj[1:]):
            if a["plant.m"] != b["plant.m"]:
                dx = (float(b["plant.m"]) - float(a["plant.m"])) / 300.0
                effects.append((float(b["event_max_abs_jerk"]) - float(a["event_max_abs_jerk"])) / dx)
    mine = next(
        r
        for r in rows
        if r["controller"] == "DhtBaselineController" and r["metric"] == "max_abs_jerk" and r["factor"] == "plant.m"
    )
    assert float(mine["mu_star"]) == pytest.approx(np.mean(np.abs(effects)), rel=1e-6)
    page = (out / "report.html").read_text()
    assert "Sensitivity (morris)" in page and "Morris mu*" in page


@pytest.mark.parametrize(
    "spec_file,method,tasks",
    [("sensitivity.toml", "morris", 2 * 20 * (4 + 1)), ("sensitivity-sobol.toml", "sobol", 2 * 16 * (4 + 2))],
)
def test_shipped_sensitivity_specs_plan_their_tasks(dist_fmus, spec_file, method, tasks):
    """studies/sensitivity.toml (Morris) and studies/sensitivity-sobol.toml (Sobol): both parse, plan the task
    count their comments state (at most 300) over the same four factors and ranges, both controllers."""
    from pathlib import Path

    studies = Path(__file__).resolve().parents[2] / "studies"
    s = st.load(str(studies / spec_file))
    assert s.method == method and len(s.tasks) == tasks <= 300
    assert len(s.controllers) == 2 and [sc.window for sc in s.scenarios] == [(590.0, 620.0)]
    morris = st.load(str(studies / "sensitivity.toml"))
    assert s.parameters == morris.parameters and len(s.parameters) == 4
    assert s.doc["samples"]["parameters"] == morris.doc["samples"]["parameters"]
    for name, (lo, hi) in {"plant.m": (1750.0, 2050.0), "plant.J_e": (0.13, 0.18)}.items():
        values = [x[name] for x in s.samples]
        assert lo <= min(values) < max(values) <= hi, name
