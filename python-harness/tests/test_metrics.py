"""The metrics (the eval crate's, through the dht_eval extension) on synthetic signals with answers known by
hand: the test oracles that do not depend on the implementation."""

import numpy as np
import pytest

from dht_harness import metrics
from dht_harness.cycle import load_wltc

H = 0.01


def test_jerk_of_cubic_speed_is_linear():
    # v = c t^3  ->  a = 3 c t^2  ->  j = d2v/dt2 = 6 c t; a zero-phase (symmetric) filter with unit DC gain
    # leaves the second derivative of a cubic unchanged, so away from the edges j = 6 c t
    c = 0.05
    t = np.arange(0, 10 + H / 2, H)
    j = metrics.jerk(c * t**3, H)
    inner = (t > 1.5) & (t < 8.5)
    np.testing.assert_allclose(j[inner], 6 * c * t[inner], rtol=1e-3, atol=1e-3)


def test_jerk_of_quadratic_speed_is_constant():
    j0 = 2.5  # v = j0 t^2 / 2 -> constant jerk j0
    t = np.arange(0, 8, H)
    j = metrics.jerk(0.5 * j0 * t**2 + 3.0, H)
    inner = (t > 1.0) & (t < 7.0)
    np.testing.assert_allclose(j[inner], j0, rtol=1e-4)


def test_second_difference_edges_and_scaling():
    x = np.array([0.0, 1.0, 4.0, 9.0, 16.0])  # t^2 with h = 1: second difference 2
    d = metrics.second_difference(x, 1.0)
    assert np.isnan(d[0]) and np.isnan(d[-1])
    np.testing.assert_allclose(d[1:-1], 2.0)
    np.testing.assert_allclose(metrics.second_difference(x * 0.01**2, 0.01)[1:-1], 2.0)


def test_lowpass_attenuates_above_cutoff():
    t = np.arange(0, 10, H)
    slow = np.sin(2 * np.pi * 0.5 * t)
    fast = 0.1 * np.sin(2 * np.pi * 30 * t)
    y = metrics.lowpass(slow + fast, H)
    inner = (t > 1) & (t < 9)
    # 2nd-order Butterworth applied twice: |H(30 Hz)|^2 = 1 / (1 + 3^4) = 0.012
    assert np.max(np.abs(y[inner] - slow[inner])) < 0.1 * 0.02


def test_slip_work_known_traces():
    # T = 100 N.m, slip falls linearly from 50 rad/s to 0 in 1 s: W = 100 * 50 / 2 = 2500 J
    t = np.arange(0, 1 + H / 2, H)
    w_in = np.full_like(t, 200.0)
    w_eng = w_in - 50.0 * (1 - t)
    T = np.full_like(t, -100.0)  # engine dragged: torque and slip both negative, |.| counts
    assert metrics.slip_work(T, w_eng, w_in, t) == pytest.approx(2500.0, rel=1e-9)
    # sign changes count positive: a slip that reverses with the torque
    dw = np.where(t < 0.5, 10.0, -10.0)
    Tc = np.where(t < 0.5, 20.0, -20.0)
    assert metrics.slip_work(Tc, w_in + dw, w_in, t) == pytest.approx(200.0, rel=1e-9)


def _modes():
    m = [1] * 10 + [2] * 5 + [3] * 5 + [4] * 3 + [5] * 2 + [6] * 4 + [7] * 10  # complete, starts k=10, ends k=29
    m += [1] * 5 + [2] * 3 + [3] * 2 + [1] * 5  # aborted back to 1
    m += [2] * 4 + [3] * 3  # still running at the end
    return np.array(m)


def test_event_detection_complete_aborted_and_unfinished():
    mode = _modes()
    t = np.arange(len(mode)) * H
    ev = metrics.find_events(mode, t)
    assert len(ev) == 3
    e0, e1, e2 = ev
    assert e0.complete and e0.k_start == 10 and e0.k_end == 29
    assert e0.switch_time == pytest.approx(0.19)
    assert sorted(e0.stage_times) == [2, 3, 4, 5, 6, 7]
    assert e0.stage_times[4] == pytest.approx(0.20)
    assert not e1.complete and e1.k_start == 44 and "aborted" in e1.end_reason
    assert not e2.complete and e2.k_end == len(mode) - 1 and "ended" in e2.end_reason


def test_event_detection_none_and_direct_restart():
    t = np.arange(20) * H
    assert metrics.find_events(np.ones(20, int), t) == []
    mode = np.array([1, 2, 3, 7, 2, 7, 1, 1] + [1] * 12)
    ev = metrics.find_events(mode, t)
    assert [(e.k_start, e.k_end, e.complete) for e in ev] == [(1, 3, True), (4, 5, True)]


