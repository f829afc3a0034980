"""The master, the command line and the SSP writer against two small stand-in FMUs (tests/mock_fmu).

These run without the project's FMUs: the stand-ins have the contract's
variable names and types and are compiled from C with the system compiler
(skipped when there is none).
"""

import logging
import os
import zipfile

import numpy as np
import pytest

from _helpers import harness
from dht_harness import cli, metrics, ssp
from dht_harness.cycle import load_wltc
from dht_harness.master import FmuError, simulate
from dht_harness.report import outputs as report


@pytest.fixture(scope="module")
def wltc():
    return load_wltc()


@pytest.fixture(scope="module")
def run700(mocks, wltc):
    return simulate(mocks[0], mocks[1], wltc.v_target, 700.0)


def test_connections_by_name(run700):
    conns = {(c.name, c.source, c.target) for c in run700.connections}
    assert ("v_target", "master", "controller") in conns
    for n in (
        "v_veh",
        "a_veh",
        "w_eng",
        "w_in",
        "w_out",
        "p_clutch",
        "T_eng",
        "clutch_state",
        "sync_state",
        "engine_state",
    ):
        assert (n, "plant", "controller") in conns
    for n in ("T_eng_req", "ign_enable", "T_isg_req", "T_tm_req", "p_clutch_cmd", "sync_cmd", "T_brake_req"):
        assert (n, "controller", "plant") in conns
    assert not any(c.name == "T_clutch" for c in run700.connections)
    assert len(run700.connections) == 18


def test_recording(run700, wltc):
    d = run700.data
    assert len(d) == 70000
    np.testing.assert_allclose(d["time"][:3], [0.0, 0.01, 0.02])
    assert d["time"][-1] == pytest.approx(699.99)
    for n in (
        "v_target",
        "v_veh",
        "w_eng",
        "w_in",
        "T_clutch",
        "T_eng",
        "T_isg",
        "T_tm",
        "E_slip",
        "mode",
        "sync_cmd",
        "ign_enable",
        "clutch_state",
        "T_dem",
        "v_ref",
    ):
        assert n in d.dtype.names
    assert d["mode"].dtype == np.int32 and d["v_veh"].dtype == np.float64
    np.testing.assert_allclose(d["v_target"], wltc.v_target(d["time"]))
    assert set(np.unique(d["mode"])) <= set(range(1, 8))
    # row k holds the commands computed at t_k from the plant outputs at t_k: the plant's pressure lags them
    assert np.max(d["p_clutch"]) > 0 and np.max(d["p_clutch_cmd"]) > 0
    assert run700.road_load == {"m": 1889.0, "Cd": 0.395, "A": 2.705, "f": 0.014, "rho": 1.2, "g": 9.81}
    assert run700.road_load_source["A"] == "plant parameter A"


def test_events_and_metrics(run700, wltc):
    m = metrics.evaluate(run700.data, run700.h, run700.road_load, wltc.time_s, wltc.speed_kmh)
    assert m["summary"]["count"] >= 3 and m["summary"]["complete"] == m["summary"]["count"]
    pe = m["paper_event"]
    assert abs(pe["t_start"] - 606.85) < 2.0
    assert pe["slip_work_J"] > 0 and pe["slip_work_J"] == pytest.approx(pe["slip_work_plant_J"], rel=0.05)


def test_window_is_a_crop_of_the_run_from_zero(run700):
    w = run700.crop(590.0, 620.0)
    assert w.data["time"][0] == pytest.approx(590.0) and w.data["time"][-1] == pytest.approx(620.0)
    assert len(w.data) == 3001 and w.window == (590.0, 620.0)


def test_logger_forwards_fmu_messages(mocks, wltc, caplog):
    with caplog.at_level(logging.INFO, logger="dht_harness.fmu"):
        simulate(mocks[0], mocks[1], wltc.v_target, 0.1)
    names = {r.name for r in caplog.records if "instantiated" in r.getMessage()}
    assert names == {"dht_harness.fmu.plant", "dht_harness.fmu.controller"}


def test_parameter_overrides(mocks, wltc):
    r = simulate(
        mocks[0], mocks[1], wltc.v_target, 700.0, plant_params={"m": 1500.0}, controller_params={"v_switch": 40.0 / 3.6}
    )
    assert r.road_load["m"] == 1500.0 and "override" in r.road_load_source["m"]
    ev = metrics.find_events(r.data["mode"], r.data["time"])
    assert ev and all(r.data["v_ref"][e.k_start] * 3.6 > 40.0 for e in ev)


