"""The modelDescription.xml of the four FMUs (the committed copies under modelDescription/, which
``cargo run -p packaging -- --check`` keeps equal to what the code generates, and the packaged
dist/*.fmu when present): every ModelStructure Unknown carries ``dependencies``, every Real and
Integer parameter has min and max, every unit is declared once (one name per unit across the
FMUs), the display units and quantities of the TypeDefinitions, the typed Integer codes; and the
harness refuses a non-integer value for an Integer parameter (exit status 2).
"""

import xml.etree.ElementTree as ET
import zipfile

import pytest

from _helpers import COORD, DIST, PLANT, ROOT, named_run

#: the plant and the controllers (their codes and nominal values), then the drive cycle
VEHICLE_MODELS = ["DhtPlant", "DhtCoordinatedController", "DhtBaselineController"]
MODELS = VEHICLE_MODELS + ["DhtDriveCycle"]


def committed(model):
    return ET.parse(ROOT / "modelDescription" / f"{model}.xml").getroot()


@pytest.fixture(params=MODELS)
def md(request):
    return request.param, committed(request.param)


@pytest.fixture(params=VEHICLE_MODELS)
def vehicle_md(request):
    return request.param, committed(request.param)


def variables(root):
    return root.find("ModelVariables").findall("ScalarVariable")


def type_element(sv):
    return next(iter(sv))


def simple_types(root):
    td = root.find("TypeDefinitions")
    return {} if td is None else {st.get("name"): st for st in td.findall("SimpleType")}


def test_every_unknown_has_dependencies(md):
    model, root = md
    ms = root.find("ModelStructure")
    n = len(variables(root))
    for element in ("Outputs", "InitialUnknowns"):
        unknowns = ms.find(element).findall("Unknown")
        assert unknowns, f"{model}: no {element}"
        for u in unknowns:
            assert "dependencies" in u.attrib, f"{model}: {element} Unknown {u.get('index')} has no dependencies"
            assert all(1 <= int(d) <= n for d in u.get("dependencies").split()), (model, u.attrib)
        if element == "Outputs":
            # computed in doStep: no output depends directly on an input
            assert all(u.get("dependencies") == "" for u in unknowns), model


def test_every_parameter_has_min_and_max(md):
    model, root = md
    types = simple_types(root)
    missing = []
    for sv in variables(root):
        if sv.get("causality") != "parameter":
            continue
        t = type_element(sv)
        if t.tag not in ("Real", "Integer"):
            continue
        declared = types.get(t.get("declaredType"))
        inherited = next(iter(declared)).attrib if declared is not None else {}
        lo, hi = t.get("min", inherited.get("min")), t.get("max", inherited.get("max"))
        if lo is None or hi is None:
            missing.append(sv.get("name"))
            continue
        assert float(lo) <= float(t.get("start")) <= float(hi), (model, sv.get("name"))
    assert not missing, f"{model}: parameters without min and max: {missing}"


def units_of(root):
    """name -> (base-unit exponents and factor/offset, display units) of UnitDefinitions."""
    out = {}
    for u in root.find("UnitDefinitions").findall("Unit"):
        assert u.get("name") not in out, f"unit {u.get('name')} declared twice"
        base = u.find("BaseUnit")
        key = tuple(sorted((k, float(v)) for k, v in (base.attrib if base is not None else {}).items()))
        out[u.get("name")] = (key, {d.get("name"): float(d.get("factor", "1")) for d in u.findall("DisplayUnit")})
    return out


def test_every_unit_is_declared_once_with_one_spelling():
    definition, quantity_of = {}, {}
    for model in MODELS:
        root = committed(model)
        units = units_of(root)
        used = {type_element(sv).get("unit") for sv in variables(root)} - {None}
        assert used <= set(units), f"{model}: undeclared units {used - set(units)}"
        for name, (key, _) in units.items():
            # the same name means the same unit in every FMU
            assert definition.setdefault(name, key) == key, f"{name} is defined differently in {model}"
        for st in simple_types(root).values():
            real = st.find("Real")
            if real is not None:
                quantity_of.setdefault(real.get("unit"), real.get("quantity"))
    # one spelling per unit: no two names for the same definition and quantity
    seen = {}
    for name, key in definition.items():
        other = seen.setdefault((key, quantity_of.get(name)), name)
        assert other == name, f"{other} and {name} are the same unit"
    assert "r/min" not in definition and "rpm" in definition


