"""The FMI 3.0 Co-Simulation archives (dist/fmi3/*.fmu, the same libraries as the FMI 2.0 ones with
the FMI 3.0 model description) through FMPy: ``validate_fmu`` finds no problem, the model
description carries the 2.0 one's variables, units and capabilities, ``simulate_fmu`` of each FMU
gives the FMI 2.0 archive's result bit for bit, plant + controller coupled by name for 60 s of the
WLTC through FMI 3.0 give the FMI 2.0 records bit for bit (both controllers), and bad input (a
wrong instantiation token, a call out of sequence, an unknown value reference, a missing trace) is
fmi3Error with a log message.
"""

import os
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from _helpers import DIST
from dht_harness.cycle import load_wltc
from dht_harness.master import simulate

MODELS = ["DhtPlant", "DhtCoordinatedController", "DhtBaselineController", "DhtDriveCycle"]
CONTROLLERS = ["DhtCoordinatedController", "DhtBaselineController"]


def path(model, version):
    p = DIST / ("fmi3" if version == 3 else "") / f"{model}.fmu"
    if not p.is_file():
        message = f"{p} not found: build it with `cargo run --release -p packaging`"
        if os.environ.get("DHT_REQUIRE_FMUS") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return str(p)


def test_mode_and_state_codes_are_enumerations():
    """The controllers' mode and every clutch, synchronizer and engine state code are Enumeration
    variables in FMI 3.0 (Integer in FMI 2.0), the alive counters stay Int32."""
    want = {
        "DhtPlant": ["clutch_state", "sync_state", "engine_state", "sync_cmd", "sync_phase"],
        "DhtCoordinatedController": ["mode", "sync_cmd", "clutch_state_meas", "sync_state_meas", "engine_state_meas"],
        "DhtBaselineController": ["mode", "sync_cmd", "clutch_state_meas", "sync_state_meas", "engine_state_meas"],
    }
    for model, names in want.items():
        v3 = {v.name: v for v in read_model_description(path(model, 3)).modelVariables}
        v2 = {v.name: v for v in read_model_description(path(model, 2)).modelVariables}
        assert [v3[n].type for n in names] == ["Enumeration"] * len(names), model
        assert [v2[n].type for n in names] == ["Integer"] * len(names), model
        assert {v.type for n, v in v3.items() if n.startswith("alive_")} == {"Int32"}, model


@pytest.mark.parametrize("model", MODELS)
def test_validate_and_model_description(model):
    p3 = path(model, 3)
    assert validate_fmu(p3) == []
    md3, md2 = read_model_description(p3, validate=True), read_model_description(path(model, 2))
    assert md3.fmiVersion == "3.0" and md3.guid == md2.guid
    cs = md3.coSimulation
    # FMPy keeps the FMI 2.0 attribute names; the XML spells them as FMI 3.0 does
    assert cs.modelIdentifier == model and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    xml = zipfile.ZipFile(p3).read("modelDescription.xml").decode()
    assert 'canGetAndSetFMUState="true"' in xml and 'canSerializeFMUState="true"' in xml
    assert cs.canHandleVariableCommunicationStepSize
    assert f"binaries/x86_64-linux/{model}.so" in zipfile.ZipFile(p3).namelist()
    v3 = {v.name: v for v in md3.modelVariables}
    assert v3.pop("time").causality == "independent"
    type3 = {"Float64": "Real", "Int32": "Integer", "Enumeration": "Integer", "Boolean": "Boolean", "String": "String"}
    for v in md2.modelVariables:
        w = v3.pop(v.name)
        assert (w.valueReference, w.causality, w.variability, type3[w.type]) == (
            v.valueReference,
            v.causality,
            v.variability,
            v.type,
        )
        assert (w.unit, w.min, w.max) == (v.unit, v.min, v.max), v.name
        if w.type == "Enumeration":  # a code type with one item per code of the FMI 2.0 Integer's range
            assert v.declaredType.name == w.declaredType.name, v.name
            values = [item.value for item in w.declaredType.items]
            assert values == [str(c) for c in range(int(v.min), int(v.max) + 1)], (v.name, values)
        if v.type == "Real" and v.declaredType is not None:
            assert (w.declaredType.name, w.declaredType.displayUnit) == (
                v.declaredType.name,
                v.declaredType.displayUnit,
            )
    assert v3 == {}
    assert sorted(u.variable.name for u in md3.outputs) == sorted(u.variable.name for u in md2.outputs)


