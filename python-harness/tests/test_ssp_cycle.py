"""DhtSystem.ssp with the drive-cycle FMU: the archive drives itself.

``fmpy.ssp.simulate_ssp`` on the archive that ``dht-harness ssp`` writes, with no input at all,
follows the WLTC within the +-2 km/h band; the controller reads the cycle component's v_target,
which is the harness's v_target at the same instant bit for bit; ``--cycle CSV`` bakes another
trace into the cycle FMU's copy, and a trace the reader refuses writes nothing (exit status 2).
The SSD carries OMSimulator's annotation in the system and in the DefaultExperiment.

The default run covers the first DHT_SSP_STOP_S = 120 s of the WLTC (FMPy's simulate_ssp runs about
5 simulated seconds per wall second here); the whole cycle::

    DHT_SSP_STOP_S=1800 pytest python-harness/tests/test_ssp_cycle.py -k follows
"""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from _helpers import DIST
from dht_harness import metrics, ssp
from dht_harness.cycle import load_cycle, load_wltc

STOP_S = float(os.environ.get("DHT_SSP_STOP_S", "120"))
FMUS = {
    k: DIST / f"{v}.fmu"
    for k, v in [("plant", "DhtPlant"), ("ctrl", "DhtCoordinatedController"), ("cycle", "DhtDriveCycle")]
}
NS = {"ssd": ssp.SSD_NS, "ssc": ssp.SSC_NS, "oms": ssp.OMS_NS}

pytestmark = pytest.mark.cosim


@pytest.fixture(scope="module")
def fmus():
    missing = [str(p) for p in FMUS.values() if not p.is_file()]
    if missing:
        message = f"{missing} not found: build them with `cargo run --release -p packaging`"
        if os.environ.get("DHT_REQUIRE_FMUS") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return {k: str(v) for k, v in FMUS.items()}


def harness(*args):
    return subprocess.run([sys.executable, "-m", "dht_harness", *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def archive(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("ssp") / "DhtSystem.ssp"
    r = harness(
        "ssp", "--plant", fmus["plant"], "--controller", fmus["ctrl"], "--cycle-fmu", fmus["cycle"], "--out", str(out)
    )
    assert r.returncode == 0, r.stderr
    assert "the cycle FMU's WLTC class 3b" in r.stdout
    return str(out)


def ssd(path):
    return ET.fromstring(zipfile.ZipFile(path).read("SystemStructure.ssd"))


def test_the_system_has_three_components_and_no_input(archive):
    root = ssd(archive)
    system = root.find("ssd:System", NS)
    assert {c.get("name") for c in system.find("ssd:Elements", NS)} == {"plant", "controller", "cycle"}
    assert [c.get("name") for c in system.find("ssd:Connectors", NS) if c.get("kind") == "input"] == []
    cons = [c.attrib for c in system.find("ssd:Connections", NS)]
    assert {
        "startElement": "cycle",
        "startConnector": "v_target",
        "endElement": "controller",
        "endConnector": "v_target",
    } in cons
    # OMSimulator's annotation in the system (its type) and in the DefaultExperiment (its result settings)
    assert (
        system.find("ssd:Annotations/ssc:Annotation/oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS)
        is not None
    )
    info = root.find(
        "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/oms:Annotations/oms:SimulationInformation", NS
    )
    assert info is not None and info.get("resultFile") == "DhtSystem_res.mat"
    assert not ssp.has_system_input(archive)
    # FMPy validates the SSD against the SSP 1.0 schema
    from fmpy.ssp.ssd import read_ssd

    read_ssd(archive, validate=True)


def test_simulate_ssp_with_no_input_follows_the_wltc(archive):
    from fmpy.ssp.simulation import simulate_ssp

    res = simulate_ssp(archive, stop_time=STOP_S, step_size=0.01)
    wltc = load_wltc()
    t = res["time"] + 0.01  # the row at `time` holds the values after the step from there
    # the controller reads the cycle FMU's output: the harness's v_target at the same instant, bit for bit
    np.testing.assert_array_equal(res["controller.v_target"], wltc.v_target(np.round(t, 6)))
    band = metrics.speed_band(t, res["plant.v_veh"], wltc.v_target(t), wltc.time_s, wltc.speed_kmh)
    assert band["max_dev_kmh"] <= 2.0, band
    assert band["inside_regulation_band"], band
    assert res["plant.v_veh"].max() > 40.0 / 3.6  # the car drives (the first WLTC hill reaches 44 km/h)


def test_a_baked_trace_is_played(fmus, tmp_path):
    from fmpy.ssp.simulation import simulate_ssp

    csv = tmp_path / "ramp.csv"
    csv.write_text("time_s,speed_kmh\n0,0\n5,0\n15,36\n30,36\n")
    out = tmp_path / "ramp.ssp"
    r = harness(
        "ssp",
        "--plant",
        fmus["plant"],
        "--controller",
        fmus["ctrl"],
        "--cycle-fmu",
        fmus["cycle"],
        "--cycle",
        str(csv),
        "--out",
        str(out),
    )
    assert r.returncode == 0, r.stderr
    assert "baked in as resources/cycle.csv" in r.stdout
    inner = zipfile.ZipFile(zipfile.ZipFile(out).open("resources/DhtDriveCycle.fmu"))
    assert inner.read("resources/cycle.csv") == csv.read_bytes()
    assert "resources/wltc_class3b.csv" in inner.namelist()
    res = simulate_ssp(str(out), stop_time=20.0, step_size=0.01)
    ramp = load_cycle(csv)
    t = res["time"] + 0.01
    np.testing.assert_array_equal(res["controller.v_target"], ramp.v_target(np.round(t, 6)))
    assert abs(res["plant.v_veh"][-1] * 3.6 - 36.0) < 2.0


@pytest.mark.parametrize(
    "text,message",
    [("time_s,speed_kmh\n0,0\n1,200\n", "m/s^2"), ("time_s,speed\n0,0\n1,1\n", "speed_kmh"), (None, "not found")],
)
def test_a_refused_trace_writes_nothing(fmus, tmp_path, text, message):
    csv = tmp_path / "bad.csv"
    if text is not None:
        csv.write_text(text)
    out = tmp_path / "bad.ssp"
    r = harness(
        "ssp",
        "--plant",
        fmus["plant"],
        "--controller",
        fmus["ctrl"],
        "--cycle-fmu",
        fmus["cycle"],
        "--cycle",
        str(csv),
        "--out",
        str(out),
    )
    assert r.returncode == 2 and message in r.stderr, (r.returncode, r.stderr)
    assert not out.exists()
