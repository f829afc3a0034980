"""Report outputs: CSV round trip, JSON cleaning, the comparison table."""
import json

import numpy as np

from dht_harness import report

BASE = {"t_start": 606.84, "jerk_min": -15.25, "jerk_max": 16.82, "max_abs_jerk": 16.82, "slip_work_J": 1953.5,
        "switch_time_s": 0.98, "max_accel": 2.15}
COORD = {"t_start": 606.84, "jerk_min": -1.89, "jerk_max": 1.49, "max_abs_jerk": 1.89, "slip_work_J": 1296.4,
         "switch_time_s": 1.18, "max_accel": 1.64}


def test_csv_round_trip(tmp_path):
    d = np.zeros(5, dtype=[("time", float), ("v_veh", float), ("mode", np.int32), ("ign_enable", np.int32)])
    d["time"] = np.arange(5) * 0.01
    d["v_veh"] = [0, 1.25, 2.5, 3.75, 1e-9]
    d["mode"] = [1, 2, 3, 7, 7]
    p = report.write_csv(d, str(tmp_path / "sub" / "run.csv"))
    lines = open(p).read().splitlines()
    assert lines[0] == "time,v_veh,mode,ign_enable"
    assert lines[2] == "0.010,1.25,2,0"
    back = np.loadtxt(p, delimiter=",", skiprows=1)
    np.testing.assert_allclose(back[:, 1], d["v_veh"], rtol=1e-6)


def test_json_nan_becomes_null(tmp_path):
    p = report.write_json({"a": float("nan"), "b": [np.float64(1.5), np.int32(2), np.bool_(True)]},
                          str(tmp_path / "m.json"))
    assert json.load(open(p)) == {"a": None, "b": [1.5, 2, True]}


def test_table_has_paper_and_our_figures():
    t = report.format_table(BASE, COORD, title="T")
    assert "20.61" in t and "2185.2" in t and "1340.7" in t and "[-2.65, 5.39]" in t and "73.8 %" in t
    assert "38.6 %" in t and "1.26" in t and "7.54" in t and "2.59" in t and "1540" in t
    assert "88.8 %" in t and "33.6 %" in t and "+0.20 s" in t and "[-15.25, 16.82]" in t
    assert "-" in report.format_table(None, COORD)
