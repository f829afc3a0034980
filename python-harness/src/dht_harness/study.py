"""Studies: controllers x scenarios x parameter samples, co-simulated on Dask distributed.

``dht-harness study SPEC.toml`` reads a study specification (TOML, read with the
standard library's ``tomllib``; nothing in it is evaluated as code), expands it
into tasks, checks every task's start values against the FMUs' model
descriptions, and runs the tasks on a ``distributed.LocalCluster`` (one worker
process per core, one thread each, scheduler and dashboard on 127.0.0.1) or on
an existing cluster (``--scheduler tcp://HOST:PORT``). A task is one
co-simulation (:func:`dht_harness.master.simulate`) of one controller with the
plant over one scenario with one sample of the parameters, evaluated with
:func:`dht_harness.metrics.evaluate` (every E-to-H event).

A specification::

    name = "smoke"                         # optional
    description = "..."                    # optional
    plant = "dist/DhtPlant.fmu"            # optional: default the project's plant
    controllers = ["baseline", "coordinated", "my/controller.fmu"]   # shipped names or FMU files

    [[scenarios]]                          # any number; default: one, the whole WLTC class 3b
    name = "paper-window"                  # optional
    cycle = "wltc"                         # "wltc" (default) or a trace CSV (time_s, speed_kmh)
    window = "590:620"                     # T0:T1 (simulated from 0, evaluated T0..T1); default the whole cycle
    plant_params = "realistic"             # optional: preset name or SSV file (--plant-params)
    extra_cmd_delay_s = [0.0, 0.01]        # added to the plant's t_cmd_delay; a list gives one scenario each
    master = "gauss-seidel"                # or "jacobi"; a list gives one scenario each

    [samples]                              # optional: default one sample, nothing changed
    method = "grid"                        # grid | random | lhs | table
    [samples.parameters]
    "plant.m" = [1700.0, 1889.0, 2100.0]   # grid: values, or {min, max, n} (evenly spaced)
    # random / lhs: n = 16, seed = 1 under [samples], and {min = .., max = ..} per parameter
    # table: parameters = ["plant.m", "plant.mu_d"] and rows = [[1800.0, 0.11], ...] under [samples]

Paths are relative to the specification's folder. Parameters are addressed
``plant.NAME`` or ``controller.NAME`` (a parameter of every controller of the
study). A plant value that the controllers copy (:data:`dht_harness.vehicle.LINKS`,
e.g. ``plant.m`` and the controllers' ``m_veh``) sets the copies too, as a
vehicle file does; an explicit ``controller.NAME`` wins over a linked copy.

Every error in a specification (unknown key, parameter or file, a value outside
the variable's min/max, a sample count of zero) is a :class:`StudyError`, one
line, found before any task runs (exit status 2).

Results in ``OUT`` (``--out``, default ``results/study``): ``results.csv``, one
row per task (inputs, the metrics of the paper's event on WLTC class 3b or
else the first event, the worst values over all events, ``events_json`` with
every event's metrics, ``status`` ok/failed and ``message``), ``study.json``
(the provenance block, the counts, the specification), and ``cache/KEY.json``
per task, KEY the SHA-256 of its inputs (FMU hashes, every start value set,
scenario, step): a rerun takes every finished task from there, and a task that
failed is recorded once as failed and not run again.
"""
from __future__ import annotations

import csv
import difflib
import hashlib
import io
import itertools
import json
import logging
import math
import os
import sys
import time
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

from . import __version__
from .cli import FMU_FILES, STEP_DEFAULT_S, UsageError, find_fmu, parse_window

log = logging.getLogger("dht_harness.study")

#: bumped when a cached result's content changes
CACHE_FORMAT = 1
METHODS = ("grid", "random", "lhs", "table")
MASTERS = ("gauss-seidel", "jacobi")
#: the event metrics given as columns of results.csv
EVENT_COLUMNS = ("t_start", "t_end", "complete", "switch_time_s", "max_abs_jerk", "jerk_min", "jerk_max",
                 "slip_work_J", "max_accel", "v_start_kmh", "end_reason")