def test_event_metrics_window_and_values():
    n = 600
    t = np.arange(n) * H
    mode = np.ones(n, int)
    mode[200:300] = 3
    mode[200] = 2
    mode[300:] = 7
    v = np.full(n, 10.0)
    j = np.zeros(n)
    j[200 - 40] = -4.0  # 0.4 s before the start: inside the window
    j[200 - 60] = -50.0  # 0.6 s before: outside
    j[300 + 90] = 6.0  # 0.9 s after the end: inside
    j[300 + 110] = 60.0  # 1.1 s after: outside
    T = np.zeros(n)
    T[200:300] = -50.0
    w_in = np.full(n, 100.0)
    w_eng = np.full(n, 100.0)
    w_eng[200:300] = 80.0
    a = np.zeros(n)
    a[250] = 1.7
    (ev,) = metrics.find_events(mode, t)
    em = metrics.event_metrics(ev, t, v, j, T, w_eng, w_in, a)
    assert em["jerk_min"] == -4.0 and em["jerk_max"] == 6.0 and em["max_abs_jerk"] == 6.0
    assert em["t_max_abs_jerk"] == pytest.approx(3.9)
    assert em["switch_time_s"] == pytest.approx(1.0)
    # |T dw| = 1000 W over 0.99 s of samples plus the trapezoid half-steps at both edges (T = 0 at k = 300)
    assert em["slip_work_J"] == pytest.approx(1000 * 0.99 + 0.5 * 1000 * 0.01, rel=1e-9)
    assert em["max_accel"] == pytest.approx(1.7)
    assert em["v_start_kmh"] == pytest.approx(36.0)
    assert em["slip_work_plant_J"] is None and em["stage_times"] == {"2": 2.0, "3": pytest.approx(2.01), "7": 3.0}


def _record(t, mode, **columns):
    """A structured record with the columns evaluate reads (zeros unless given)."""
    names = ("v_veh", "a_veh", "v_target", "T_clutch", "w_eng", "w_in", "T_dem", "T_brake_req", "E_slip")
    rec = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in names] + [("mode", np.int32)])
    rec["time"] = t
    rec["mode"] = mode
    for k, v in columns.items():
        rec[k] = v
    return rec


def test_nearest_event_and_summary():
    t = np.arange(100000) * H
    mode = np.ones(len(t), int)
    for start, dur in ((100.0, 1.0), (606.0, 1.2), (620.0, 0.8)):
        k = int(round(start / H))
        mode[k : k + int(round(dur / H))] = 2
        mode[k + int(round(dur / H))] = 7
    mode[int(900 / H) : int(900 / H) + 30] = 2  # incomplete (back to 1)
    ev = metrics.find_events(mode, t)
    assert len(ev) == 4
    m = metrics.evaluate(_record(t, mode), H, t_paper=606.85)
    assert m["paper_event"]["t_start"] == pytest.approx(606.0)
    assert metrics.evaluate(_record(t, mode), H, t_paper=None)["paper_event"] is None
    s = m["summary"]
    assert s["count"] == 4 and s["complete"] == 3 and s["incomplete_at_s"] == [900.0]
    assert s["switch_time_s"]["worst"] == pytest.approx(1.2)
    assert s["switch_time_s"]["worst_at_s"] == pytest.approx(606.0)
    assert s["switch_time_s"]["median"] == pytest.approx(1.0)
    z = np.zeros(len(t))
    assert metrics.summarize([metrics.event_metrics(e, t, z, z, z, z, z, z) for e in ev]) == s


def test_constant_slip_work_is_torque_times_slip_times_duration():
    # T = 80 N.m at a constant slip of 15 rad/s through a whole switch of 1.25 s: W = T dw duration = 1500 J
    t = np.arange(1000) * H
    mode = np.ones(len(t), int)
    mode[200:325] = 2
    mode[325:] = 7
    slip = (t >= 2.0 - 1e-9) & (t <= 3.25 + 1e-9)
    rec = _record(t, mode, T_clutch=80.0, w_in=100.0, w_eng=np.where(slip, 115.0, 100.0), v_veh=10.0, v_target=10.0)
    (e,) = metrics.evaluate(rec, H)["events"]
    assert e["complete"] and e["switch_time_s"] == pytest.approx(1.25)
    assert e["slip_work_J"] == pytest.approx(80.0 * 15.0 * 1.25, rel=1e-12)


def test_evaluate_of_a_quadratic_speed_gives_its_constant_jerk_and_window():
    # v = 2 + c t^2 / 2: a = c t, the jerk c everywhere; away from the filter's ends the measured range is c
    c = 0.6
    t = np.arange(0, 20 + H / 2, H)
    mode = np.ones(len(t), int)
    mode[1000:1100] = 2
    mode[1100] = 7
    v = 2.0 + c * t**2 / 2
    m = metrics.evaluate(_record(t, mode, v_veh=v, v_target=v), H, window=(5.0, 15.0))
    (e,) = m["events"]
    assert e["max_abs_jerk"] == pytest.approx(c, rel=1e-3) and e["jerk_min"] == pytest.approx(c, rel=1e-3)
    assert m["window_s"] == [5.0, 15.0] and m["t_first_s"] == 5.0 and m["t_last_s"] == pytest.approx(15.0)
    assert m["speed_band"]["max_dev_kmh"] == 0.0


