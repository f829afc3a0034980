"""dht-harness calibrate and dht-harness front: the objectives and the choice on known points, a tiny
calibration end to end (front.csv, front.png, chosen.ssv that the FMU accepts, the held-out comparison,
a rerun from the cache), a study's front against it, and bad input (exit 2 before any task).

Needs the FMUs in dist/ (skipped when absent, failed with DHT_REQUIRE_FMUS=1), dask[distributed] and pymoo.
"""

import csv
import json
import math
import os
from pathlib import Path

import pytest

from dht_harness import cli, ssv
from dht_harness.calibrate.front import (
    OBJECTIVES,
    aggregate,
    choose,
    dominance_2d,
    front_axes,
    non_dominated,
    study_points,
    task_point,
)
from dht_harness.calibrate.spec import candidate_tasks, load as load_calibration

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))
TINY = ROOT / "studies" / "calibrate-tiny.toml"


# ----------------------------------------------------------------------------- the definitions


def test_task_point_and_aggregate():
    ev = lambda j, w, s, c=True: {"max_abs_jerk": j, "slip_work_J": w, "switch_time_s": s, "complete": c}  # noqa: E731
    assert task_point("ok", [ev(3.0, 900.0, 1.1), ev(5.0, 800.0, 1.3)]) == ([5.0, 900.0, 1.3], 0)
    assert task_point("ok", [ev(3.0, 900.0, 1.1), ev(9.0, 9.0, 9.0, False)]) == ([3.0, 900.0, 1.1], 1)
    p, bad = task_point("failed", [])
    assert bad == 1 and all(math.isnan(x) for x in p)
    assert task_point("ok", [])[1] == 1
    pts = [[float(k), 10.0 * k, 0.1 * k] for k in range(1, 21)]
    assert aggregate(pts, "worst") == [20.0, 200.0, 2.0]
    assert aggregate(pts, "p95") == pytest.approx([19.05, 190.5, 1.905])
    assert aggregate([[math.nan] * 3, [1.0, 2.0, 3.0]], "worst") == [1.0, 2.0, 3.0]


def test_front_choice_and_dominance():
    F = [[1.0, 10.0, 1.0], [2.0, 5.0, 1.0], [3.0, 3.0, 1.0], [3.0, 11.0, 2.0], [2.0, 5.0, 1.0]]
    assert non_dominated(F) == [0, 1, 2, 4]  # [3] is dominated by [0]; equal points kept
    front = [F[i] for i in (0, 1, 2)]
    assert choose(front, "utopia", [9.0, 9.0, 9.0]) == (1, "utopia")
    # the smallest jerk with slip work at most the defaults' 6 J
    assert choose(front, "jerk-within-default-slip", [9.0, 6.0, 9.0]) == (1, "jerk-within-default-slip")
    k, rule = choose(front, "jerk-within-default-slip", [9.0, 1.0, 9.0])
    assert k == 1 and rule.startswith("utopia")
    assert dominance_2d(front, [[2.5, 6.0], [0.5, 20.0], [1.0, 10.0]]) == [True, False, False]


# ----------------------------------------------------------------------------- end to end


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, dist_fmus):
    pytest.importorskip("pymoo")
    out = tmp_path_factory.mktemp("cal") / "tiny"
    assert cli.main(["calibrate", str(TINY), "--out", str(out), "-q", "--dashboard-address", "127.0.0.1:0"]) == 0
    return out


