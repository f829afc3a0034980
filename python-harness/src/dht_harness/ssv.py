"""Plant parameter presets and controller profiles: SSP 1.0 parameter-value files (SSV).

The packaging tool writes the plant's presets (``ideal.ssv``, ``realistic.ssv``,
generated from ``fmu_plant::presets``) and the coordinated controller's profiles
into ``dist/presets/``; the same files are shipped with this package
(``dht_harness/presets/``) and checked against the code by
``cargo run -p packaging -- --check``. ``--plant-params`` and
``--controller-params`` take one of their names or the path of any SSV file.

An SSV file is applied as start values of an FMU, before initialization. It is
read, checked and written by eval (``eval/src/ssv.rs``, through the
``dht_eval`` extension module), the reader the native master uses too, with the
same messages. Before a run starts it is checked against the FMU's
modelDescription.xml:

- the root is ``ssv:ParameterSet`` (namespace
  ``http://ssp-standard.org/SSP1/SystemStructureParameterValues``) with
  ``version`` 1.x, holding ``ssv:Parameters``; no parameter is listed twice;
- every name is a parameter of the FMU (causality ``parameter``, not
  constant);
- the value element is the variable's type: ``ssv:Real`` for a Real (a
  finite xs:double), ``ssv:Integer`` for an Integer or Enumeration (an
  xs:int), ``ssv:Boolean`` for a Boolean (``true``, ``false``, ``1``, ``0``);
- the value lies inside the variable's ``min``/``max``.

What stays here: finding the shipped presets, turning FMPy's model description
into the plain variable description eval checks against (:func:`variables`),
and raising :class:`PresetError` (a ``ValueError``) with the eval crate's message,
which names the file and the parameter; the command line prints it and exits
with status 2.
"""

from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import dht_eval as _ext

from .master import model_description, unit_of

SSV_NS = _ext.SSV_NS
#: the presets shipped with the package (committed copies of dist/presets/)
PRESET_DIR = Path(__file__).resolve().parent / "presets"


class PresetError(ValueError):
    """A parameter file that cannot be applied to the FMU."""


@contextlib.contextmanager
def _refusals():
    """The eval crate's refusals (SsvError) as PresetError, with the same message."""
    try:
        yield
    except _ext.SsvError as e:
        raise PresetError(str(e)) from None


@dataclass
class SsvParameter:
    name: str
    type: str  # Real, Integer, Boolean, String, Enumeration or Binary (the SSV element)
    text: str  # the value attribute as written
    unit: Optional[str] = None


@dataclass
class Preset:
    """A parameter file checked against the FMU: values to set as start values."""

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


def _text(x) -> Optional[str]:
    return None if x is None else str(x)


def variable(v) -> Tuple:
    """The plain description of an FMPy ModelVariable eval checks against: (name, causality, variability,
    type, min, max, unit), min, max and unit its own or else its declared type's."""

    dt = getattr(v, "declaredType", None)

    def own_or_declared(key):
        x = getattr(v, key, None)
        return getattr(dt, key, None) if x is None and dt is not None else x

    return (
        v.name,
        str(v.causality),
        str(v.variability),
        str(v.type),
        _text(own_or_declared("min")),
        _text(own_or_declared("max")),
        unit_of(v) or None,
    )


def variables(model_description) -> List[Tuple]:
    """:func:`variable` of every variable of FMPy's model description."""
    return [variable(v) for v in model_description.modelVariables]


def read_ssv(path) -> Tuple[str, List[SsvParameter], str]:
    """(ParameterSet name, parameters in file order, SHA-256 of the bytes) of an SSV file."""
    with _refusals():
        name, params, digest = _ext.ssv_read(str(path))
    return name, [SsvParameter(*p) for p in params], digest


def check_bounds(where: str, text: str, value, v) -> None:
    """PresetError unless value lies inside the variable's min/max (declared type's when absent)."""
    with _refusals():
        _ext.ssv_check_bounds(where, text, float(value), variable(v))


def plant_parameter(path: str, name: str, model_description, role: str = "plant"):
    """The variable ``name`` of the FMU (the plant, or the ``role`` given), which must be a (non-constant)
    parameter, else PresetError."""
    with _refusals():
        _ext.ssv_parameter(str(path), name, variables(model_description), role, model_description.modelName)
    return next(v for v in model_description.modelVariables if v.name == name)


def check(path, params: List[SsvParameter], model_description, role: str = "plant") -> Dict[str, object]:
    """name -> value of every parameter, checked against the FMU's model description (FMPy's)."""
    given = [(p.name, p.type, p.text, p.unit) for p in params]
    with _refusals():
        values = _ext.ssv_check(str(path), given, variables(model_description), role, model_description.modelName)
    return dict(values)


def fmu_model_description(fmu, role: str = "plant"):
    """FMPy's model description of ``fmu`` (a path of an FMU, or a model description already read); ``role``
    names the FMU in a message about a bad file."""
    if not isinstance(fmu, (str, os.PathLike)):
        return fmu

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
    ``model_description``, each checked as :func:`check` reads it back (a parameter, of its type, inside its
    min/max; a Real with the unit of the model description, declared in ssv:Units), atomically."""
    with _refusals():
        _ext.ssv_write(
            str(path),
            name,
            list(values.items()),
            variables(model_description),
            role,
            model_description.modelName,
            description,
            generation_tool,
        )
    return path
