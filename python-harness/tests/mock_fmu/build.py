"""Build the two stand-in FMUs of mock.c (MockPlant.fmu, MockController.fmu) with the system C compiler."""

import os
import shutil
import subprocess
import uuid
import xml.etree.ElementTree as ET
import zipfile

import fmpy

HERE = os.path.dirname(os.path.abspath(__file__))

REPO = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
#: The plant's committed modelDescription: the mock plant has its inputs and outputs (names, types, order).
PLANT_MD = os.path.join(REPO, "modelDescription", "DhtPlant.xml")


def plant_interface(path=PLANT_MD):
    """The plant's inputs and outputs, {causality: [(name, type)]} in document order, without the bus copies *_meas."""
    io = {"input": [], "output": []}
    for sv in ET.parse(path).getroot().iter("ScalarVariable"):
        if sv.get("causality") in io and not sv.get("name").endswith("_meas"):
            io[sv.get("causality")].append((sv.get("name"), next(iter(sv)).tag))
    return io


def numbered(variables, first):
    """(name, type, value reference) of each (name, type), grouped by type as in first and numbered from first[type]."""
    other = {t for _, t in variables} - set(first)
    if other:
        raise ValueError(f"mock.c has no value references for the type(s) {', '.join(sorted(other))}")
    out = []
    for typ, vr in first.items():
        out += [(name, typ, vr + k) for k, name in enumerate(n for n, t in variables if t == typ)]
    return out


# mock.c reads and writes the variables by value reference: Reals r[vr], Integers i[vr - 100], Booleans b[vr - 200]
_PLANT_IO = plant_interface()
PLANT = {
    "out": numbered(_PLANT_IO["output"], {"Real": 0, "Integer": 100}),
    "in": numbered(_PLANT_IO["input"], {"Real": 30, "Integer": 110, "Boolean": 200}),
    # (name, type, vr, start[, min, max]); gear_max and fault_flag are read by nothing (they give the
    # parameter-file checks an Integer with bounds and a Boolean)
    "par": [
        ("m", "Real", 40, 1889.0, 0.0),
        ("Cd", "Real", 41, 0.395),
        ("A", "Real", 42, 2.705),
        ("f", "Real", 43, 0.014),
        ("rho", "Real", 44, 1.2),
        ("g", "Real", 45, 9.81),
        ("gear_max", "Integer", 112, 2, 1, 2),
        ("fault_flag", "Boolean", 203, "false"),
    ],
}
CONTROLLER = {
    "in": [
        ("v_target", "Real", 0),
        ("v_veh", "Real", 1),
        ("a_veh", "Real", 2),
        ("w_eng", "Real", 3),
        ("w_in", "Real", 4),
        ("w_out", "Real", 5),
        ("p_clutch", "Real", 6),
        ("T_eng", "Real", 7),
        ("clutch_state", "Integer", 100),
        ("sync_state", "Integer", 101),
        ("engine_state", "Integer", 102),
    ],
    # a command for every plant input, and the demanded torque, the reference speed and the mode
    "out": numbered(
        _PLANT_IO["input"] + [("T_dem", "Real"), ("v_ref", "Real"), ("mode", "Integer")],
        {"Real": 10, "Integer": 110, "Boolean": 200},
    ),
    "par": [("p_start", "Real", 20, 0.1), ("v_switch", "Real", 21, 24.0 / 3.6)],
}


def _xml(model_id, spec):
    guid = "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, model_id)) + "}"
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<fmiModelDescription fmiVersion="2.0" modelName="{model_id}" guid="{guid}" '
        f'variableNamingConvention="flat" numberOfEventIndicators="0">',
        f'  <CoSimulation modelIdentifier="{model_id}" canHandleVariableCommunicationStepSize="true"/>',
        "  <ModelVariables>",
    ]
    outputs = []
    idx = 0
    for kind, caus in (("par", "parameter"), ("in", "input"), ("out", "output")):
        for item in spec.get(kind, []):
            name, typ, vr = item[:3]
            idx += 1
            if caus == "parameter":
                bounds = "".join(f' {k}="{x}"' for k, x in zip(("min", "max"), item[4:6]))
                attr, start = 'variability="fixed" initial="exact"', f'{bounds} start="{item[3]}"'
            elif caus == "input":
                attr = 'variability="continuous"' if typ == "Real" else 'variability="discrete"'
                start = ' start="false"' if typ == "Boolean" else ' start="0"'
            else:
                attr = (
                    'variability="continuous"' if typ == "Real" else 'variability="discrete"'
                ) + ' initial="calculated"'
                start = ""
                outputs.append(idx)
            lines.append(
                f'    <ScalarVariable name="{name}" valueReference="{vr}" causality="{caus}" {attr}>'
                f"<{typ}{start}/></ScalarVariable>"
            )
    lines.append("  </ModelVariables>")
    lines.append(
        "  <ModelStructure><Outputs>"
        + "".join(f'<Unknown index="{i}"/>' for i in outputs)
        + "</Outputs></ModelStructure>"
    )
    lines.append("</fmiModelDescription>")
    return "\n".join(lines)


def build(outdir):
    """Compile and package both mocks into outdir; returns (plant_fmu, controller_fmu)."""
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise RuntimeError("no C compiler")
    include = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
    os.makedirs(outdir, exist_ok=True)
    out = []
    for model_id, define, spec in (
        ("MockPlant", "MOCK_PLANT", PLANT),
        ("MockController", "MOCK_CONTROLLER", CONTROLLER),
    ):
        so = os.path.join(outdir, model_id + ".so")
        subprocess.run(
            [
                cc,
                "-O2",
                "-shared",
                "-fPIC",
                f"-D{define}",
                "-DFMI2_FUNCTION_PREFIX=",
                "-I",
                include,
                os.path.join(HERE, "mock.c"),
                "-o",
                so,
                "-lm",
            ],
            check=True,
        )
        fmu = os.path.join(outdir, model_id + ".fmu")
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", _xml(model_id, spec))
            z.write(so, f"binaries/{fmpy.platform}/{model_id}.so")
        out.append(fmu)
    return tuple(out)


if __name__ == "__main__":
    import sys

    print(build(sys.argv[1] if len(sys.argv) > 1 else "/tmp/mockfmu"))