WORST_KEYS = ("max_abs_jerk", "slip_work_J", "switch_time_s")
#: FMU log categories enabled in every task (where the FMU declares them): a failed task's row carries
#: the FMU's own message
LOG_CATEGORIES = ("logStatusError", "logStatusWarning")


class StudyError(UsageError):
    """A specification (or scheduler) that cannot be used; one line, exit status 2."""


# ----------------------------------------------------------------------------- the specification

@dataclass
class Scenario:
    name: str
    cycle_arg: Optional[str]             # None: the bundled WLTC
    cycle: object                        # dht_harness.cycle.Cycle
    window: Optional[Tuple[float, float]]
    plant_params: Optional[str]          # the preset name or file as given
    preset: object                       # ssv.Preset or None
    extra_cmd_delay_s: float
    master: str

    def record(self) -> Dict[str, object]:
        return {"name": self.name, "cycle": self.cycle.name, "cycle_values_sha256": self.cycle.values_sha256,
                "window_s": list(self.window) if self.window else None, "plant_params": self.plant_params,
                "plant_params_sha256": self.preset.sha256 if self.preset else None,
                "extra_cmd_delay_s": self.extra_cmd_delay_s, "master": self.master}


@dataclass
class Task:
    index: int
    controller: int                      # index into Study.controllers
    scenario: int
    sample: int
    plant_values: Dict[str, object]      # every plant start value set
    controller_values: Dict[str, object]
    key: str = ""


@dataclass
class Study:
    path: str
    sha256: str
    doc: Dict[str, object]
    name: str
    plant: str
    plant_sha256: str
    controllers: List[str]
    controller_sha256: List[str]
    labels: List[str]
    scenarios: List[Scenario]
    parameters: List[str]                # "plant.NAME" / "controller.NAME", the sampled ones
    samples: List[Dict[str, object]]     # address -> value
    method: str
    tasks: List[Task] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)


def _keys(where: str, table: Mapping, allowed: Sequence[str]):
    extra = [k for k in table if k not in allowed]
    if extra:
        close = difflib.get_close_matches(extra[0], list(allowed), 1)
        raise StudyError(f"{where}: unknown key {extra[0]!r}" + (f" (did you mean {close[0]!r}?)" if close else "")
                         + f"; allowed: {', '.join(allowed)}")


def _number(where: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)):
        raise StudyError(f"{where}: {x!r} is not a finite number")
    return float(x)


def _str(where: str, x) -> str:
    if not isinstance(x, str) or not x:
        raise StudyError(f"{where}: expected a non-empty string, got {x!r}")
    return x


def _file(base: Path, text: str) -> str:
    p = Path(text).expanduser()
    return str(p if p.is_absolute() else base / p)


def _sha256(path: str) -> str:
    from .provenance import sha256_file
    return sha256_file(path)


def _fmu(where: str, base: Path, text: str, role: str) -> str:
    names = ["plant"] if role == "plant" else [r for r in FMU_FILES if r != "plant"]
    if text in names:
        return os.path.abspath(find_fmu(text))
    path = _file(base, text)
    if not os.path.isfile(path):
        names = ", ".join(names)
        raise StudyError(f"{where}: {text!r} is neither an FMU file ({path} does not exist) nor a shipped "
                         f"{role} ({names})")
    return os.path.abspath(path)


def _variable(where: str, md, name: str, role: str):
    vs = {v.name: v for v in md.modelVariables}
    v = vs.get(name)
    if v is None:
        close = difflib.get_close_matches(name, [n for n, x in vs.items() if x.causality == "parameter"], 3)
        raise StudyError(f"{where}: {md.modelName} has no parameter {name!r}"
                         + (f" (did you mean {', '.join(close)}?)" if close else "")
                         + f"; `dht-harness params` lists the {role}'s parameters")
    if v.causality != "parameter" or v.variability == "constant":
        raise StudyError(f"{where}: {name} is not a parameter of {md.modelName} (causality {v.causality})")
    return v


def _checked(where: str, v, value):
    """value as the variable's type, inside its min/max (StudyError otherwise)."""
    from .ssv import PresetError, check_bounds
    typ = "Integer" if v.type == "Enumeration" else v.type
    if typ == "Boolean":
        if not isinstance(value, bool):
            raise StudyError(f"{where}: {v.name} is a Boolean; give true or false, not {value!r}")
        return value
    x = _number(where, value)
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


