"""Plant parameter presets: SSP 1.0 parameter-value files (SSV).

The packaging tool writes the plant's presets (``ideal.ssv``, ``realistic.ssv``,
generated from ``dht_plant::presets``) into ``dist/presets/``; the same files
are shipped with this package (``dht_harness/presets/``) and checked against
the code by ``cargo run -p packaging -- --check``. ``--plant-params`` takes
one of their names or the path of any SSV file.

An SSV file is applied as start values of the plant FMU, before
initialization. It is read with the standard library (``xml.etree``) and
checked against the plant's modelDescription.xml before a run starts:

- the root is ``ssv:ParameterSet`` (namespace
  ``http://ssp-standard.org/SSP1/SystemStructureParameterValues``) with
  ``version`` 1.x, holding ``ssv:Parameters``; no parameter is listed twice;
- every name is a parameter of the plant (causality ``parameter``, not
  constant);
- the value element is the variable's type: ``ssv:Real`` for a Real (a
  finite xs:double), ``ssv:Integer`` for an Integer or Enumeration (an
  xs:int), ``ssv:Boolean`` for a Boolean (``true``, ``false``, ``1``, ``0``);
- the value lies inside the variable's ``min``/``max``.

Anything else raises :class:`PresetError` (a ``ValueError``) naming the file
and the parameter; the command line prints it and exits with status 2.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple

SSV_NS = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
_Q = "{" + SSV_NS + "}"
#: the presets shipped with the package (committed copies of dist/presets/)
PRESET_DIR = Path(__file__).resolve().parent / "presets"

_DOUBLE = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
_NONFINITE = {"INF", "+INF", "-INF", "NaN"}
_INT = re.compile(r"[+-]?\d+")
_BOOL = {"true": True, "1": True, "false": False, "0": False}
_VALUE_TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration", "Binary")
I32 = (-(2**31), 2**31 - 1)


class PresetError(ValueError):
    """A parameter file that cannot be applied to the plant."""


@dataclass
class SsvParameter:
    name: str
    type: str  # Real, Integer, Boolean, String, Enumeration or Binary (the SSV element)
    text: str  # the value attribute as written
    unit: Optional[str] = None


@dataclass
class Preset:
    """A parameter file checked against the plant: values to set as start values."""

    path: str  # absolute path of the file
    name: str  # the ParameterSet's name attribute
    sha256: str  # of the file's bytes
    values: Dict[str, object] = field(default_factory=dict)  # name -> float / int / bool, file order

    def record(self) -> Dict[str, object]:
        """What a result's metrics.json records of the preset."""
        return {"file": self.path, "name": self.name, "sha256": self.sha256, "values": dict(self.values)}


def shipped() -> Dict[str, Path]:
    """The presets shipped with the package: name -> path."""
    if not PRESET_DIR.is_dir():
        return {}
    return {p.stem: p for p in sorted(PRESET_DIR.glob("*.ssv"))}


def resolve(file_or_name: str, option: str = "--plant-params") -> Path:
    """The file ``file_or_name`` names: an existing path, else a shipped preset of that name."""
    p = Path(file_or_name)
    if p.is_file():
        return p
    if p.exists():
        raise PresetError(f"{option} {file_or_name!r}: not a file")
    known = shipped()
    if file_or_name in known:
        return known[file_or_name]
    names = ", ".join(known) or "none installed"
    raise PresetError(f"{option} {file_or_name!r}: no such file, and not the name of a shipped preset ({names})")


