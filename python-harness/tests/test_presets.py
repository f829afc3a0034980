"""Plant parameter files (SSP 1.0 SSV, ``--plant-params``): the shipped presets, the reader's checks,
the command line (applied values, refused files, the record in metrics.json) and the SSP binding.

The command-line and SSP tests use the stand-in FMUs of tests/mock_fmu (skipped without a C
compiler); the tests marked cosim use dist/DhtPlant.fmu (skipped when it is absent).
"""

import hashlib
import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from _helpers import BASE, COORD, DIST, FMUS, PLANT, ROOT, harness, named_run, run_args
from dht_harness import cli, ssp, ssv
from dht_harness.cycle import load_wltc
from dht_harness.master import Slave
from dht_harness.report import outputs as report
from dht_harness.run.setup import PlantStart

COMMITTED_MD = ROOT / "modelDescription" / "DhtPlant.xml"

HEAD = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
    'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="{name}">\n'
    "  <ssv:Parameters>\n"
)
TAIL = "  </ssv:Parameters>\n</ssv:ParameterSet>\n"


def ssv_text(params, name="handmade"):
    """An SSV document from (name, element, value[, unit]) tuples."""
    body = ""
    for p in params:
        unit = f' unit="{p[3]}"' if len(p) > 3 else ""
        body += f'    <ssv:Parameter name="{p[0]}"><ssv:{p[1]} value="{p[2]}"{unit}/></ssv:Parameter>\n'
    return HEAD.format(name=name) + body + TAIL