@pytest.mark.parametrize(
    "column, k, value, message",
    [
        ("w_in", None, None, "the record has no column w_in"),
        ("v_veh", 50, np.nan, "column v_veh is NaN at sample 50"),
        ("time", 50, 0.49, "time column does not increase strictly: sample 50"),
        ("time", 7, np.nan, "time column is not finite at sample 7"),
    ],
)
def test_evaluate_refuses_a_bad_record_naming_the_problem(column, k, value, message):
    t = np.arange(200) * H
    rec = _record(t, np.ones(len(t), int))
    if k is None:
        rec = rec[[n for n in rec.dtype.names if n != column]]
    else:
        rec[column][k] = value
    with pytest.raises(ValueError, match=message):
        metrics.evaluate(rec, H)


def test_positive_tractive_energy_of_the_wltc_trace():
    c = load_wltc()
    e = metrics.positive_tractive_energy(c.time_s, c.speed_ms)
    assert e == pytest.approx(4.77, rel=0.002)  # data/README.md
    # the same trace interpolated to 10 ms gives the same figure
    t = np.arange(0, 1800 + H / 2, H)
    assert metrics.positive_tractive_energy(t, c.v_target(t)) == pytest.approx(e, rel=0.002)


def test_positive_tractive_energy_constant_speed_and_braking():
    p = metrics.DEFAULT_ROAD_LOAD
    t = np.arange(0, 100 + H / 2, H)
    v = np.full_like(t, 20.0)
    F = p["m"] * p["g"] * p["f"] + 0.5 * p["rho"] * p["Cd"] * p["A"] * 400.0
    assert metrics.positive_tractive_energy(t, v, p) == pytest.approx(F * 20.0 * 100 / 3.6e6, rel=1e-9)
    # a hard deceleration needs no positive traction
    tb = t[t <= 45.0]
    assert metrics.positive_tractive_energy(tb, 20.0 - 0.4 * tb, p) == 0.0


def test_speed_band():
    t = np.arange(0, 10, H)
    vt = np.full_like(t, 10.0)
    v = vt.copy()
    v[500] += 1.5 / 3.6
    b = metrics.speed_band(t, v, vt)
    assert b["max_dev_kmh"] == pytest.approx(1.5) and b["inside"] and b["t_max_dev_s"] == pytest.approx(5.0)
    v[600] -= 2.5 / 3.6
    b = metrics.speed_band(t, v, vt, trace_t=np.arange(0, 11.0), trace_v_kmh=np.full(11, 36.0))
    assert not b["inside"] and b["max_dev_kmh"] == pytest.approx(2.5)
    assert b["max_excess_kmh"] == pytest.approx(0.5) and not b["inside_regulation_band"]


def test_regulation_band_allows_one_second_shift():
    # achieved speed lagging a ramp by 0.8 s: 2.9 km/h instantaneous error, inside the +-2 km/h / +-1 s band
    tt = np.arange(0, 21.0)
    vk = np.clip((tt - 5) * 3.6, 0, None)
    t = np.arange(0, 20, H)
    vt = np.interp(t, tt, vk) / 3.6
    v = np.interp(t - 0.8, tt, vk) / 3.6
    b = metrics.speed_band(t, v, vt, trace_t=tt, trace_v_kmh=vk)
    assert b["max_dev_kmh"] > 2.0 and b["inside_regulation_band"]


def test_reduction_and_compare():
    assert metrics.reduction_pct(20.61, 5.39) == pytest.approx(73.85, abs=0.01)
    assert metrics.reduction_pct(2185.2, 1340.7) == pytest.approx(38.65, abs=0.01)
    c = metrics.compare_events(
        {"max_abs_jerk": 20.0, "slip_work_J": 2000.0, "switch_time_s": 1.14},
        {"max_abs_jerk": 5.0, "slip_work_J": 1000.0, "switch_time_s": 1.16},
    )
    assert c["jerk_reduction_pct"] == pytest.approx(75.0)
    assert c["slip_work_reduction_pct"] == pytest.approx(50.0)
    assert c["switch_time_increase_s"] == pytest.approx(0.02)


def test_evaluate_reads_a_structured_record_as_its_columns():
    """The record's rows gathered in one pass give what its columns handed over one by one give."""
    import dht_eval

    t = np.arange(3000) * H
    mode = np.ones(len(t), int)
    mode[1000:1100] = 2
    mode[1100:] = 7
    v = 5.0 + np.sin(t)
    rec = _record(t, mode, v_veh=v, v_target=v + 0.1, T_clutch=30.0, w_eng=110.0, w_in=100.0, E_slip=t)
    by_columns = dht_eval.evaluate({n: rec[n].copy() for n in rec.dtype.names}, H)
    assert metrics.evaluate(rec, H) == by_columns
    # a record whose fields are not native float64 / int32 is read field by field
    other = rec.astype([(n, ">f8" if n != "mode" else "<i8") for n in rec.dtype.names])
    assert metrics.evaluate(other, H) == by_columns
