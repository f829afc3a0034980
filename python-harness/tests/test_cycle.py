"""Cycle loading: the shipped WLTC class 3b trace, its checksum and phases, user traces and their refusal
(the eval crate's reader, through the dht_eval extension: the one dht-master reads traces with too)."""

import numpy as np
import pytest

from dht_harness import cycle
from dht_harness.cycle import CycleError, load_cycle, load_wltc, read_trace_csv


def test_wltc_checksum_facts():
    c = load_wltc()
    assert len(c.time_s) == 1801
    assert c.speed_sum_kmh() == pytest.approx(83758.6, abs=0.05)
    assert np.all(np.diff(c.time_s) == 1.0) and c.time_s[0] == 0 and c.t_end == 1800
    assert c.distance_km() == pytest.approx(23.266, abs=0.001)
    assert c.speed_kmh.max() == pytest.approx(131.3) and c.time_s[np.argmax(c.speed_kmh)] == 1724
    a = np.diff(c.speed_ms)
    assert a.max() == pytest.approx(1.667, abs=0.001) and a.min() == pytest.approx(-1.5, abs=0.001)


def test_wltc_phases():
    c = load_wltc()
    assert c.phases == {"low": (0, 589), "medium": (590, 1022), "high": (1023, 1477), "extra-high": (1478, 1800)}
    assert c.phase_of(0.0) == "low" and c.phase_of(589.0) == "low"
    assert c.phase_of(606.85) == "medium" and c.phase_of(1022.0) == "medium"
    assert c.phase_of(1023.0) == "high" and c.phase_of(1800.0) == "extra-high"
    assert c.phase_of(1800.5) is None


def test_v_target_interpolates_linearly_in_ms():
    c = load_wltc()
    k = 606
    t = k + 0.85
    expected = (c.speed_kmh[k] + 0.85 * (c.speed_kmh[k + 1] - c.speed_kmh[k])) / 3.6
    assert c.v_target(t) == pytest.approx(expected)
    assert c.v_target(606.84) * 3.6 == pytest.approx(24.6, abs=0.05)  # data/README.md
    tt = np.array([0.0, 606.85, 1800.0, 1900.0])
    vv = c.v_target(tt)
    assert vv.shape == (4,) and vv[-1] == vv[-2]
    # a number gives a float, an array (of one sample too) an array
    assert isinstance(c.v_target(606.84), float) and c.v_target(np.array([606.84])).shape == (1,)


def test_locate_and_default():
    p = cycle.locate_wltc_csv()
    assert p.name == "wltc_class3b.csv" and p.is_file()
    assert load_cycle(None).name == "WLTC class 3b"


def test_checksum_mismatch_refused(tmp_path):
    src = cycle.locate_wltc_csv().read_text().splitlines()
    src[607] = src[607].split(",")[0] + ",25.0"  # change one speed
    f = tmp_path / "wltc_bad.csv"
    f.write_text("\n".join(src) + "\n")
    with pytest.raises(CycleError, match="checksum"):
        load_wltc(f)


def test_user_trace_accepted(tmp_path):
    f = tmp_path / "own.csv"
    f.write_text("# my trace\nspeed_kmh,time_s,comment\n0,0,start\n\n10.5,2,x\n20,4.5,y\n")
    c = load_cycle(f)
    np.testing.assert_array_equal(c.time_s, [0, 2, 4.5])
    np.testing.assert_array_equal(c.speed_kmh, [0, 10.5, 20])
    assert c.v_target(1.0) == pytest.approx(5.25 / 3.6)
    assert c.phases == {}


#: Broken or undrivable traces and the refusal's message (a regular expression).
BROKEN_TRACES = [
    ("", "empty file"),
    ("\n\n", "empty file"),
    ("time_s,speed_kmh\n", "0 sample"),
    ("time_s,speed_kmh\n0,1\n", "1 sample"),
    ("time,speed\n0,0\n1,1\n", "line 1: .*lacks column.*time_s, speed_kmh"),
    ("time_s,velocity\n0,0\n1,1\n", "line 1: .*lacks column.*speed_kmh"),
    ("time_s,speed_kmh\n0,0\n1,abc\n2,3\n", "line 3: column 'speed_kmh' is not a number"),
    ("time_s,speed_kmh\n0,0\nx,1\n", "line 3: column 'time_s' is not a number"),
    ("time_s,speed_kmh\n0,0\n1,1\n1,2\n", "line 4: time 1.0 s does not increase .*line 3"),
    ("time_s,speed_kmh\n0,0\n2,1\n1,2\n", "line 4: time 1.0 s does not increase"),
    ("time_s,speed_kmh\n0,0\n1,-3\n", "line 3: negative speed"),
    ("time_s,speed_kmh\n0,0\n1,nan\n", "line 3: column 'speed_kmh' is NaN"),
    ("time_s,speed_kmh\n0,0\n1,inf\n", "line 3: column 'speed_kmh' is infinite"),
    ("time_s,speed_kmh\n0,0\n1\n", "line 3: expected 2 fields, found 1"),
    # not drivable: the line and the value named
    ("time_s,speed_kmh\n0,0\n1,500\n", "line 3: speed 500.0 km/h is above 250 km/h"),
    ("time_s,speed_kmh\n0,0\n10,100\n20,251\n", "line 4: speed 251.0 km/h is above 250 km/h"),
    (
        "time_s,speed_kmh\n0,0\n1,40\n",
        r"line 3: acceleration of 11.1 m/s\^2 from line 2 \(0.0 km/h at 0.0 s to 40.0 km/h at 1.0 s\)",
    ),
    ("time_s,speed_kmh\n0,50\n1,10\n", r"line 3: deceleration of 11.1 m/s\^2"),
    ("# c\ntime_s,speed_kmh\n0,0\n0.01,0.37\n", r"line 4: acceleration of 10.3 m/s\^2"),
]