@pytest.mark.parametrize("model", MODELS)
def test_simulate_fmu_gives_the_fmi2_result(model):
    kw = dict(stop_time=3.0, step_size=0.01, output_interval=0.01)
    r3, r2 = simulate_fmu(path(model, 3), **kw), simulate_fmu(path(model, 2), **kw)
    assert len(r3) == len(r2) == 301
    for name in r2.dtype.names:
        np.testing.assert_array_equal(r3[name], r2[name], err_msg=name)


class Slave:
    """One FMU through FMPy's FMU2Slave or FMU3Slave, with the by-name view the loop needs."""

    def __init__(self, model, version, name):
        p = path(model, version)
        self.md = read_model_description(p)
        self.dir = extract(p)
        cls = FMU3Slave if version == 3 else FMU2Slave
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=model, instanceName=name)
        self.version = version
        self.fmu.instantiate()
        if version == 3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.vars = {v.name: v for v in self.md.modelVariables}

    def get(self, names):
        out = {}
        for n in names:
            v = self.vars[n]
            if v.type in ("Real", "Float64"):
                f = self.fmu.getFloat64 if self.version == 3 else self.fmu.getReal
            elif v.type == "Enumeration" and self.version == 3:
                f = self.fmu.getInt64
            elif v.type in ("Integer", "Int32"):
                f = self.fmu.getInt32 if self.version == 3 else self.fmu.getInteger
            else:
                f = self.fmu.getBoolean
            out[n] = f([v.valueReference])[0]
        return out

    def set(self, values):
        for n, x in values.items():
            v = self.vars[n]
            if v.type in ("Real", "Float64"):
                (self.fmu.setFloat64 if self.version == 3 else self.fmu.setReal)([v.valueReference], [x])
            elif v.type == "Enumeration" and self.version == 3:
                self.fmu.setInt64([v.valueReference], [int(x)])
            elif v.type in ("Integer", "Int32"):
                (self.fmu.setInt32 if self.version == 3 else self.fmu.setInteger)([v.valueReference], [int(x)])
            else:
                self.fmu.setBoolean([v.valueReference], [bool(x)])

    def step(self, t, h):
        self.fmu.doStep(t, h)

    def outputs(self):
        return [v.name for v in self.md.modelVariables if v.causality == "output"]

    def inputs(self):
        return [v.name for v in self.md.modelVariables if v.causality == "input"]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def closed_loop(controller, version, t_stop=60.0, h=0.01):
    """Gauss-Seidel plant + controller by name on the WLTC (the harness's rule): every output of both FMUs per step."""
    wltc = load_wltc()
    plant, ctrl = Slave("DhtPlant", version, "plant"), Slave(controller, version, "controller")
    p_out, c_out = plant.outputs(), ctrl.outputs()
    p2c = [n for n in ctrl.inputs() if n in p_out]
    c2p = [n for n in plant.inputs() if n in c_out]
    rows, t = [], 0.0
    for k in range(int(round(t_stop / h))):
        y = plant.get(p_out)
        ctrl.set({**{n: y[n] for n in p2c}, "v_target": float(wltc.v_target(round(k * h, 9)))})
        ctrl.step(t, h)
        u = ctrl.get(c_out)
        plant.set({n: u[n] for n in c2p})
        plant.step(t, h)
        rows.append(tuple(y.values()) + tuple(u.values()))
        t += h
    plant.close()
    ctrl.close()
    return rows


@pytest.mark.cosim
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_closed_loop_through_fmi3_gives_the_fmi2_records(controller):
    r3, r2 = closed_loop(controller, 3), closed_loop(controller, 2)
    assert len(r3) == len(r2) == 6000
    assert np.array_equal(np.array(r3, dtype=float), np.array(r2, dtype=float))
    assert max(r[0] for r in r3) > 40.0 / 3.6  # the car drives (v_veh is the plant's first output)


