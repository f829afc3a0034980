"""Event replay from FMU-state checkpoints (``start = "checkpoint"``): a replayed task with no parameter
changed gives the row of the run from t = 0 bit for bit on both engines; tasks that differ only in a tunable
parameter that acts in no mode of the window (the upshift speed v_up) give identical figures under replay,
where from t = 0 the history before the window moves them; the checkpoint is checked.

Needs the FMUs in dist/ with tunable controller parameters, dask[distributed] and the dht-master binary.
"""

import csv
import json
import os
from pathlib import Path

import pytest

from dht_harness import study as st

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))
FIGURES = ("event_t_start", "event_max_abs_jerk", "event_slip_work_J", "event_switch_time_s", "events")
V_UP = 50 / 3.6


@pytest.fixture(autouse=True)
def need_fmus(dist_fmus):
    from dht_harness.master import model_description

    md = model_description(str(DIST / "DhtCoordinatedController.fmu"))
    if {v.name: v for v in md.modelVariables}["v_up"].variability != "tunable":
        pytest.skip("the controller FMU in dist/ has no tunable parameters (cargo run --release -p packaging)")
    return dist_fmus


def spec(tmp_path, values, folder=DIST):
    p = tmp_path / "replay.toml"
    p.write_text(
        f'plant = "{folder / "DhtPlant.fmu"}"\ncontrollers = ["{folder / "DhtCoordinatedController.fmu"}"]\n'
        '[[scenarios]]\nname = "t0"\nwindow = "590:620"\n'
        '[[scenarios]]\nname = "cp"\nwindow = "590:620"\nstart = "checkpoint"\n'
        f'[samples]\nmethod = "grid"\n[samples.parameters]\n"controller.v_up" = {values!r}\n'
    )
    return p


def rows(out):
    """The rows of results.csv; ``events`` the events' metrics without ``index`` (an event's number in
    the record, which starts at the checkpoint in a replay)."""
    with open(Path(out) / "results.csv", newline="") as fh:
        out = list(csv.DictReader(fh))
    for r in out:
        r["events"] = json.dumps([{k: v for k, v in e.items() if k != "index"} for e in json.loads(r["events_json"])])
    return out


@pytest.mark.parametrize("fmi", ["2", "3"])
@pytest.mark.parametrize("engine", ["native", "fmpy"])
def test_replay_without_change_is_the_run_from_zero_and_v_up_does_not_move_the_event(tmp_path, master_bin, engine, fmi):
    """Both engines, on the FMI 2.0 archives and on the FMI 3.0 ones (dist/fmi3/: the states serialized
    through FMI 3.0)."""
    n = 20 if engine == "native" else 3
    values = [V_UP] + [13.0 + 0.1 * k for k in range(n - 1)]
    s = st.load(str(spec(tmp_path, values, DIST / "fmi3" if fmi == "3" else DIST)), engine)
    s.master_binary = master_bin
    doc = st.run(s, str(tmp_path / "out"), workers=2, dashboard_address="127.0.0.1:0", quiet=True)
    assert doc["counts"]["ok"] == 2 * n
    got = rows(tmp_path / "out")
    t0 = [r for r in got if r["scenario"] == "t0"]
    cp = [r for r in got if r["scenario"] == "cp"]
    assert {r["start"] for r in t0} == {"t0"} and {r["start"] for r in cp} == {"checkpoint"}
    assert (Path(tmp_path) / "out" / "cache" / "states").is_dir()
    # (a) nothing changed: the replayed figures are the run's from t = 0, bit for bit (the same text)
    for k in FIGURES:
        assert cp[0][k] == t0[0][k], k
    # (b) v_up acts only in hybrid drive above 45 km/h: under replay every task meets the switch alike
    for r in cp[1:]:
        for k in FIGURES:
            assert r[k] == cp[0][k], (r["controller.v_up"], k)
    spread = {k: sorted(float(r[k]) for r in t0) for k in ("event_max_abs_jerk", "event_slip_work_J")}
    print(
        f"{engine}, FMI {fmi}: from t = 0 over {n} values of v_up: "
        + ", ".join(f"{k} {v[0]:.4g}..{v[-1]:.4g}" for k, v in spread.items())
    )


@pytest.mark.parametrize(
    "text, message",
    [
        ('start = "checkpoint"\ncheckpoint_s = 600.0', "after the window's start"),
        ('start = "checkpoint"\ncheckpoint_s = -1.0', "outside the cycle"),
        ('start = "later"', "expected t0 or checkpoint"),
    ],
)
def test_bad_checkpoints_are_refused(tmp_path, text, message):
    p = tmp_path / "bad.toml"
    p.write_text(f'[[scenarios]]\nwindow = "590:620"\n{text}\n')
    with pytest.raises(st.StudyError, match=message):
        st.load(str(p), "fmpy")