def test_display_units_and_quantities(vehicle_md):
    model, root = vehicle_md
    units = units_of(root)
    types = simple_types(root)
    expect = {
        "m/s": ("Velocity", "km/h", 3.6),
        "rad/s": ("AngularVelocity", "rpm", 9.54929658551372),
        "Pa": ("Pressure", "bar", 1e-5),
        "rad": ("Angle", "deg", 57.2957795130823),
    }
    for unit, (quantity, display, factor) in expect.items():
        if unit not in units:
            continue
        assert units[unit][1].get(display) == pytest.approx(factor, rel=1e-14), (model, unit, units[unit])
        st = [t for t in types.values() if t.find("Real") is not None and t.find("Real").get("unit") == unit]
        assert len(st) == 1, (model, unit)
        real = st[0].find("Real")
        assert (real.get("quantity"), real.get("displayUnit")) == (quantity, display), (model, unit)
    # every Real variable with a unit of a declared type refers to it
    by_unit = {t.find("Real").get("unit"): name for name, t in types.items() if t.find("Real") is not None}
    for sv in variables(root):
        t = type_element(sv)
        if t.tag == "Real" and t.get("unit") in by_unit:
            assert t.get("declaredType") == by_unit[t.get("unit")], (model, sv.get("name"))
    assert any(t.find("Real") is not None and t.find("Real").get("nominal") for t in types.values()), model


def test_codes_are_typed_integers_with_their_meaning(vehicle_md):
    model, root = vehicle_md
    types = simple_types(root)
    codes = {
        "clutch_state": "ClutchState",
        "clutch_state_meas": "ClutchState",
        "sync_state": "SyncState",
        "sync_state_meas": "SyncState",
        "sync_cmd": "SyncState",
        "sync_start": "SyncState",
        "engine_state": "EngineState",
        "engine_state_meas": "EngineState",
        "mode": "ControllerMode",
    }
    found = 0
    for sv in variables(root):
        name = sv.get("name")
        if name not in codes:
            continue
        found += 1
        t = type_element(sv)
        assert t.tag == "Integer" and t.get("declaredType") == codes[name], (model, name, t.attrib)
        st = types[codes[name]]
        integer = st.find("Integer")
        lo, hi = int(integer.get("min")), int(integer.get("max"))
        for k in range(lo, hi + 1):
            assert f"{k} " in st.get("description"), (model, codes[name], k)
    assert found >= 4, model
    if model != "DhtPlant":
        mode = types["ControllerMode"]
        assert mode.find("Integer").attrib == {"min": "1", "max": "12"}
        assert "7 hybrid drive" in mode.get("description")


@pytest.mark.parametrize("model", MODELS)
def test_packaged_fmus_carry_the_committed_description(model):
    fmu = DIST / f"{model}.fmu"
    if not fmu.is_file():
        pytest.skip(f"{fmu} absent: cargo run --release -p packaging")
    with zipfile.ZipFile(fmu) as z:
        assert z.read("modelDescription.xml") == (ROOT / "modelDescription" / f"{model}.xml").read_bytes()


@pytest.mark.cosim
@pytest.mark.parametrize(
    "value, message",
    [
        ("1.5", "sync_start: 1.5 is not an integer"),
        ("true", "sync_start: True is not a number"),
        ("1e10", "outside the range of a 32-bit Integer"),
    ],
)
def test_integer_parameter_refuses_a_non_integer(tmp_path, capsys, value, message):
    if not (PLANT.is_file() and COORD.is_file()):
        pytest.skip(f"FMUs absent from {DIST}: cargo run --release -p packaging")
    rc = named_run(PLANT, COORD, tmp_path / "out", "--plant-param", f"sync_start={value}")
    err = capsys.readouterr().err
    assert rc == 2, err
    assert message in err and err.startswith("dht-harness: error: "), err
    # a whole number is accepted, also written as a float
    rc = named_run(PLANT, COORD, tmp_path / "ok", "--plant-param", "sync_start=2.0")
    assert rc == 0, capsys.readouterr().err
