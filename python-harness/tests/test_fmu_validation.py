"""Validation of the packaged FMUs in dist/ with FMPy.

Each shipped FMU must pass ``fmpy.validation.validate_fmu`` without a single
problem, expose its model description and binary for this platform, and
simulate through ``fmpy.simulate_fmu``: the plant with a TM torque ramp (the
vehicle moves forward), each controller with a constant target speed, the
drive cycle playing the WLTC from its resources (exactly the harness's
v_target at every output point) and refusing a trace it cannot read.

The FMUs are built by ``cargo run --release -p packaging`` (scripts/test.sh
does it before running pytest). A missing file skips its tests with a message
naming the command, unless DHT_REQUIRE_FMUS=1 (set by scripts/test.sh), which
turns it into a failure. DHT_FMU_DIR overrides the dist/ location.
"""

import os
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

REPO = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_FMU_DIR", REPO / "dist"))
PLANT = "DhtPlant"
CONTROLLERS = ["DhtCoordinatedController", "DhtBaselineController"]
CYCLE = "DhtDriveCycle"
SHIPPED = [PLANT] + CONTROLLERS + [CYCLE]

# Test FMUs (cargo run --release -p packaging -- --include-test-fmus) are
# validated too when present.
EXTRA = sorted(p.stem for p in DIST.glob("*.fmu") if p.stem not in SHIPPED)


def fmu_path(model_identifier):
    path = DIST / f"{model_identifier}.fmu"
    if not path.is_file():
        message = f"{path} not found: build it with `cargo run --release -p packaging` (scripts/test.sh does)"
        if os.environ.get("DHT_REQUIRE_FMUS") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return str(path)


def var(md, name):
    for v in md.modelVariables:
        if v.name == name:
            return v
    raise AssertionError(f"{md.modelName} has no variable {name!r}")


@pytest.mark.parametrize("model_identifier", SHIPPED + EXTRA)
def test_validate_fmu_reports_no_problems(model_identifier):
    problems = validate_fmu(fmu_path(model_identifier))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("model_identifier", SHIPPED + EXTRA)
def test_archive_layout_and_model_description(model_identifier, capsys):
    path = fmu_path(model_identifier)
    md = read_model_description(path, validate=True)
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None
    assert md.coSimulation.modelIdentifier == model_identifier
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert md.modelExchange is None
    assert md.guid
    assert md.defaultExperiment is not None and md.defaultExperiment.stepSize

    names = zipfile.ZipFile(path).namelist()
    assert "modelDescription.xml" in names
    assert "documentation/index.html" in names
    assert fmpy.platform in fmpy.supported_platforms(path), names
    ext = {"linux64": "so", "linux32": "so", "darwin64": "dylib", "win64": "dll", "win32": "dll"}[fmpy.platform]
    assert f"binaries/{fmpy.platform}/{model_identifier}.{ext}" in names

    # every output listed once in ModelStructure/Outputs, every unit declared
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert sorted(u.variable.name for u in md.outputs) == sorted(v.name for v in outputs)
    units = {u.name for u in md.unitDefinitions}
    assert all(v.unit in units for v in md.modelVariables if v.unit)

    fmpy.dump(path)
    out = capsys.readouterr().out
    assert md.modelName in out and "Variables" in out


@pytest.mark.cosim
def test_plant_moves_forward_under_tm_torque():
    path = fmu_path(PLANT)
    md = read_model_description(path)
    assert var(md, "T_tm_req").causality == "input"
    for name in ["v_veh", "a_veh", "x_veh", "w_out", "E_residual"]:
        assert var(md, name).causality == "output"

    # TM torque ramp 0 -> 120 N.m in 1 s, then held; engine off (no
    # ignition, no torque), clutch open, synchronizer neutral, no brake.
    # The TM sits on the AMT output shaft, so it drives the wheels alone.
    fields = [
        ("time", np.float64),
        ("T_tm_req", np.float64),
        ("T_eng_req", np.float64),
        ("ign_enable", np.bool_),
        ("T_isg_req", np.float64),
        ("p_clutch_cmd", np.float64),
        ("sync_cmd", np.int32),
        ("T_brake_req", np.float64),
    ]
    signals = np.array(
        [
            (0.0, 0.0, 0.0, False, 0.0, 0.0, 0, 0.0),
            (1.0, 120.0, 0.0, False, 0.0, 0.0, 0, 0.0),
            (4.0, 120.0, 0.0, False, 0.0, 0.0, 0, 0.0),
        ],
        dtype=fields,
    )
    result = simulate_fmu(
        path,
        start_time=0.0,
        stop_time=4.0,
        output_interval=0.01,
        input=signals,
        output=["v_veh", "a_veh", "x_veh", "w_out", "E_residual"],
    )
    assert result["time"][-1] == pytest.approx(4.0)
    for name in ["v_veh", "a_veh", "x_veh", "w_out"]:
        assert np.all(np.isfinite(result[name])), name
    assert result["v_veh"][0] == pytest.approx(0.0, abs=1e-9)
    assert result["v_veh"][-1] > 0.5, "the vehicle moves forward under positive TM torque"
    assert result["x_veh"][-1] > 0.0
    assert np.all(np.diff(result["x_veh"]) >= -1e-9), "no rolling backwards"
    assert result["w_out"][-1] > 0.0