def read_ssv(path) -> Tuple[str, List[SsvParameter], str]:
    """(ParameterSet name, parameters in file order, SHA-256 of the bytes) of an SSV file."""
    path = str(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as e:
        raise PresetError(f"{path}: cannot read: {e.strerror or e}") from None
    digest = hashlib.sha256(raw).hexdigest()
    try:
        root = ET.fromstring(raw)
    except ET.ParseError as e:
        raise PresetError(f"{path}: not well-formed XML: {e}") from None
    if root.tag != _Q + "ParameterSet":
        raise PresetError(
            f"{path}: the root element is {_pretty(root.tag)}, not an SSP 1.0 ssv:ParameterSet (namespace {SSV_NS})"
        )
    version = (root.get("version") or "").strip()
    if not re.fullmatch(r"1[.][0-9]+(-.*)?", version):
        raise PresetError(f"{path}: ssv:ParameterSet version {root.get('version')!r}; this reader takes SSP 1.x")
    set_name = root.get("name")
    if set_name is None:
        raise PresetError(f"{path}: ssv:ParameterSet has no name attribute")
    blocks = root.findall(_Q + "Parameters")
    if len(blocks) != 1:
        raise PresetError(f"{path}: ssv:ParameterSet needs exactly one ssv:Parameters element, has {len(blocks)}")
    params: List[SsvParameter] = []
    seen = set()
    for i, el in enumerate(blocks[0], 1):
        if not isinstance(el.tag, str):  # comments, processing instructions
            continue
        if el.tag != _Q + "Parameter":
            raise PresetError(f"{path}: unexpected element {_pretty(el.tag)} in ssv:Parameters")
        name = el.get("name")
        if not name:
            raise PresetError(f"{path}: ssv:Parameter number {i} has no name")
        if name in seen:
            raise PresetError(f"{path}: parameter {name!r} is listed twice")
        seen.add(name)
        values = [c for c in el if isinstance(c.tag, str) and c.tag != _Q + "Annotations"]
        if len(values) != 1 or not values[0].tag.startswith(_Q) or values[0].tag[len(_Q) :] not in _VALUE_TYPES:
            got = ", ".join(_pretty(c.tag) for c in values) or "nothing"
            raise PresetError(
                f"{path}: parameter {name!r}: expected one value element (ssv:Real, ssv:Integer, "
                f"ssv:Boolean, ...), found {got}"
            )
        v = values[0]
        text = v.get("value")
        if text is None:
            raise PresetError(f"{path}: parameter {name!r}: ssv:{v.tag[len(_Q) :]} has no value attribute")
        params.append(SsvParameter(name, v.tag[len(_Q) :], text, v.get("unit")))
    return set_name, params, digest


def _pretty(tag: str) -> str:
    if tag.startswith(_Q):
        return "ssv:" + tag[len(_Q) :]
    return tag


def _bound(v, key):
    x = getattr(v, key, None)
    if x is None and getattr(v, "declaredType", None) is not None:
        x = getattr(v.declaredType, key, None)
    return x


def _convert(path: str, p: SsvParameter, v) -> object:
    """The Python value of p for variable v (FMPy ModelVariable), after the type and bound checks."""
    typ = "Integer" if v.type == "Enumeration" else v.type
    where = f"{path}: parameter {p.name!r}"
    if p.type != typ:
        raise PresetError(
            f"{where}: the plant declares it {v.type}, the file gives ssv:{p.type} "
            f"(value {p.text!r}); write it as ssv:{typ}"
        )
    text = p.text.strip()
    if typ == "Real":
        if text in _NONFINITE:
            raise PresetError(f"{where}: value {p.text!r} is not finite")
        if not _DOUBLE.fullmatch(text):
            raise PresetError(f"{where}: value {p.text!r} is not a number (xs:double)")
        value = float(text)
        if not math.isfinite(value):
            raise PresetError(f"{where}: value {p.text!r} is not finite (outside the range of a double)")
    elif typ == "Integer":
        if not _INT.fullmatch(text):
            raise PresetError(f"{where}: value {p.text!r} is not an integer")
        value = int(text)
        if not I32[0] <= value <= I32[1]:
            raise PresetError(f"{where}: value {p.text!r} does not fit a 32-bit Integer")
    elif typ == "Boolean":
        if text not in _BOOL:
            raise PresetError(f"{where}: value {p.text!r} is not a Boolean (true, false, 1 or 0)")
        return _BOOL[text]
    else:
        raise PresetError(f"{where}: the plant's variable has type {v.type}, which presets cannot set")
    check_bounds(where, p.text, value, v)
    return value


def check_bounds(where: str, text: str, value, v) -> None:
    """PresetError unless value lies inside the variable's min/max (declared type's when absent)."""
    lo, hi = _bound(v, "min"), _bound(v, "max")
    if lo is not None and value < float(lo):
        raise PresetError(f"{where}: value {text} is below the variable's min {lo}")
    if hi is not None and value > float(hi):
        raise PresetError(f"{where}: value {text} is above the variable's max {hi}")


def plant_parameter(path: str, name: str, model_description, role: str = "plant"):
    """The variable ``name`` of the FMU (the plant, or the ``role`` given), which must be a (non-constant)
    parameter, else PresetError."""
    v = {x.name: x for x in model_description.modelVariables}.get(name)
    model = model_description.modelName
    if v is None:
        raise PresetError(f"{path}: {name!r} is not a variable of the {role} {model}")
    if v.causality != "parameter" or v.variability == "constant":
        raise PresetError(
            f"{path}: {name!r} is not a parameter of the {role} {model} "
            f"(causality {v.causality}, variability {v.variability})"
        )
    return v


def check(path, params: List[SsvParameter], model_description, role: str = "plant") -> Dict[str, object]:
    """name -> value of every parameter, checked against the FMU's model description (FMPy's)."""
    path = str(path)
    out: Dict[str, object] = {}
    for p in params:
        out[p.name] = _convert(path, p, plant_parameter(path, p.name, model_description, role))
    return out


def fmu_model_description(fmu, role: str = "plant"):
    """FMPy's model description of ``fmu`` (a path of an FMU, or a model description already read); ``role``
    names the FMU in a message about a bad file."""
    if not isinstance(fmu, (str, os.PathLike)):
        return fmu
    from .master import model_description

    return model_description(str(fmu), role)


def load(file_or_name: str, plant) -> Preset:
    """Resolve, read and check a parameter file for the plant FMU at ``plant`` (a path, or a model description)."""
    path = resolve(file_or_name)
    name, params, digest = read_ssv(path)
    values = check(path, params, fmu_model_description(plant))
    return Preset(path=str(Path(path).resolve()), name=name, sha256=digest, values=values)


def load_controller(file_or_name: str, controller) -> Preset:
    """Resolve, read and check a controller parameter file (a profile) for the controller FMU at ``controller``
    (a path, or a model description)."""
    path, name, params, digest = read_for_controllers(file_or_name)
    md = fmu_model_description(controller, "controller")
    return Preset(path=path, name=name, sha256=digest, values=check(path, params, md, "controller"))


def read_for_controllers(file_or_name: str):
    """Resolve and read a controller parameter file (a profile) once: (path, name, parameters, SHA-256); each
    controller checks it with ``check(path, params, md, "controller")``."""
    path = resolve(file_or_name, "--controller-params")
    name, params, digest = read_ssv(path)
    return str(Path(path).resolve()), name, params, digest


def write_ssv(
    path: str,
    name: str,
    values: Dict[str, object],
    model_description,
    role: str = "plant",
    description: str = "",
    generation_tool: str = "",
) -> str:
    """Write ``values`` (parameter name -> value) as an SSP 1.0 parameter-value file for the FMU of
    ``model_description``, each checked as :func:`check` reads it back (a parameter, inside its min/max;
    the value element of its type, the unit of the model description), atomically."""
    from .master import unit_of
    from .report import atomic_open

    ET.register_namespace("ssv", SSV_NS)
    attrs = {"version": "1.0", "name": name}
    if description:
        attrs["description"] = description
    if generation_tool:
        attrs["generationTool"] = generation_tool
    root = ET.Element(_Q + "ParameterSet", attrs)
    ps = ET.SubElement(root, _Q + "Parameters")
    for n, x in values.items():
        v = plant_parameter(path, n, model_description, role)
        typ = "Integer" if v.type == "Enumeration" else v.type
        if typ == "Boolean":
            text = "true" if x else "false"
        else:
            text = str(int(x)) if typ == "Integer" else repr(float(x))
            check_bounds(f"{path}: {n}", text, float(x), v)
        a = {"value": text}
        if typ == "Real" and unit_of(v):
            a["unit"] = unit_of(v)
        ET.SubElement(ET.SubElement(ps, _Q + "Parameter", {"name": n}), _Q + typ, a)
    ET.indent(root, "  ")
    data = b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8") + b"\n"
    with atomic_open(path, "wb") as fh:
        fh.write(data)
    return path