def _scenarios(where: str, base: Path, items, plant_md) -> List[Scenario]:
    from . import ssv
    from .cycle import load_cycle
    if items is None:
        items = [{}]
    if not isinstance(items, list) or not items or not all(isinstance(s, dict) for s in items):
        raise StudyError(f"{where}: scenarios must be one or more [[scenarios]] tables")
    out = []
    cycles: Dict[Optional[str], object] = {}
    for k, s in enumerate(items, 1):
        w = f"{where}: scenario {k}"
        _keys(w, s, ("name", "cycle", "window", "plant_params", "extra_cmd_delay_s", "master"))
        name = _str(f"{w}: name", s["name"]) if "name" in s else f"scenario{k}"
        c = s.get("cycle", "wltc")
        c = None if _str(f"{w}: cycle", c).lower() == "wltc" else _file(base, c)
        if c not in cycles:
            try:
                cycles[c] = load_cycle(c)
            except (OSError, ValueError) as e:
                raise StudyError(f"{w}: cycle: {e}") from None
        cycle = cycles[c]
        win = s.get("window")
        if win is None or (isinstance(win, str) and win.lower() == "whole"):
            window = None
        else:
            try:
                window = parse_window(_str(f"{w}: window", win))
            except UsageError as e:
                raise StudyError(f"{w}: window {win!r}: expected T0:T1 in seconds ({e})".replace("--window ", "")) \
                    from None
            if window[1] > cycle.t_end + 1e-9:
                raise StudyError(f"{w}: window {win!r} ends after the end of the cycle ({cycle.t_end:g} s)")
        preset, pp = None, s.get("plant_params")
        if pp is not None:
            pp = _str(f"{w}: plant_params", pp)
            given = _file(base, pp)
            try:
                preset = ssv.load(given if os.path.isfile(given) else pp, plant_md)
            except ssv.PresetError as e:
                raise StudyError(f"{w}: plant_params: {e}") from None
        delays = s.get("extra_cmd_delay_s", 0.0)
        delays = delays if isinstance(delays, list) else [delays]
        masters = s.get("master", "gauss-seidel")
        masters = masters if isinstance(masters, list) else [masters]
        if not delays or not masters:
            raise StudyError(f"{w}: extra_cmd_delay_s and master must not be empty lists")
        for m in masters:
            if m not in MASTERS:
                raise StudyError(f"{w}: master {m!r}: expected {' or '.join(MASTERS)}")
        for d, m in itertools.product(delays, masters):
            d = _number(f"{w}: extra_cmd_delay_s", d)
            suffix = (f"+{d * 1000:g}ms" if len(delays) > 1 else "") + (f"-{m}" if len(masters) > 1 else "")
            out.append(Scenario(name + suffix, c, cycle, window, pp, preset, d, m))
    return out


