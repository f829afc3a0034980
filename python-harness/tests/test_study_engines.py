"""The engines of a study: the native engine (dht-master serve) gives the rows of the FMPy engine to 1e-9;
a native process that crashes or stops answering fails its task with a message (and is restarted), never
a hang; the engine choice and the cluster options are checked before any task runs; results.parquet.

Needs the FMUs in dist/ (skipped when absent, failed with DHT_REQUIRE_FMUS=1), dask[distributed] and the
dht-master binary (the session fixture master_bin builds it with cargo).
"""

import csv
import json
import math
import os
import stat
from pathlib import Path

import pytest

from dht_harness import cli, native, study as st
from dht_harness.study import cache

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))
REL = 1e-9


@pytest.fixture(autouse=True)
def need_fmus(dist_fmus):
    return dist_fmus


def spec(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(
        f'plant = "{DIST / "DhtPlant.fmu"}"\n'
        f'controllers = ["{DIST / "DhtBaselineController.fmu"}", "{DIST / "DhtCoordinatedController.fmu"}"]\n' + text
    )
    return p


# both exchange orders, a factor group and a sampled controller gain: 2 x 2 x 2 = 8 tasks
PARITY = (
    '[[scenarios]]\nwindow = "595:615"\nmaster = ["gauss-seidel", "jacobi"]\n'
    '[samples]\nmethod = "table"\nparameters = ["plant.m", "plant.mu_d"]\nrows = [[1800.0, 0.115], '
    "[2000.0, 0.12]]\n"
)


def rows(out):
    with open(Path(out) / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def close(a: str, b: str) -> bool:
    try:
        x, y = float(a), float(b)
    except ValueError:
        return a == b
    return math.isclose(x, y, rel_tol=REL, abs_tol=1e-9) or (math.isnan(x) and math.isnan(y))


def same_json(a, b, path=""):
    if isinstance(b, dict):
        assert isinstance(a, dict) and set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in b:
            same_json(a[k], b[k], f"{path}/{k}")
    elif isinstance(b, list):
        assert isinstance(a, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same_json(x, y, f"{path}[{i}]")
    elif isinstance(b, (int, float)) and not isinstance(b, bool):
        assert isinstance(a, (int, float)) and math.isclose(a, b, rel_tol=REL, abs_tol=1e-9), f"{path}: {a} {b}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def test_native_rows_equal_fmpy_rows(tmp_path, master_bin):
    p = spec(tmp_path, PARITY)
    out = {}
    for engine in ("native", "fmpy"):
        s = st.load(str(p), engine)
        if engine == "native":
            s.master_binary = master_bin
        assert s.engine == engine and len(s.tasks) == 8
        doc = st.run(s, str(tmp_path / engine), workers=2, dashboard_address="127.0.0.1:0", quiet=True)
        assert doc["counts"]["ok"] == 8, [r["message"] for r in rows(tmp_path / engine)]
        assert doc["provenance"]["experiment"]["engine"] == engine
        out[engine] = rows(tmp_path / engine)
    assert out["native"][0]["key"] != out["fmpy"][0]["key"]  # each engine has its own cache entries
    for a, b in zip(out["native"], out["fmpy"]):
        assert (a["engine"], b["engine"]) == ("native", "fmpy")
        for k in b:
            if k in ("key", "engine", "wall_s", "events_json"):
                continue
            assert close(a[k], b[k]), f"task {b['task']} {k}: native {a[k]!r}, fmpy {b[k]!r}"
        same_json(json.loads(a["events_json"]), json.loads(b["events_json"]), f"task {b['task']}")
        assert int(b["events"]) >= 1 and b["event"] == "paper"


def fake_master(tmp_path, body: str) -> str:
    """A stand-in for dht-master: a shell script; every start appends a line to starts.txt."""
    p = tmp_path / "fake-master"
    p.write_text(f"#!/bin/sh\necho start >> {tmp_path / 'starts.txt'}\n{body}\n")
    p.chmod(p.stat().st_mode | stat.S_IXUSR)
    return str(p)


@pytest.mark.parametrize(
    "body, message",
    [
        (
            "read line; echo 'native engine broke' >&2; exit 3",
            "dht-master serve exited with status 3: native engine broke",
        ),
        ("read line; sleep 30", "no reply within 1 s"),
        ("read line; echo 'this is not json'", "not JSON"),
    ],
)
def test_native_crash_or_silence_fails_the_task(tmp_path, body, message):
    s = st.load(str(spec(tmp_path, '[[scenarios]]\nwindow = "0:1"\n')), "fmpy")
    s.engine, s.master_binary, s.timeout_s = "native", fake_master(tmp_path, body), 1.0
    for t in s.tasks:
        t.key = cache.task_key(s, t)
    doc = st.run(s, str(tmp_path / "out"), workers=1, dashboard_address="127.0.0.1:0", quiet=True)
    assert doc["counts"] == {"tasks": 2, "done": 2, "failed": 2, "cached": 0, "ok": 0}
    r = rows(tmp_path / "out")
    assert all(x["status"] == "failed" and message in x["message"] for x in r), [x["message"] for x in r]
    # the process was started again for the second task
    assert (tmp_path / "starts.txt").read_text().count("start") == 2


def test_fmpy_task_past_the_timeout_fails_with_the_message(tmp_path):
    """The FMPy engine holds a task to the task timeout between chunks of its steps."""
    s = st.load(str(spec(tmp_path, '[[scenarios]]\nwindow = "0:120"\n')), "fmpy")
    s.timeout_s = 0.02
    for t in s.tasks:
        t.key = cache.task_key(s, t)
    doc = st.run(s, str(tmp_path / "out"), workers=1, dashboard_address="127.0.0.1:0", quiet=True)
    assert doc["counts"] == {"tasks": 2, "done": 2, "failed": 2, "cached": 0, "ok": 0}
    r = rows(tmp_path / "out")
    assert all(x["status"] == "failed" and "time limit of 0.02 s" in x["message"] for x in r), [x["message"] for x in r]


def test_simulate_stops_at_its_timeout_and_not_before():
    from dht_harness.master import SimulationTimeout, simulate

    plant, ctrl = str(DIST / "DhtPlant.fmu"), str(DIST / "DhtBaselineController.fmu")
    with pytest.raises(SimulationTimeout, match=r"time limit of 1e-06 s, at t = \d"):
        simulate(plant, ctrl, lambda t: 0.0 * t, 5.0, timeout_s=1e-6)
    assert len(simulate(plant, ctrl, lambda t: 0.0 * t, 5.0, timeout_s=60.0).data) == 500


def test_server_survives_bad_requests_in_process(master_bin):
    """The client side of native.py against the real binary: an error reply, then a good one, same process."""
    bad = native.evaluate(master_bin, {"id": 1, "plant": "/nonexistent.fmu", "controller": "/nonexistent.fmu"})
    assert bad["status"] == "failed" and "nonexistent" in bad["message"]
    pid = native._SERVERS[master_bin].proc.pid
    good = native.evaluate(
        master_bin,
        {
            "id": 2,
            "plant": str(DIST / "DhtPlant.fmu"),
            "controller": str(DIST / "DhtBaselineController.fmu"),
            "window": [0.0, 2.0],
        },
    )
    assert good["status"] == "ok" and good["id"] == 2 and native._SERVERS[master_bin].proc.pid == pid


def test_engine_choice_checked_before_running(tmp_path, capsys, monkeypatch):
    p = spec(tmp_path, '[[scenarios]]\nwindow = "0:1"\n')
    monkeypatch.setattr(native, "find_master", lambda: None)
    out = tmp_path / "out"
    assert cli.main(["study", str(p), "--out", str(out), "--engine", "native"]) == 2
    err = capsys.readouterr().err
    assert "engine native: no dht-master binary" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
    s = st.load(str(p))  # auto without a binary: FMPy, with a warning
    assert s.engine == "fmpy" and any("runs on FMPy" in w for w in s.warnings)
    bad = spec(tmp_path, 'engine = "gpu"\n', "bad.toml")
    assert cli.main(["study", str(bad), "--out", str(out)]) == 2
    assert "engine 'gpu': expected one of auto, native, fmpy" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args, message",
    [
        (["--tls-cert", "c.pem"], "go with a --scheduler tls://HOST:PORT address"),
        (["--scheduler", "tls://127.0.0.1:9", "--tls-cert", "c.pem", "--tls-key", "k.pem"], "--tls-ca-file missing"),
        (
            ["--scheduler", "tls://127.0.0.1:9", "--tls-ca-file", "nope.pem", "--tls-cert", "c", "--tls-key", "k"],
            "--tls-ca-file nope.pem: no such file",
        ),
        (["--task-timeout", "0"], "--task-timeout 0: must be > 0 s"),
    ],
)
def test_cluster_options_exit_2(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    rc = cli.main(["study", str(ROOT / "studies" / "smoke.toml"), "--out", str(out), *args])
    err = capsys.readouterr().err
    assert rc == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()


def test_factors_and_groups(tmp_path):
    text = (
        '[[scenarios]]\nwindow = "0:1"\nplant_params = "ideal"\n[samples]\nmethod = "lhs"\nn = 4\nseed = 3\n'
        "link_copies = false\n[samples.parameters]\n"
        'friction = {factor = [0.8, 1.2], sets = ["plant.mu_d", "plant.mu_s"]}\n'
        '"plant.J_e" = {factor = [0.5, 0.6]}\n'
        'latency = {min = 0.0, max = 0.03, sets = ["plant.t_cmd_delay", "plant.t_meas_delay"]}\n'
    )
    s = st.load(str(spec(tmp_path, text)))
    ideal = s.scenarios[0].preset.values
    from dht_harness.master import model_description

    starts = {v.name: v.start for v in model_description(str(DIST / "DhtPlant.fmu")).modelVariables}

    def nominal(n):  # the preset's value, else the FMU's start value
        return float(ideal.get(n, starts[n]))

    assert s.parameters == ["friction", "plant.J_e", "latency"] and len(s.tasks) == 8
    for t in s.tasks:
        x = s.samples[t.sample]
        assert t.plant_values["mu_d"] == pytest.approx(x["friction"] * nominal("mu_d"))
        assert t.plant_values["mu_s"] == pytest.approx(x["friction"] * nominal("mu_s"))
        assert t.plant_values["J_e"] == pytest.approx(x["plant.J_e"] * nominal("J_e"))
        assert t.plant_values["t_cmd_delay"] == t.plant_values["t_meas_delay"] == x["latency"]
        assert "mu_clutch" not in t.controller_values and "I1" not in t.controller_values  # link_copies = false
    linked = st.load(str(spec(tmp_path, text.replace("link_copies = false\n", ""), "linked.toml")))
    assert all("mu_clutch" in t.controller_values for t in linked.tasks)
    grid = st.load(
        str(
            spec(
                tmp_path,
                '[[scenarios]]\nwindow = "0:1"\n[samples]\nmethod = "grid"\n'
                '[samples.parameters]\n"plant.m" = {factor = [0.9, 1.1]}\n'
                'bus = {values = [0.0, 0.02], sets = ["plant.t_cmd_delay"]}\n',
                "g.toml",
            )
        )
    )
    assert sorted({t.plant_values["m"] for t in grid.tasks}) == pytest.approx([0.9 * 1889.0, 1.1 * 1889.0])


@pytest.mark.parametrize(
    "text, message",
    [
        ("x = {factor = [0.8, 1.2]}\n", "or name a group and give the parameters it sets with sets = [...]"),
        ('x = {factor = [0.8, 1.2], sets = ["plant.nope"]}\n', "DhtPlant has no parameter 'nope'"),
        ("x = {factor = [0.8, 1.2], sets = []}\n", "sets must be a list"),
        ('x = {factor = [0.8], sets = ["plant.m"]}\n', "give the range [LO, HI]"),
        ('x = {factor = [0.0, 200.0], sets = ["plant.mu_d"]}\n', "above the variable's max"),
    ],
)
def test_bad_factor_exit_2(tmp_path, capsys, text, message):
    p = spec(
        tmp_path, '[[scenarios]]\nwindow = "0:1"\n[samples]\nmethod = "random"\nn = 3\n[samples.parameters]\n' + text
    )
    assert cli.main(["study", str(p), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err


def test_parquet_results(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    p = spec(
        tmp_path,
        '[[scenarios]]\nwindow = "0:2"\n[samples]\nmethod = "grid"\n[samples.parameters]\n"plant.m" = [1800, 1900.0]\n',
    )
    out = tmp_path / "out"
    assert (
        cli.main(
            ["study", str(p), "--out", str(out), "-q", "--format", "parquet", "--dashboard-address", "127.0.0.1:0"]
        )
        == 0
    )
    assert not (out / "results.csv").exists()
    t = pq.read_table(out / "results.parquet").to_pylist()
    assert [r["task"] for r in t] == [0, 1, 2, 3] and all(r["status"] == "ok" for r in t)
    assert sorted({r["plant.m"] for r in t}) == [1800.0, 1900.0]
    assert all(isinstance(r["plant.m"], float) and isinstance(r["cached"], bool) for r in t)
    assert json.loads((out / "study.json").read_text())["results"] == "results.parquet"
    # the same study as CSV: the same values, from the cache
    assert cli.main(["study", str(p), "--out", str(out), "-q"]) == 0
    for a, b in zip(rows(out), t):
        assert float(a["worst_max_abs_jerk"] or "nan") == pytest.approx(
            b["worst_max_abs_jerk"] or float("nan"), nan_ok=True
        )
