"""A study's summary tables (dht_harness.study.summary, OUT/summary.md): each layout on rows with known figures,
the [summary] table's refusals, and the shipped figure studies' specifications.

The layouts are checked on hand-made rows (no FMU needed); the refusals and the shipped specs need the
FMUs in dist/ (skipped when absent, failed with DHT_REQUIRE_FMUS=1).
"""

import json
from pathlib import Path
from types import SimpleNamespace as NS

import numpy as np
import pytest

from dht_harness import cli, study as st
from dht_harness.study import summary as tables

ROOT = Path(__file__).resolve().parents[2]
LABELS = ["DhtBaselineController", "DhtCoordinatedController"]


def scenario(name, delay=0.0, master="gauss-seidel", preset="realistic"):
    return NS(name=name, extra_cmd_delay_s=delay, master=master, plant_params=preset)


def row(jerk, slip, time_s, complete=True, events=None, stalls=0, status="ok"):
    """A result row as study.result_values gives it: the paper's event and every event."""
    evs = events if events is not None else [(jerk, slip, time_s, complete)]
    return {
        "status": status,
        "event": "paper",
        "event_complete": complete,
        "event_max_abs_jerk": jerk,
        "event_slip_work_J": slip,
        "event_switch_time_s": time_s,
        "engine_stalls": stalls,
        "events_json": json.dumps(
            [{"max_abs_jerk": j, "slip_work_J": w, "switch_time_s": t, "complete": c} for j, w, t, c in evs]
        ),
    }


def fake_study(scenarios, n_samples, rows_by_task):
    """A study of both controllers: tasks in the order controller, scenario, sample (as load orders them)."""
    tasks, rows = [], []
    for ci in range(2):
        for si in range(len(scenarios)):
            for k in range(n_samples):
                tasks.append(NS(controller=ci, scenario=si, sample=k))
                rows.append(rows_by_task[ci, si, k])
    study = NS(labels=LABELS, controllers=LABELS, scenarios=scenarios, samples=[{}] * n_samples, tasks=tasks)
    return study, rows


def parsed(**kw):
    return tables.parse("SPEC x", kw, 2, LABELS)


def test_columns_layout_orders_scenario_sample_controller():
    evs_b = [(10.0, 1400.0, 0.9, True), (20.0, 1500.0, 1.0, True), (30.0, 1600.0, 1.1, False)]
    rows_by = {
        (0, 0, 0): row(20.0, 1500.0, 1.0, events=evs_b),
        (0, 0, 1): row(21.0, 1501.0, 1.01),
        (1, 0, 0): row(2.0, 700.04, 1.18, events=[(1.0, 700.0, 1.1, True), (2.0, 700.04, 1.18, True)]),
        (1, 0, 1): row(3.0, 701.0, 1.2, stalls=1),
    }
    study, rows = fake_study([scenario("realistic")], 2, rows_by)
    text = tables.markdown(study, parsed(layout="columns", corner="whole WLTC", sample_labels=["off", "on"]), rows)
    lines = text.splitlines()
    assert lines[0] == "| whole WLTC | baseline, off | coordinated, off | baseline, on | coordinated, on |"
    assert lines[2] == "| E-to-H events (complete) | 3 (2) | 2 (2) | 1 (1) | 1 (1) |"
    assert lines[3] == "| engine stalls | 0 | 0 | 0 | 1 |"
    # median over every event, incomplete ones too (20.0 of 10, 20, 30; 1.5 of 1, 2)
    assert (
        lines[4]
        == "| max \\|jerk\\| median / worst [m/s^3] | 20.00 / 30.00 | 1.50 / 2.00 | 21.00 / 21.00 | 3.00 / 3.00 |"
    )
    assert lines[5].split(" | ")[2] == "2.00, 700.0, 1.18"


def test_rows_layout_keys_on_what_varies():
    scs = [scenario(f"s{d}{m}", d, m) for d in (0.0, 0.01) for m in ("gauss-seidel", "jacobi")]
    rows_by = {(ci, si, 0): row(10.0 * (2 - ci) + si, 1000.0 + si, 1.0 + ci / 10) for ci in range(2) for si in range(4)}
    study, rows = fake_study(scs, 1, rows_by)
    lines = tables.markdown(study, parsed(layout="rows"), rows).splitlines()
    assert lines[0].startswith("| extra command delay [ms] | master | baseline max abs jerk [m/s3] | coordinated ")
    assert lines[2] == "| 0 | Gauss-Seidel | 20.00 | 10.00 | 1000 | 1000 | 1.00 | 1.10 |"
    assert lines[5] == "| 10 | Jacobi | 23.00 | 13.00 | 1003 | 1003 | 1.00 | 1.10 |"