def _samples(where: str, s, plant_md, ctrl_mds) -> Tuple[str, List[str], List[Dict[str, object]]]:
    """(method, the parameters' addresses, the samples: address -> value)."""
    if s is None:
        return "none", [], [{}]
    if not isinstance(s, dict):
        raise StudyError(f"{where}: samples must be a table ([samples])")
    w = f"{where}: samples"
    method = s.get("method")
    if method not in METHODS:
        raise StudyError(f"{w}: method {method!r}: expected one of {', '.join(METHODS)}")
    allowed = {"grid": ("method", "parameters"), "random": ("method", "parameters", "n", "seed"),
               "lhs": ("method", "parameters", "n", "seed"), "table": ("method", "parameters", "rows")}[method]
    _keys(f"{w} ({method})", s, allowed)
    params = s.get("parameters")
    if method == "table":
        if not isinstance(params, list) or not params or not all(isinstance(p, str) for p in params):
            raise StudyError(f"{w}: parameters must be a list of names (plant.NAME, controller.NAME)")
        names = list(params)
    else:
        if not isinstance(params, dict) or not params:
            raise StudyError(f"{w}: no [samples.parameters] table (plant.NAME / controller.NAME = ...)")
        names = list(params)
    if len(set(names)) != len(names):
        raise StudyError(f"{w}: a parameter is listed twice")
    variables = {}
    for a in names:
        side, _, nm = a.partition(".")
        if side == "plant" and nm:
            variables[a] = _variable(f"{w}: {a}", plant_md, nm, "plant")
        elif side == "controller" and nm:
            for md in ctrl_mds:
                variables[a] = _variable(f"{w}: {a}", md, nm, "controller")
        else:
            raise StudyError(f"{w}: parameter {a!r}: address it as plant.NAME or controller.NAME")
    if method == "table":
        rows = s.get("rows")
        if not isinstance(rows, list) or not rows:
            raise StudyError(f"{w}: rows: no samples (a sample count of zero); give rows = [[...], ...]")
        out = []
        for i, r in enumerate(rows, 1):
            if not isinstance(r, list) or len(r) != len(names):
                raise StudyError(f"{w}: row {i} must be a list of {len(names)} value(s) ({', '.join(names)})")
            out.append(dict(zip(names, r)))
        return method, names, out
    if method == "grid":
        axes = []
        for a in names:
            spec = params[a]
            if isinstance(spec, dict):
                _keys(f"{w}: {a}", spec, ("min", "max", "n"))
                if not all(k in spec for k in ("min", "max", "n")):
                    raise StudyError(f"{w}: {a}: a grid range needs min, max and n")
                n = spec["n"]
                if isinstance(n, bool) or not isinstance(n, int) or n < 1:
                    raise StudyError(f"{w}: {a}: n = {n!r}: the sample count must be a whole number >= 1")
                lo, hi = _number(f"{w}: {a}: min", spec["min"]), _number(f"{w}: {a}: max", spec["max"])
                axes.append([lo] if n == 1 else [lo + (hi - lo) * i / (n - 1) for i in range(n)])
            elif isinstance(spec, list):
                if not spec:
                    raise StudyError(f"{w}: {a}: no values (a sample count of zero)")
                axes.append(list(spec))
            else:
                raise StudyError(f"{w}: {a}: a grid takes a list of values or {{min, max, n}}")
        return method, names, [dict(zip(names, combo)) for combo in itertools.product(*axes)]
    # random / lhs: uniform over [min, max] per parameter
    n = s.get("n")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise StudyError(f"{w}: n = {n!r}: the sample count must be a whole number >= 1")
    seed = s.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise StudyError(f"{w}: seed = {seed!r}: must be a whole number >= 0")
    lo, hi = [], []
    for a in names:
        spec = params[a]
        if not isinstance(spec, dict):
            raise StudyError(f"{w}: {a}: {method} takes {{min = .., max = ..}}")
        _keys(f"{w}: {a}", spec, ("min", "max"))
        if "min" not in spec or "max" not in spec:
            raise StudyError(f"{w}: {a}: give min and max")
        a_lo, a_hi = _number(f"{w}: {a}: min", spec["min"]), _number(f"{w}: {a}: max", spec["max"])
        if not a_lo < a_hi:
            raise StudyError(f"{w}: {a}: min {a_lo:g} must be below max {a_hi:g}")
        for x in (a_lo, a_hi):
            _checked(f"{w}: {a}", variables[a], x)
        lo.append(a_lo)
        hi.append(a_hi)
    import numpy as np
    if method == "random":
        u = np.random.default_rng(seed).random((n, len(names)))
    else:
        from scipy.stats import qmc
        u = qmc.LatinHypercube(d=len(names), seed=seed).random(n)
    x = np.asarray(lo) + u * (np.asarray(hi) - np.asarray(lo))
    out = []
    for row in x:
        smp = {}
        for a, val in zip(names, row):
            val = float(val)
            if variables[a].type in ("Integer", "Enumeration"):
                val = int(round(val))
            smp[a] = val
        out.append(smp)
    return method, names, out


def _labels(mds) -> List[str]:
    from .cli import _labels as lab
    return lab([md.modelName for md in mds])