def test_bad_input_is_fmi3_error_with_a_message(tmp_path):
    p = path("DhtDriveCycle", 3)
    md = read_model_description(p)
    d = extract(p, unzipdir=tmp_path / "fmu")
    messages = []

    def log(env, status, category, message):
        messages.append(message.decode())

    wrong = FMU3Slave(
        guid="{00000000-0000-0000-0000-000000000000}",
        unzipDirectory=d,
        modelIdentifier="DhtDriveCycle",
        instanceName="x",
    )
    with pytest.raises(Exception, match="Failed to instantiate"):
        wrong.instantiate(logMessage=log)
    assert any("instantiationToken" in m and "does not match" in m for m in messages), messages

    fmu = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="DhtDriveCycle", instanceName="y")
    fmu.instantiate(logMessage=log)
    messages.clear()
    with pytest.raises(FMICallException):
        fmu.doStep(0.0, 0.01)
    assert any(m.startswith("fmi3DoStep: illegal call sequence") for m in messages), messages
    with pytest.raises(FMICallException):
        fmu.setFloat64([999], [1.0])
    assert any(m == "fmi3SetFloat64: unknown value reference 999" for m in messages), messages
    fmu.setString([10], ["missing.csv"])
    fmu.enterInitializationMode(startTime=0.0)
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert any(m.startswith("fmi3ExitInitializationMode: ") and "missing.csv: file not found" in m for m in messages), (
        messages
    )
    fmu.freeInstance()


@pytest.mark.cosim
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_harness_master_runs_fmi3_like_fmi2(controller):
    """dht_harness.master.simulate loads the FMI 3.0 archives itself (FMU3Slave, the fmi3 functions in
    the same batches and step loop): 90 s of the WLTC, both exchange orders, give the FMI 2.0 record
    byte for byte (every column, its name and its unit)."""
    wltc = load_wltc()
    for jacobi in (False, True):
        r3, r2 = (
            simulate(path("DhtPlant", v), path(controller, v), wltc.v_target, 90.0, jacobi=jacobi) for v in (3, 2)
        )
        assert r3.data.dtype.names == r2.data.dtype.names and r3.units == r2.units
        assert len(r3.data) == 9000 and r3.data.tobytes() == r2.data.tobytes(), (controller, jacobi)
        assert r3.data["v_veh"].max() > 40.0 / 3.6 and r3.plant_guid == r2.plant_guid


def _csv_rows(p):
    """The lines of a result CSV without its comment lines (provenance: FMU paths and hashes)."""
    return [line for line in p.read_text().splitlines() if not line.startswith("#")]


@pytest.mark.cosim
def test_fmi_version_option_of_both_masters(tmp_path, master_bin, monkeypatch):
    """``--fmi-version 3`` of dht-harness run and dht-master run picks dist/fmi3/ and writes the CSV of
    the FMI 2.0 run (90 s); an FMI 2.0 FMU given by path with --fmi-version 3 is refused (exit 2)."""
    import subprocess

    from dht_harness import cli

    path("DhtPlant", 3), path("DhtCoordinatedController", 3)
    monkeypatch.setenv("DHT_FMU_DIR", str(DIST))
    for v in ("2", "3"):
        args = ["-q", "run", "--fmi-version", v, "--window", "0:90", "--plots", "none", "--out", str(tmp_path / v)]
        assert cli.main([*args, "--name", "r"]) == 0
        subprocess.run(
            [master_bin, "run", "--fmi-version", v, "--window", "0:90", "-q", "--out", str(tmp_path / v)], check=True
        )
    assert _csv_rows(tmp_path / "3" / "r.csv") == _csv_rows(tmp_path / "2" / "r.csv")
    # dht-master's CSV has its provenance in comment lines too (FMU paths and hashes differ)
    native = [_csv_rows(tmp_path / v / "DhtCoordinatedController.csv") for v in ("3", "2")]
    assert len(native[0]) == 9002 and native[0] == native[1], "FMI 3.0 and 2.0 records of dht-master differ"
    fmi2_plant = str(DIST / "DhtPlant.fmu")
    assert cli.main(["-q", "run", "--fmi-version", "3", "--plant", fmi2_plant, "--window", "0:1", "--no-csv"]) == 2
    p = subprocess.run(
        [master_bin, "run", "--fmi-version", "3", "--plant", fmi2_plant, "--out", str(tmp_path / "x")],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2 and "not FMI 3.0 as --fmi-version asks" in p.stderr, p.stderr