def test_unknown_parameter_refused(mocks, wltc):
    with pytest.raises(FmuError, match="no variable named 'no_such'"):
        simulate(mocks[0], mocks[1], wltc.v_target, 1.0, plant_params={"no_such": 1.0})
    with pytest.raises(FmuError, match="causality output"):
        simulate(mocks[0], mocks[1], wltc.v_target, 1.0, plant_params={"v_veh": 1.0})


def test_fmu_failure_reports_status_and_log(mocks, wltc):
    # a negative start pressure makes the controller command a negative pressure, which the plant refuses
    with pytest.raises(FmuError) as ei:
        simulate(mocks[0], mocks[1], wltc.v_target, 700.0, controller_params={"p_start": -0.5})
    text = str(ei.value)
    assert "plant" in text and "fmi2DoStep" in text and "Error" in text
    assert "negative clutch pressure command" in text


def test_missing_fmu(tmp_path, wltc, mocks):
    with pytest.raises(FmuError, match="FMU not found"):
        simulate(str(tmp_path / "none.fmu"), mocks[1], wltc.v_target, 1.0)


def test_full_cycle_speed_of_the_master(mocks, wltc):
    r = simulate(mocks[0], mocks[1], wltc.v_target, 1800.0)
    assert len(r.data) == 180000
    print(f"\nstand-in FMUs, 180000 steps: {r.elapsed_s:.2f} s ({1e6 * r.elapsed_s / 180000:.1f} us/step)")
    assert r.elapsed_s < 20.0  # ~3-4 s on an idle core; generous for a shared machine


def test_cli_run_window(mocks, tmp_path, capsys):
    assert harness(mocks[0], mocks[1], "--window", "590:620", "--out", str(tmp_path)) == 0
    out = capsys.readouterr().out
    assert "E-to-H events" in out and "event nearest 606.85 s" in out
    csv = tmp_path / "MockController.csv"
    data, meta = report.read_csv(str(csv))
    assert data.dtype.names[0] == "time" and data["time"][0] == pytest.approx(590.0)
    assert data["time"][-1] == pytest.approx(620.0)
    # the default output interval: a row every 0.1 s (the metrics use every 10 ms step)
    assert len(data) == 301 and np.allclose(np.diff(data["time"]), 0.1)
    assert meta["units"]["time"] == "s" and set(meta["units"]) == set(data.dtype.names)
    assert (tmp_path / "MockController.metrics.json").is_file()
    pngs = sorted(p.name for p in (tmp_path / "plots").iterdir())
    # the report figures: the overview and the paper's event (the trace is WLTC class 3b)
    assert "MockController_overview.png" in pngs and any("event" in p for p in pngs) and len(pngs) == 2
    assert not [p for p in tmp_path.rglob("*.partial")]