@pytest.mark.parametrize("content, message", BROKEN_TRACES)
def test_broken_trace_refused_with_line(tmp_path, content, message):
    f = tmp_path / "broken.csv"
    f.write_text(content)
    with pytest.raises(CycleError, match=message):
        read_trace_csv(f)


def test_native_master_refuses_a_broken_trace_before_the_run(tmp_path):
    """dht-master (the same reader) stops with exit status 2 naming the line, and writes no result file."""
    import subprocess

    from _helpers import COORD, PLANT, require_fmus
    from dht_harness import native

    binary = native.find_master()
    if binary is None:
        pytest.skip(f"no dht-master binary ({native.where_looked()})")
    require_fmus()
    f = tmp_path / "broken.csv"
    f.write_text("time_s,speed_kmh\n0,0\n1,40\n")
    cmd = [binary, "run", "--plant", str(PLANT), "--controller", str(COORD), "--cycle", str(f)]
    r = subprocess.run([*cmd, "--out", str(tmp_path / "out"), "--no-csv", "--quiet"], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "line 3: acceleration of 11.1 m/s^2" in r.stderr
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir()), "no result files"


def test_csv_read_as_pythons_csv_module_reads_it(tmp_path):
    """Quoted fields (a comma, a doubled quote, a line break inside), a byte-order mark, CRLF and lone CR."""
    import csv

    text = (
        '\ufeff# mine\r\n"speed_kmh",time_s,"note, with comma"\r\n"0",0,"a""b"\r\n\r\n10.5,2,"two\nlines"\r20,4.5,x\n'
    )
    f = tmp_path / "quoted.csv"
    f.write_bytes(text.encode("utf-8"))
    c = read_trace_csv(f)
    np.testing.assert_array_equal(c.time_s, [0, 2, 4.5])
    np.testing.assert_array_equal(c.speed_kmh, [0, 10.5, 20])
    with open(f, newline="", encoding="utf-8-sig") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    assert [float(r[0]) for r in rows[1:] if r] == list(c.speed_kmh)
    # a row spanning two lines counts once, as enumerate(csv.reader(...)) counts rows
    g = tmp_path / "rows.csv"
    g.write_text('time_s,speed_kmh,c\n0,0,"x\ny"\n1,-1,z\n')
    with pytest.raises(CycleError, match="line 3: negative speed -1.0 km/h"):
        read_trace_csv(g)


def test_record_distance_and_pickling():
    import pickle

    c = load_wltc()
    r = c.record()
    keys = ["name", "source", "file_sha256", "values_sha256", "is_wltc_class3b", "samples", "t_start_s", "t_end_s"]
    assert list(r) == keys
    assert r["is_wltc_class3b"] and r["samples"] == 1801 and r["t_end_s"] == 1800.0 and len(r["file_sha256"]) == 64
    assert c.duration == 1800.0 and c.phase_times()["medium"] == (590.0, 1022.0)
    # the trapezoidal distance of the 1 Hz trace, summed here by hand
    v = c.speed_kmh / 3.6
    assert c.distance_km() == pytest.approx(sum(0.5 * (v[k] + v[k - 1]) for k in range(1, 1801)) / 1000, rel=1e-12)
    d = pickle.loads(pickle.dumps(c))  # the studies send cycles to their workers
    assert d.values_sha256 == c.values_sha256 and d.phases == c.phases and d.source == c.source
    np.testing.assert_array_equal(d.time_s, c.time_s)


def test_missing_and_binary_files_refused(tmp_path):
    with pytest.raises(CycleError, match="file not found"):
        read_trace_csv(tmp_path / "nope.csv")
    with pytest.raises(CycleError, match="directory"):
        read_trace_csv(tmp_path)
    b = tmp_path / "bin.csv"
    b.write_bytes(b"\xff\xfe\x00\x81\x00garbage")
    with pytest.raises(CycleError):
        read_trace_csv(b)


def test_limits_are_inclusive(tmp_path):
    f = tmp_path / "edge.csv"
    f.write_text("time_s,speed_kmh\n0,0\n1,36\n100,250\n")  # exactly 10 m/s^2, exactly 250 km/h
    c = read_trace_csv(f)
    assert c.speed_kmh.max() == 250.0


def test_wltc_recognised_by_its_samples_not_its_name(tmp_path):
    src = cycle.locate_wltc_csv().read_text().splitlines()
    # the same samples, columns swapped, a comment, another file name
    swapped = ["# my copy", "speed_kmh,time_s"] + [",".join(reversed(line.split(","))) for line in src[1:]]
    f = tmp_path / "my_trace.csv"
    f.write_text("\n".join(swapped) + "\n")
    c = load_cycle(f)
    assert c.is_wltc_class3b and c.name == "WLTC class 3b" and c.phases and c.source == str(f)
    # one speed changed, under the project's file name: not WLTC class 3b
    src2 = list(src)
    src2[607] = src2[607].split(",")[0] + ",25.0"
    g = tmp_path / "wltc_class3b.csv"
    g.write_text("\n".join(src2) + "\n")
    c2 = load_cycle(g)
    assert not c2.is_wltc_class3b and c2.name == "wltc_class3b" and c2.phases == {}
    assert load_wltc().is_wltc_class3b
    assert load_wltc().values_sha256 == cycle.WLTC_VALUES_SHA256
