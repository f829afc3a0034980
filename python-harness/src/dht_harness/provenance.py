"""How a result was made: the provenance block of every metrics file and CSV header.

:func:`collect` returns a JSON-ready dict:

- ``created_utc`` (ISO 8601, seconds), ``host`` (name, platform), ``command``
  (the command line as given, ``argv``) and ``working_directory``;
- ``versions`` of dht-harness, FMPy, NumPy, SciPy, Matplotlib and Python;
- ``fmus``: for each FMU of the run its file, SHA-256 of the file, GUID,
  modelName, generationTool and the start values set that differ from the
  FMU's own defaults (``start_values``, name -> {value, default, unit, source});
- ``cycle`` (:meth:`dht_harness.cycle.Cycle.record`), the ``experiment``
  (start and stop time, step size, output interval, exchange order) and any
  ``warnings`` the run produced (for example one copy of a linked value set
  without the other, :mod:`dht_harness.vehicle`).

:func:`header_lines` turns the block into the ``#`` comment lines at the top
of a result CSV.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import os
import platform
import shlex
import sys
from typing import Dict, List, Mapping, Optional, Sequence

from . import __version__
from .master import model_description, unit_of


def sha256_file(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _typed(v, text):
    if text is None:
        return None
    if v.type == "Real":
        return float(text)
    if v.type in ("Integer", "Enumeration"):
        return int(text)
    if v.type == "Boolean":
        return text if isinstance(text, bool) else str(text).lower() in ("true", "1")
    return text


def defaults(md) -> Dict[str, object]:
    """Start values of the FMU's parameters and inputs, typed, by name."""
    return {
        v.name: _typed(v, v.start)
        for v in md.modelVariables
        if v.causality in ("parameter", "input") and v.start is not None
    }


def _same(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return bool(a) == bool(b)
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return a == b


def fmu_record(
    path: str, start_values: Optional[Mapping[str, object]] = None, sources: Optional[Mapping[str, str]] = None
) -> Dict[str, object]:
    """File, SHA-256, GUID, model name and the start values that differ from the FMU's defaults."""

    md = model_description(path)
    dflt = defaults(md)
    variables = {v.name: v for v in md.modelVariables}
    changed = {}
    for name, value in (start_values or {}).items():
        if name in dflt and _same(value, dflt[name]):
            continue
        v = variables.get(name)
        changed[name] = {
            "value": value,
            "default": dflt.get(name),
            "unit": unit_of(v) if v is not None else "",
            "source": (sources or {}).get(name, ""),
        }
    return {
        "file": os.path.abspath(path),
        "sha256": sha256_file(path),
        "guid": md.guid,
        "model_name": md.modelName,
        "generation_tool": md.generationTool,
        "start_values": changed,
    }


def versions() -> Dict[str, str]:
    out = {"dht-harness": __version__, "python": platform.python_version()}
    for mod, key in (("fmpy", "fmpy"), ("numpy", "numpy"), ("scipy", "scipy"), ("matplotlib", "matplotlib")):
        m = sys.modules.get(mod)
        if m is None:
            try:
                m = __import__(mod)
            except Exception:  # pragma: no cover - a dependency missing
                out[key] = "not installed"
                continue
        out[key] = getattr(m, "__version__", "unknown")
    return out


def command_line(argv: Optional[Sequence[str]] = None) -> str:
    argv = list(sys.argv if argv is None else argv)
    prog = os.path.basename(argv[0]) if argv else "dht-harness"
    if prog in ("__main__.py", "-m", "-c", "pytest", "py.test") or prog.startswith("python"):
        prog = "dht-harness"
    return " ".join(shlex.quote(a) for a in [prog, *argv[1:]])


def collect(
    fmus: Mapping[str, Mapping[str, object]],
    cycle: Optional[Mapping[str, object]] = None,
    experiment: Optional[Mapping[str, object]] = None,
    warnings: Sequence[str] = (),
    argv: Optional[Sequence[str]] = None,
) -> Dict[str, object]:
    """The provenance block (see the module's documentation); fmus: role -> :func:`fmu_record`."""
    return {
        "created_utc": _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat().replace("+00:00", "Z"),
        "host": {"name": platform.node(), "platform": platform.platform()},
        "command": command_line(argv),
        "argv": list(sys.argv if argv is None else argv),
        "working_directory": os.getcwd(),
        "versions": versions(),
        "fmus": {k: dict(v) for k, v in fmus.items()},
        "cycle": dict(cycle) if cycle else None,
        "experiment": dict(experiment) if experiment else None,
        "warnings": list(warnings),
    }


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return repr(x)
    return str(x)


def header_lines(prov: Mapping[str, object]) -> List[str]:
    """The provenance block as '# ' comment lines (without the '# ' prefix and newline)."""
    v = prov["versions"]
    out = [
        f"created: {prov['created_utc']} on {prov['host']['name']} ({prov['host']['platform']})",
        f"command: {prov['command']}",
        f"working directory: {prov['working_directory']}",
        "versions: " + ", ".join(f"{k} {val}" for k, val in v.items()),
    ]
    for role, f in prov["fmus"].items():
        out.append(
            f"{role}: {os.path.basename(f['file'])} ({f['model_name']}, guid {f['guid']}, "
            f"sha256 {f['sha256']}) {f['file']}"
        )
        for name, sv in f["start_values"].items():
            unit = f" {sv['unit']}" if sv.get("unit") not in ("", "1", None) else ""
            src = f", from {sv['source']}" if sv.get("source") else ""
            out.append(f"  {role}.{name} = {_fmt(sv['value'])}{unit} (FMU default {_fmt(sv['default'])}{src})")
    c = prov.get("cycle")
    if c:
        out.append(
            f"cycle: {c['name']} ({c['samples']} samples, {c['t_start_s']:g}..{c['t_end_s']:g} s, "
            f"sha256 of the samples {c['values_sha256']}"
            + (", WLTC class 3b" if c.get("is_wltc_class3b") else ", not WLTC class 3b")
            + ")"
            + (f" {c['source']}" if c.get("source") else "")
        )
    e = prov.get("experiment")
    if e:
        out.append("experiment: " + ", ".join(f"{k} {_fmt(val)}" for k, val in e.items() if val is not None))
    for w in prov.get("warnings") or []:
        out.append(f"warning: {w}")
    return out