def load(path: str) -> Study:
    """Read, expand and check a specification (StudyError on anything wrong)."""
    from . import vehicle
    from .master import FmuError, model_description
    p = Path(path)
    where = f"SPEC {path}"
    try:
        raw, doc = vehicle.read_toml(str(path), where, StudyError)
    except vehicle.VehicleError as e:     # tomllib missing
        raise StudyError(f"{where}: {e}") from None
    _keys(where, doc, ("name", "description", "plant", "controllers", "scenarios", "samples"))
    base = p.resolve().parent
    for k in ("name", "description"):
        if k in doc:
            _str(f"{where}: {k}", doc[k])
    try:
        plant = _fmu(f"{where}: plant", base, doc["plant"], "plant") if "plant" in doc else \
            os.path.abspath(find_fmu("plant"))
        ctrls = doc.get("controllers", ["baseline", "coordinated"])
        if not isinstance(ctrls, list) or not ctrls:
            raise StudyError(f"{where}: controllers must be a list of FMU files or shipped names "
                             "(baseline, coordinated)")
        controllers = [_fmu(f"{where}: controllers", base, _str(f"{where}: controllers", c), "controller")
                       for c in ctrls]
        plant_md = model_description(plant, "plant")
        ctrl_mds = [model_description(c, "controller") for c in controllers]
    except FmuError as e:
        raise StudyError(f"{where}: {e}") from None
    except UsageError as e:
        raise StudyError(f"{where}: {str(e).splitlines()[0]}") from None
    scenarios = _scenarios(where, base, doc.get("scenarios"), plant_md)
    method, names, samples = _samples(where, doc.get("samples"), plant_md, ctrl_mds)
    study = Study(path=str(p.resolve()), sha256=hashlib.sha256(raw).hexdigest(), doc=doc,
                  name=doc.get("name", p.stem), plant=plant, plant_sha256=_sha256(plant),
                  controllers=controllers, controller_sha256=[_sha256(c) for c in controllers],
                  labels=_labels(ctrl_mds), scenarios=scenarios, parameters=names, samples=samples, method=method)
    pvars = {v.name: v for v in plant_md.modelVariables}
    delay = _variable(where, plant_md, "t_cmd_delay", "plant") if any(s.extra_cmd_delay_s for s in scenarios) \
        else None
    idx = 0
    for si, sc in enumerate(scenarios):
        for ki, smp in enumerate(samples):
            sp = {a[6:]: v for a, v in smp.items() if a.startswith("plant.")}
            sctrl = {a[11:]: v for a, v in smp.items() if a.startswith("controller.")}
            w = f"{where}: scenario {sc.name}, sample {ki + 1}"
            plant_values = dict(sc.preset.values) if sc.preset else {}
            for nm, v in sp.items():
                plant_values[nm] = _checked(f"{w}: plant.{nm}", pvars[nm], v)
            if delay is not None and sc.extra_cmd_delay_s:
                base_delay = float(plant_values.get("t_cmd_delay", delay.start))
                plant_values["t_cmd_delay"] = _checked(f"{w}: t_cmd_delay {base_delay:g} s + extra_cmd_delay_s",
                                                       delay, base_delay + sc.extra_cmd_delay_s)
            for ci, md in enumerate(ctrl_mds):
                cvars = {v.name: v for v in md.modelVariables}
                cv = {}
                for nm, v in vehicle.controller_values(plant_values, plant_md, md).items():
                    cv[nm] = _checked(f"{w}: {study.labels[ci]}'s {nm} (the copy of the plant's value)",
                                      cvars[nm], v)
                for nm, v in sctrl.items():
                    cv[nm] = _checked(f"{w}: controller.{nm} of {study.labels[ci]}", cvars[nm], v)
                t = Task(idx, ci, si, ki, plant_values, cv)
                t.key = task_key(study, t)
                study.tasks.append(t)
                idx += 1
    # order: controller, scenario, sample (as the table reads)
    study.tasks.sort(key=lambda t: (t.controller, t.scenario, t.sample))
    for i, t in enumerate(study.tasks):
        t.index = i
    return study