def test_cli_errors_are_messages(mocks, tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,speed_kmh\n0,0\n1,-4\n")
    rc = harness(mocks[0], mocks[1], "--cycle", str(bad), "--out", str(tmp_path))
    err = capsys.readouterr().err
    assert rc == 2 and "line 3: negative speed" in err and "Traceback" not in err
    rc = harness(tmp_path / "missing.fmu", mocks[1], "--out", str(tmp_path))
    err = capsys.readouterr().err
    assert rc == 2 and "FMU not found" in err
    rc = harness(
        mocks[0], mocks[1], "--out", str(tmp_path), "--controller-param", "p_start=-0.5", "--no-plots", "--no-csv"
    )
    err = capsys.readouterr().err
    assert rc == 2 and "negative clutch pressure command" in err and "Traceback" not in err
    rc = harness(mocks[0], mocks[1], "--window", "620:590")
    assert rc == 2 and "T_START < T_STOP" in capsys.readouterr().err


def test_cli_help(capsys):
    with pytest.raises(SystemExit) as ei:
        cli.main(["--help"])
    assert ei.value.code == 0
    out = capsys.readouterr().out
    assert "run" in out and "compare" in out and "ssp" in out


def test_ssp_with_fmpy(mocks, wltc, tmp_path):
    path = ssp.write_ssp(mocks[0], mocks[1], str(tmp_path / "DhtSystem.ssp"))
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        text = z.read("SystemStructure.ssd").decode()
    assert {"SystemStructure.ssd", "resources/MockPlant.fmu", "resources/MockController.fmu"} <= names
    assert 'startConnector="v_target" endElement="controller"' in text
    res = ssp.simulate(path, wltc.v_target, 30.0)
    assert len(res) >= 3000
    rec = ssp.record_from_result(res)
    assert rec["v_veh"].max() * 3.6 > 20


def ssd_of(path):
    with zipfile.ZipFile(path) as z:
        return z.read("SystemStructure.ssd")


def test_ssd_validates_against_the_ssp_1_0_schema(mocks, tmp_path):
    """Against FMPy's copy of the SSP 1.0 schema (SystemStructureDescription.xsd, which includes
    SystemStructureCommon.xsd), with lxml (an FMPy dependency); the vendor annotation included."""
    import fmpy
    from lxml import etree

    xsd = os.path.join(os.path.dirname(fmpy.__file__), "ssp", "schema", "SystemStructureDescription.xsd")
    if not os.path.isfile(xsd):
        pytest.skip("this FMPy ships no SSP schema")
    schema = etree.XMLSchema(etree.parse(xsd))
    doc = etree.fromstring(ssd_of(ssp.write_ssp(mocks[0], mocks[1], str(tmp_path / "s.ssp"))))
    assert schema.validate(doc), schema.error_log
    # the schema's checks are real: a misplaced element fails
    bad = etree.fromstring(ssd_of(str(tmp_path / "s.ssp")))
    system = bad.find(f"{{{ssp.SSD_NS}}}System")
    system.insert(0, etree.Element(f"{{{ssp.SSD_NS}}}Annotations"))
    assert not schema.validate(bad)


def test_ssd_carries_what_omsimulator_reads(mocks, tmp_path):
    """OMSimulator's SSD importer (facts of its source, src/OMSimulatorLib/Model.cpp, System.cpp,
    SystemWC.cpp, ssd/Tags.cpp): it matches qualified names literally (the prefixes ssd, ssc, oms);
    the root holds only ssd:System, ssd:Units, ssd:Enumerations and ssd:DefaultExperiment
    (anything else: "wrong xml schema detected"); the system's type comes from
    ssd:Annotations/ssc:Annotation[@type="org.openmodelica"]/oms:Annotations/oms:SimulationInformation
    (without it: "Unable to add System"): oms:FixedStepMaster with a non-empty description, one of
    its weakly coupled masters (oms-ma, oms-mav, oms-mav2), makes a co-simulation system whose step
    is the stepSize attribute."""
    from lxml import etree

    root = etree.fromstring(ssd_of(ssp.write_ssp(mocks[0], mocks[1], str(tmp_path / "s.ssp"))))
    assert root.prefix == "ssd" and root.get("version") == "1.0"
    children = [etree.QName(c).localname for c in root]
    assert children[0] == "System" and set(children) <= {"System", "Units", "Enumerations", "DefaultExperiment"}
    system = root.find("ssd:System", root.nsmap)
    annotations = system.findall("ssd:Annotations", root.nsmap)
    assert len(annotations) == 1 and annotations[0].getparent() is system
    ann = annotations[0].find("ssc:Annotation", root.nsmap)
    assert ann.prefix == "ssc" and ann.get("type") == "org.openmodelica"
    oms = ann.find("oms:Annotations", root.nsmap)
    assert oms is not None and oms.prefix == "oms" and root.nsmap["oms"] == ssp.OMS_NS
    master = oms.find("oms:SimulationInformation/oms:FixedStepMaster", root.nsmap)
    assert master.get("description") in ("oms-ma", "oms-mav", "oms-mav2")
    assert float(master.get("stepSize")) == 0.01
    for comp in system.findall("ssd:Elements/ssd:Component", root.nsmap):
        assert comp.get("type") == "application/x-fmu-sharedlibrary" and comp.get("source").startswith("resources/")
    # and FMPy reads the annotated archive as before (read_ssd validates it too)
    from fmpy.ssp.ssd import read_ssd

    assert {e.name for e in read_ssd(str(tmp_path / "s.ssp"), validate=True).system.elements} == {"plant", "controller"}
