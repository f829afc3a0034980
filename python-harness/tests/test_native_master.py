"""The native Rust master (``dht-master``, crate master/) against this harness.

Both masters drive the same deterministic FMUs (dist/) with the same inputs (v_target by linear
interpolation of the same trace at the same communication points, the same step order and
connections), so their records must agree, and with them the metrics, which both compute with
the same code (eval; here through the dht_eval extension): what these tests compare is the
two masters' records, through the metrics (to 1e-9 relative, with an absolute floor of 1e-9)
and the CSV (the same header and the same values as written, 7 significant digits).

The binary is $DHT_MASTER, or built with ``cargo build --release -p master`` (honouring
$CARGO_TARGET_DIR). FMUs from $DHT_DIST (default dist/); tests skip when they or cargo are
missing.
"""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from dht_harness import metrics
from dht_harness.cycle import load_wltc
from dht_harness.master import STEP_S, simulate
from dht_harness.report import outputs as report

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))
PLANT = DIST / "DhtPlant.fmu"
CONTROLLERS = {"coordinated": DIST / "DhtCoordinatedController.fmu", "baseline": DIST / "DhtBaselineController.fmu"}
WINDOW = (590.0, 625.0)  # holds the paper's event at 606.85 s
REL = 1e-9
ABS = 1e-9

_missing = [p.name for p in [PLANT, *CONTROLLERS.values()] if not p.is_file()]
pytestmark = [
    pytest.mark.cosim,
    pytest.mark.skipif(
        bool(_missing), reason=f"{', '.join(_missing)} absent from {DIST}: cargo run --release -p packaging"
    ),
]


@pytest.fixture(scope="module")
def wltc():
    return load_wltc()


def run_native(binary, controller, out_dir, window=None, csv=True, jacobi=False, plant_params=None):
    args = [
        binary,
        "run",
        "--plant",
        str(PLANT),
        "--controller",
        str(controller),
        "--out",
        str(out_dir),
        "--name",
        "native",
        "-q",
    ]
    if jacobi:
        args.append("--jacobi")
    if plant_params:
        args += ["--plant-params", plant_params]
    if window:
        args += ["--window", f"{window[0]}:{window[1]}"]
    if not csv:
        args.append("--no-csv")
    subprocess.run(args, check=True)
    with open(out_dir / "native.metrics.json") as fh:
        return json.load(fh)


def run_python(controller, cycle, out_dir, window=None, csv=True, jacobi=False, plant_params=None):
    t_stop = window[1] + STEP_S if window else cycle.t_end
    kw = {"jacobi": True} if jacobi else {}
    if plant_params:
        kw["plant_params"] = plant_params
    res = simulate(str(PLANT), str(controller), cycle.v_target, t_stop, **kw)
    m = metrics.evaluate(res.data, res.h, res.road_load, cycle.time_s, cycle.speed_kmh, window=window)
    if csv:
        data = res.crop(*window).data if window else res.data
        report.write_csv(data, str(out_dir / "python.csv"), units=res.units)
    # through JSON like the files the CLI writes (NaN -> null)
    return json.loads(json.dumps(report.clean_value(m)))


def assert_same(native, py, path="", tol=REL):
    """Same keys, same structure, numbers equal to tol relative (abs floor ABS), others equal."""
    if isinstance(py, dict):
        assert isinstance(native, dict), path
        assert set(native) == set(py), f"{path}: keys {sorted(set(native) ^ set(py))} differ"
        for k in py:
            assert_same(native[k], py[k], f"{path}/{k}", tol)
    elif isinstance(py, list):
        assert isinstance(native, list) and len(native) == len(py), f"{path}: lengths differ"
        for i, (a, b) in enumerate(zip(native, py)):
            assert_same(a, b, f"{path}[{i}]", tol)
    elif isinstance(py, bool) or py is None or isinstance(py, str):
        assert native == py, f"{path}: {native!r} != {py!r}"
    elif isinstance(py, (int, float)):
        assert isinstance(native, (int, float)) and not isinstance(native, bool), f"{path}: {native!r}"
        assert math.isclose(native, py, rel_tol=tol, abs_tol=ABS), f"{path}: native {native!r} != python {py!r}"
    else:
        assert native == py, path


