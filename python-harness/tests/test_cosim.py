"""Co-simulation through FMPy of the project's FMUs over the whole WLTC class 3b, both controllers.

Needs dist/DhtPlant.fmu, dist/DhtCoordinatedController.fmu and dist/DhtBaselineController.fmu
(`cargo run --release -p packaging`; the CI builds them first). Each controller runs once per
session (module-scoped fixture).
"""
import os
from pathlib import Path

import numpy as np
import pytest

from dht_harness import metrics, ssp
from dht_harness.cycle import load_wltc
from dht_harness.master import simulate

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", ROOT / "dist"))
PLANT = DIST / "DhtPlant.fmu"
CONTROLLERS = {"baseline": DIST / "DhtBaselineController.fmu", "coordinated": DIST / "DhtCoordinatedController.fmu"}
_missing = [p.name for p in [PLANT, *CONTROLLERS.values()] if not p.is_file()]

pytestmark = [pytest.mark.cosim,
              pytest.mark.skipif(bool(_missing), reason=f"{', '.join(_missing)} absent from {DIST}: build the "
                                 f"FMUs with `cargo run --release -p packaging` (the CI does this first)")]

PAPER_T = metrics.PAPER_EVENT_TIME_S


@pytest.fixture(scope="module")
def wltc():
    return load_wltc()


@pytest.fixture(scope="module")
def runs(wltc):
    out = {}
    for kind, path in CONTROLLERS.items():
        r = simulate(str(PLANT), str(path), wltc.v_target, wltc.t_end)
        m = metrics.evaluate(r.data, r.h, r.road_load, wltc.time_s, wltc.speed_kmh)
        out[kind] = (r, m)
        print(f"\n{kind}: 180000 steps in {r.elapsed_s:.2f} s (setup {r.setup_s:.2f} s)")
    return out


@pytest.mark.parametrize("kind", ["baseline", "coordinated"])
def test_full_cycle_recorded(runs, kind):
    r, _ = runs[kind]
    assert len(r.data) == 180000
    assert r.road_load_source["m"].startswith("plant parameter")


@pytest.mark.parametrize("kind", ["baseline", "coordinated"])
def test_full_cycle_wall_time(runs, kind):
    r, _ = runs[kind]
    # about 10 s is the target on an idle core; the bound leaves room for a loaded shared machine
    assert r.elapsed_s < 30.0, f"{kind}: {r.elapsed_s:.1f} s for the whole WLTC"


@pytest.mark.parametrize("kind", ["baseline", "coordinated"])
def test_every_e_to_h_event_completes(runs, kind):
    s = runs[kind][1]["summary"]
    assert s["count"] >= 1
    assert s["complete"] == s["count"], f"{kind}: incomplete events at {s['incomplete_at_s']} s"


@pytest.mark.parametrize("kind", ["baseline", "coordinated"])
def test_speed_within_band(runs, kind):
    b = runs[kind][1]["speed_band"]
    assert b["inside_regulation_band"], (
        f"{kind}: {b['max_excess_kmh']:.2f} km/h beyond +-2 km/h / +-1 s at {b['t_max_excess_s']:.2f} s")
    assert b["max_dev_kmh"] <= 2.0, f"{kind}: max |v - v_target| {b['max_dev_kmh']:.2f} km/h at {b['t_max_dev_s']:.2f} s"


@pytest.mark.parametrize("kind", ["baseline", "coordinated"])
def test_positive_tractive_energy(runs, kind):
    e = runs[kind][1]["positive_tractive_energy_kWh"]
    assert e == pytest.approx(4.77, rel=0.03)


def _paper_events(runs):
    pb, pc = runs["baseline"][1]["paper_event"], runs["coordinated"][1]["paper_event"]
    assert pb is not None and pc is not None
    for e in (pb, pc):
        assert abs(e["t_start"] - PAPER_T) < 2.0, f"event nearest {PAPER_T} s starts at {e['t_start']:.2f} s"
        assert e["complete"]
    return pb, pc


def test_paper_event_jerk_reduction(runs):
    pb, pc = _paper_events(runs)
    red = metrics.reduction_pct(pb["max_abs_jerk"], pc["max_abs_jerk"])
    assert red >= 73.8, f"max |j| {pb['max_abs_jerk']:.2f} -> {pc['max_abs_jerk']:.2f} m/s^3: {red:.1f} %"


def test_paper_event_slip_work_reduction(runs):
    pb, pc = _paper_events(runs)
    red = metrics.reduction_pct(pb["slip_work_J"], pc["slip_work_J"])
    assert red >= 38.6, f"slip work {pb['slip_work_J']:.0f} -> {pc['slip_work_J']:.0f} J: {red:.1f} %"


