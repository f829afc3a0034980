"""Vehicle description files and the links between the plant's and the controllers' copies of a value.

The controllers carry their own copies of some plant values (the vehicle mass
for the road-load feedforward, the gear ratios, the clutch geometry, the
inertias their ADRC and feedforwards are designed on). :data:`LINKS` lists
each controller parameter that is such a copy and how it follows from the
plant's parameters. A run that changes one side and not the other gets a
warning (:func:`check_links`), and a vehicle description file sets both
sides together.

A vehicle description file is TOML (read with the standard library's
``tomllib``, Python 3.11)::

    name = "test car, 2100 kg"            # optional
    description = "heavier, worn clutch"  # optional

    [plant]                  # plant parameter names and units (dht-harness params)
    m = 2100.0               # kg: also the controllers' m_veh and m_eq
    mu_d = 0.10              # clutch dynamic friction: also the controllers' mu_clutch
    mu_s = 0.115

Every name under ``[plant]`` must be a parameter of the plant, of its type and
inside its min/max (the checks of the SSV reader, :mod:`dht_harness.ssv`);
nothing else may appear in the file. The values are set as plant start values
and every linked controller parameter of every controller of the run is set
from them (:func:`controller_values`). The order, last wins: plant preset
(``--plant-params``), vehicle file, explicit ``--plant-param`` /
``--controller-param`` / ``--start-values``.

How a copy follows: ``exact`` links are the formula itself (``m_veh = m``,
``I2 = J_cr + J_isg i1^2 + J_si_ti``, ``adrc_b0 = i1 / I2``); ``m_eq`` (the
equivalent mass of the driver's inertia feedforward, rounded by its author)
moves by the change of its formula: ``m_eq = m_eq0 + f(plant) - f(plant
defaults)``.
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional, Tuple

from .master import unit_of
from .provenance import defaults
from .ssv import PresetError, check_bounds, fmu_model_description, plant_parameter


class VehicleError(PresetError):
    """A vehicle description file that cannot be applied."""


def _m_eq(m, J_w, J_ra, J_to_so, J_tm, i2, i0, J_cr, J_isg, i1, J_si_ti, i_g1, r):
    """m plus the rotating inertias reflected to the wheel (wheels and axle, output side, input side in gear 1)."""
    return (
        m + (J_w + J_ra + (J_to_so + J_tm * i2**2) * i0**2 + (J_cr + J_isg * i1**2 + J_si_ti) * i_g1**2 * i0**2) / r**2
    )


@dataclass(frozen=True)
class Link:
    """A controller parameter that is a copy of (or computed from) plant parameters."""

    controller: str
    plant: Tuple[str, ...]
    formula: Callable[..., float]
    text: str  # the formula in words, for messages and docs
    exact: bool = True  # False: moves by the change of the formula from the plant defaults

    def value(self, plant_values: Mapping[str, object]) -> float:
        return float(self.formula(*(float(plant_values[n]) for n in self.plant)))


def _same(name: str, ctrl: Optional[str] = None) -> Link:
    return Link(ctrl or name, (name,), lambda x: x, name)


#: The controller parameters that are copies of plant values (both controllers carry them, the
#: ADRC's b0 only the coordinated one). Names: the FMUs' (dht-harness params).
LINKS: Tuple[Link, ...] = (
    _same("m", "m_veh"),
    _same("r", "r_wheel"),
    _same("f_roll"),
    _same("rho_air"),
    Link("CdA", ("Cd", "A_front"), lambda cd, a: cd * a, "Cd*A_front"),
    _same("i1"),
    _same("i2"),
    _same("i0"),
    _same("i_g1", "ig1"),
    _same("i_g2", "ig2"),
    _same("T_eng_max"),
    _same("T_isg_max"),
    _same("P_isg_max"),
    _same("T_tm_max"),
    _same("P_tm_max"),
    _same("p_clutch_max"),
    _same("mu_d", "mu_clutch"),
    _same("A_c", "A_clutch"),
    _same("R_c", "R_clutch"),
    _same("N_c", "N_clutch"),
    Link("I1", ("J_e", "J_cl"), lambda a, b: a + b, "J_e + J_cl"),
    Link(
        "I2",
        ("J_cr", "J_isg", "i1", "J_si_ti"),
        lambda cr, isg, i1, si: cr + isg * i1**2 + si,
        "J_cr + J_isg*i1^2 + J_si_ti",
    ),
    Link("adrc_b0", ("i1", "J_cr", "J_isg", "J_si_ti"), lambda i1, cr, isg, si: i1 / (cr + isg * i1**2 + si), "i1/I2"),
    Link(
        "adrc_b0_locked",
        ("i1", "J_e", "J_cl", "J_cr", "J_isg", "J_si_ti"),
        lambda i1, e, cl, cr, isg, si: i1 / (e + cl + cr + isg * i1**2 + si),
        "i1/(I1 + I2)",
    ),
    Link(
        "m_eq",
        ("m", "J_w", "J_ra", "J_to_so", "J_tm", "i2", "i0", "J_cr", "J_isg", "i1", "J_si_ti", "i_g1", "r"),
        _m_eq,
        "m + (J_w + J_ra + (J_to_so + J_tm*i2^2)*i0^2 + I2*i_g1^2*i0^2)/r^2",
        exact=False,
    ),
)


@dataclass
class Vehicle:
    """A vehicle description file, checked against the plant."""

    path: str
    sha256: str
    name: str = ""
    description: str = ""
    plant_values: Dict[str, object] = field(default_factory=dict)

    def record(self) -> Dict[str, object]:
        return {
            "file": self.path,
            "sha256": self.sha256,
            "name": self.name,
            "description": self.description,
            "plant_values": dict(self.plant_values),
        }


def _toml():
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        try:
            import tomli as tomllib  # type: ignore
        except ImportError:
            raise VehicleError(
                "reading a vehicle file (TOML) needs Python 3.11 (tomllib) or the tomli package"
            ) from None
    return tomllib


def _value(where: str, name: str, value, v) -> object:
    typ = "Integer" if v.type == "Enumeration" else v.type
    if typ == "Boolean":
        if not isinstance(value, bool):
            raise VehicleError(
                f"{where}: {name} is a Boolean parameter of the plant; write true or false, not {value!r}"
            )
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise VehicleError(f"{where}: {name} = {value!r} is not a number (the plant declares it {v.type})")
    if typ == "Integer":
        if not isinstance(value, int):
            raise VehicleError(f"{where}: {name} = {value!r}: the plant declares it Integer; write a whole number")
        out = value
    elif typ == "Real":
        out = float(value)
        if not math.isfinite(out):
            raise VehicleError(f"{where}: {name} = {value!r} is not finite")
    else:
        raise VehicleError(f"{where}: {name} has type {v.type}, which a vehicle file cannot set")
    check_bounds(f"{where}: parameter {name!r}", repr(value), out, v)
    return out


def read_toml(path: str, what: str, error=None):
    """(bytes, parsed document) of a TOML file; ``error`` (VehicleError by default) naming ``what`` (when the
    file is missing) or the path (when it is not UTF-8 or not TOML)."""
    error = error or VehicleError
    p = Path(path)
    if not p.is_file():
        raise error(f"{what}: " + ("not a file" if p.exists() else "no such file"))
    raw = p.read_bytes()
    tomllib = _toml()
    try:
        return raw, tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise error(f"{path}: not a text (UTF-8) file") from None
    except tomllib.TOMLDecodeError as e:
        raise error(f"{path}: not valid TOML: {e}") from None


def load(path, plant) -> Vehicle:
    """Read and check a vehicle file against the plant (an FMU path or its model description)."""
    path = str(path)
    p = Path(path)
    raw, doc = read_toml(path, f"--vehicle {path!r}", VehicleError)
    extra = sorted(set(doc) - {"name", "description", "plant"})
    if extra:
        raise VehicleError(
            f"{path}: unknown key(s) {', '.join(extra)}; a vehicle file holds name, description "
            "and a [plant] table of plant parameters"
        )
    for key in ("name", "description"):
        if key in doc and not isinstance(doc[key], str):
            raise VehicleError(f"{path}: {key} must be a string")
    table = doc.get("plant")
    if not isinstance(table, dict) or not table:
        raise VehicleError(f"{path}: no [plant] table of parameter values")
    md = fmu_model_description(plant)
    values = {}
    for name, value in table.items():
        if isinstance(value, dict):
            raise VehicleError(f"{path}: [plant.{name}] is a table; write {name} = VALUE")
        v = plant_parameter(path, name, md)
        values[name] = _value(path, name, value, v)
    return Vehicle(
        path=str(p.resolve()),
        sha256=hashlib.sha256(raw).hexdigest(),
        name=doc.get("name", ""),
        description=doc.get("description", ""),
        plant_values=values,
    )


def _defaults(md) -> Dict[str, object]:

    return defaults(md)


def applicable(plant_md, controller_md) -> List[Link]:
    """The links whose controller parameter and plant parameters both FMUs have."""
    p, c = _defaults(plant_md), _defaults(controller_md)
    return [lk for lk in LINKS if lk.controller in c and all(n in p for n in lk.plant)]


def linked_value(link: Link, plant_values: Mapping[str, object], plant_md, controller_md) -> float:
    """The controller copy that goes with these plant values."""
    if link.exact:
        return link.value(plant_values)
    p0, c0 = _defaults(plant_md), _defaults(controller_md)
    return float(c0[link.controller]) + link.value(plant_values) - link.value(p0)


def controller_values(plant_values: Mapping[str, object], plant_md, controller_md) -> Dict[str, float]:
    """The controller's linked parameters for these plant values (the plant's defaults where not given);
    only the links whose plant parameters appear in plant_values."""
    full = {**_defaults(plant_md), **plant_values}
    return {
        lk.controller: linked_value(lk, full, plant_md, controller_md)
        for lk in applicable(plant_md, controller_md)
        if any(n in plant_values for n in lk.plant)
    }


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


def _g(x) -> str:
    return f"{float(x):.6g}"


def check_links(
    plant_md,
    plant_values: Mapping[str, object],
    controller_md,
    controller_values_: Mapping[str, object],
    label: str = "",
) -> List[str]:
    """Warnings for each link that a run's start values set on one side (or both) inconsistently.

    plant_values / controller_values_: the start values the run sets (not the defaults); a link
    neither of whose sides the run sets is not checked.
    """

    label = label or controller_md.modelName
    p_all = {**_defaults(plant_md), **plant_values}
    c_all = {**_defaults(controller_md), **controller_values_}
    pvars = {v.name: v for v in plant_md.modelVariables}
    cvars = {v.name: v for v in controller_md.modelVariables}

    def u(v):
        unit = unit_of(v)
        return f" {unit}" if unit and unit != "1" else ""

    out = []
    for lk in applicable(plant_md, controller_md):
        p_set = [n for n in lk.plant if n in plant_values]
        c_set = lk.controller in controller_values_
        if not p_set and not c_set:
            continue
        want = linked_value(lk, p_all, plant_md, controller_md)
        have = float(c_all[lk.controller])
        if _close(want, have):
            continue
        plant_text = ", ".join(f"{n} = {_g(p_all[n])}{u(pvars[n])}" for n in (p_set or lk.plant[:1]))
        cu = u(cvars[lk.controller])
        rule = f"{lk.controller} = {lk.text}" if lk.exact else f"{lk.controller} follows {lk.text}"
        if p_set and not c_set:
            out.append(
                f"plant {plant_text}, but {label}'s copy {lk.controller} stays {_g(have)}{cu} "
                f"(expected {_g(want)}{cu}: {rule}); set both with --vehicle FILE, or "
                f"--controller-param {lk.controller}={_g(want)}"
            )
        elif c_set and not p_set:
            out.append(
                f"{label}'s {lk.controller} = {_g(have)}{cu}, but the plant keeps {plant_text} "
                f"(which gives {_g(want)}{cu}: {rule})"
            )
        else:
            out.append(
                f"{label}'s {lk.controller} = {_g(have)}{cu} does not match plant {plant_text} "
                f"(which gives {_g(want)}{cu}: {rule})"
            )
    return out


def links_of(name: str, side: str) -> List[str]:
    """Short notes for ``params``: what a parameter is linked to (side 'plant' or 'controller')."""
    if side == "plant":
        return [lk.controller for lk in LINKS if name in lk.plant]
    return [
        f"copy of the plant's {lk.text}" if lk.exact else f"follows the plant's {lk.text}"
        for lk in LINKS
        if lk.controller == name
    ]


def template(plant) -> str:
    """A vehicle file holding every plant parameter that a controller copies, at its default."""

    md = fmu_model_description(plant)
    dflt = _defaults(md)
    pvars = {v.name: v for v in md.modelVariables}
    names = []
    for lk in LINKS:
        for n in lk.plant:
            if n in dflt and n not in names:
                names.append(n)
    lines = [
        "# dht-harness vehicle description (dht-harness run/compare --vehicle FILE)",
        f"# generated from {os.path.basename(getattr(md, 'modelName', 'the plant'))}'s defaults: the plant",
        "# parameters that the controllers copy; any other plant parameter may be added.",
        'name = "my vehicle"',
        "",
        "[plant]",
    ]
    for n in names:
        v = pvars[n]
        copies = ", ".join(links_of(n, "plant"))
        unit = unit_of(v)
        lines.append(f"{n} = {dflt[n]!r}".ljust(28) + f"# {unit + ', ' if unit else ''}controllers' {copies}")
    return "\n".join(lines) + "\n"
