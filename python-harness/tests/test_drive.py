"""The whole-drive evaluation (docs/design.md section 5b) through the harness: the metrics document's drive
block from a record with a launch, an E-to-H switch and a stop of known jerk, its table and summary lines, its
study columns, and the refusals of a record it cannot judge."""

import math

import numpy as np
import pytest

from dht_harness import metrics
from dht_harness.report import outputs as report
from dht_harness.study import results

H = 0.01


def _pulse(j, k0, n, peak):
    """A raised-cosine jerk pulse of peak `peak` [m/s^3] over n samples from sample k0 (the 10 Hz filter
    passes it within about 1 %)."""
    i = np.arange(n)
    j[k0 : k0 + n] += peak * 0.5 * (1 - np.cos(2 * np.pi * i / n))


def _integrate(j):
    """The speed whose second difference is exactly j, at rest before the first sample."""
    v = np.zeros_like(j)
    for k in range(1, len(j) - 1):
        v[k + 1] = 2 * v[k] - v[k - 1] + H * H * j[k]
    return v


def record(brake_chatter: bool = True) -> np.ndarray:
    """30 s: at rest, a launch (4 m/s^3), an E-to-H switch (modes 2..6 at 10-11 s, 7 after; +-6 m/s^3),
    a stop (3 m/s^3 at its end) and rest; every other change of acceleration below the threshold, the cruise
    speed set by a doublet so that the stop ends at v = 0 with a = 0."""
    n = 3001
    t = np.round(np.arange(n) * H, 10)

    def speed(amp):
        j = np.zeros(n)
        _pulse(j, 200, 100, 4.0)  # launch: a -> 2 m/s^2
        _pulse(j, 400, 400, -1.0)  # a -> 0
        _pulse(j, 1020, 40, 6.0)  # switch
        _pulse(j, 1060, 40, -6.0)
        _pulse(j, 1400, 200, amp)  # cruise speed
        _pulse(j, 1600, 200, -amp)
        _pulse(j, 1800, 400, -0.75)  # a -> -1.5 m/s^2
        _pulse(j, 2600, 100, 3.0)  # stop: a -> 0
        return _integrate(j)

    v0, v1 = speed(0.0)[-1], speed(1.0)[-1]
    v = np.maximum(speed(-v0 / (v1 - v0)), 0.0)
    mode = np.ones(n, dtype=np.int32)
    for (a, b), m in zip(((10.0, 10.2), (10.2, 10.6), (10.6, 10.8), (10.8, 10.9), (10.9, 11.0)), range(2, 7)):
        mode[(t >= a - 1e-9) & (t < b - 1e-9)] = m
    mode[t >= 11.0 - 1e-9] = 7
    brake = np.where((np.arange(n) < 100) & ((np.arange(n) // 5) % 2 == 1), 300.0, 0.0) if brake_chatter else 0 * t
    cols = {
        "time": t,
        "v_veh": v,
        "a_veh": np.gradient(v, t),
        "v_target": v,
        "T_clutch": np.zeros(n),
        "w_eng": np.zeros(n),
        "w_in": np.zeros(n),
        "T_dem": np.zeros(n),
        "T_brake_req": brake,
    }
    dt = [(k, "f8") for k in cols] + [("mode", "i4")]
    data = np.zeros(n, dtype=dt)
    for k, c in cols.items():
        data[k] = c
    data["mode"] = mode
    return data


def test_launch_switch_and_stop_are_classified_with_their_jerk():
    d = metrics.evaluate(record(), H, t_paper=None)["drive"]
    assert [e["class"] for e in d["episodes"]] == ["launch", "e2h", "stop"]
    for e, want in zip(d["episodes"], (4.0, 6.0, 3.0)):
        assert e["max_abs_jerk"] == pytest.approx(want, rel=0.02)
    assert d["classes"]["e2h"]["count"] == 1 and d["classes"]["cruise"]["count"] == 0
    assert d["max_abs_jerk"] == pytest.approx(6.0, rel=0.02)
    assert d["seconds_above"]["10"] == 0.0 and d["seconds_above"]["5.39"] > 0.0
    assert d["brake_reversals_at_rest"] == 19 and d["rollback_kmh"] == 0.0
    assert d["entries_abort"] == 0 and d["entries_lost"] == 0


def test_comfort_threshold_is_a_setting():
    d = metrics.evaluate(record(), H, t_paper=None, drive={"comfort_mps3": 5.0})["drive"]
    assert [e["class"] for e in d["episodes"]] == ["e2h"]
    assert d["options"]["comfort_mps3"] == 5.0
    with pytest.raises(ValueError, match="comfort_mps3"):
        metrics.evaluate(record(), H, t_paper=None, drive={"comfort_mps3": 0.0})
    with pytest.raises(ValueError, match='unknown setting "threshold"'):
        metrics.evaluate(record(), H, t_paper=None, drive={"threshold": 3.0})


def test_table_summary_and_study_columns():
    m = metrics.evaluate(record(), H, t_paper=None)
    table = report.whole_drive_table([("A", m), ("B", m)])
    assert "| stop: count: worst / median / p95 [m/s^3]" in table and "1: 3.0" in table
    assert "5.99 at 10.8 s (e2h)" in table.splitlines()[2]
    text = metrics.drive_summary(m["drive"])
    assert "worst |jerk| 5.99 m/s^3 at 10.80 s (e2h)" in text and "launch 1 (4.00)" in text
    row = results._drive_row(m["drive"])
    assert row["episodes"] == 3 and row["classes"]["stop"]["count"] == 1
    cols = [f"drive_{c}_{k}" for c in results.DRIVE_CLASSES for k in ("worst", "count")]
    assert len(cols) == 2 * len(results.DRIVE_CLASSES) == 18


@pytest.mark.parametrize(
    "spoil, message",
    [
        (lambda d: d.__setitem__("v_veh", np.where(np.arange(len(d)) == 7, np.nan, d["v_veh"])), "v_veh"),
        (lambda d: d["T_brake_req"].__setitem__(100, math.nan), "T_brake_req is not finite at t = 1 s"),
        (lambda d: d["time"].__setitem__(50, d["time"][40]), "time"),
    ],
)
def test_a_record_it_cannot_judge_is_refused_naming_the_column(spoil, message):
    data = record()
    spoil(data)
    with pytest.raises(ValueError, match=message):
        metrics.evaluate(data, H, t_paper=None)


@pytest.mark.parametrize("missing", ["T_dem", "T_brake_req", "mode"])
def test_a_missing_column_of_the_classifier_is_named(missing):
    data = record()
    keep = [n for n in data.dtype.names if n != missing]
    with pytest.raises(ValueError, match=f"no column {missing}"):
        metrics.evaluate(data[keep], H, t_paper=None)