def read(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_tiny_calibration_outputs(tiny):
    doc = json.loads((tiny / "calibration.json").read_text())
    assert doc["optimizer"]["algorithm"] == "NSGA2" and doc["optimizer"]["pop_size"] == 4
    assert doc["candidates"] == 8 and doc["task_counts"]["tasks"] == 16  # 4 x 2 generations x 2 scenarios
    assert doc["provenance"]["fmus"]["controller DhtCoordinatedController"]["sha256"]
    front = read(tiny / "front.csv")
    assert len(front) == doc["front_points"] >= 1
    assert [r["chosen"] for r in front].count("true") == 1
    F = [[float(r[c]) for _, c in OBJECTIVES] for r in front]
    assert non_dominated(F) == list(range(len(F)))  # nothing on it dominated
    bounds = {v["name"]: (v["min"], v["max"]) for v in doc["variables"]}
    for r in front:
        for n, (lo, hi) in bounds.items():
            assert lo <= float(r[n]) <= hi
    chosen = next(r for r in front if r["chosen"] == "true")
    assert doc["chosen"]["values"] == {n: float(chosen[n]) for n in bounds}
    cands = read(tiny / "candidates.csv")
    assert len(cands) == 8 and {r["generation"] for r in cands} == {"1", "2"}
    assert (tiny / "front.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    held = read(tiny / "heldout.csv")
    assert [r["point"] for r in held] == ["shipped defaults", "chosen"]
    assert all(r["status"] == "ok" and r["complete"] == "1" for r in held)
    assert "first-switch+25ms" in (tiny / "heldout.md").read_text()


def test_chosen_ssv_is_accepted_by_the_fmu(tiny, tmp_path):
    from dht_harness.master import model_description

    md = model_description(str(DIST / "DhtCoordinatedController.fmu"))
    name, params, _ = ssv.read_ssv(str(tiny / "chosen.ssv"))
    values = ssv.check(str(tiny / "chosen.ssv"), params, md, "controller")
    doc = json.loads((tiny / "calibration.json").read_text())
    assert values == doc["chosen"]["values"] and name == "DhtCoordinatedController-calibrated"
    out = tmp_path / "run"
    assert (
        cli.main(
            [
                "run",
                "--window",
                "0:40",
                "--controller-params",
                str(tiny / "chosen.ssv"),
                "--out",
                str(out),
                "--no-plots",
                "--no-csv",
                "-q",
            ]
        )
        == 0
    )
    m = json.loads(next(out.glob("*.metrics.json")).read_text())
    # the run with the file gives the event of the calibration's task of these values on the nominal scenario
    cal = load_calibration(str(TINY))
    task = next(t for t in candidate_tasks(cal.study, values) if cal.study.scenarios[t.scenario].extra_cmd_delay_s == 0)
    cached = json.loads((tiny / "cache" / f"{task.key}.json").read_text())
    assert m["events"] and cached["events"]
    for k in ("t_start", "max_abs_jerk", "slip_work_J", "switch_time_s"):
        assert m["events"][0][k] == pytest.approx(cached["events"][0][k], rel=1e-9, abs=1e-9), k


def test_rerun_takes_everything_from_the_cache(tiny, capsys):
    before = (tiny / "front.csv").read_text()
    assert cli.main(["calibrate", str(TINY), "--out", str(tiny), "-q"]) == 0
    doc = json.loads((tiny / "calibration.json").read_text())
    assert doc["task_counts"]["run"] == 0 and doc["task_counts"]["cached"] == doc["task_counts"]["tasks"]
    assert (tiny / "front.csv").read_text() == before


def test_front_command_against_the_calibration(tiny, tmp_path, capsys):
    spec = tmp_path / "b.toml"
    spec.write_text(
        'controllers = ["baseline"]\n[[scenarios]]\nwindow = "0:40"\nplant_params = "realistic"\n'
        'extra_cmd_delay_s = [0.0, 0.015]\n[samples]\nmethod = "grid"\n[samples.parameters]\n'
        '"controller.p_lock_rate" = [2.0, 6.0]\n'
    )
    out = tmp_path / "study"
    assert cli.main(["study", str(spec), "--out", str(out), "-q", "--dashboard-address", "127.0.0.1:0"]) == 0
    capsys.readouterr()
    fig = tmp_path / "front.svg"
    assert (
        cli.main(["front", str(out / "results.csv"), "--calibration", str(tiny / "front.csv"), "--out", str(fig)]) == 0
    )
    text = capsys.readouterr().out
    assert "controller.p_lock_rate = 2" in text or "controller.p_lock_rate = 6" in text
    assert "non-dominated point(s) of" in text and fig.read_text().lstrip().startswith("<?xml")
    pts = study_points(str(out / "results.csv"))
    assert sorted(p[2]["controller.p_lock_rate"] for p in pts) == [2.0, 6.0]
    page = (tmp_path / "front.html").read_text()
    assert 'data-report-kind="front"' in page and "DhtBaselineController: non-dominated" in page
    assert "calibration front (front.csv)" in page
    # an unknown controller is named as such, with the ones the file has
    rc = cli.main(["front", str(out / "results.csv"), "--controller", "DhtBaseline", "--out", str(tmp_path / "x.png")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "--controller 'DhtBaseline': no such controller" in err and "DhtBaselineController" in err
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "x.html").exists()


def test_front_figure_one_series_per_controller_legend_beside_the_axes():
    compare = [[1.0, 100.0, 1.0], [2.0, 50.0, 1.0], [3.0, 60.0, 1.0], [0.5, 200.0, 1.0], [1.5, 80.0, 1.0]]
    groups = ["A", "A", "A", "B", "B"]
    for F in ([], [[0.8, 90.0, 1.1], [1.2, 70.0, 1.2]]):
        fig = front_axes(F, compare=compare, groups=groups, label="calibration front")
        ax = fig.axes[0]
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        assert texts[:4] == [
            "A: every point",
            "A: non-dominated (jerk, slip work)",
            "B: every point",
            "B: non-dominated (jerk, slip work)",
        ]
        # A's front: (1, 100) and (2, 50); (3, 60) is dominated by (2, 50)
        line = [ln for ln in ax.get_lines() if ln.get_label() == "A: non-dominated (jerk, slip work)"][0]
        assert list(line.get_xdata()) == [1.0, 2.0]
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        right = max(a.get_window_extent(r).x1 for a in fig.axes)  # the axes and the colour bar
        assert ax.get_legend().get_window_extent(r).x0 >= right - 1, "the legend overlaps the axes"
        import matplotlib.pyplot as plt

        plt.close(fig)


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "no [calibration] table"),
        (
            "[calibration]\n[calibration.variables]\nadrc_beta9 = {min = 1.0, max = 2.0}\n",
            "has no parameter 'adrc_beta9'",
        ),
        ("[calibration]\n[calibration.variables]\nadrc_a1 = {min = 0.5, max = 1.5}\n", "above the variable's max"),
        ("[calibration]\n[calibration.variables]\nadrc_beta1 = {min = 300.0, max = 100.0}\n", "must be below max"),
        (
            "[calibration]\npop_size = 0\n[calibration.variables]\nadrc_beta1 = {min = 100.0, max = 300.0}\n",
            "pop_size: 0: expected a whole number >= 2",
        ),
        (
            '[calibration]\naggregate = "mean"\n[calibration.variables]\nadrc_beta1 = {min = 100.0, max = 300.0}\n',
            "aggregate 'mean'",
        ),
        (
            "[calibration]\n[calibration.variables]\nadrc_beta1 = {min = 100.0, max = 300.0}\n"
            '[[heldout]]\nwindwo = "1"\n',
            "unknown key 'windwo'",
        ),
        ("[calibration]\npopsize = 3\n", "unknown key 'popsize'"),
    ],
)
def test_bad_calibration_spec_exit_2(tmp_path, capsys, text, message, dist_fmus):
    p = tmp_path / "c.toml"
    p.write_text('controllers = ["coordinated"]\n[[scenarios]]\nwindow = "0:40"\n' + text)
    out = tmp_path / "out"
    assert cli.main(["calibrate", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1 and message in lines[0], err
    assert not out.exists()


def test_bad_calibrate_options_exit_2(tmp_path, capsys, dist_fmus):
    two = tmp_path / "two.toml"
    two.write_text(
        'controllers = ["coordinated", "baseline"]\n[calibration]\n[calibration.variables]\n'
        "p_lock_rate = {min = 1.0, max = 5.0}\n"
    )
    for args, message in (
        ([str(two)], "tunes one controller"),
        ([str(TINY), "--compare-front", str(tmp_path / "none.csv")], "none.csv"),
        ([str(TINY), "--scheduler", "tcp://127.0.0.1:9"], "cannot reach the scheduler"),
    ):
        out = tmp_path / "out"
        assert cli.main(["calibrate", *args, "--out", str(out), "-q"]) == 2, args
        err = capsys.readouterr().err
        assert message in err and len(err.strip().splitlines()) == 1, err
        assert not (out / "front.csv").exists()