@pytest.mark.parametrize("kind,jacobi", [("coordinated", False), ("baseline", False), ("coordinated", True)])
def test_window_metrics_and_csv_agree(master_bin, wltc, tmp_path, kind, jacobi):
    ctrl = CONTROLLERS[kind]
    native = run_native(master_bin, ctrl, tmp_path, WINDOW, jacobi=jacobi)
    py = run_python(ctrl, wltc, tmp_path, WINDOW, jacobi=jacobi)
    for k in ("controller", "plant", "road_load_source", "wall_time_s", "cycle"):
        assert k in native, k
    assert native["wall_time_s"]["steps"] == int(round((WINDOW[1] + STEP_S) / STEP_S))
    assert native["cycle"]["name"] == "WLTC class 3b"
    assert_same({k: native[k] for k in py}, py)
    assert py["events"], "the window should hold an E-to-H event"

    # the same columns with the same units; the native header's comment lines are the harness's provenance
    (da, info_a), (db, info_b) = report.read_csv(tmp_path / "native.csv"), report.read_csv(tmp_path / "python.csv")
    assert da.dtype.names == db.dtype.names, "CSV headers differ"
    assert info_a["units"] == info_b["units"] and info_b["units"]["v_veh"] == "m/s", "CSV units differ"
    comments = info_a["comments"]
    assert comments[0].startswith("dht-master result: ") and comments[1].startswith("created: "), comments[:2]
    assert any(c.startswith("command: dht-master run ") for c in comments), comments
    na = np.column_stack([da[n] for n in da.dtype.names])
    nb = np.column_stack([db[n] for n in db.dtype.names])
    assert na.shape == nb.shape
    assert na[0, 0] == WINDOW[0] and na[-1, 0] == WINDOW[1]
    # as written with %.7g: equal to the 7th significant digit
    np.testing.assert_allclose(na, nb, rtol=5e-7, atol=1e-12)


@pytest.mark.parametrize("kind", ["coordinated", "baseline"])
def test_whole_cycle_metrics_agree(master_bin, wltc, tmp_path, kind):
    ctrl = CONTROLLERS[kind]
    native = run_native(master_bin, ctrl, tmp_path, csv=False)
    py = run_python(ctrl, wltc, tmp_path, csv=False)
    assert native["wall_time_s"]["steps"] == 180000
    assert_same({k: native[k] for k in py}, py)
    assert native["summary"]["count"] >= 1


@pytest.mark.parametrize("preset", ["ideal", "realistic"])
def test_preset_runs_agree(master_bin, wltc, tmp_path, preset):
    """--plant-params NAME: the same checked values, the same checksum, the same metrics."""
    from dht_harness import ssv

    p = ssv.load(preset, str(PLANT))
    native = run_native(master_bin, CONTROLLERS["coordinated"], tmp_path, WINDOW, csv=False, plant_params=preset)
    py = run_python(CONTROLLERS["coordinated"], wltc, tmp_path, WINDOW, csv=False, plant_params=p.values)
    rec = native["plant_preset"]
    assert (rec["name"], rec["sha256"], rec["values"]) == (p.name, p.sha256, p.values)
    assert Path(rec["file"]).read_bytes() == Path(p.path).read_bytes()
    assert_same({k: native[k] for k in py}, py)


@pytest.mark.parametrize(
    "plant, controller, message",
    [
        (CONTROLLERS["coordinated"], PLANT, "plant and controller swapped? --controller DhtPlant.fmu is a plant"),
        (CONTROLLERS["coordinated"], CONTROLLERS["baseline"], 'reads "v_target" as a controller does'),
        (PLANT, PLANT, '--controller DhtPlant.fmu: has no input "v_target"; it outputs v_veh'),
    ],
)
def test_native_refuses_swapped_fmus_before_the_run(master_bin, tmp_path, plant, controller, message):
    out = tmp_path / "o"
    args = [master_bin, "run", "--plant", str(plant), "--controller", str(controller), "--out", str(out), "-q"]
    r = subprocess.run(args + ["--window", "0:1"], capture_output=True, text=True)
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert r.stderr.count("\n") == 1 and not out.exists()


def test_serve_help_exits_0_with_the_request_format(master_bin):
    for args in (["serve", "--help"], ["serve", "-h"], ["--help"]):
        r = subprocess.run([master_bin, *args], capture_output=True, text=True)
        assert r.returncode == 0 and r.stderr == "", (args, r.stderr)
        for key in ('"plant"', '"controller"', '"window"', '"checkpoint_s"', '"status": "failed"'):
            assert key in r.stdout, (args, key)
    r = subprocess.run([master_bin, "serve", "extra"], capture_output=True, text=True)
    assert r.returncode == 2 and "serve takes no arguments" in r.stderr
