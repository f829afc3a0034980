"""dht-harness study: specifications (sampling, linked copies, bad input) and studies on a Dask LocalCluster
(every row once, the cache on a rerun, a failing task recorded once).

Needs the FMUs in dist/ (skipped when absent, failed with DHT_REQUIRE_FMUS=1) and dask[distributed].
"""

import csv
import json
import os
import shutil
from pathlib import Path

import pytest

from dht_harness import cli, study as st
from dht_harness.study import engines

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))
SMOKE = ROOT / "studies" / "smoke.toml"


@pytest.fixture(autouse=True)
def need_fmus(dist_fmus):
    return dist_fmus


def spec(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(f'plant = "{DIST / "DhtPlant.fmu"}"\n' + text)
    return p


CTRLS = f'controllers = ["{DIST / "DhtBaselineController.fmu"}", "{DIST / "DhtCoordinatedController.fmu"}"]\n'
EVENT = '[[scenarios]]\nwindow = "590:620"\n'


def rows(out):
    with open(Path(out) / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


# ----------------------------------------------------------------------------- specifications


def test_shipped_specs_expand():
    for name, n in (
        ("smoke", 12),
        ("sweep", 45),
        ("montecarlo", 384),
        ("montecarlo-wltc", 400),
        ("baseline-front", 216),
    ):
        s = st.load(str(ROOT / "studies" / f"{name}.toml"))
        assert len(s.tasks) == n, name
        assert len({t.index for t in s.tasks}) == n
    from dht_harness.calibrate import spec as calibrate

    for name in ("calibrate", "calibrate-tiny"):
        c = calibrate.load(str(ROOT / "studies" / f"{name}.toml"))
        assert c.variables and c.heldout is not None and len(c.study.controllers) == 1
    s = st.load(str(SMOKE))
    assert len(s.tasks) <= 12 and {sc.window for sc in s.scenarios} == {(590.0, 620.0)}
    assert len(s.controllers) == 2 and any(sc.extra_cmd_delay_s for sc in s.scenarios)


def test_grid_counts_and_values(tmp_path):
    s = st.load(
        str(
            spec(
                tmp_path,
                CTRLS
                + EVENT
                + '[samples]\nmethod = "grid"\n[samples.parameters]\n'
                '"plant.m" = [1700.0, 2100.0]\n'
                '"controller.kp_scale" = {min = 0.5, max = 1.5, n = 3}\n'.replace(
                    "kp_scale", _common_controller_parameter()
                ),
            )
        )
    )
    assert len(s.samples) == 6 and len(s.tasks) == 2 * 1 * 6
    assert sorted({x["plant.m"] for x in s.samples}) == [1700.0, 2100.0]
    name = "controller." + _common_controller_parameter()
    assert sorted({x[name] for x in s.samples}) == [0.5, 1.0, 1.5]


def _common_controller_parameter():
    """A Real parameter both controllers have, that is no copy of a plant value."""
    from dht_harness import vehicle
    from dht_harness.master import model_description

    mds = [model_description(str(DIST / f)) for f in ("DhtBaselineController.fmu", "DhtCoordinatedController.fmu")]
    copies = {lk.controller for lk in vehicle.LINKS}
    names = [
        {
            v.name
            for v in md.modelVariables
            if v.causality == "parameter"
            and v.type == "Real"
            and v.variability != "constant"
            and (v.min is None or float(v.min) <= 0.5)
            and (v.max is None or float(v.max) >= 1.5)
        }
        for md in mds
    ]
    common = sorted((names[0] & names[1]) - copies)
    assert common
    return common[0]


@pytest.mark.parametrize("method", ["random", "lhs"])
def test_random_and_lhs(tmp_path, method):
    text = (
        CTRLS + EVENT + f'[samples]\nmethod = "{method}"\nn = 10\nseed = 7\n[samples.parameters]\n'
        '"plant.m" = {min = 1700.0, max = 2100.0}\n"plant.mu_d" = {min = 0.10, max = 0.12}\n'
    )
    s = st.load(str(spec(tmp_path, text)))
    assert len(s.samples) == 10 and len(s.tasks) == 20
    m = [x["plant.m"] for x in s.samples]
    mu = [x["plant.mu_d"] for x in s.samples]
    assert all(1700.0 <= x <= 2100.0 for x in m) and all(0.10 <= x <= 0.12 for x in mu)
    assert len(set(m)) == 10
    if method == "lhs":  # one draw in each tenth of each range
        assert sorted(int((x - 1700.0) / 40.0) for x in m) == list(range(10))
        assert sorted(int((x - 0.10) / 0.002) for x in mu) == list(range(10))
    again = st.load(str(spec(tmp_path, text, "again.toml")))
    assert again.samples == s.samples  # seeded
    other = st.load(str(spec(tmp_path, text.replace("seed = 7", "seed = 8"), "other.toml")))
    assert other.samples != s.samples


def test_table_and_linked_copies(tmp_path):
    s = st.load(
        str(
            spec(
                tmp_path,
                CTRLS + EVENT + '[samples]\nmethod = "table"\n'
                'parameters = ["plant.m", "plant.mu_d", "controller.m_veh"]\n'
                "rows = [[2000.0, 0.11, 1500.0], [1800.0, 0.10, 1800.0]]\n",
            )
        )
    )
    assert len(s.samples) == 2 and len(s.tasks) == 4
    for t in s.tasks:
        smp = s.samples[t.sample]
        assert t.plant_values == {"m": smp["plant.m"], "mu_d": smp["plant.mu_d"]}
        # the controllers' copies of the plant's values, set together; the explicit value wins
        assert t.controller_values["mu_clutch"] == smp["plant.mu_d"]
        assert t.controller_values["m_veh"] == smp["controller.m_veh"]
        assert "m_eq" in t.controller_values
    grid = st.load(
        str(
            spec(
                tmp_path,
                CTRLS + EVENT + '[samples]\nmethod = "grid"\n[samples.parameters]\n"plant.m" = [2000.0]\n',
                "g.toml",
            )
        )
    )
    for t in grid.tasks:
        assert t.controller_values["m_veh"] == 2000.0 == t.plant_values["m"]
    assert len({t.key for t in grid.tasks}) == len(grid.tasks)


def test_extra_delay_and_preset(tmp_path):
    s = st.load(
        str(
            spec(
                tmp_path,
                CTRLS + '[[scenarios]]\nwindow = "590:620"\nplant_params = "ideal"\n'
                'extra_cmd_delay_s = [0.0, 0.02]\nmaster = ["gauss-seidel", "jacobi"]\n',
            )
        )
    )
    assert len(s.scenarios) == 4 and len(s.tasks) == 8
    base = s.scenarios[0].preset.values["t_cmd_delay"]
    for t in s.tasks:
        sc = s.scenarios[t.scenario]
        assert t.plant_values["t_cmd_delay"] == pytest.approx(base + sc.extra_cmd_delay_s)
    assert {sc.master for sc in s.scenarios} == {"gauss-seidel", "jacobi"}


@pytest.mark.parametrize(
    "text, message",
    [
        ('[samples]\nmethod = "grid"\n[samples.parameters]\n"plant.mm" = [1.0]\n', "DhtPlant has no parameter 'mm'"),
        ('[samples]\nmethod = "grid"\n[samples.parameters]\n"plant.m" = [-5.0]\n', "below the variable's min"),
        (
            '[samples]\nmethod = "lhs"\nn = 2\n[samples.parameters]\n"plant.mu_d" = {min = 0.5, max = 1.5}\n',
            "above the variable's max",
        ),
        (
            '[samples]\nmethod = "random"\nn = 0\n[samples.parameters]\n"plant.m" = {min = 1.0, max = 2.0}\n',
            "sample count",
        ),
        ('[samples]\nmethod = "grid"\n[samples.parameters]\n"plant.m" = []\n', "sample count of zero"),
        ('colour = "red"\n', "unknown key 'colour'"),
        ('[[scenarios]]\nwindwo = "1:2"\n', "unknown key 'windwo' (did you mean 'window'?)"),
        (
            '[samples]\nmethod = "grid"\n[samples.parameters]\n"controller.adrc_b0" = [1.0]\n',
            "DhtBaselineController has no parameter 'adrc_b0'",
        ),
        ("[[scenarios]]\nextra_cmd_delay_s = 0.5\n", "above the variable's max"),
        ('[[scenarios]]\nmaster = "newton"\n', "master 'newton'"),
    ],
)
def test_bad_spec_exit_2(tmp_path, capsys, text, message):
    out = tmp_path / "out"
    rc = cli.main(["study", str(spec(tmp_path, CTRLS + text)), "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith("dht-harness: error: SPEC ") and message in lines[0], err
    assert not out.exists()  # before any task runs


def test_unreachable_scheduler_exit_2(tmp_path, capsys):
    out = tmp_path / "out"
    rc = cli.main(["study", str(SMOKE), "--out", str(out), "--scheduler", "tcp://127.0.0.1:9", "-q"])
    err = capsys.readouterr().err
    assert rc == 2 and "--scheduler tcp://127.0.0.1:9: cannot reach the scheduler" in err
    assert len([x for x in err.splitlines() if x.strip()]) == 1
    assert not (out / "results.csv").exists()


# ----------------------------------------------------------------------------- studies on a LocalCluster


def test_smoke_study_and_rerun_from_cache(tmp_path, capsys):
    out = tmp_path / "smoke"
    assert cli.main(["study", str(SMOKE), "--out", str(out), "-q", "--dashboard-address", "127.0.0.1:0"]) == 0
    s = st.load(str(SMOKE))
    r = rows(out)
    assert [int(x["task"]) for x in r] == list(range(len(s.tasks)))  # every row once, in order
    assert len({x["key"] for x in r}) == len(r)
    assert all(x["status"] == "ok" and x["cached"] == "false" for x in r), [x["message"] for x in r]
    assert {x["controller"] for x in r} == {"DhtBaselineController", "DhtCoordinatedController"}
    for x in r:
        assert x["event"] == "paper" and 606.0 < float(x["event_t_start"]) < 608.0
        evs = json.loads(x["events_json"])
        assert len(evs) == int(x["events"]) >= 1
        assert float(x["event_max_abs_jerk"]) == pytest.approx(
            max(e["max_abs_jerk"] for e in evs if abs(e["t_start"] - 606.85) < 1)
        )
        sv = json.loads(x["start_values_json"])
        assert sv["plant"]["m"] == float(x["plant.m"]) == sv["controller"]["m_veh"]
    # the coordinated controller beats the baseline on the paper's event at every sample
    by = {(x["scenario"], x["plant.m"], x["controller"]): float(x["event_max_abs_jerk"]) for x in r}
    for (sc, m, c), j in by.items():
        if c == "DhtCoordinatedController":
            assert j < by[sc, m, "DhtBaselineController"]
    # times without float noise: a switch time is a multiple of the 10 ms step, written as such
    for x in r:
        assert len(x["event_switch_time_s"].split(".")[-1]) <= 2, x["event_switch_time_s"]
        for e in json.loads(x["events_json"]):
            assert len(repr(e["switch_time_s"]).split(".")[-1]) <= 2, e
    doc = json.loads((out / "study.json").read_text())
    assert doc["counts"] == {"tasks": 12, "done": 12, "failed": 0, "cached": 0, "ok": 12}
    assert doc["provenance"]["fmus"]["plant"]["sha256"] and doc["spec"]["sha256"]
    assert doc["provenance"]["experiment"]["cluster"]["workers"] >= 1
    assert len(list((out / "cache").glob("*.json"))) == 12
    first = (out / "results.csv").read_text()
    capsys.readouterr()

    assert cli.main(["study", str(SMOKE), "--out", str(out), "-q"]) == 0
    doc = json.loads((out / "study.json").read_text())
    assert doc["counts"]["cached"] == 12 and doc["counts"]["done"] == 0
    assert "12 from the cache" in capsys.readouterr().out
    again = rows(out)
    assert all(x["cached"] == "true" for x in again)
    strip = lambda rs: [{k: v for k, v in x.items() if k != "cached"} for x in rs]  # noqa: E731
    assert strip(again) == strip(r) and first != (out / "results.csv").read_text()


def test_failing_task_recorded_once(tmp_path):
    # mu_d above the plant's mu_s: the plant refuses it at initialization (its own check)
    p = spec(
        tmp_path,
        f'controllers = ["{DIST / "DhtCoordinatedController.fmu"}"]\n'
        + EVENT.replace("590", "600")
        + '[samples]\nmethod = "table"\nparameters = ["plant.mu_d"]\nrows = [[0.5], [0.12]]\n',
    )
    out = tmp_path / "out"
    doc = st.run(st.load(str(p)), str(out), workers=1, dashboard_address="127.0.0.1:0", quiet=True)
    assert doc["counts"] == {"tasks": 2, "done": 2, "failed": 1, "cached": 0, "ok": 1}
    bad, good = rows(out)
    assert bad["status"] == "failed" and good["status"] == "ok"
    assert "fmi2ExitInitializationMode" in bad["message"] and "mu_s" in bad["message"]
    # a rerun does not retry it
    doc = st.run(st.load(str(p)), str(out), quiet=True)
    assert doc["counts"] == {"tasks": 2, "done": 0, "failed": 1, "cached": 2, "ok": 1}
    assert rows(out)[0]["message"] == bad["message"]
    shutil.rmtree(out)


def test_ctrl_c_on_a_study_prints_one_line(tmp_path):
    """Ctrl-C in a terminal reaches the whole process group (here: a session of its own, signalled as a
    group): the workers do not print tracebacks, the command says it was interrupted, nothing is written
    but the cache."""
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "dht_harness", "study", str(SMOKE), "--out", str(out), "--engine", "fmpy"]
        + ["--workers", "2", "--dashboard-address", "127.0.0.1:0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    t0 = time.monotonic()
    while time.monotonic() - t0 < 120 and proc.poll() is None and not list((out / "cache").glob("*.json")):
        time.sleep(0.05)
    assert proc.poll() is None, "the study ended before it could be interrupted"
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=90)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    after = [
        ln
        for ln in err.splitlines()
        if ln.strip() and not ln.lstrip().startswith(("study smoke:", "dht-harness study"))
    ]
    assert after == ["dht-harness: interrupted; results not complete were not written"], err
    assert not (out / "results.csv").exists() and not (out / "study.json").exists()


def test_study_failures_in_the_last_line_and_all_failed_exits_1(tmp_path, capsys):
    head = f'controllers = ["{DIST / "DhtCoordinatedController.fmu"}"]\n' + EVENT.replace("590", "600")
    # mu_d above the plant's mu_s: refused at initialization
    some = spec(tmp_path, head + '[samples]\nmethod = "table"\nparameters = ["plant.mu_d"]\nrows = [[0.5], [0.12]]\n')
    opts = ["-q", "--workers", "1", "--dashboard-address", "127.0.0.1:0"]
    assert cli.main(["study", str(some), "--out", str(tmp_path / "some"), *opts]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("dht-harness study: 1 of 2 task(s) failed") and "fmi2ExitInitializationMode" in last
    every = tmp_path / "every.toml"
    every.write_text(head + '[samples]\nmethod = "table"\nparameters = ["plant.mu_d"]\nrows = [[0.5], [0.6]]\n')
    assert cli.main(["study", str(every), "--out", str(tmp_path / "every"), *opts]) == 1
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("dht-harness study: every task failed") and "2 x " in last, last
    assert (tmp_path / "every" / "results.csv").is_file()  # the failures are recorded


# ----------------------------------------------------------------------------- a real cluster, a worker killed


def test_worker_killed_mid_study(tmp_path):
    """`dask scheduler` and two `dask worker` processes (no nanny) on localhost; one worker is killed while the
    smoke study runs on them; the study completes on the other with every task's row exactly once."""
    import signal
    import subprocess
    import sys
    import time

    from distributed import Client

    dask_cmd = Path(sys.executable).with_name("dask")
    if not dask_cmd.is_file():
        pytest.skip(f"no {dask_cmd}")
    harness = Path(sys.executable).with_name("dht-harness")
    sched_file = tmp_path / "scheduler.json"
    logs = open(tmp_path / "cluster.log", "w")
    procs = []

    def start(*args):
        procs.append(subprocess.Popen([str(dask_cmd), *args], stdout=logs, stderr=subprocess.STDOUT))
        return procs[-1]

    out = tmp_path / "out"
    try:
        start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file))
        t0 = time.time()
        while not sched_file.is_file() and time.time() - t0 < 60:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        workers = [
            start(
                "worker",
                address,
                "--nthreads",
                "1",
                "--no-nanny",
                "--no-dashboard",
                "--host",
                "127.0.0.1",
                "--name",
                f"w{k}",
            )
            for k in range(2)
        ]
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        study = subprocess.Popen(
            [str(harness), "study", str(SMOKE), "--out", str(out), "--scheduler", address, "-q"],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        procs.append(study)
        t0 = time.time()
        while len(list((out / "cache").glob("*.json"))) < 2 and time.time() - t0 < 120 and study.poll() is None:
            time.sleep(0.1)
        assert study.poll() is None, study.communicate()[0]
        workers[0].send_signal(signal.SIGKILL)
        workers[0].wait(30)
        text = study.communicate(timeout=240)[0]
        assert study.returncode == 0, text
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()
        logs.close()
    r = rows(out)
    n = len(st.load(str(SMOKE)).tasks)
    assert sorted(int(x["task"]) for x in r) == list(range(n))  # every row exactly once
    assert all(x["status"] == "ok" for x in r), [x["message"] for x in r]
    doc = json.loads((out / "study.json").read_text())
    assert doc["counts"]["done"] == n and doc["counts"]["ok"] == n
    assert doc["provenance"]["experiment"]["cluster"]["local_cluster"] is False


def test_chunks_cover_every_task_once_in_order():
    keys = [f"k{i}" for i in range(1000)]
    for workers, size in ((2, engines.CHUNK_MAX), (None, 1), (64, 3)):
        cs = engines.chunks(keys, workers)
        assert [k for c in cs for k in c] == keys
        assert max(len(c) for c in cs) == size
        if workers:
            assert len(cs) >= engines.CHUNKS_PER_WORKER * workers or size == engines.CHUNK_MAX
            sizes = [len(c) for c in cs]
            assert sizes == sorted(sizes, reverse=True), "largest first"
            assert sizes[-engines.CHUNKS_PER_WORKER * workers :] == [1] * (engines.CHUNKS_PER_WORKER * workers)
    assert engines.chunks(keys[:3], 2) == [["k0"], ["k1"], ["k2"]]