@pytest.mark.cosim
@pytest.mark.parametrize("model_identifier", CONTROLLERS)
def test_controller_simulates_with_constant_target_speed(model_identifier):
    path = fmu_path(model_identifier)
    md = read_model_description(path)
    assert var(md, "v_target").causality == "input"
    for name in ["mode", "T_dem", "T_tm_req", "T_eng_req", "p_clutch_cmd", "sync_cmd", "ign_enable"]:
        assert var(md, name).causality == "output"

    # v_target = 10 m/s from the master; every plant-fed input held at its
    # start value (a standing vehicle).
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    dtype = {"Real": np.float64, "Integer": np.int32, "Boolean": np.bool_}
    fields = [("time", np.float64)] + [(v.name, dtype[v.type]) for v in inputs]

    def start(v):
        if v.name == "v_target":
            return 10.0
        if v.type == "Boolean":
            return v.start in (True, "true", "1")
        return dtype[v.type](v.start)

    row = tuple(start(v) for v in inputs)
    signals = np.array([(0.0,) + row, (3.0,) + row], dtype=fields)
    result = simulate_fmu(
        path,
        start_time=0.0,
        stop_time=3.0,
        output_interval=0.01,
        input=signals,
        output=["mode", "T_dem", "T_tm_req", "T_eng_req", "p_clutch_cmd", "v_ref"],
    )
    assert result["time"][-1] == pytest.approx(3.0)
    for name in ["T_dem", "T_tm_req", "T_eng_req", "p_clutch_cmd", "v_ref"]:
        assert np.all(np.isfinite(result[name])), name
    assert np.all(result["mode"] >= 1)
    # standing vehicle (v_veh keeps its start value) and a 10 m/s target:
    # the driver asks for positive wheel torque
    assert result["T_dem"][-1] > 0.0
    assert result["p_clutch_cmd"].min() >= 0.0


def test_drive_cycle_plays_the_wltc_from_its_resources():
    from dht_harness.cycle import load_wltc

    path = fmu_path(CYCLE)
    assert "resources/wltc_class3b.csv" in zipfile.ZipFile(path).namelist()
    # the output is declared like the controllers' input: m/s, shown in km/h
    out = var(read_model_description(path), "v_target")
    inp = var(read_model_description(fmu_path(CONTROLLERS[0])), "v_target")
    assert out.causality == "output" and inp.causality == "input"
    for v in (out, inp):
        assert (v.unit, v.declaredType.name, v.declaredType.displayUnit) == ("m/s", "Velocity", "km/h")
    result = simulate_fmu(
        path, stop_time=1800.0, step_size=0.01, output_interval=0.5, output=["v_target", "v_target_accel"]
    )
    wltc = load_wltc()
    assert result["time"][-1] == pytest.approx(1800.0)
    # the harness's input at the same times (FMPy records the outputs at its communication points)
    np.testing.assert_array_equal(result["v_target"], wltc.v_target(np.round(result["time"], 9)))
    assert result["v_target"].max() == pytest.approx(131.3 / 3.6)
    assert np.all(np.abs(result["v_target_accel"]) < 2.5)


def test_drive_cycle_refuses_a_trace_it_cannot_read(tmp_path):
    from fmpy.fmi1 import FMICallException

    path = fmu_path(CYCLE)
    bad = tmp_path / "jump.csv"
    bad.write_text("time_s,speed_kmh\n0,0\n1,200\n")
    messages = []

    def logger(component, instance, status, category, message):
        messages.append(message.decode())

    for value, text in [("missing.csv", "file not found"), (str(bad), "m/s^2")]:
        messages.clear()
        with pytest.raises(FMICallException):
            simulate_fmu(path, stop_time=1.0, start_values={"cycle_file": value}, logger=logger)
        assert any(m.startswith("fmi2ExitInitializationMode: ") and text in m for m in messages), messages
