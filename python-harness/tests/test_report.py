"""Report outputs: CSV round trip, JSON cleaning, the comparison table."""

import json

import numpy as np

from dht_harness.report import outputs as report

BASE = {
    "t_start": 606.84,
    "jerk_min": -15.25,
    "jerk_max": 16.82,
    "max_abs_jerk": 16.82,
    "slip_work_J": 1953.5,
    "switch_time_s": 0.98,
    "max_accel": 2.15,
}
COORD = {
    "t_start": 606.84,
    "jerk_min": -1.89,
    "jerk_max": 1.49,
    "max_abs_jerk": 1.89,
    "slip_work_J": 1296.4,
    "switch_time_s": 1.18,
    "max_accel": 1.64,
}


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
    p = report.write_json(
        {"a": float("nan"), "b": [np.float64(1.5), np.int32(2), np.bool_(True)]}, str(tmp_path / "m.json")
    )
    assert json.load(open(p)) == {"a": None, "b": [1.5, 2, True]}


def test_table_has_paper_and_our_figures():
    t = report.paper_table([("base", "DhtBaselineController", BASE), ("coord", "DhtCoordinatedController", COORD)])
    assert "20.61" in t and "2185.2" in t and "1340.7" in t and "[-2.65, 5.39]" in t and "73.8 %" in t
    assert "38.6 %" in t and "1.26" in t and "7.54" in t and "2.59" in t and "1540" in t
    assert "88.8 %" in t and "33.6 %" in t and "+0.20 s" in t and "[-15.25, 16.82]" in t
    assert "coord vs base" in t.splitlines()[0]
    t = report.paper_table([("base", "DhtBaselineController", None), ("coord", "DhtCoordinatedController", COORD)])
    row = [c.strip() for c in t.splitlines()[4].strip("|").split("|")]  # max |jerk|
    assert row[-3:] == ["-", "1.89", "-"]


def test_paper_table_reference_is_the_baseline_model_for_any_order():
    t = report.paper_table(
        [("coord", "DhtCoordinatedController", COORD), ("x", "Other", COORD), ("base", "DhtBaselineController", BASE)]
    )
    head = [c.strip() for c in t.splitlines()[0].strip("|").split("|")]
    assert head[-2:] == ["coord vs base", "x vs base"]
    assert "88.8 %" in t


def test_markdown_table_is_well_formed():
    t = report.md_table(["a", "b|c"], [["1", "2"], ["long cell", "x"]])
    lines = t.splitlines()
    assert lines[0].startswith("| a") and "b\\|c" in lines[0]
    assert set(lines[1].replace("|", "").replace(" ", "")) <= {"-", ":"}
    assert len({len(x) for x in lines}) == 1


def test_events_are_matched_across_runs_by_start():
    def ev(t, i):
        return {
            "t_start": t,
            "index": i,
            "complete": True,
            "max_abs_jerk": 1.0,
            "slip_work_J": 100.0,
            "switch_time_s": 0.8,
        }

    runs = [("a", {"events": [ev(10.0, 0), ev(50.0, 1)]}), ("b", {"events": [ev(10.5, 0), ev(80.0, 1)]})]
    rows = report.match_events(runs)
    assert [[e and e["t_start"] for e in r] for r in rows] == [[10.0, 10.5], [50.0, None], [None, 80.0]]
    t = report.event_table(runs)
    assert len(t.splitlines()) == 2 + 3


def test_atomic_open_leaves_nothing_on_interrupt(tmp_path):
    target = tmp_path / "r.csv"
    target.write_text("old, complete\n")
    try:
        with report.atomic_open(str(target)) as fh:
            fh.write("half")
            raise KeyboardInterrupt
    except KeyboardInterrupt:
        pass
    assert target.read_text() == "old, complete\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]
    with report.atomic_open(str(tmp_path / "new.txt")) as fh:
        fh.write("done")
    assert (tmp_path / "new.txt").read_text() == "done"
    assert oct((tmp_path / "new.txt").stat().st_mode & 0o777) != oct(0o600)


def test_csv_with_comments_and_units_reads_back(tmp_path):
    d = np.zeros(3, dtype=[("time", float), ("v_veh", float), ("mode", np.int32)])
    d["time"] = [0.0, 0.1, 0.2]
    d["v_veh"] = [0.0, 1.5, 3.0]
    d["mode"] = [1, 2, 7]
    p = report.write_csv(
        d, str(tmp_path / "r.csv"), comments=["made by a test", "second line"], units={"time": "s", "v_veh": "m/s"}
    )
    lines = open(p).read().splitlines()
    assert lines[:4] == ["# made by a test", "# second line", "# units: s,m/s,", "time,v_veh,mode"]
    back, meta = report.read_csv(p)
    assert back.dtype.names == ("time", "v_veh", "mode") and list(back["mode"]) == [1, 2, 7]
    assert meta["units"] == {"time": "s", "v_veh": "m/s", "mode": ""}
    assert meta["comments"][0] == "made by a test"
    sel = report.every(d, 0.2)
    assert list(sel["time"]) == [0.0, 0.2]


def test_overview_event_labels_clear_of_the_title_and_of_each_other(tmp_path, monkeypatch):
    from dht_harness.report import plots

    t = np.arange(0.0, 1800.0, 0.1)
    data = np.zeros(len(t), dtype=[(n, float) for n in ("time", "v_target", "v_veh", "mode")])
    data["time"], data["v_target"] = t, 10 + 5 * np.sin(t / 50)
    data["v_veh"], data["mode"] = data["v_target"] + 0.1, 1
    starts = [100, 103, 106, 109, 112, 400, 405, 800, 1500]  # a burst of close events, a pair, singles
    ems = [{"index": k, "t_start": s, "t_end": s + 1.0, "complete": True} for k, s in enumerate(starts)]
    figs = []
    monkeypatch.setattr(plots, "_save", lambda fig, path: figs.append(fig))
    plots.overview_figure(data, ems, "x", str(tmp_path / "o.png"), jerk_t=t, jerk=np.zeros(len(t)))
    fig = figs[0]
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    top = fig.axes[0]
    labels = [a.get_window_extent(r) for a in top.texts if a.get_text().isdigit()]
    assert len(labels) == len(starts)
    title = fig._suptitle.get_window_extent(r)
    box = top.get_window_extent(r)
    for i, a in enumerate(labels):
        assert a.y1 <= box.y1 + 0.5 and a.y1 < title.y0, "a label reaches into the title"
        for b in labels[i + 1 :]:
            assert not a.overlaps(b), "two event labels overlap"
    assert len(fig.axes) == 4  # speed, deviation, jerk, mode
    import matplotlib.pyplot as plt

    plt.close(fig)