def test_distribution_and_paired_tables():
    n = 21
    rng = np.random.default_rng(1)
    jb, jc = rng.uniform(10, 30, n), rng.uniform(1, 9, n)
    rows_by = {}
    for k in range(n):
        rows_by[0, 0, k] = row(float(jb[k]), 1500.0, 1.0)
        # one coordinated run incomplete, one with a stall
        rows_by[1, 0, k] = row(float(jc[k]), 750.0, 1.2, complete=k != 3, stalls=int(k == 5))
    study, rows = fake_study([scenario("event")], n, rows_by)
    text = tables.markdown(study, parsed(compare=["coordinated", "baseline"], figures=["event", "worst"]), rows)
    assert text.startswith("Of the paper's event:") and "Of each run's worst E-to-H switch:" in text
    first = text.split("\n\n")[1].splitlines()
    assert first[0].startswith("| controller | runs | completed | stalls | max abs jerk < 7.54 m/s3 |")
    done = np.delete(jc, 3)
    below = 100.0 * np.sum(done < 7.54) / n  # of all runs: the incomplete one counts as a failure
    stats = " / ".join(f"{v:.2f}" for v in (np.median(done), np.percentile(done, 95), done.max()))
    assert (
        first[3] == f"| DhtCoordinatedController | {n} | {n - 1} | 1 | {below:.1f} % | {stats} | 750 / 750 / 750 "
        "| 1.20 / 1.20 / 1.20 |"
    )
    paired = text.split("\n\n")[2].splitlines()
    red = 1.0 - np.delete(jc, 3) / np.delete(jb, 3)
    assert paired[0] == "| metric | runs | coordinated smaller | median reduction | smallest reduction |"
    assert paired[2] == f"| max abs jerk | {n - 1} | {n - 1} | {100 * np.median(red):.1f} % | {100 * red.min():.1f} % |"
    assert paired[4] == f"| switch time | {n - 1} | 0 | -20.0 % | -20.0 % |"


def test_worst_figures_need_every_switch_complete():
    rows_by = {
        (0, 0, 0): row(5.0, 100.0, 1.0, events=[(5.0, 100.0, 1.0, True), (9.0, 50.0, 2.0, True)]),
        (1, 0, 0): row(5.0, 100.0, 1.0, events=[(5.0, 100.0, 1.0, True), (9.0, 50.0, 2.0, False)]),
    }
    study, rows = fake_study([scenario("wltc")], 1, rows_by)
    text = tables.markdown(study, parsed(figures=["worst"]), rows)
    lines = text.split("\n\n")[1].splitlines()
    assert (
        lines[2]
        == "| DhtBaselineController | 1 | 1 | 0 | 0.0 % | 9.00 / 9.00 / 9.00 | 100 / 100 / 100 | 2.00 / 2.00 / 2.00 |"
    )
    assert lines[3] == "| DhtCoordinatedController | 1 | 0 | 0 | 0.0 % | - | - | - |"


@pytest.mark.parametrize(
    "table, message",
    [
        ({"layout": "wide"}, "layout 'wide'"),
        ({"colour": 1}, "unknown key 'colour'"),
        ({"sample_labels": ["a"]}, "sample_labels must be 2 string(s)"),
        ({"compare": ["coordinated", "fuzzy"]}, "no controller 'fuzzy'"),
        ({"compare": ["coordinated"]}, "compare must name two controllers"),
        ({"jerk_limit": -1}, "jerk_limit must be a positive number"),
        ({"figures": ["best"]}, "figures must be a list of event, worst"),
    ],
)
def test_bad_summary_tables(table, message):
    with pytest.raises(tables.SummaryError, match=message.replace("(", r"\(").replace(")", r"\)")):
        tables.parse("SPEC x", table, 2, LABELS)


def test_bad_summary_in_a_spec_exits_2(tmp_path, capsys, dist_fmus):
    p = tmp_path / "s.toml"
    p.write_text('controllers = ["coordinated"]\n[[scenarios]]\nwindow = "590:620"\n[summary]\nlayout = "wide"\n')
    out = tmp_path / "out"
    assert cli.main(["study", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "summary: layout 'wide'" in err[0]
    assert not out.exists()


def test_controller_profile_of_a_scenario(tmp_path, capsys, dist_fmus):
    p = tmp_path / "s.toml"
    text = '[[scenarios]]\nwindow = "590:620"\ncontroller_params = "DhtCoordinatedController-paper"\n'
    p.write_text('controllers = ["coordinated"]\n' + text)
    s = st.load(str(p))
    paper = s.scenarios[0].controller_presets[0].values
    assert paper and all(s.tasks[0].controller_values[k] == v for k, v in paper.items())
    assert s.scenarios[0].record()["controller_params"] == "DhtCoordinatedController-paper"
    # a profile that is not every controller's is refused, naming the controller
    p.write_text('controllers = ["coordinated", "baseline"]\n' + text)
    assert cli.main(["study", str(p), "--check"]) == 2
    assert "DhtBaselineController" in capsys.readouterr().err


@pytest.mark.parametrize(
    "name, n, layout",
    [("presets", 4, "columns"), ("profiles", 4, "columns"), ("damping", 4, "columns"), ("latency", 24, "rows")],
)
def test_shipped_figure_studies(name, n, layout, dist_fmus):
    s = st.load(str(ROOT / "studies" / f"{name}.toml"))
    assert len(s.tasks) == n and s.summary.layout == layout