def write(tmp_path, text, name="params.ssv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def xsd_validate(path):
    """Validate against FMPy's copy of the SSP 1.0 SSV schema (lxml is an FMPy dependency)."""
    import fmpy
    from lxml import etree

    xsd = Path(fmpy.__file__).parent / "ssp" / "schema" / "SystemStructureParameterValues.xsd"
    if not xsd.is_file():
        pytest.skip("this FMPy ships no SSV schema")
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    doc = etree.parse(str(path))
    assert schema.validate(doc), f"{path}: {schema.error_log}"


@pytest.fixture(scope="module")
def mock_md(mocks):
    from fmpy import read_model_description

    return read_model_description(mocks[0], validate=False)


# -- the shipped presets


def test_ideal_and_realistic_are_shipped():
    shipped = ssv.shipped()
    assert {"ideal", "realistic"} <= set(shipped)
    for name in ("ideal", "realistic"):
        assert ssv.resolve(name) == shipped[name]
        assert shipped[name].parent == ssv.PRESET_DIR


@pytest.mark.parametrize("name", ["ideal", "realistic"])
def test_shipped_presets_validate_against_the_ssv_schema(name):
    path = ssv.resolve(name)
    xsd_validate(path)
    set_name, params, digest = ssv.read_ssv(path)
    assert set_name == name and params
    assert digest == hashlib.sha256(path.read_bytes()).hexdigest()
    # FMPy's own reader agrees on names and types
    from fmpy.ssp.ssd import read_ssv

    fm = read_ssv(str(path), validate=True)
    assert [(p.name, p.type) for p in fm.parameters] == [(p.name, p.type) for p in params]


@pytest.mark.parametrize("name", ["ideal", "realistic"])
def test_shipped_presets_fit_the_committed_model_description(name):
    if not COMMITTED_MD.is_file():
        pytest.skip("not in a checkout (modelDescription/DhtPlant.xml absent)")
    from fmpy import read_model_description

    md = read_model_description(str(COMMITTED_MD), validate=False)
    preset = ssv.load(name, md)
    assert preset.name == name and len(preset.values) >= 2
    assert {"tau_isg", "tau_tm"} <= set(preset.values)


def test_both_presets_list_the_same_parameters():
    names = [[p.name for p in ssv.read_ssv(ssv.resolve(n))[1]] for n in ("ideal", "realistic")]
    assert names[0] == names[1]


# -- the reader's checks, against the stand-in plant's model description


def test_good_file_gives_typed_values(tmp_path, mock_md):
    p = write(
        tmp_path,
        ssv_text(
            [
                ("m", "Real", "1500.5", "kg"),
                ("gear_max", "Integer", "+1"),
                ("fault_flag", "Boolean", "1"),
                ("Cd", "Real", " 3E-1 "),
            ]
        ),
    )
    preset = ssv.load(str(p), mock_md)
    assert preset.values == {"m": 1500.5, "gear_max": 1, "fault_flag": True, "Cd": 0.3}
    assert type(preset.values["gear_max"]) is int and type(preset.values["fault_flag"]) is bool
    assert list(preset.values) == ["m", "gear_max", "fault_flag", "Cd"]
    assert preset.path == str(p.resolve()) and preset.name == "handmade"
    assert preset.sha256 == hashlib.sha256(p.read_bytes()).hexdigest()
    xsd_validate(p)


def test_reals_are_read_bit_for_bit(tmp_path, mock_md):
    xs = [0.1, 1 / 3, 5e-324, 1.7976931348623157e308, 2 * np.pi / 60]
    for x in xs:
        p = write(tmp_path, ssv_text([("m", "Real", repr(x))]))
        assert ssv.load(str(p), mock_md).values["m"] == x


@pytest.mark.parametrize(
    "params,message",
    [
        ([("no_such", "Real", "1")], "'no_such' is not a variable of the plant"),
        ([("v_veh", "Real", "1")], "'v_veh' is not a parameter of the plant"),
        ([("sync_cmd", "Integer", "1")], "'sync_cmd' is not a parameter"),
        ([("fault_flag", "Real", "1.0")], "the plant declares it Boolean, the file gives ssv:Real"),
        ([("m", "Boolean", "true")], "the plant declares it Real, the file gives ssv:Boolean"),
        ([("gear_max", "Real", "2.0")], "the plant declares it Integer, the file gives ssv:Real"),
        ([("m", "Integer", "1500")], "the plant declares it Real, the file gives ssv:Integer"),
        ([("gear_max", "Integer", "1.5")], "'1.5' is not an integer"),
        ([("gear_max", "Integer", "4294967297")], "does not fit a 32-bit Integer"),
        ([("fault_flag", "Boolean", "yes")], "'yes' is not a Boolean"),
        ([("m", "Real", "INF")], "'INF' is not finite"),
        ([("m", "Real", "NaN")], "'NaN' is not finite"),
        ([("m", "Real", "1e999")], "is not finite"),
        ([("m", "Real", "1,5")], "'1,5' is not a number"),
        ([("m", "Real", "1_000")], "'1_000' is not a number"),
        ([("m", "Real", "-1.0")], "below the variable's min 0.0"),
        ([("gear_max", "Integer", "0")], "below the variable's min 1"),
        ([("gear_max", "Integer", "3")], "above the variable's max 2"),
        ([("m", "Real", "1"), ("m", "Real", "2")], "'m' is listed twice"),
    ],
)
def test_bad_values_are_refused(tmp_path, mock_md, params, message):
    p = write(tmp_path, ssv_text(params))
    with pytest.raises(ssv.PresetError) as ei:
        ssv.load(str(p), mock_md)
    assert message in str(ei.value) and str(p) in str(ei.value)


@pytest.mark.parametrize(
    "text,message",
    [
        ("", "not well-formed XML"),
        (HEAD.format(name="x") + '    <ssv:Parameter name="m"><ssv:Real value="1"/>\n' + TAIL, "not well-formed XML"),
        ('<ParameterSet version="1.0" name="x"><Parameters/></ParameterSet>', "not an SSP 1.0 ssv:ParameterSet"),
        (HEAD.format(name="x").replace('version="1.0"', 'version="2.0"') + TAIL, "version '2.0'"),
        (HEAD.format(name="x").replace(' name="x"', "") + TAIL, "has no name attribute"),
        (HEAD.format(name="x") + '    <ssv:Parameter><ssv:Real value="1"/></ssv:Parameter>\n' + TAIL, "has no name"),
        (HEAD.format(name="x") + '    <ssv:Parameter name="m"/>\n' + TAIL, "expected one value element"),
        (
            HEAD.format(name="x") + '    <ssv:Parameter name="m"><ssv:Real/></ssv:Parameter>\n' + TAIL,
            "has no value attribute",
        ),
        (
            HEAD.format(name="x") + '    <ssv:Parameter name="m"><ssv:String value="a"/></ssv:Parameter>\n' + TAIL,
            "the file gives ssv:String",
        ),
        (HEAD.format(name="x") + '    <ssv:Thing name="m"/>\n' + TAIL, "unexpected element ssv:Thing"),
    ],
)
def test_broken_files_are_refused(tmp_path, mock_md, text, message):
    p = write(tmp_path, text)
    with pytest.raises(ssv.PresetError, match=message.replace("(", r"\(")):
        ssv.load(str(p), mock_md)


def test_missing_file_or_unknown_name(tmp_path):
    with pytest.raises(ssv.PresetError, match="no such file, and not the name of a shipped preset .*ideal"):
        ssv.resolve(str(tmp_path / "none.ssv"))
    with pytest.raises(ssv.PresetError, match="not the name of a shipped preset"):
        ssv.resolve("ideally")
    with pytest.raises(ssv.PresetError, match="not a file"):
        ssv.resolve(str(tmp_path))


# -- the command line with the stand-in FMUs


def run_cli(mocks, out, *extra):
    """The exit status of a two-second run of the stand-in FMUs (no CSV, no figures), its outputs named r in out."""
    return named_run(mocks[0], mocks[1], out, *extra, window="0:2")


def test_cli_applies_the_file_and_records_it(mocks, tmp_path, capsys):
    p = write(tmp_path, ssv_text([("m", "Real", "1500.0", "kg"), ("Cd", "Real", "0.3")]))
    assert run_cli(mocks, tmp_path / "a", "--plant-params", str(p)) == 0
    m = json.loads((tmp_path / "a" / "r.metrics.json").read_text())
    assert m["plant_preset"] == {
        "file": str(p.resolve()),
        "name": "handmade",
        "sha256": hashlib.sha256(p.read_bytes()).hexdigest(),
        "values": {"m": 1500.0, "Cd": 0.3},
    }
    assert m["plant_param_overrides"] == {} and m["controller_param_overrides"] == {}
    assert m["road_load_source"]["m"] == "plant parameter m (override)"
    # an explicit --plant-param wins over the file
    assert run_cli(mocks, tmp_path / "b", "--plant-params", str(p), "--plant-param", "m=1600") == 0
    m = json.loads((tmp_path / "b" / "r.metrics.json").read_text())
    assert m["plant_preset"]["values"]["m"] == 1500.0 and m["plant_param_overrides"] == {"m": 1600}
    # no file: recorded as none
    assert run_cli(mocks, tmp_path / "c") == 0
    m = json.loads((tmp_path / "c" / "r.metrics.json").read_text())
    assert m["plant_preset"] is None


def test_values_reach_the_fmu_and_overrides_win(mocks, tmp_path):
    p = write(
        tmp_path,
        ssv_text(
            [
                ("m", "Real", "1234.5"),
                ("gear_max", "Integer", "1"),
                ("fault_flag", "Boolean", "true"),
                ("g", "Real", "9.80665"),
            ]
        ),
    )
    start = PlantStart(
        cli.build_parser().parse_args(
            ["run", "--plant", mocks[0], "--plant-params", str(p), "--plant-param", "g=9.81"]
        ),
        mocks[0],
    )
    assert start.values == {"m": 1234.5, "gear_max": 1, "fault_flag": True, "g": 9.81}
    s = Slave(mocks[0], "plant")
    try:
        s.initialize(0.0, 1.0, start.values)
        vr = {n: s.vars[n].valueReference for n in start.values}
        assert s.fmu.getReal([vr["m"], vr["g"]]) == [1234.5, 9.81]
        assert s.fmu.getInteger([vr["gear_max"]]) == [1]
        assert s.fmu.getBoolean([vr["fault_flag"]]) == [True]
    finally:
        s.free()


def test_the_same_file_drives_the_simulation(mocks, tmp_path):
    """A heavier vehicle accelerates less under the same commands."""
    heavy = write(tmp_path, ssv_text([("m", "Real", "3000.0")]), "heavy.ssv")
    opts = ("--window", "0:30", "--no-plots", "--out", str(tmp_path))
    for name, extra in (("nominal", []), ("heavy", ["--plant-params", str(heavy)])):
        assert harness(mocks[0], mocks[1], *opts, "--name", name, *extra) == 0
    a = report.read_csv(str(tmp_path / "nominal.csv"))[0]
    b = report.read_csv(str(tmp_path / "heavy.csv"))[0]
    assert np.max(np.abs(a["v_veh"] - b["v_veh"])) > 0.01


@pytest.mark.parametrize(
    "case", ["missing", "broken", "unknown", "output", "type", "nonint", "nonfinite", "bounds", "badname"]
)
def test_cli_refuses_bad_files_before_running(mocks, tmp_path, capsys, case):
    texts = {
        "broken": "<ssv:ParameterSet",
        "unknown": ssv_text([("no_such", "Real", "1")]),
        "output": ssv_text([("v_veh", "Real", "1")]),
        "type": ssv_text([("fault_flag", "Real", "1.0")]),
        "nonint": ssv_text([("gear_max", "Integer", "1.5")]),
        "nonfinite": ssv_text([("m", "Real", "-INF")]),
        "bounds": ssv_text([("gear_max", "Integer", "5")]),
    }
    messages = {
        "missing": "no such file",
        "broken": "not well-formed XML",
        "unknown": "not a variable",
        "output": "not a parameter",
        "type": "the file gives ssv:Real",
        "nonint": "not an integer",
        "nonfinite": "not finite",
        "bounds": "above the variable's max 2",
        "badname": "not the name of a shipped preset",
    }
    arg = {"missing": str(tmp_path / "missing.ssv"), "badname": "unreal"}.get(case)
    if arg is None:
        arg = str(write(tmp_path, texts[case]))
    out = tmp_path / "out"
    for command in (
        ["run", "--controller", mocks[1], "--window", "0:1"],
        ["compare", "--controller", mocks[1], "--controller", mocks[1], "--window", "0:1"],
        ["ssp", "--controller", mocks[1], "--out", str(out / "x.ssp")],
    ):
        rc = cli.main(
            [
                "-q",
                command[0],
                "--plant",
                mocks[0],
                *command[1:],
                "--plant-params",
                arg,
                *(["--out", str(out)] if command[0] != "ssp" else []),
            ]
        )
        err = capsys.readouterr().err
        assert rc == 2, (command[0], err)
        assert messages[case] in err and "Traceback" not in err, err
        assert not out.exists(), f"{command[0]}: started although the file was refused"


def test_cli_help_names_the_option(capsys):
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    out = capsys.readouterr().out
    assert "--plant-params" in out and "ideal" in out


# -- SSP


def test_ssp_binds_the_file_to_the_plant(mocks, tmp_path):
    p = write(
        tmp_path,
        ssv_text([("m", "Real", "3000.0", "kg")]).replace(
            TAIL,
            '  </ssv:Parameters>\n  <ssv:Units><ssc:Unit name="kg"><ssc:BaseUnit kg="1"/></ssc:Unit></ssv:Units>\n'
            "</ssv:ParameterSet>\n",
        ),
        "my heavy car.ssv",
    )
    preset = ssv.load(str(p), mocks[0])
    path = ssp.write_ssp(mocks[0], mocks[1], str(tmp_path / "bound.ssp"), plant_preset=preset)
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        text = z.read("SystemStructure.ssd").decode()
        assert z.read("resources/my_heavy_car.ssv") == p.read_bytes()
    assert "resources/my_heavy_car.ssv" in names
    plant_block = text[text.index('<ssd:Component name="plant"') :]
    plant_block = plant_block[: plant_block.index("</ssd:Component>")]
    assert (
        '<ssd:ParameterBinding type="application/x-ssp-parameter-set" source="resources/my_heavy_car.ssv"/>'
        in plant_block
    )
    assert text.count("ParameterBinding ") == 1
    # FMPy reads the binding (and validates the bound file)
    from fmpy.ssp.ssd import read_ssd

    comps = {c.name: c for c in read_ssd(path, validate=True).system.elements}
    [binding] = comps["plant"].parameterBindings
    assert binding.source == "resources/my_heavy_car.ssv"
    assert [(q.name, q.value) for q in binding.parameterValues[0].parameters] == [("m", "3000.0")]
    assert not comps["controller"].parameterBindings
    ps = ssp.binding_parameter_set(path)
    assert [(q.name, q.value) for q in ps.parameters] == [("plant.m", 3000.0)]


def test_simulate_ssp_runs_with_a_binding_and_the_helper_applies_it(mocks, tmp_path):
    wltc = load_wltc()
    preset = ssv.load(str(write(tmp_path, ssv_text([("m", "Real", "3000.0")]))), mocks[0])
    plain = ssp.write_ssp(mocks[0], mocks[1], str(tmp_path / "plain.ssp"))
    bound = ssp.write_ssp(mocks[0], mocks[1], str(tmp_path / "bound.ssp"), plant_preset=preset)
    assert ssp.binding_parameter_set(plain) is None
    from fmpy.ssp.simulation import simulate_ssp

    kw = dict(stop_time=30.0, step_size=0.01, input={"v_target": wltc.v_target})
    # FMPy's simulate_ssp reads the binding but does not apply it: the same result as without
    r_fmpy = simulate_ssp(bound, **kw)
    r_plain = simulate_ssp(plain, **kw)
    np.testing.assert_array_equal(r_fmpy["plant.v_veh"], r_plain["plant.v_veh"])
    # the harness's helper passes the bound values as simulate_ssp's parameter_set
    r_bound = ssp.simulate(bound, wltc.v_target, 30.0)
    assert len(r_bound) == len(r_plain)
    assert np.max(np.abs(r_bound["plant.v_veh"] - r_plain["plant.v_veh"])) > 0.01


def test_cli_ssp_with_a_shipped_preset(tmp_path, capsys):
    if not (PLANT.is_file() and COORD.is_file()):
        pytest.skip(f"{PLANT.name} or {COORD.name} absent from {DIST}")
    out = tmp_path / "DhtSystem.ssp"
    args = run_args(PLANT, COORD, "--out", str(out), "--plant-params", "ideal", command="ssp", quiet=False)
    assert cli.main(args) == 0
    assert "resources/ideal.ssv" in capsys.readouterr().out
    with zipfile.ZipFile(out) as z:
        assert z.read("resources/ideal.ssv") == ssv.resolve("ideal").read_bytes()


def _ssp_check_rows(out: str):
    """The rows of the table `dht-harness ssp --check` prints: run label -> (start, switch time, slip, jerk)."""
    rows = {}
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 6 and cells[0].startswith(("dht-harness", "fmpy")):
            rows[cells[0]] = tuple(cells[2:])
    return rows


def test_cli_ssp_binds_a_controller_profile_and_simulate_ssp_applies_it(tmp_path, capsys):
    """--controller-params binds the profile to the controller component; the archive run through FMPy
    with the bound values gives the harness's Jacobi result with the same profile, not the default one."""
    if not (PLANT.is_file() and COORD.is_file()):
        pytest.skip(f"{PLANT.name} or {COORD.name} absent from {DIST}")
    rows = {}
    for profile in (None, "DhtCoordinatedController-paper"):
        out = tmp_path / f"{profile}.ssp"
        extra = ["--controller-params", profile] if profile else []
        args = run_args(PLANT, COORD, "--out", str(out), "--check", "25", *extra, command="ssp", quiet=False)
        assert cli.main(args) == 0
        captured = capsys.readouterr()
        text = captured.out
        # progress on stderr: the harness's two runs, then each simulate_ssp run with its time
        for what in ("Gauss-Seidel 0..25 s:", "Jacobi 0..25 s:", "==> fmpy.ssp.simulate_ssp", "    done in"):
            assert what in captured.err, (what, captured.err)
        rows[profile] = _ssp_check_rows(text)
        assert (
            rows[profile]["fmpy.ssp.simulate_ssp from 0 s"]
            == rows[profile]["dht-harness, Jacobi (like simulate_ssp), from 0 s"]
        )
    res = "resources/DhtCoordinatedController-paper.ssv"
    assert (
        f"controller parameters bound to {res}" in text
        and "controller parameters DhtCoordinatedController-paper" in text
    )
    with zipfile.ZipFile(out) as z:
        assert z.read(res) == ssv.resolve("DhtCoordinatedController-paper").read_bytes()
    ps = {q.name: q.value for q in ssp.binding_parameter_set(str(out)).parameters}
    profile = ssv.load_controller("DhtCoordinatedController-paper", str(COORD))
    assert ps == {f"controller.{k}": v for k, v in profile.values.items()}
    assert ps["controller.eng_sync_assist"] is False
    jacobi = "dht-harness, Jacobi (like simulate_ssp), from 0 s"
    assert rows[None][jacobi] != rows["DhtCoordinatedController-paper"][jacobi], "the profile changed nothing"


def test_cli_ssp_refuses_a_profile_that_is_not_the_controllers(tmp_path, capsys):
    if not (PLANT.is_file() and COORD.is_file()):
        pytest.skip(f"{PLANT.name} or {COORD.name} absent from {DIST}")
    out = tmp_path / "DhtSystem.ssp"
    args = run_args(PLANT, COORD, "--out", str(out), "--controller-params", "ideal", command="ssp")
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert "ideal" in err and "Traceback" not in err
    assert not out.exists()


# -- the project's plant


@pytest.mark.cosim
def test_handmade_file_on_the_project_plant(tmp_path):
    if not (PLANT.is_file() and COORD.is_file()):
        pytest.skip(f"{PLANT.name} or {COORD.name} absent from {DIST}: cargo run --release -p packaging")
    p = write(tmp_path, ssv_text([("m", "Real", "2100.0", "kg"), ("tau_tm", "Real", "0.025", "s")]))
    preset = ssv.load(str(p), str(PLANT))
    assert preset.values == {"m": 2100.0, "tau_tm": 0.025}
    s = Slave(str(PLANT), "plant")
    try:
        s.initialize(0.0, 1.0, preset.values)
        assert s.fmu.getReal([s.vars["m"].valueReference, s.vars["tau_tm"].valueReference]) == [2100.0, 0.025]
    finally:
        s.free()
    assert named_run(PLANT, COORD, tmp_path / "out", "--plant-params", str(p)) == 0
    m = json.loads((tmp_path / "out" / "r.metrics.json").read_text())
    assert m["plant_preset"]["values"] == {"m": 2100.0, "tau_tm": 0.025}
    assert m["plant_preset"]["sha256"] == hashlib.sha256(p.read_bytes()).hexdigest()
    # the plant refuses what its modelDescription refuses: a negative lag
    bad = write(tmp_path, ssv_text([("tau_tm", "Real", "-0.01", "s")]), "bad.ssv")
    with pytest.raises(ssv.PresetError, match="below the variable's min"):
        ssv.load(str(bad), str(PLANT))


@pytest.mark.cosim
@pytest.mark.parametrize("name", ["ideal", "realistic"])
def test_shipped_presets_fit_the_packaged_plant(name):
    if not PLANT.is_file():
        pytest.skip(f"{PLANT.name} absent from {DIST}: cargo run --release -p packaging")
    preset = ssv.load(name, str(PLANT))
    s = Slave(str(PLANT), "plant")
    try:
        s.initialize(0.0, 1.0, preset.values)  # the FMU accepts every value
    finally:
        s.free()


# -- controller profiles (--controller-params), with the packaged FMUs

needs_fmus = pytest.mark.skipif(not all((DIST / f).is_file() for f in FMUS), reason="packaged FMUs absent from dist/")


def profile_run(controller, out, profile="DhtCoordinatedController-paper"):
    """The arguments of a quiet one-second run of the project's plant and controller with a controller profile."""
    quick = ("--window", "0:1", "--no-plots", "--no-csv", "--out", str(out))
    return run_args(PLANT, controller, *quick, "--controller-params", profile)


@pytest.mark.parametrize("name", ["DhtCoordinatedController-paper", "DhtCoordinatedController-default"])
def test_controller_profiles_are_shipped_and_valid(name):
    path = ssv.resolve(name, "--controller-params")
    xsd_validate(path)
    set_name, params, _ = ssv.read_ssv(path)
    assert set_name == name and {p.name for p in params} >= {"adrc_t_delay", "adrc_h0"}


@needs_fmus
def test_controller_profile_applied_and_recorded(tmp_path):
    assert cli.main(profile_run(COORD, tmp_path / "a")) == 0
    (m,) = [json.loads(p.read_text()) for p in (tmp_path / "a").glob("*.metrics.json")]
    sv = m["provenance"]["fmus"]["controller"]["start_values"]
    assert sv["adrc_h0"]["value"] == 0.06 and sv["adrc_t_delay"]["value"] == 0.0
    assert sv["adrc_h0"]["source"] == "--controller-params DhtCoordinatedController-paper"


@needs_fmus
def test_controller_profile_refused_for_a_controller_without_its_parameters(tmp_path, capsys):
    assert cli.main(profile_run(BASE, tmp_path / "b")) == 2
    assert "DhtBaselineController has no parameter" in capsys.readouterr().err
    assert cli.main(profile_run(BASE, tmp_path / "b", str(tmp_path / "missing.ssv"))) == 2