def task_key(study: Study, t: Task) -> str:
    """SHA-256 of everything a task's result depends on."""
    sc = study.scenarios[t.scenario]
    doc = {"format": CACHE_FORMAT, "harness": __version__, "plant_sha256": study.plant_sha256,
           "controller_sha256": study.controller_sha256[t.controller], "plant_values": t.plant_values,
           "controller_values": t.controller_values, "cycle_values_sha256": sc.cycle.values_sha256,
           "window_s": list(sc.window) if sc.window else None, "jacobi": sc.master == "jacobi",
           "step_s": STEP_DEFAULT_S}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


# ----------------------------------------------------------------------------- one task (on a worker)

@lru_cache(maxsize=16)
def _fmu_on_worker(path: str, sha256: str) -> str:
    """The FMU file as this worker process sees it, checked once per process against the client's hash (a
    worker on another machine must see the same file)."""
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: not found on worker host {os.uname().nodename}")
    got = _sha256(path)
    if got != sha256:
        raise ValueError(f"{path}: SHA-256 {got[:16]}... on this worker, {sha256[:16]}... on the client")
    return path


def run_task(spec: Mapping[str, object]) -> Dict[str, object]:
    """One co-simulation and its metrics; failures are returned as status 'failed' with the message."""
    from . import metrics
    from .master import simulate
    t0 = time.perf_counter()
    out: Dict[str, object] = {"key": spec["key"], "host": os.uname().nodename, "pid": os.getpid()}
    try:
        plant = _fmu_on_worker(spec["plant"], spec["plant_sha256"])
        ctrl = _fmu_on_worker(spec["controller"], spec["controller_sha256"])
        cycle = spec["cycle"]
        window = spec["window"]
        h = STEP_DEFAULT_S
        t_stop = window[1] + h if window else cycle.t_end
        res = simulate(plant, ctrl, cycle.v_target, t_stop, h=h, plant_params=spec["plant_values"],
                       controller_params=spec["controller_values"], jacobi=spec["jacobi"],
                       log_categories=spec.get("log_categories"))
        m = metrics.evaluate(res.data, res.h, res.road_load, cycle.time_s, cycle.speed_kmh,
                             t_paper=metrics.PAPER_EVENT_TIME_S if cycle.is_wltc_class3b else None,
                             window=window)
        data = res.data
        if window:
            data = data[(data["time"] >= window[0] - 1e-9) & (data["time"] <= window[1] + 1e-9)]
        stalls = int(data["n_stall"][-1] - data["n_stall"][0]) if "n_stall" in data.dtype.names else None
        out.update(status="ok", message="", events=m["events"], paper_event=m["paper_event"],
                   summary=m["summary"], engine_stalls=stalls, cosim_s=res.elapsed_s)
    except Exception as e:   # the FMU's (or the master's) message, recorded with the task
        out.update(status="failed", message=f"{type(e).__name__}: {e}" if not str(e) else str(e),
                   events=[], paper_event=None, summary=None, engine_stalls=None, cosim_s=None)
    out["wall_s"] = time.perf_counter() - t0
    return out


def _log_categories(path: str) -> List[str]:
    from .master import model_description
    declared = {c.name for c in model_description(path).logCategories or []}
    return [c for c in LOG_CATEGORIES if c in declared]


def task_payload(study: Study, t: Task) -> Dict[str, object]:
    sc = study.scenarios[t.scenario]
    return {"log_categories": {"plant": _log_categories(study.plant),
                               "controller": _log_categories(study.controllers[t.controller])},
            "key": t.key, "plant": study.plant, "plant_sha256": study.plant_sha256,
            "controller": study.controllers[t.controller], "controller_sha256": study.controller_sha256[t.controller],
            "cycle": sc.cycle, "window": sc.window, "jacobi": sc.master == "jacobi",
            "plant_values": t.plant_values, "controller_values": t.controller_values}


# ----------------------------------------------------------------------------- results

def _cell(x) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return "" if not math.isfinite(x) else repr(x)
    return str(x)


def result_columns(study: Study) -> List[str]:
    return (["task", "key", "controller", "scenario", "cycle", "window", "plant_params", "extra_cmd_delay_s",
             "master", "sample"] + list(study.parameters)
            + ["status", "message", "cached", "event", "events"] + [f"event_{c}" for c in EVENT_COLUMNS]
            + [f"worst_{k}" for k in WORST_KEYS] + ["engine_stalls", "wall_s", "start_values_json", "events_json"])


