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
    engine = "auto"                        # optional: auto (default) | native | fmpy (--engine wins)

    [[scenarios]]                          # any number; default: one, the whole WLTC class 3b
    name = "paper-window"                  # optional
    cycle = "wltc"                         # "wltc" (default) or a trace CSV (time_s, speed_kmh)
    window = "590:620"                     # T0:T1 (simulated from 0, evaluated T0..T1); default the whole cycle
    plant_params = "realistic"             # optional: preset name or SSV file (--plant-params)
    controller_params = "DhtCoordinatedController-paper"   # optional: a profile (--controller-params) of
                                           #   every controller of the study
    extra_cmd_delay_s = [0.0, 0.01]        # added to the plant's t_cmd_delay; a list gives one scenario each
    master = "gauss-seidel"                # or "jacobi"; a list gives one scenario each
    start = "checkpoint"                   # optional, with a window: "t0" (default) or "checkpoint"
    checkpoint_s = 585.0                   # optional: default 5 s before the window's start

    [samples]                              # optional: default one sample, nothing changed
    method = "grid"                        # grid | random | lhs | table | morris | sobol
    [samples.parameters]
    "plant.m" = [1700.0, 1889.0, 2100.0]   # grid: values, or {min, max, n} (evenly spaced)
    # random / lhs: n = 16, seed = 1 under [samples], and {min = .., max = ..} per parameter
    # table: parameters = ["plant.m", "plant.mu_d"] and rows = [[1800.0, 0.11], ...] under [samples]
    # morris: n trajectories (n * (k + 1) samples), levels = 4, seed; sobol: n a power of two
    #   (n * (k + 2) samples), seed; ranges as for lhs; OUT/sensitivity.csv (dht_harness.sensitivity)
    "plant.J_e" = {factor = [0.8, 1.2]}    # a factor of the nominal value (random / lhs: the range;
                                           #   grid: the factors, e.g. [0.9, 1.0, 1.1])
    clutch_friction = {factor = [0.8, 1.2], sets = ["plant.mu_d", "plant.mu_s"]}   # one draw, several
    bus_latency = {min = 0.0, max = 0.03, sets = ["plant.t_cmd_delay", "plant.t_meas_delay"]}
    # link_copies = false under [samples]: sampled plant values do not set the controllers' copies

A key under [samples.parameters] is a column of results.csv. ``plant.NAME`` / ``controller.NAME`` sets
that parameter; any other name is a group and needs ``sets = [...]``, the parameters its one draw sets.
``{factor = ...}`` draws a factor (the column holds the factor) that multiplies each parameter's nominal
value: the scenario's preset value where the preset sets it, else the FMU's start value (an Integer is
rounded); otherwise the drawn number is the value. Every value a factor gives is checked against the
variable's min/max, task by task, before anything runs.