def test_paper_event_switch_time(runs):
    pb, pc = _paper_events(runs)
    assert pc["switch_time_s"] - pb["switch_time_s"] <= 0.1 + 1e-9, (
        f"switch time {pb['switch_time_s']:.2f} s (baseline) vs {pc['switch_time_s']:.2f} s (coordinated)")


# FMPy's simulate_ssp exchanges values Jacobi-style (fmpy/ssp/simulation.py): the plant gets the
# commands one 10 ms step later than in the harness and the controller sees v_target one step late.
# Tolerances against the harness's event, from what that delay can do:
# - start and switch time within 0.05 s: the trigger and each stage transition are detected on
#   10 ms steps, and the extra step of delay in the loop can move each by one or two steps;
# - slip work within 20 %: during cranking the clutch dissipates about 6 kW (about 58 N.m at
#   about 100 rad/s of slip), so each 10 ms by which the firing or the lock moves changes W by
#   about 60 J, some 5 % of W; the crank angle the engine starts from (compression pulses) moves
#   the firing by a few steps as well;
# - max |jerk| within a factor of 2: the jerk after the torque handover is the driveline's shuffle
#   (about 6 Hz, lightly damped) that the controller's torque commands excite and damp; one more
#   10 ms step in the loop shifts their phase by about 20 degrees of that oscillation, which can
#   change the residual oscillation's amplitude by a large factor. Measured with the FMUs of this
#   writing: 2.9 m/s^3 in the harness, 5.6 (from 0) and 5.4 (from 590 s) through simulate_ssp.
#   The factor bounds that sensitivity; it is a finding about the controller, not noise.
SSP_TOL = {"t_start": 0.05, "switch_time_s": 0.05, "slip_work_rel": 0.20, "jerk_ratio": 2.0}


def _check_ssp_event(pe, ref):
    print(f"\nSSP: t_start {pe['t_start']:.2f} s, switch {pe['switch_time_s']:.2f} s, W {pe['slip_work_J']:.0f} J, "
          f"max|j| {pe['max_abs_jerk']:.2f} m/s^3\nharness: t_start {ref['t_start']:.2f} s, switch "
          f"{ref['switch_time_s']:.2f} s, W {ref['slip_work_J']:.0f} J, max|j| {ref['max_abs_jerk']:.2f} m/s^3")
    assert pe is not None and pe["complete"]
    assert abs(pe["t_start"] - ref["t_start"]) <= SSP_TOL["t_start"]
    assert abs(pe["switch_time_s"] - ref["switch_time_s"]) <= SSP_TOL["switch_time_s"]
    assert pe["slip_work_J"] == pytest.approx(ref["slip_work_J"], rel=SSP_TOL["slip_work_rel"])
    ratio = pe["max_abs_jerk"] / ref["max_abs_jerk"]
    assert 1 / SSP_TOL["jerk_ratio"] <= ratio <= SSP_TOL["jerk_ratio"]


@pytest.fixture(scope="module")
def ssp_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("ssp")
    return ssp.write_ssp(str(PLANT), str(CONTROLLERS["coordinated"]), str(d / "DhtSystem.ssp"))


def test_ssp_from_zero_runs_the_paper_event(runs, wltc, ssp_file):
    # simulated 0..620 s: the plant starts at rest at t = 0, as in the harness
    res = ssp.simulate(ssp_file, wltc.v_target, 620.0)
    m = metrics.evaluate(ssp.record_from_result(res), 0.01, runs["coordinated"][0].road_load)
    _check_ssp_event(m["paper_event"], runs["coordinated"][1]["paper_event"])


def test_ssp_window_590_620(runs, wltc, ssp_file):
    # the trace is at standstill from before 590 s to 598 s, so a run that starts at 590 s with the
    # plant at rest (start_time=590) is a consistent initial state, and the window is meaningful
    assert np.all(wltc.speed_kmh[(wltc.time_s >= 585) & (wltc.time_s <= 598)] == 0.0)
    res = ssp.simulate(ssp_file, wltc.v_target, 620.0, start_time=590.0)
    rec = ssp.record_from_result(res)
    assert rec["time"][0] == pytest.approx(590.01) and rec["time"][-1] == pytest.approx(620.0, abs=0.011)
    m = metrics.evaluate(rec, 0.01, runs["coordinated"][0].road_load)
    _check_ssp_event(m["paper_event"], runs["coordinated"][1]["paper_event"])