def result_row(study: Study, t: Task, r: Mapping[str, object], cached: bool) -> Dict[str, str]:
    from .report import _clean
    sc = study.scenarios[t.scenario]
    smp = study.samples[t.sample]
    ev, which = r.get("paper_event"), "paper"
    if ev is None and r.get("events"):
        ev, which = r["events"][0], "first"
    if ev is None:
        which = ""
    summ = r.get("summary") or {}
    row = {"task": t.index, "key": t.key, "controller": study.labels[t.controller], "scenario": sc.name,
           "cycle": sc.cycle.name, "window": f"{sc.window[0]:g}:{sc.window[1]:g}" if sc.window else "whole",
           "plant_params": sc.plant_params or "", "extra_cmd_delay_s": sc.extra_cmd_delay_s, "master": sc.master,
           "sample": t.sample + 1, **{a: smp[a] for a in study.parameters},
           "status": r["status"], "message": r.get("message", ""), "cached": cached, "event": which,
           "events": len(r.get("events") or []),
           **{f"event_{c}": (ev or {}).get(c) for c in EVENT_COLUMNS},
           **{f"worst_{k}": (summ.get(k) or {}).get("worst") for k in WORST_KEYS},
           "engine_stalls": r.get("engine_stalls"), "wall_s": r.get("wall_s"),
           "start_values_json": json.dumps({"plant": t.plant_values, "controller": t.controller_values},
                                           sort_keys=True),
           "events_json": json.dumps(_clean(r.get("events") or []))}
    return {k: _cell(v) for k, v in row.items()}


def write_results_csv(study: Study, rows: Sequence[Mapping[str, str]], path: str) -> str:
    from .report import atomic_open
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=result_columns(study), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    with atomic_open(path, "w", newline="") as fh:
        fh.write(buf.getvalue())
    return path


def read_cache(folder: Path, key: str) -> Optional[Dict[str, object]]:
    f = folder / f"{key}.json"
    try:
        with open(f) as fh:
            r = json.load(fh)
    except (OSError, ValueError):
        return None
    return r if isinstance(r, dict) and r.get("key") == key and r.get("status") in ("ok", "failed") else None


# ----------------------------------------------------------------------------- the cluster and the run

def _dashboard(client) -> str:
    try:
        import bokeh  # noqa: F401  (distributed serves its dashboard only with bokeh installed)
    except ImportError:
        return "not served (pip install bokeh to serve it)"
    return client.dashboard_link or "not served"


