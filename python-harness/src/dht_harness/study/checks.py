"""A specification's errors and the checks of its values (types, files, FMU variables, min/max)."""

from __future__ import annotations

import difflib
import math
import os
from pathlib import Path
from typing import Mapping, Sequence

from ..fmus import FMU_FILES, find_fmu
from ..options import UsageError
from ..provenance import sha256_file
from ..ssv import PresetError, check_bounds


class StudyError(UsageError):
    """A specification (or scheduler) that cannot be used; one line, exit status 2."""


def check_keys(where: str, table: Mapping, allowed: Sequence[str]):
    extra = [k for k in table if k not in allowed]
    if extra:
        close = difflib.get_close_matches(extra[0], list(allowed), 1)
        raise StudyError(
            f"{where}: unknown key {extra[0]!r}"
            + (f" (did you mean {close[0]!r}?)" if close else "")
            + f"; allowed: {', '.join(allowed)}"
        )


def check_number(where: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)):
        raise StudyError(f"{where}: {x!r} is not a finite number")
    return float(x)


def check_str(where: str, x) -> str:
    if not isinstance(x, str) or not x:
        raise StudyError(f"{where}: expected a non-empty string, got {x!r}")
    return x


def resolve_file(base: Path, text: str) -> str:
    p = Path(text).expanduser()
    return str(p if p.is_absolute() else base / p)


def sha256_of(path: str) -> str:

    return sha256_file(path)


def check_fmu(where: str, base: Path, text: str, role: str) -> str:
    names = ["plant"] if role == "plant" else [r for r in FMU_FILES if r != "plant"]
    if text in names:
        return os.path.abspath(find_fmu(text))
    path = resolve_file(base, text)
    if not os.path.isfile(path):
        names = ", ".join(names)
        raise StudyError(
            f"{where}: {text!r} is neither an FMU file ({path} does not exist) nor a shipped {role} ({names})"
        )
    return os.path.abspath(path)


def check_variable(where: str, md, name: str, role: str):
    vs = {v.name: v for v in md.modelVariables}
    v = vs.get(name)
    if v is None:
        close = difflib.get_close_matches(name, [n for n, x in vs.items() if x.causality == "parameter"], 3)
        raise StudyError(
            f"{where}: {md.modelName} has no parameter {name!r}"
            + (f" (did you mean {', '.join(close)}?)" if close else "")
            + f"; `dht-harness params` lists the {role}'s parameters"
        )
    if v.causality != "parameter" or v.variability == "constant":
        raise StudyError(f"{where}: {name} is not a parameter of {md.modelName} (causality {v.causality})")
    return v


def check_value(where: str, v, value):
    """value as the variable's type, inside its min/max (StudyError otherwise)."""

    typ = "Integer" if v.type == "Enumeration" else v.type
    if typ == "Boolean":
        if not isinstance(value, bool):
            raise StudyError(f"{where}: {v.name} is a Boolean; give true or false, not {value!r}")
        return value
    x = check_number(where, value)
    if typ == "Integer":
        if not x.is_integer():
            raise StudyError(f"{where}: {v.name} is an Integer; {value!r} is not a whole number")
        x = int(x)
    elif typ != "Real":
        raise StudyError(f"{where}: {v.name} has type {v.type}, which a study cannot set")
    try:
        check_bounds(where, repr(value), x, v)
    except PresetError as e:
        raise StudyError(str(e)) from None
    return x