Engines: ``native`` runs each task on a ``dht-master serve`` process (:mod:`dht_harness.native`), one per
worker process, its FMU instances reused with fmi2Reset (about ten times faster than FMPy; metrics equal
to FMPy's to 1e-9); ``fmpy`` on :func:`dht_harness.master.simulate`; ``auto`` is native when the
dht-master binary is found, else FMPy (with a warning). A native task that takes longer than the task
timeout (``--task-timeout``, default 120 s), or whose process dies, fails with the message; the process
is started again for the next task. An FMPy task checks the same timeout between chunks of its steps
(:class:`dht_harness.master.SimulationTimeout`): a slow run fails with the message, a call that hangs
inside an FMU is not interrupted.

Event replay (``start = "checkpoint"``, a window scenario): the prefix 0..checkpoint_s runs once per group of
tasks that share everything but tunable parameters (plant file and preset, controller FMU, cycle, master
order, the values that are not tunable); both FMUs' serialized states are kept per worker and on disk in
``OUT/cache/states/`` (keyed by the SHA-256 of what made them); each task restores them, sets its own values
(the sampled ones and a calibration's candidate, which must all be tunable: ``variability="tunable"``) and
runs to the window's end. Every task then meets the window from the same state, at a fraction of the cost.
A task whose sampled values are not all tunable runs from t = 0; the column ``start`` of results.csv says
which (``t0`` or ``checkpoint``). Replay is implemented on both engines.

Paths are relative to the specification's folder. Parameters are addressed
``plant.NAME`` or ``controller.NAME`` (a parameter of every controller of the
study). A plant value that the controllers copy (:data:`dht_harness.vehicle.LINKS`,
e.g. ``plant.m`` and the controllers' ``m_veh``) sets the copies too, as a
vehicle file does; an explicit ``controller.NAME`` wins over a linked copy.

Every error in a specification (unknown key, parameter or file, a value outside
the variable's min/max, a sample count of zero) is a :class:`StudyError`, one
line, found before any task runs (exit status 2).

Results in ``OUT`` (``--out``, default ``results/study``): ``results.csv`` (``--format parquet``:
``results.parquet``, the same columns typed, with pyarrow), one
row per task (inputs, the metrics of the paper's event on WLTC class 3b or
else the first event, the worst values over all events, ``events_json`` with
every event's metrics, ``status`` ok/failed and ``message``), ``study.json``
(the provenance block, the counts, the specification), and ``cache/KEY.json``
per task, KEY the SHA-256 of its inputs (FMU hashes, every start value set,
scenario, step, and the engine unless it is FMPy): a rerun takes every finished task from there, and a
task that failed is recorded once as failed and not run again. :class:`Runner` runs batches of tasks on one
client with this cache; :mod:`dht_harness.calibrate` runs its generations through it.
"""

from __future__ import annotations

import contextlib
import csv
import difflib
import hashlib
import io
import itertools
import json
import logging
import math
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from types import SimpleNamespace
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import __version__, html_report, metrics, native, provenance, report, sensitivity, ssv, tables, vehicle
from .cycle import load_cycle
from .fmus import FMU_FILES, find_fmu, labels as _model_labels
from .master import (
    FmuError,
    Recorder,
    SimulationOptions,
    Slave,
    check_roles,
    communication_points,
    connect_by_name,
    model_description,
    plan_exchange,
    record_table,
    resolve_road_load,
    simulate,
    step_loop,
)
from .options import STEP_DEFAULT_S, UsageError, parse_window
from .provenance import sha256_file
from .report import _clean, atomic_open
from .ssv import PresetError, check_bounds

log = logging.getLogger("dht_harness.study")

#: bumped when a cached result's content changes
CACHE_FORMAT = 2
METHODS = ("grid", "random", "lhs", "table", "morris", "sobol")
MASTERS = ("gauss-seidel", "jacobi")
ENGINES = ("auto", "native", "fmpy")
#: the event metrics given as columns of results.csv
EVENT_COLUMNS = (
    "t_start",
    "t_end",
    "complete",
    "switch_time_s",
    "max_abs_jerk",
    "jerk_min",
    "jerk_max",
    "slip_work_J",
    "max_accel",
    "v_start_kmh",
    "end_reason",
)
WORST_KEYS = ("max_abs_jerk", "slip_work_J", "switch_time_s")
#: the whole-drive figures given as columns of results.csv (the metrics' drive block, docs/design.md 5b)
DRIVE_COLUMNS = ("max_abs_jerk", "rollback_kmh", "brake_chatter_per_s", "entries_abort", "entries_lost")
#: the causes of whole-drive episodes, each a column group (worst |jerk|, count) of results.csv
DRIVE_CLASSES = ("stop", "launch", "tip", "e2h", "h2e", "shift", "abort", "lost", "cruise")
#: default time of a checkpoint before the window's start [s]
CHECKPOINT_BEFORE_S = 5.0
STARTS = ("t0", "checkpoint")
#: FMU log categories enabled in every task (where the FMU declares them): a failed task's row carries
#: the FMU's own message
LOG_CATEGORIES = ("logStatusError", "logStatusWarning")


class StudyError(UsageError):
    """A specification (or scheduler) that cannot be used; one line, exit status 2."""


# ----------------------------------------------------------------------------- the specification


@dataclass
class Scenario:
    name: str
    cycle_arg: Optional[str]  # None: the bundled WLTC
    cycle: object  # dht_harness.cycle.Cycle
    window: Optional[Tuple[float, float]]
    plant_params: Optional[str]  # the preset name or file as given
    preset: object  # ssv.Preset or None
    extra_cmd_delay_s: float
    master: str
    start: Optional[str] = None  # "t0" or "checkpoint" (None: t0, unless a calibration chooses)
    checkpoint_s: Optional[float] = None  # None: CHECKPOINT_BEFORE_S before the window's start
    controller_params: Optional[str] = None  # the profile name or file as given
    controller_presets: List[object] = field(default_factory=list)  # ssv.Preset per controller, or empty

    @property
    def replay(self) -> bool:
        return self.start == "checkpoint" and self.window is not None

    @property
    def checkpoint_time(self) -> Optional[float]:
        if not self.replay:
            return None
        return self.checkpoint_s if self.checkpoint_s is not None else max(0.0, self.window[0] - CHECKPOINT_BEFORE_S)

    def record(self) -> Dict[str, object]:
        return {
            "name": self.name,
            "cycle": self.cycle.name,
            "cycle_values_sha256": self.cycle.values_sha256,
            "window_s": list(self.window) if self.window else None,
            "plant_params": self.plant_params,
            "plant_params_sha256": self.preset.sha256 if self.preset else None,
            "extra_cmd_delay_s": self.extra_cmd_delay_s,
            "master": self.master,
            "start": self.start or "t0",
            "checkpoint_s": self.checkpoint_time,
            "controller_params": self.controller_params,
            "controller_params_sha256": self.controller_presets[0].sha256 if self.controller_presets else None,
        }


@dataclass
class Task:
    index: int
    controller: int  # index into Study.controllers
    scenario: int
    sample: int
    plant_values: Dict[str, object]  # every plant start value set
    controller_values: Dict[str, object]
    key: str = ""
    start: str = "t0"  # "checkpoint": replayed from the scenario's checkpoint
    base_plant_values: Dict[str, object] = field(default_factory=dict)  # the prefix's (checkpoint)
    base_controller_values: Dict[str, object] = field(default_factory=dict)
    tune_plant_values: Dict[str, object] = field(default_factory=dict)  # set at the checkpoint
    tune_controller_values: Dict[str, object] = field(default_factory=dict)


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
    parameters: List[str]  # "plant.NAME" / "controller.NAME", the sampled ones
    samples: List[Dict[str, object]]  # address -> value
    method: str
    tasks: List[Task] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)
    columns: List[Column] = field(default_factory=list)
    link_copies: bool = True  # sampled plant values set the controllers' copies too
    engine: str = "fmpy"  # "native" (dht-master serve) or "fmpy"
    master_binary: Optional[str] = None  # the dht-master binary of the native engine
    timeout_s: Optional[float] = None  # a native task's limit [s] (None: native.TIMEOUT_DEFAULT_S)
    plant_md: object = None
    ctrl_mds: List[object] = field(default_factory=list)
    summary: tables.Summary = field(default_factory=tables.Summary)  # the [summary] table: OUT/summary.md


def _keys(where: str, table: Mapping, allowed: Sequence[str]):
    extra = [k for k in table if k not in allowed]
    if extra:
        close = difflib.get_close_matches(extra[0], list(allowed), 1)
        raise StudyError(
            f"{where}: unknown key {extra[0]!r}"
            + (f" (did you mean {close[0]!r}?)" if close else "")
            + f"; allowed: {', '.join(allowed)}"
        )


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

    return sha256_file(path)


def _fmu(where: str, base: Path, text: str, role: str) -> str:
    names = ["plant"] if role == "plant" else [r for r in FMU_FILES if r != "plant"]
    if text in names:
        return os.path.abspath(find_fmu(text))
    path = _file(base, text)
    if not os.path.isfile(path):
        names = ", ".join(names)
        raise StudyError(
            f"{where}: {text!r} is neither an FMU file ({path} does not exist) nor a shipped {role} ({names})"
        )
    return os.path.abspath(path)


def _variable(where: str, md, name: str, role: str):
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


def _checked(where: str, v, value):
    """value as the variable's type, inside its min/max (StudyError otherwise)."""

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


def _start(w: str, s: Mapping, window, cycle) -> Tuple[Optional[str], Optional[float]]:
    """A scenario's start ("t0", "checkpoint" or None) and checkpoint time, checked."""
    start, cp = s.get("start"), s.get("checkpoint_s")
    if start is not None and start not in STARTS:
        raise StudyError(f"{w}: start {start!r}: expected {' or '.join(STARTS)}")
    if cp is not None:
        cp = _number(f"{w}: checkpoint_s", cp)
        if window is None:
            raise StudyError(f"{w}: checkpoint_s needs a window (a replay evaluates a window)")
        if not 0.0 <= cp <= cycle.t_end:
            raise StudyError(f"{w}: checkpoint_s = {cp:g} s lies outside the cycle (0..{cycle.t_end:g} s)")
        if cp > window[0]:
            raise StudyError(f"{w}: checkpoint_s = {cp:g} s lies after the window's start ({window[0]:g} s)")
    if start == "checkpoint" and window is None:
        raise StudyError(f'{w}: start = "checkpoint" needs a window')
    return start, cp


def _controller_presets(w: str, base: Path, s: Mapping, ctrl_mds) -> Tuple[Optional[str], List[object]]:
    """A scenario's controller profile (name or file as given) and its values, checked against each
    controller of the study (every one must have all its parameters)."""

    cp = s.get("controller_params")
    if cp is None:
        return None, []
    cp = _str(f"{w}: controller_params", cp)
    given = _file(base, cp)
    try:
        return cp, [ssv.load_controller(given if os.path.isfile(given) else cp, md) for md in ctrl_mds]
    except ssv.PresetError as e:
        raise StudyError(f"{w}: controller_params: {str(e).replace('--controller-params ', '')}") from None


def _scenarios(where: str, base: Path, items, plant_md, ctrl_mds) -> List[Scenario]:

    if items is None:
        items = [{}]
    if not isinstance(items, list) or not items or not all(isinstance(s, dict) for s in items):
        raise StudyError(f"{where}: scenarios must be one or more [[scenarios]] tables")
    out = []
    cycles: Dict[Optional[str], object] = {}
    for k, s in enumerate(items, 1):
        w = f"{where}: scenario {k}"
        _keys(
            w,
            s,
            (
                "name",
                "cycle",
                "window",
                "plant_params",
                "controller_params",
                "extra_cmd_delay_s",
                "master",
                "start",
                "checkpoint_s",
            ),
        )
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
                raise StudyError(
                    f"{w}: window {win!r}: expected T0:T1 in seconds ({e})".replace("--window ", "")
                ) from None
            if window[1] > cycle.t_end + 1e-9:
                raise StudyError(f"{w}: window {win!r} ends after the end of the cycle ({cycle.t_end:g} s)")
        start, cp = _start(w, s, window, cycle)
        preset, pp = None, s.get("plant_params")
        if pp is not None:
            pp = _str(f"{w}: plant_params", pp)
            given = _file(base, pp)
            try:
                preset = ssv.load(given if os.path.isfile(given) else pp, plant_md)
            except ssv.PresetError as e:
                raise StudyError(f"{w}: plant_params: {e}") from None
        cparams, cpresets = _controller_presets(w, base, s, ctrl_mds)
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
            out.append(Scenario(name + suffix, c, cycle, window, pp, preset, d, m, start, cp, cparams, cpresets))
    return out


@dataclass
class Column:
    """One sampled quantity: its name (the key under [samples.parameters], a column of results.csv), the
    parameters it sets and how: ``value`` sets each to the sampled number, ``factor`` multiplies each one's
    nominal value (the scenario's preset value, else the FMU's start value) by it."""

    name: str
    targets: List[str]  # "plant.NAME" / "controller.NAME"
    kind: str = "value"  # "value" | "factor"

    def record(self) -> Dict[str, object]:
        return {"name": self.name, "sets": self.targets, "kind": self.kind}


def _address(where: str, a: str, plant_md, ctrl_mds) -> List[object]:
    """The variables an address names (the plant's, or every controller's)."""
    side, _, nm = a.partition(".")
    if side == "plant" and nm:
        return [_variable(f"{where}: {a}", plant_md, nm, "plant")]
    if side == "controller" and nm:
        return [_variable(f"{where}: {a}", md, nm, "controller") for md in ctrl_mds]
    raise StudyError(f"{where}: parameter {a!r}: address it as plant.NAME or controller.NAME")


def _column(w: str, key: str, spec, plant_md, ctrl_mds) -> Tuple[Column, object]:
    """(the column, its spec without ``sets``) of one [samples.parameters] entry."""
    targets = [key]
    if isinstance(spec, dict) and "sets" in spec:
        sets = spec["sets"]
        if not isinstance(sets, list) or not sets or not all(isinstance(x, str) for x in sets):
            raise StudyError(f"{w}: {key}: sets must be a list of plant.NAME / controller.NAME")
        if len(set(sets)) != len(sets):
            raise StudyError(f"{w}: {key}: a parameter is listed twice in sets")
        targets = list(sets)
        spec = {k: v for k, v in spec.items() if k != "sets"}
    elif not key.startswith(("plant.", "controller.")):
        raise StudyError(
            f"{w}: parameter {key!r}: address it as plant.NAME or controller.NAME, or name a "
            "group and give the parameters it sets with sets = [...]"
        )
    for a in targets:
        _address(f"{w}: {key}", a, plant_md, ctrl_mds)
    kind = "factor" if isinstance(spec, dict) and "factor" in spec else "value"
    return Column(key, targets, kind), spec


def _samples(where: str, s, plant_md, ctrl_mds) -> Tuple[str, List[Column], List[Dict[str, object]]]:
    """(method, the sampled columns, the samples: column name -> number)."""
    if s is None:
        return "none", [], [{}]
    if not isinstance(s, dict):
        raise StudyError(f"{where}: samples must be a table ([samples])")
    w = f"{where}: samples"
    method = s.get("method")
    if method not in METHODS:
        raise StudyError(f"{w}: method {method!r}: expected one of {', '.join(METHODS)}")
    allowed = {
        "grid": ("method", "parameters"),
        "random": ("method", "parameters", "n", "seed"),
        "lhs": ("method", "parameters", "n", "seed"),
        "table": ("method", "parameters", "rows"),
        "morris": ("method", "parameters", "n", "seed", "levels"),
        "sobol": ("method", "parameters", "n", "seed"),
    }[method]
    _keys(f"{w} ({method})", s, allowed + ("link_copies",))
    names = _sample_names(w, method, s.get("parameters"))
    if method == "table":
        return method, *_table_samples(w, names, s.get("rows"), plant_md, ctrl_mds)
    params = s["parameters"]
    specs = {}
    cols = []
    for a in names:
        col, specs[a] = _column(w, a, params[a], plant_md, ctrl_mds)
        cols.append(col)
    all_vars = {c.name: [v for a in c.targets for v in _address(w, a, plant_md, ctrl_mds)] for c in cols}
    if method == "grid":
        axes = [_grid_axis(w, c, specs[c.name]) for c in cols]
        return method, cols, [dict(zip(names, combo)) for combo in itertools.product(*axes)]
    if method in ("morris", "sobol"):
        return method, cols, _sensitivity_samples(w, method, s, cols, specs, all_vars)
    return method, cols, _uniform_samples(w, method, s, cols, specs, all_vars)


def sensitivity_design(study: Study):
    """(factor names, ranges, options, SALib sample matrix) of a study with method morris or sobol."""

    s = study.doc["samples"]
    w = f"SPEC {study.path}: samples"
    opts = sensitivity.options(w, study.method, s)
    ranges = [_range_of(w, study.method, c, s["parameters"][c.name]) for c in study.columns]
    names = [c.name for c in study.columns]
    return names, ranges, opts, sensitivity.sample(study.method, names, ranges, opts)


def _range_of(w: str, method: str, c: Column, spec) -> Tuple[float, float]:
    if c.kind == "factor":
        return float(spec["factor"][0]), float(spec["factor"][1])
    return float(spec["min"]), float(spec["max"])


def _rows_to_samples(x, cols: List[Column], all_vars) -> List[Dict[str, object]]:
    """One sample per row of the design `x`: column name to value, rounded where every variable the column sets
    is an Integer or Enumeration."""
    out = []
    for row in x:
        smp = {}
        for c, val in zip(cols, row):
            val = float(val)
            if c.kind == "value" and all(v.type in ("Integer", "Enumeration") for v in all_vars[c.name]):
                val = int(round(val))
            smp[c.name] = val
        out.append(smp)
    return out


def _sensitivity_samples(w: str, method: str, s, cols: List[Column], specs, all_vars) -> List[Dict[str, object]]:
    """morris / sobol: SALib's design over each column's range (seeded)."""

    try:
        opts = sensitivity.options(w, method, s)
        ranges = [_uniform_range(w, method, c, specs[c.name], all_vars[c.name]) for c in cols]
        x = sensitivity.sample(method, [c.name for c in cols], ranges, opts)
    except sensitivity.SensitivityError as e:
        raise StudyError(str(e)) from None
    return _rows_to_samples(x, cols, all_vars)


def _sample_names(w: str, method: str, params) -> List[str]:
    """The sampled parameters' names, each once."""
    if method == "table":
        if not isinstance(params, list) or not params or not all(isinstance(p, str) for p in params):
            raise StudyError(f"{w}: parameters must be a list of names (plant.NAME, controller.NAME)")
    elif not isinstance(params, dict) or not params:
        raise StudyError(f"{w}: no [samples.parameters] table (plant.NAME / controller.NAME = ...)")
    names = list(params)
    if len(set(names)) != len(names):
        raise StudyError(f"{w}: a parameter is listed twice")
    return names


def _table_samples(w: str, names: List[str], rows, plant_md, ctrl_mds) -> Tuple[List[Column], List[Dict[str, object]]]:
    """An explicit table: one column per name, one sample per row."""
    cols = [Column(a, [a]) for a in names]
    for a in names:
        _address(w, a, plant_md, ctrl_mds)
    if not isinstance(rows, list) or not rows:
        raise StudyError(f"{w}: rows: no samples (a sample count of zero); give rows = [[...], ...]")
    out = []
    for i, r in enumerate(rows, 1):
        if not isinstance(r, list) or len(r) != len(names):
            raise StudyError(f"{w}: row {i} must be a list of {len(names)} value(s) ({', '.join(names)})")
        out.append(dict(zip(names, r)))
    return cols, out


def _grid_axis(w: str, c: Column, spec) -> List[object]:
    """A grid column's values: a list, {values = [...]}, {factor = [...]} or {min, max, n}."""
    a = c.name
    if isinstance(spec, dict) and c.kind == "factor":
        _keys(f"{w}: {a}", spec, ("factor",))
        spec = spec["factor"]
        if not isinstance(spec, list):
            raise StudyError(f"{w}: {a}: a grid's factor is a list of factors, e.g. [0.8, 1.0, 1.2]")
    elif isinstance(spec, dict) and "values" in spec:
        _keys(f"{w}: {a}", spec, ("values",))
        spec = spec["values"]
        if not isinstance(spec, list):
            raise StudyError(f"{w}: {a}: values must be a list")
    if isinstance(spec, dict):
        _keys(f"{w}: {a}", spec, ("min", "max", "n", "values", "factor"))
        if not all(k in spec for k in ("min", "max", "n")):
            raise StudyError(f"{w}: {a}: a grid range needs min, max and n")
        n = spec["n"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise StudyError(f"{w}: {a}: n = {n!r}: the sample count must be a whole number >= 1")
        lo, hi = _number(f"{w}: {a}: min", spec["min"]), _number(f"{w}: {a}: max", spec["max"])
        return [lo] if n == 1 else [lo + (hi - lo) * i / (n - 1) for i in range(n)]
    if isinstance(spec, list):
        if not spec:
            raise StudyError(f"{w}: {a}: no values (a sample count of zero)")
        if c.kind == "factor":
            spec = [_number(f"{w}: {a}: factor", x) for x in spec]
        return list(spec)
    raise StudyError(f"{w}: {a}: a grid takes a list of values, {{min, max, n}} or {{factor = [...]}}")


def _uniform_range(w: str, method: str, c: Column, spec, variables) -> Tuple[float, float]:
    """A random / LHS column's range: [min, max] of a value or [LO, HI] of a factor."""
    a = c.name
    if not isinstance(spec, dict):
        raise StudyError(f"{w}: {a}: {method} takes {{min = .., max = ..}} or {{factor = [LO, HI]}}")
    if c.kind == "factor":
        _keys(f"{w}: {a}", spec, ("factor",))
        f = spec["factor"]
        if not isinstance(f, list) or len(f) != 2:
            raise StudyError(f"{w}: {a}: factor = {f!r}: give the range [LO, HI]")
        lo, hi = _number(f"{w}: {a}: factor", f[0]), _number(f"{w}: {a}: factor", f[1])
    else:
        _keys(f"{w}: {a}", spec, ("min", "max"))
        if "min" not in spec or "max" not in spec:
            raise StudyError(f"{w}: {a}: give min and max")
        lo, hi = _number(f"{w}: {a}: min", spec["min"]), _number(f"{w}: {a}: max", spec["max"])
    if not lo < hi:
        raise StudyError(f"{w}: {a}: min {lo:g} must be below max {hi:g}")
    if c.kind == "value":  # a factor's values are checked per task (they depend on the nominal)
        for v in variables:
            for x in (lo, hi):
                _checked(f"{w}: {a}", v, x)
    return lo, hi


def _uniform_samples(w: str, method: str, s, cols: List[Column], specs, all_vars) -> List[Dict[str, object]]:
    """random / lhs: n draws, uniform over each column's range (seeded)."""
    n = s.get("n")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise StudyError(f"{w}: n = {n!r}: the sample count must be a whole number >= 1")
    seed = s.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise StudyError(f"{w}: seed = {seed!r}: must be a whole number >= 0")
    ranges = [_uniform_range(w, method, c, specs[c.name], all_vars[c.name]) for c in cols]
    lo = [r[0] for r in ranges]
    hi = [r[1] for r in ranges]

    if method == "random":
        u = np.random.default_rng(seed).random((n, len(cols)))
    else:
        from scipy.stats import qmc

        u = qmc.LatinHypercube(d=len(cols), seed=seed).random(n)
    x = np.asarray(lo) + u * (np.asarray(hi) - np.asarray(lo))
    return _rows_to_samples(x, cols, all_vars)


def _labels(mds) -> List[str]:
    """The controllers' labels: their model names (numbered where one occurs twice)."""
    return _model_labels([md.modelName for md in mds])


def load(path: str, engine_override: Optional[str] = None, extra_keys: Sequence[str] = ()) -> Study:
    """Read, expand and check a specification (StudyError on anything wrong); ``extra_keys``: further
    top-level keys the caller reads from ``Study.doc`` (the calibration's)."""

    p = Path(path)
    where = f"SPEC {path}"
    try:
        raw, doc = vehicle.read_toml(str(path), where, StudyError)
    except vehicle.VehicleError as e:  # tomllib missing
        raise StudyError(f"{where}: {e}") from None
    _keys(
        where,
        doc,
        ("name", "description", "plant", "controllers", "engine", "scenarios", "samples", "summary")
        + tuple(extra_keys),
    )
    base = p.resolve().parent
    for k in ("name", "description"):
        if k in doc:
            _str(f"{where}: {k}", doc[k])
    try:
        plant = (
            _fmu(f"{where}: plant", base, doc["plant"], "plant")
            if "plant" in doc
            else os.path.abspath(find_fmu("plant"))
        )
        ctrls = doc.get("controllers", ["baseline", "coordinated"])
        if not isinstance(ctrls, list) or not ctrls:
            raise StudyError(
                f"{where}: controllers must be a list of FMU files or shipped names (baseline, coordinated)"
            )
        controllers = [
            _fmu(f"{where}: controllers", base, _str(f"{where}: controllers", c), "controller") for c in ctrls
        ]
        plant_md = model_description(plant, "plant")
        ctrl_mds = [model_description(c, "controller") for c in controllers]
        check_roles(plant, plant_md, controllers, ctrl_mds)
    except FmuError as e:
        raise StudyError(f"{where}: {e}") from None
    except UsageError as e:
        raise StudyError(f"{where}: {str(e).splitlines()[0]}") from None
    scenarios = _scenarios(where, base, doc.get("scenarios"), plant_md, ctrl_mds)
    method, columns, samples = _samples(where, doc.get("samples"), plant_md, ctrl_mds)
    link = (doc.get("samples") or {}).get("link_copies", True)
    if not isinstance(link, bool):
        raise StudyError(f"{where}: samples: link_copies = {link!r}: give true or false")
    engine = _engine(where, doc.get("engine", "auto"), engine_override)
    try:
        summary = tables.parse(where, doc.get("summary"), len(samples), _labels(ctrl_mds))
    except tables.SummaryError as e:
        raise StudyError(str(e)) from None
    study = Study(
        path=str(p.resolve()),
        sha256=hashlib.sha256(raw).hexdigest(),
        doc=doc,
        name=doc.get("name", p.stem),
        plant=plant,
        plant_sha256=_sha256(plant),
        controllers=controllers,
        controller_sha256=[_sha256(c) for c in controllers],
        labels=_labels(ctrl_mds),
        scenarios=scenarios,
        parameters=[c.name for c in columns],
        samples=samples,
        method=method,
        columns=columns,
        link_copies=link,
        engine=engine[0],
        master_binary=engine[1],
        summary=summary,
    )
    if engine[2]:
        study.warnings.append(engine[2])
    study.plant_md, study.ctrl_mds = plant_md, ctrl_mds
    for si in range(len(scenarios)):
        for ki in range(len(samples)):
            add_tasks(study, si, ki)
    order_tasks(study)
    return study


def order_tasks(study: Study):
    """Tasks in the order controller, scenario, sample (as the table reads), numbered."""
    study.tasks.sort(key=lambda t: (t.controller, t.scenario, t.sample))
    for i, t in enumerate(study.tasks):
        t.index = i


def _nominal(v, base: Mapping[str, object]) -> float:
    x = base.get(v.name, v.start)
    if x is None:
        raise StudyError(f"{v.name} has no start value to scale (give a value, not a factor)")
    return float(x)


def add_tasks(
    study: Study, si: int, ki: int, extra: Optional[Mapping[str, object]] = None, into: Optional[List[Task]] = None
) -> List[Task]:
    """The tasks of scenario si and sample ki, one per controller (checked, keyed), appended to ``into``
    (default study.tasks) and returned; ``extra``: controller start values set on top (calibration
    candidates)."""
    into = study.tasks if into is None else into
    new: List[Task] = []

    sc, smp = study.scenarios[si], study.samples[ki]
    plant_md, ctrl_mds = study.plant_md, study.ctrl_mds
    w = f"SPEC {study.path}: scenario {sc.name}, sample {ki + 1}"
    pvars = {v.name: v for v in plant_md.modelVariables}
    cvars = [{v.name: v for v in md.modelVariables} for md in ctrl_mds]
    base = dict(sc.preset.values) if sc.preset else {}
    plant_values = dict(base)
    ctrl_set: List[Dict[str, object]] = [{} for _ in ctrl_mds]

    def value(c: Column, v, x, base_values):
        y = x if c.kind == "value" else x * _nominal(v, base_values)
        if c.kind == "factor" and v.type in ("Integer", "Enumeration"):
            y = int(round(y))
        how = f"{c.name} = {x!r}" + (f" x nominal {_nominal(v, base_values):g}" if c.kind == "factor" else "")
        return _checked(f"{w}: {how}: {v.name}", v, y)

    for c in study.columns:
        x = smp[c.name]
        for a in c.targets:
            side, _, nm = a.partition(".")
            if side == "plant":
                plant_values[nm] = value(c, pvars[nm], x, base)
            else:
                for ci in range(len(ctrl_mds)):
                    ctrl_set[ci][nm] = value(c, cvars[ci][nm], x, {})
    if sc.extra_cmd_delay_s:
        delay = _variable(w, plant_md, "t_cmd_delay", "plant")
        base_delay = float(plant_values.get("t_cmd_delay", delay.start))
        plant_values["t_cmd_delay"] = _checked(
            f"{w}: t_cmd_delay {base_delay:g} s + extra_cmd_delay_s", delay, base_delay + sc.extra_cmd_delay_s
        )
    # the scenario's own values (no sample, no candidate): a checkpoint's prefix runs with them
    base_plant = dict(base)
    if "t_cmd_delay" in plant_values and sc.extra_cmd_delay_s:
        base_plant["t_cmd_delay"] = _checked(
            f"{w}: t_cmd_delay + extra_cmd_delay_s",
            pvars["t_cmd_delay"],
            float(base.get("t_cmd_delay", pvars["t_cmd_delay"].start)) + sc.extra_cmd_delay_s,
        )
    for ci, md in enumerate(ctrl_mds):
        # the scenario's profile, then the copies of the plant's values, then the sampled values
        profile = dict(sc.controller_presets[ci].values) if sc.controller_presets else {}
        cv = dict(profile)
        for nm, v in vehicle.controller_values(plant_values if study.link_copies else base, plant_md, md).items():
            cv[nm] = _checked(f"{w}: {study.labels[ci]}'s {nm} (the copy of the plant's value)", cvars[ci][nm], v)
        cv.update(ctrl_set[ci])
        for nm, v in (extra or {}).items():
            cv[nm] = _checked(f"{w}: controller.{nm} of {study.labels[ci]}", cvars[ci][nm], v)
        t = Task(len(into), ci, si, ki, plant_values, cv)
        if sc.replay:
            base_ctrl = dict(profile)
            base_ctrl.update(
                {
                    nm: _checked(f"{w}: {study.labels[ci]}'s {nm}", cvars[ci][nm], v)
                    for nm, v in vehicle.controller_values(base, plant_md, md).items()
                }
            )
            tune_p = {k: v for k, v in plant_values.items() if k not in base_plant or base_plant[k] != v}
            tune_c = {k: v for k, v in cv.items() if k not in base_ctrl or base_ctrl[k] != v}
            tunable = all(pvars[k].variability == "tunable" for k in tune_p) and all(
                cvars[ci][k].variability == "tunable" for k in tune_c
            )
            if tunable:
                t.start = "checkpoint"
                t.base_plant_values, t.base_controller_values = base_plant, base_ctrl
                t.tune_plant_values, t.tune_controller_values = tune_p, tune_c
        t.key = task_key(study, t)
        into.append(t)
        new.append(t)
    return new


def _engine(where: str, value, override: Optional[str]) -> Tuple[str, Optional[str], str]:
    """(engine, dht-master binary or None, a warning or ""): ``native`` needs the binary; ``auto`` takes
    it when there is one, else FMPy."""

    e = override or value
    if e not in ENGINES:
        raise StudyError(f"{where}: engine {e!r}: expected one of {', '.join(ENGINES)}")
    binary = native.find_master() if e in ("native", "auto") else None
    if e == "native" and binary is None:
        raise StudyError(
            f"{where}: engine native: no dht-master binary (cargo build --release -p dht-master); "
            f"looked at {native.where_looked()}"
        )
    if e == "auto":
        if binary is None:
            return (
                "fmpy",
                None,
                (
                    "engine auto: no dht-master binary found, the study runs on FMPy "
                    "(cargo build --release -p dht-master for the native engine)"
                ),
            )
        return "native", binary, ""
    return e, binary, ""


def task_key(study: Study, t: Task) -> str:
    """SHA-256 of everything a task's result depends on."""
    sc = study.scenarios[t.scenario]
    doc = {
        "format": CACHE_FORMAT,
        "harness": __version__,
        "plant_sha256": study.plant_sha256,
        "controller_sha256": study.controller_sha256[t.controller],
        "plant_values": t.plant_values,
        "controller_values": t.controller_values,
        "cycle_values_sha256": sc.cycle.values_sha256,
        "window_s": list(sc.window) if sc.window else None,
        "jacobi": sc.master == "jacobi",
        "step_s": STEP_DEFAULT_S,
    }
    if t.start == "checkpoint":  # the prefix's values and the checkpoint make another result
        doc["start"] = {
            "checkpoint_s": sc.checkpoint_time,
            "plant_values": t.base_plant_values,
            "controller_values": t.base_controller_values,
        }
    if study.engine != "fmpy":  # the engines agree to 1e-9, not bit for bit: each has its own results
        doc["engine"] = study.engine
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
    t0 = time.perf_counter()
    out: Dict[str, object] = {
        "key": spec["key"],
        "host": os.uname().nodename,
        "pid": os.getpid(),
        "engine": spec.get("engine", "fmpy"),
    }
    try:
        plant = _fmu_on_worker(spec["plant"], spec["plant_sha256"])
        ctrl = _fmu_on_worker(spec["controller"], spec["controller_sha256"])
        if out["engine"] == "native":
            out.update(_run_native(spec, plant, ctrl))
        else:
            out.update(_run_fmpy(spec, plant, ctrl))
    except Exception as e:  # the FMU's (or the master's) message, recorded with the task
        out.update(
            status="failed",
            message=f"{type(e).__name__}: {e}" if not str(e) else str(e),
            events=[],
            paper_event=None,
            summary=None,
            drive=None,
            engine_stalls=None,
            cosim_s=None,
        )
    out["wall_s"] = time.perf_counter() - t0
    return out


def run_tasks(specs: Sequence[Mapping[str, object]]) -> List[Dict[str, object]]:
    """The tasks of one chunk, one after the other on this worker (each as :func:`run_task`)."""
    return [run_task(s) for s in specs]


#: tasks per Dask task at most, and chunks per worker at least (for balance): a chunk of several tasks
#: pays the scheduler's and the transfer's cost per task once
CHUNK_MAX = 16
CHUNKS_PER_WORKER = 4


def chunks(items: Sequence, workers: Optional[int]) -> List[List]:
    """``items`` cut into runs of consecutive items: at least CHUNKS_PER_WORKER per worker, at most CHUNK_MAX
    items each (one each when the worker count is unknown)."""
    size = max(1, min(CHUNK_MAX, len(items) // (CHUNKS_PER_WORKER * workers))) if workers else 1
    return [list(items[i : i + size]) for i in range(0, len(items), size)]


def _run_native(spec: Mapping[str, object], plant: str, ctrl: str) -> Dict[str, object]:
    """One task on this process's ``dht-master serve`` (:mod:`dht_harness.native`)."""

    binary = spec.get("master_binary")
    if not binary or not os.path.isfile(binary):
        binary = native.find_master()
        if binary is None:
            raise native.NativeError(
                f"no dht-master binary on worker host {os.uname().nodename}; looked at {native.where_looked()}"
            )
    cycle, window = spec["cycle"], spec["window"]
    wltc = cycle.is_wltc_class3b
    req = {
        "id": spec["key"],
        "plant": plant,
        "controller": ctrl,
        "cycle": None if wltc else cycle.source,
        "window": list(window) if window else None,
        "jacobi": spec["jacobi"],
        "h": STEP_DEFAULT_S,
        "plant_values": spec["plant_values"],
        "controller_values": spec["controller_values"],
        "paper_event": wltc,
    }
    cp = spec.get("checkpoint")
    if cp:
        req.update(
            checkpoint_s=cp["t_s"],
            plant_values=cp["plant_values"],
            controller_values=cp["controller_values"],
            tune_plant_values=cp["tune_plant_values"],
            tune_controller_values=cp["tune_controller_values"],
            state_dir=cp.get("state_dir"),
        )
    r = native.evaluate(binary, req, float(spec.get("timeout_s") or native.TIMEOUT_DEFAULT_S))
    if r.get("status") != "ok":
        raise RuntimeError(r.get("message") or f"dht-master serve: {r}")
    for w in r.get("warnings") or []:
        if "checkpoint" in w:
            log.warning("%s", w)
    return _task_row(r["metrics"], r.get("engine_stalls"), r.get("cosim_s"), r.get("start", "t0"))


def _task_row(m: Mapping[str, object], engine_stalls, cosim_s, start: str = "t0") -> Dict[str, object]:
    """The result of a task that ran: its events, paper event and summary from the metrics ``m``."""
    return dict(
        start=start,
        status="ok",
        message="",
        events=m["events"],
        paper_event=m["paper_event"],
        summary=m["summary"],
        drive=_drive_row(m.get("drive")),
        engine_stalls=engine_stalls,
        cosim_s=cosim_s,
    )


def _drive_row(d: Optional[Mapping[str, object]]) -> Optional[Dict[str, object]]:
    """The whole-drive figures a study keeps of a task (the drive block without its episode list)."""
    if d is None:
        return None
    return {**{k: v for k, v in d.items() if k != "episodes"}, "episodes": len(d.get("episodes") or [])}


#: this worker process's FMPy instances of each (plant, controller) pair and checkpoint states
_FMPY_PAIRS: Dict[Tuple[str, str], object] = {}
_FMPY_STATES: Dict[str, Tuple[bytes, bytes]] = {}
STATE_FILE_FORMAT = "dht-harness-fmpy-checkpoint-1"


def _state_file_read(path: Path, key: str, plant_sha: str, ctrl_sha: str) -> Optional[Tuple[bytes, bytes]]:
    """The two states of a checkpoint file, None when there is none; a file that does not match (another
    key or FMU, content that differs from its SHA-256) is reported and None returned (recomputed)."""
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return None
    except OSError as e:
        log.warning("checkpoint file %s: %s; recomputed", path, e)
        return None
    head, nl, body = raw.partition(b"\n")
    try:
        h = json.loads(head) if nl else {}
    except ValueError:
        h = {}
    ok = (
        h.get("format") == STATE_FILE_FORMAT
        and h.get("key") == key
        and h.get("plant_sha256") == plant_sha
        and h.get("controller_sha256") == ctrl_sha
        and isinstance(h.get("plant_len"), int)
        and h["plant_len"] <= len(body)
    )
    if ok:
        p, c = body[: h["plant_len"]], body[h["plant_len"] :]
        ok = hashlib.sha256(p).hexdigest() == h.get("plant_state_sha256") and (
            hashlib.sha256(c).hexdigest() == h.get("controller_state_sha256")
        )
    if not ok:
        log.warning("checkpoint file %s: corrupt or written for other FMUs or another checkpoint; recomputed", path)
        return None
    return p, c


def _state_file_write(path: Path, key: str, plant_sha: str, ctrl_sha: str, states: Tuple[bytes, bytes]):
    p, c = states
    head = {
        "format": STATE_FILE_FORMAT,
        "key": key,
        "plant_sha256": plant_sha,
        "controller_sha256": ctrl_sha,
        "plant_len": len(p),
        "plant_state_sha256": hashlib.sha256(p).hexdigest(),
        "controller_state_sha256": hashlib.sha256(c).hexdigest(),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(json.dumps(head).encode() + b"\n" + p + c)
    os.replace(tmp, path)


def _fmpy_pair(spec: Mapping[str, object], plant: str, ctrl: str):
    """(plant Slave, controller Slave, Exchange) kept in this worker process for replays."""

    k = (plant, ctrl)
    if k not in _FMPY_PAIRS:
        cats = spec.get("log_categories") or {}
        ps = Slave(plant, "plant", False, cats.get("plant"))
        try:
            cs = Slave(ctrl, "controller", False, cats.get("controller"))
        except Exception:
            ps.free()
            raise
        conns, _ = connect_by_name(ps, cs)
        _FMPY_PAIRS[k] = (ps, cs, plan_exchange(ps, cs, conns))
    return _FMPY_PAIRS[k]


def _run_fmpy_replay(spec: Mapping[str, object], plant: str, ctrl: str) -> Dict[str, object]:
    """One task replayed from its checkpoint on FMPy: the prefix run once per checkpoint key in this
    process (or read from the state file), both states restored (fmi2DeSerializeFMUstate +
    fmi2SetFMUstate), the tuned values set in step mode, the steps to the window's end."""

    cycle, window, cp = spec["cycle"], spec["window"], spec["checkpoint"]
    h = STEP_DEFAULT_S
    opt = SimulationOptions.of(None, h=h)
    n, k = opt.steps(window[1] + h), opt.steps(cp["t_s"]) if cp["t_s"] > 0 else 0
    jacobi = spec["jacobi"]
    key = hashlib.sha256(
        json.dumps(
            {
                "format": STATE_FILE_FORMAT,
                "plant_sha256": spec["plant_sha256"],
                "controller_sha256": spec["controller_sha256"],
                "plant_values": cp["plant_values"],
                "controller_values": cp["controller_values"],
                "cycle_values_sha256": cycle.values_sha256,
                "jacobi": jacobi,
                "step_s": h,
                "checkpoint_step": k,
            },
            sort_keys=True,
        ).encode()
    ).hexdigest()
    ps, cs, ex = _fmpy_pair(spec, plant, ctrl)
    try:
        points = communication_points(0.0, h, n)
        times = np.round(np.arange(n) * h, 9)
        values = np.asarray(cycle.v_target(times), dtype=float)
        states = _FMPY_STATES.get(key)
        path = Path(cp["state_dir"]) / f"fmpy-{key}.fmustate" if cp.get("state_dir") else None
        if states is None and path is not None:
            states = _state_file_read(path, key, spec["plant_sha256"], spec["controller_sha256"])
        if states is None:
            for sl, vals in ((ps, cp["plant_values"]), (cs, cp["controller_values"])):
                if sl.initialized:
                    sl.call(f"{sl.fmi}Reset", sl.fmu.reset)
                sl.initialize(0.0, cycle.t_end + h, vals)
            step_loop(ps, cs, ex, points[:k], values[:k].tolist(), h, jacobi)
            states = (ps.serialized_state(), cs.serialized_state())
            if path is not None:
                _state_file_write(path, key, spec["plant_sha256"], spec["controller_sha256"], states)
        if len(_FMPY_STATES) >= 64:
            _FMPY_STATES.clear()
        _FMPY_STATES[key] = states
        for sl, b in ((ps, states[0]), (cs, states[1])):
            sl.restore_state(b)
        ps.set_start_values(cp["tune_plant_values"])
        cs.set_start_values(cp["tune_controller_values"])
        rec = Recorder(ex.row, n - k)
        elapsed, _ = step_loop(
            ps,
            cs,
            ex,
            points[k:],
            values[k:].tolist(),
            h,
            jacobi,
            rec,
            timeout_s=float(spec.get("timeout_s") or native.TIMEOUT_DEFAULT_S),
        )
        data, _ = record_table(ex, rec, SimpleNamespace(times=times[k:], values=values[k:]))
    except Exception:
        _FMPY_PAIRS.pop((plant, ctrl), None)
        for sl in (cs, ps):
            sl.free()
        raise
    road, _ = resolve_road_load(ps, {**cp["plant_values"], **cp["tune_plant_values"]})
    m = metrics.evaluate(
        data,
        h,
        road,
        cycle.time_s,
        cycle.speed_kmh,
        t_paper=metrics.PAPER_EVENT_TIME_S if cycle.is_wltc_class3b else None,
        window=window,
    )
    data = data[(data["time"] >= window[0] - 1e-9) & (data["time"] <= window[1] + 1e-9)]
    stalls = int(data["n_stall"][-1] - data["n_stall"][0]) if "n_stall" in data.dtype.names else None
    return _task_row(m, stalls, elapsed, "checkpoint")


def _run_fmpy(spec: Mapping[str, object], plant: str, ctrl: str) -> Dict[str, object]:
    """One task through FMPy (:func:`dht_harness.master.simulate`) and :func:`dht_harness.metrics.evaluate`."""

    if spec.get("checkpoint"):
        return _run_fmpy_replay(spec, plant, ctrl)
    cycle = spec["cycle"]
    window = spec["window"]
    h = STEP_DEFAULT_S
    t_stop = window[1] + h if window else cycle.t_end
    res = simulate(
        plant,
        ctrl,
        cycle.v_target,
        t_stop,
        h=h,
        plant_params=spec["plant_values"],
        controller_params=spec["controller_values"],
        jacobi=spec["jacobi"],
        log_categories=spec.get("log_categories"),
        timeout_s=float(spec.get("timeout_s") or native.TIMEOUT_DEFAULT_S),
    )
    m = metrics.evaluate(
        res.data,
        res.h,
        res.road_load,
        cycle.time_s,
        cycle.speed_kmh,
        t_paper=metrics.PAPER_EVENT_TIME_S if cycle.is_wltc_class3b else None,
        window=window,
    )
    data = res.data
    if window:
        data = data[(data["time"] >= window[0] - 1e-9) & (data["time"] <= window[1] + 1e-9)]
    stalls = int(data["n_stall"][-1] - data["n_stall"][0]) if "n_stall" in data.dtype.names else None
    return _task_row(m, stalls, res.elapsed_s)


def _log_categories(path: str) -> List[str]:

    declared = {c.name for c in model_description(path).logCategories or []}
    return [c for c in LOG_CATEGORIES if c in declared]


def task_payload(study: Study, t: Task, state_dir: Optional[str] = None) -> Dict[str, object]:
    sc = study.scenarios[t.scenario]
    checkpoint = None
    if t.start == "checkpoint":
        checkpoint = {
            "t_s": sc.checkpoint_time,
            "plant_values": t.base_plant_values,
            "controller_values": t.base_controller_values,
            "tune_plant_values": t.tune_plant_values,
            "tune_controller_values": t.tune_controller_values,
            "state_dir": state_dir,
        }
    return {
        "checkpoint": checkpoint,
        "log_categories": {
            "plant": _log_categories(study.plant),
            "controller": _log_categories(study.controllers[t.controller]),
        },
        "key": t.key,
        "plant": study.plant,
        "plant_sha256": study.plant_sha256,
        "controller": study.controllers[t.controller],
        "controller_sha256": study.controller_sha256[t.controller],
        "cycle": sc.cycle,
        "window": sc.window,
        "jacobi": sc.master == "jacobi",
        "plant_values": t.plant_values,
        "controller_values": t.controller_values,
        "engine": study.engine,
        "master_binary": study.master_binary,
        "timeout_s": study.timeout_s,
    }


# ----------------------------------------------------------------------------- results

FORMATS = ("csv", "parquet")


def _cell(x) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return "" if not math.isfinite(x) else repr(x)
    return str(x)


def result_columns(study: Study) -> List[str]:
    return (
        [
            "task",
            "key",
            "controller",
            "scenario",
            "cycle",
            "window",
            "plant_params",
            "extra_cmd_delay_s",
            "master",
            "sample",
        ]
        + list(study.parameters)
        + ["status", "message", "cached", "engine", "start", "event", "events"]
        + [f"event_{c}" for c in EVENT_COLUMNS]
        + [f"worst_{k}" for k in WORST_KEYS]
        + [f"drive_{k}" for k in DRIVE_COLUMNS]
        + [f"drive_{c}_{k}" for c in DRIVE_CLASSES for k in ("worst", "count")]
        + ["engine_stalls", "wall_s", "start_values_json", "events_json"]
    )


def result_values(study: Study, t: Task, r: Mapping[str, object], cached: bool) -> Dict[str, object]:
    """One row of results, typed (None where there is no value)."""

    sc = study.scenarios[t.scenario]
    smp = study.samples[t.sample]
    ev, which = r.get("paper_event"), "paper"
    if ev is None and r.get("events"):
        ev, which = r["events"][0], "first"
    if ev is None:
        which = ""
    else:
        ev = _tidy_times(ev)
    summ = r.get("summary") or {}
    drive = r.get("drive") or {}
    classes = drive.get("classes") or {}
    row = {
        "task": t.index,
        "key": t.key,
        "controller": study.labels[t.controller],
        "scenario": sc.name,
        "cycle": sc.cycle.name,
        "window": f"{sc.window[0]:g}:{sc.window[1]:g}" if sc.window else "whole",
        "plant_params": sc.plant_params or "",
        "extra_cmd_delay_s": sc.extra_cmd_delay_s,
        "master": sc.master,
        "sample": t.sample + 1,
        **{a: smp[a] for a in study.parameters},
        "status": r["status"],
        "message": r.get("message", ""),
        "cached": cached,
        "engine": r.get("engine", "fmpy"),
        "start": r.get("start", "t0") if r["status"] == "ok" else t.start,
        "event": which,
        "events": len(r.get("events") or []),
        **{f"event_{c}": (ev or {}).get(c) for c in EVENT_COLUMNS},
        **{f"worst_{k}": _tidy_times({k: (summ.get(k) or {}).get("worst")})[k] for k in WORST_KEYS},
        **{f"drive_{k}": drive.get(k) for k in DRIVE_COLUMNS},
        **{
            f"drive_{c}_{k}": (classes.get(c) or {}).get(k) if drive else None
            for c in DRIVE_CLASSES
            for k in ("worst", "count")
        },
        "engine_stalls": r.get("engine_stalls"),
        "wall_s": r.get("wall_s"),
        "start_values_json": json.dumps({"plant": t.plant_values, "controller": t.controller_values}, sort_keys=True),
        "events_json": json.dumps(_clean([_tidy_times(e) for e in r.get("events") or []])),
    }
    for k, v in row.items():
        if isinstance(v, float) and not math.isfinite(v):
            row[k] = None
    return row


#: the time-valued keys of an event [s], written to the nanosecond (a difference of two times of the record,
#: 607.85 - 606.84, is 1.009999999999991 in floating point: written 1.01)
TIME_KEYS = ("t_start", "t_end", "switch_time_s", "t_max_abs_jerk")


def _tidy_times(ev: Mapping[str, object]) -> Dict[str, object]:
    out = dict(ev)
    for k in TIME_KEYS:
        if isinstance(out.get(k), float) and math.isfinite(out[k]):
            out[k] = round(out[k], 9)
    return out


def result_row(study: Study, t: Task, r: Mapping[str, object], cached: bool) -> Dict[str, str]:
    """One row of results.csv (text cells)."""
    return {k: _cell(v) for k, v in result_values(study, t, r, cached).items()}


def write_results_csv(study: Study, rows: Sequence[Mapping[str, object]], path: str) -> str:

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=result_columns(study), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: _cell(v) for k, v in r.items()})
    with atomic_open(path, "w", newline="") as fh:
        fh.write(buf.getvalue())
    return path


def need_pyarrow():
    """pyarrow, or a StudyError saying how to install it."""
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        raise StudyError(
            "--format parquet needs pyarrow: pip install pyarrow "
            "(or pip install './python-harness[parquet]'); --format csv needs nothing"
        ) from None


def write_results_parquet(study: Study, rows: Sequence[Mapping[str, object]], path: str) -> str:
    """results.parquet: the columns of results.csv, typed (a column of numbers with a float is float64)."""
    need_pyarrow()
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols = result_columns(study)
    data = {c: [r.get(c) for r in rows] for c in cols}
    for c, xs in data.items():
        nums = [x for x in xs if x is not None]
        if (
            nums
            and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in nums)
            and any(isinstance(x, float) for x in nums)
        ):
            data[c] = [None if x is None else float(x) for x in xs]
    table = pa.table(data)
    with atomic_open(path, "wb") as fh:
        pq.write_table(table, fh)
    return path


def write_results(study: Study, rows: Sequence[Mapping[str, object]], outdir: Path, fmt: str = "csv") -> str:
    if fmt == "parquet":
        return write_results_parquet(study, rows, str(outdir / "results.parquet"))
    return write_results_csv(study, rows, str(outdir / "results.csv"))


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


def security(
    scheduler: Optional[str], ca_file: Optional[str] = None, cert: Optional[str] = None, key: Optional[str] = None
):
    """Dask's Security for a tls:// scheduler from certificate files (None: Dask's configuration,
    distributed.comm.tls.*); StudyError for options that do not fit."""
    given = {"--tls-ca-file": ca_file, "--tls-cert": cert, "--tls-key": key}
    if not any(given.values()):
        return None
    if not scheduler or not scheduler.startswith("tls://"):
        raise StudyError("--tls-ca-file / --tls-cert / --tls-key go with a --scheduler tls://HOST:PORT address")
    for opt, f in given.items():
        if f is None:
            raise StudyError(f"{opt} missing: a TLS connection needs --tls-ca-file, --tls-cert and --tls-key")
        if not os.path.isfile(f):
            raise StudyError(f"{opt} {f}: no such file")
    try:
        from distributed.security import Security
    except ImportError:
        raise StudyError(
            "a study needs Dask distributed (Python 3.10 or later): pip install 'dask[distributed]'"
        ) from None
    return Security(tls_ca_file=ca_file, tls_client_cert=cert, tls_client_key=key, require_encryption=True)


def connect(
    scheduler: Optional[str], workers: Optional[int], dashboard_address: str, verbose: bool = False, security_=None
):
    """(client, cluster or None): a LocalCluster on 127.0.0.1, or the existing scheduler (StudyError when it
    cannot be reached)."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise StudyError(
            "a study needs Dask distributed (Python 3.10 or later): pip install 'dask[distributed]'"
        ) from None
    if not verbose:  # distributed sets its loggers to INFO when imported: every scheduler and worker event
        logging.getLogger("distributed").setLevel(logging.WARNING)
    if scheduler:
        try:
            kw = {"security": security_} if security_ is not None else {}
            client = Client(scheduler, timeout="5s", **kw)
        except (OSError, TimeoutError, ValueError, TypeError) as e:
            raise StudyError(f"--scheduler {scheduler}: cannot reach the scheduler ({e})".replace("\n", " ")) from None
        return client, None
    n = workers or os.cpu_count() or 1
    # the worker processes start with SIGINT ignored (inherited): Ctrl-C in a terminal reaches the whole
    # process group, and only this process acts on it (it closes the cluster); the workers would each
    # print a traceback
    with _sigint_ignored():
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=dashboard_address,
            silence_logs=logging.ERROR,
        )
    return Client(cluster), cluster


@contextlib.contextmanager
def _sigint_ignored():

    try:
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread
        old = None
    try:
        yield
    finally:
        if old is not None:
            signal.signal(signal.SIGINT, old)


class Counter:
    """Progress of a study on stderr: one line, rewritten on a terminal; every 10 % otherwise."""

    def __init__(self, total: int, enabled: bool, what: str = "study"):
        self.total, self.enabled, self.tty, self.what = total, enabled, sys.stderr.isatty(), what
        self.t0 = time.perf_counter()
        self.last = -1

    def __call__(self, done: int, failed: int, cached: int):
        if not self.enabled or not self.total:
            return
        n = done + cached
        text = (
            f"  {self.what}: {n}/{self.total} tasks ({cached} cached, {failed} failed) "
            f"{time.perf_counter() - self.t0:6.1f} s"
        )
        if self.tty:
            sys.stderr.write("\r" + text + ("\n" if n >= self.total else ""))
        elif 10 * n // self.total != self.last:
            self.last = 10 * n // self.total
            sys.stderr.write(text + "\n")
        sys.stderr.flush()


@dataclass(frozen=True)
class ClusterOptions:
    """Where and how the tasks run: an existing scheduler's address (else a LocalCluster of `workers`
    processes, one per core by default), the dashboard's address, progress and log output, Dask's
    Security for a tls:// scheduler."""

    scheduler: Optional[str] = None
    workers: Optional[int] = None
    dashboard_address: str = "127.0.0.1:8787"
    quiet: bool = False
    verbose: bool = False
    security: object = None


class Runner:
    """Runs tasks on one Dask client (started on first use, kept until :meth:`close`) with the cache of a
    folder; the study and the calibration (every generation) use the same one."""

    def __init__(self, cache: Path, cluster: ClusterOptions = ClusterOptions()):
        self.cache = cache
        self.cache.mkdir(exist_ok=True)
        self.opts = cluster
        self.quiet = cluster.quiet
        self.client = self.cluster = None
        self.info: Dict[str, object] = {"scheduler": cluster.scheduler or "LocalCluster", "workers": None}

    def _connect(self, name: str, n_tasks: int, n_todo: int, n_cached: int):
        if self.client is None:
            o = self.opts
            self.client, self.cluster = connect(o.scheduler, o.workers, o.dashboard_address, o.verbose, o.security)
            info = self.client.scheduler_info()
            self.info = {
                "scheduler": self.client.scheduler.address,
                "dashboard": _dashboard(self.client),
                "workers": len(info.get("workers", {})),
                "local_cluster": self.cluster is not None,
            }
            if not self.quiet:
                print(
                    f"dht-harness {name}: {n_tasks} task(s), {n_todo} to run, {n_cached} cached; scheduler "
                    f"{self.info['scheduler']} with {self.info['workers']} worker(s); dashboard "
                    f"{self.info['dashboard']}",
                    file=sys.stderr,
                )

    def results(self, study: Study, tasks: Sequence[Task], name: str = "study"):
        """(key -> result, keys taken from the cache, tasks run now, tasks failed now) for these tasks."""

        results: Dict[str, Dict[str, object]] = {}
        from_cache = set()
        todo: Dict[str, Task] = {}
        for t in tasks:
            if t.key in results or t.key in todo:
                continue
            r = read_cache(self.cache, t.key)
            if r is not None:
                results[t.key] = r
                from_cache.add(t.key)
            else:
                todo[t.key] = t
        n_cached = sum(1 for t in tasks if t.key in from_cache)
        done = failed = 0
        progress = Counter(len(tasks), not self.quiet, name)
        if todo:
            self._connect(name, len(tasks), len(todo), n_cached)
            from distributed import as_completed

            keys = list(todo)
            futures = {
                self.client.submit(
                    run_tasks,
                    [task_payload(study, todo[k], str((self.cache / "states").resolve())) for k in chunk],
                    key=f"dht-tasks-{chunk[0]}-{len(chunk)}",
                    pure=False,
                ): chunk
                for chunk in chunks(keys, self.info.get("workers"))
            }
            per_key: Dict[str, int] = {}  # tasks of the same inputs share one run
            for t in tasks:
                per_key[t.key] = per_key.get(t.key, 0) + 1
            progress(0, 0, n_cached)
            for fut in as_completed(list(futures)):
                chunk = futures[fut]
                if fut.status == "finished":
                    rs = fut.result()
                else:
                    exc = fut.exception()
                    rs = [
                        {
                            "key": k,
                            "status": "failed",
                            "message": f"{type(exc).__name__}: {exc}",
                            "events": [],
                            "paper_event": None,
                            "summary": None,
                            "engine": study.engine,
                        }
                        for k in chunk
                    ]
                for k, r in zip(chunk, rs):
                    report.write_json(r, str(self.cache / f"{k}.json"), indent=None)
                    results[k] = r
                    done += per_key[k]
                    failed += per_key[k] if r["status"] == "failed" else 0
                progress(done, failed, n_cached)
                fut.release()
        return results, from_cache, done, failed

    def close(self):
        # the shutdown's own warnings (a worker killed after an interrupted task) are no news to the user
        logging.getLogger("distributed").setLevel(logging.ERROR)
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None


def engine_record(study: Study) -> Dict[str, object]:
    """What study.json records of the engine."""

    rec: Dict[str, object] = {"engine": study.engine}
    if study.engine == "native" and study.master_binary:
        rec["dht_master"] = {"path": study.master_binary, "sha256": sha256_file(study.master_binary)}
        rec["task_timeout_s"] = study.timeout_s
    return rec


def provenance_of(study: Study, cluster_info: Mapping[str, object], argv=None) -> Dict[str, object]:

    fmus = {"plant": provenance.fmu_record(study.plant)}
    for label, c in zip(study.labels, study.controllers):
        fmus[f"controller {label}"] = provenance.fmu_record(c)
    cycles = {s.cycle.values_sha256: s.cycle for s in study.scenarios}
    return provenance.collect(
        fmus,
        next(iter(cycles.values())).record() if len(cycles) == 1 else None,
        {"step_size_s": STEP_DEFAULT_S, "cluster": dict(cluster_info), **engine_record(study)},
        study.warnings,
        argv=argv,
    )


def run(
    study: Study,
    out: str,
    cluster: Optional[ClusterOptions] = None,
    argv=None,
    fmt: str = "csv",
    **cluster_kw,
) -> Dict[str, object]:
    """Run the study's tasks not in the cache; write results.csv (or .parquet) and study.json; return
    study.json's content. The cluster as `cluster`, or as ClusterOptions' fields by keyword."""

    if fmt not in FORMATS:
        raise StudyError(f"--format {fmt!r}: expected one of {', '.join(FORMATS)}")
    if fmt == "parquet":
        need_pyarrow()
    t_start = time.perf_counter()
    outdir = Path(report.check_out_dir(out))
    runner = Runner(outdir / "cache", cluster or ClusterOptions(**cluster_kw))
    try:
        results, from_cache, done, _ = runner.results(study, study.tasks, f"study {study.name}")
    finally:
        runner.close()
    rows = [result_values(study, t, results[t.key], t.key in from_cache) for t in study.tasks]
    failed_total = sum(1 for t in study.tasks if results[t.key]["status"] == "failed")
    n_cached = sum(1 for t in study.tasks if t.key in from_cache)
    # the set (results, study.json, report.html) is written into a staging folder and moved into place
    # together; cache/ stays where it is (one file per task, each written whole)
    with report.ResultSet(str(outdir), "study") as rs:
        doc = _write_set(study, Path(rs.staging), rows, runner, argv, fmt, t_start, (done, failed_total, n_cached))
        rs.commit()
    return doc


def _write_set(study: Study, stage: Path, rows, runner, argv, fmt: str, t_start: float, counts) -> Dict[str, object]:
    """results.csv (or .parquet), study.json and report.html of a study into the folder ``stage``."""

    done, failed_total, n_cached = counts
    path = write_results(study, rows, stage, fmt)
    doc = {
        "provenance": provenance_of(study, runner.info, argv),
        "counts": {
            "tasks": len(study.tasks),
            "done": done,
            "failed": failed_total,
            "cached": n_cached,
            "ok": len(study.tasks) - failed_total,
        },
        "wall_time_s": time.perf_counter() - t_start,
        "spec": {"file": study.path, "sha256": study.sha256, "content": study.doc},
        "scenarios": [s.record() for s in study.scenarios],
        "sampling": study.method,
        "parameters": study.parameters,
        "columns": [c.record() for c in study.columns],
        "link_copies": study.link_copies,
        "samples": study.samples,
        "results": os.path.relpath(path, stage),
        "summary": {**study.summary.record(), "file": "summary.md"},
    }
    if study.method in ("morris", "sobol"):
        names, ranges, opts, x = sensitivity_design(study)
        doc["sensitivity"] = sensitivity.analyze(study.method, names, ranges, opts, x, rows)
        sensitivity.write_csv(doc["sensitivity"], str(stage / "sensitivity.csv"))
    with report.atomic_open(str(stage / "summary.md")) as fh:
        fh.write(tables.markdown(study, study.summary, rows))
    report.write_json(doc, str(stage / "study.json"))
    html_report.write(str(stage))
    return doc