def connect(scheduler: Optional[str], workers: Optional[int], dashboard_address: str, verbose: bool = False):
    """(client, cluster or None): a LocalCluster on 127.0.0.1, or the existing scheduler (StudyError when it
    cannot be reached)."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise StudyError("a study needs Dask distributed (Python 3.10 or later): pip install 'dask[distributed]'") \
            from None
    if not verbose:    # distributed sets its loggers to INFO when imported: every scheduler and worker event
        logging.getLogger("distributed").setLevel(logging.WARNING)
    if scheduler:
        try:
            client = Client(scheduler, timeout="5s")
        except (OSError, TimeoutError, ValueError) as e:
            raise StudyError(f"--scheduler {scheduler}: cannot reach the scheduler ({e})".replace("\n", " ")) \
                from None
        return client, None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=dashboard_address, silence_logs=logging.ERROR)
    return Client(cluster), cluster


class Counter:
    """Progress of a study on stderr: one line, rewritten on a terminal; every 10 % otherwise."""

    def __init__(self, total: int, enabled: bool):
        self.total, self.enabled, self.tty = total, enabled, sys.stderr.isatty()
        self.t0 = time.perf_counter()
        self.last = -1

    def __call__(self, done: int, failed: int, cached: int):
        if not self.enabled or not self.total:
            return
        n = done + cached
        text = (f"  study: {n}/{self.total} tasks ({cached} cached, {failed} failed) "
                f"{time.perf_counter() - self.t0:6.1f} s")
        if self.tty:
            sys.stderr.write("\r" + text + ("\n" if n >= self.total else ""))
        elif 10 * n // self.total != self.last:
            self.last = 10 * n // self.total
            sys.stderr.write(text + "\n")
        sys.stderr.flush()


def run(study: Study, out: str, scheduler: Optional[str] = None, workers: Optional[int] = None,
        dashboard_address: str = "127.0.0.1:8787", quiet: bool = False, argv=None,
        verbose: bool = False) -> Dict[str, object]:
    """Run the study's tasks not in the cache; write results.csv and study.json; return study.json's content."""
    from . import provenance, report
    t_start = time.perf_counter()
    outdir = Path(report.check_out_dir(out))
    cache = outdir / "cache"
    cache.mkdir(exist_ok=True)
    results: Dict[str, Dict[str, object]] = {}
    from_cache = set()
    for t in study.tasks:
        if t.key not in results:
            r = read_cache(cache, t.key)
            if r is not None:
                results[t.key] = r
                from_cache.add(t.key)
    todo = {}
    for t in study.tasks:
        if t.key not in results and t.key not in todo:
            todo[t.key] = t
    n_cached = sum(1 for t in study.tasks if t.key in from_cache)
    done = failed = 0
    progress = Counter(len(study.tasks), not quiet)
    cluster_info: Dict[str, object] = {"scheduler": scheduler or "LocalCluster", "workers": None}
    if todo:
        client, cluster = connect(scheduler, workers, dashboard_address, verbose)
        try:
            info = client.scheduler_info()
            cluster_info = {"scheduler": client.scheduler.address, "dashboard": _dashboard(client),
                            "workers": len(info.get("workers", {})),
                            "local_cluster": cluster is not None}
            if not quiet:
                print(f"dht-harness study {study.name}: {len(study.tasks)} task(s), {len(todo)} to run, "
                      f"{n_cached} cached; scheduler {cluster_info['scheduler']} with {cluster_info['workers']} "
                      f"worker(s); dashboard {cluster_info['dashboard']}", file=sys.stderr)
            from distributed import as_completed
            futures = {client.submit(run_task, task_payload(study, t), key=f"dht-task-{k}", pure=False): k
                       for k, t in todo.items()}
            progress(0, 0, n_cached)
            for fut in as_completed(list(futures)):
                k = futures[fut]
                if fut.status == "finished":
                    r = fut.result()
                else:
                    exc = fut.exception()
                    r = {"key": k, "status": "failed", "message": f"{type(exc).__name__}: {exc}", "events": [],
                         "paper_event": None, "summary": None}
                report.write_json(r, str(cache / f"{k}.json"))
                results[k] = r
                n = sum(1 for t in study.tasks if t.key == k)
                done += n
                failed += n if r["status"] == "failed" else 0
                progress(done, failed, n_cached)
                fut.release()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    rows = [result_row(study, t, results[t.key], t.key in from_cache) for t in study.tasks]
    failed_total = sum(1 for t in study.tasks if results[t.key]["status"] == "failed")
    report_csv = write_results_csv(study, rows, str(outdir / "results.csv"))
    fmus = {"plant": provenance.fmu_record(study.plant)}
    for label, c in zip(study.labels, study.controllers):
        fmus[f"controller {label}"] = provenance.fmu_record(c)
    cycles = {s.cycle.values_sha256: s.cycle for s in study.scenarios}
    prov = provenance.collect(fmus, next(iter(cycles.values())).record() if len(cycles) == 1 else None,
                              {"step_size_s": STEP_DEFAULT_S, "cluster": cluster_info}, study.warnings, argv=argv)
    doc = {"provenance": prov,
           "counts": {"tasks": len(study.tasks), "done": done, "failed": failed_total, "cached": n_cached,
                      "ok": len(study.tasks) - failed_total},
           "wall_time_s": time.perf_counter() - t_start,
           "spec": {"file": study.path, "sha256": study.sha256, "content": study.doc},
           "scenarios": [s.record() for s in study.scenarios], "sampling": study.method,
           "parameters": study.parameters, "samples": study.samples,
           "results": os.path.relpath(report_csv, outdir)}
    report.write_json(doc, str(outdir / "study.json"))
    return doc
