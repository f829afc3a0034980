"""Command line: dht-harness run | compare | params | ssp | study | calibrate | front | report (``dht-harness --help``).

Options follow FMPy's names where FMPy has them (``--start-time``, ``--stop-time``,
``--step-size``, ``--output-interval``, ``--output-variables``, ``--start-values``,
``--debug-logging``); ``-v``, ``-q`` and ``--debug`` may stand before or after the
command. Every error in the input (files, options, parameters, an FMU that refuses a
call) is one message on stderr and exit status 2, found before the co-simulation
starts wherever it can be; Ctrl-C exits with 130 and SIGTERM with 143, leaving no
result file under its final name that is not complete.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import difflib
import logging
import math
import os
import re
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

from . import (
    __version__,
    calibrate as cb,
    html_report,
    metrics,
    plots,
    provenance,
    report,
    ssp,
    ssv,
    ssv as ssv_mod,
    study as st,
    vehicle,
)
from .cycle import CycleError, load_cycle
from .fmus import ENV_FMU_DIR, FMU_FILES, default_dist, find_fmu, labels as _labels
from .master import FmuError, check_log_categories, check_roles, model_description, simulate, unit_of
from .metrics import PAPER_EVENT_TIME_S
from .native import TIMEOUT_DEFAULT_S
from .options import (
    COMFORT_JERK_DEFAULT_MPS3,
    LOG_CATEGORIES_DEFAULT,
    LOG_LINES_KEPT,
    OUTPUT_INTERVAL_DEFAULT_S,
    PLOT_SETS,
    STEP_DEFAULT_S,
    UsageError,
    parse_categories,
    parse_params,
    parse_start_values,
    parse_window,
)
from .report import check_out_dir, md_table

log = logging.getLogger("dht_harness")


def warn(message: str) -> None:
    """A warning about the input, on stderr (also recorded in the results' provenance by the caller)."""
    print(f"dht-harness: warning: {message}", file=sys.stderr)


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C (results not complete are not left behind)."""


class Progress:
    """A one-line progress bar on stderr (a line every 10 % when stderr is not a terminal)."""

    def __init__(self, label: str, enabled: bool = True):
        self.label, self.enabled = label, enabled
        self.tty = sys.stderr.isatty()
        self.t0 = time.perf_counter()
        self.last_decile = -1

    def __call__(self, k: int, n: int, t: float):
        if not self.enabled:
            return
        frac = k / n if n else 1.0
        el = time.perf_counter() - self.t0
        if self.tty:
            w = 30
            bar = "#" * int(frac * w) + "." * (w - int(frac * w))
            sys.stderr.write(f"\r  {self.label:<28} [{bar}] {100 * frac:5.1f} %  t = {t:7.1f} s  {el:5.1f} s")
            if k >= n:
                sys.stderr.write("\n")
            sys.stderr.flush()
        else:
            d = int(frac * 10)
            if d != self.last_decile:
                self.last_decile = d
                sys.stderr.write(f"  {self.label}: {100 * frac:3.0f} % (t = {t:.0f} s, {el:.1f} s)\n")
                sys.stderr.flush()


# ----------------------------------------------------------------------------- start values


@dataclass
class StartValues:
    """Start values of one FMU with the source of each (for the provenance block)."""

    values: Dict[str, object] = field(default_factory=dict)
    sources: Dict[str, str] = field(default_factory=dict)

    def set(self, items: Mapping[str, object], source: str):
        for k, v in items.items():
            self.values[k] = v
            self.sources[k] = source


class PlantStart:
    """The plant's start values of a run, in this order (the last wins): the preset of --plant-params,
    the vehicle file of --vehicle, --plant-param, --start-values plant.NAME."""

    def __init__(self, args, plant):

        self.overrides = parse_params(getattr(args, "plant_param", None))
        file_or_name = getattr(args, "plant_params", None)
        self.preset = ssv.load(file_or_name, plant) if file_or_name else None
        vfile = getattr(args, "vehicle", None)
        self.vehicle = vehicle.load(vfile, plant) if vfile else None
        self.start = StartValues()
        if self.preset:
            self.start.set(self.preset.values, f"--plant-params {file_or_name}")
        if self.vehicle:
            self.start.set(self.vehicle.plant_values, f"--vehicle {vfile}")
        self.start.set(self.overrides, "--plant-param")

    @property
    def values(self) -> Dict[str, object]:
        return self.start.values

    def record(self, m, args):
        """Record the preset (file, SHA-256, values), the vehicle file and the overrides in a metrics document."""
        m["plant_preset"] = self.preset.record() if self.preset else None
        m["vehicle"] = self.vehicle.record() if self.vehicle else None
        m["plant_param_overrides"] = dict(self.overrides)
        m["controller_param_overrides"] = parse_params(args.controller_param)


def _check_names(md, names: Sequence[str], what: str, role: str):
    variables = {v.name: v for v in md.modelVariables}
    for n in names:
        v = variables.get(n)
        if v is None:
            close = difflib.get_close_matches(n, list(variables), 3)
            raise UsageError(
                f"{what}: {md.modelName} has no variable {n!r}"
                + (f" (did you mean {', '.join(close)}?)" if close else "")
                + f"; `dht-harness params` lists the {role}'s parameters"
            )
        if v.causality not in ("parameter", "input"):
            raise UsageError(
                f"{what}: {n} is an {v.causality} of {md.modelName}; only parameters and inputs take start values"
            )


# ----------------------------------------------------------------------------- a run's set-up


@dataclass
class Setup:
    """Everything a run or comparison needs, checked before the first co-simulation."""

    args: argparse.Namespace
    plant: str
    controllers: List[str]
    labels: List[str]
    models: List[str]
    cycle: object
    t_start: float
    t_stop: float
    window: Optional[Tuple[float, float]]
    h: float
    output_interval: float
    output_variables: Optional[List[str]]
    plant_start: PlantStart
    controller_starts: List[StartValues]
    warnings: List[str]
    log_categories: Optional[Dict[str, List[str]]]  # controller i -> {"plant": [...], "controller": [...]}
    plots: str
    plot_format: str
    out: Path

    @property
    def wltc(self) -> bool:
        return bool(self.cycle.is_wltc_class3b)

    def experiment(self) -> Dict[str, object]:
        return {
            "start_time_s": self.t_start,
            "stop_time_s": self.t_stop,
            "step_size_s": self.h,
            "window_s": list(self.window) if self.window else None,
            "output_interval_s": self.output_interval,
            "exchange": "Jacobi (both FMUs on the previous step's values)"
            if self.args.jacobi
            else "Gauss-Seidel (controller, then the plant on the new commands)",
            "log_categories": None if self.args.debug_logging else (self.args.log_categories or "default"),
        }


def _expected_columns(plant_md, ctrl_md) -> List[str]:
    p_out = [v.name for v in plant_md.modelVariables if v.causality == "output"]
    c_out = [v.name for v in ctrl_md.modelVariables if v.causality == "output"]
    return (
        ["time", "v_target"] + p_out + [n if n not in p_out and n != "v_target" else f"controller.{n}" for n in c_out]
    )


def _times(args, cycle):
    """(window, start time, stop time, step size, output interval) [s], checked against the cycle."""
    window = parse_window(args.window)
    t_first, t_last = float(cycle.time_s[0]), cycle.t_end
    t_start = float(args.start_time) if args.start_time is not None else max(0.0, t_first)
    if t_start < t_first - 1e-9:
        raise UsageError(f"--start-time {t_start:g} s is before the cycle's first sample ({t_first:g} s)")
    if window and args.stop_time is not None:
        raise UsageError("give either --window T0:T1 (record T0..T1) or --stop-time, not both")
    if window:
        if window[0] < t_start - 1e-9:
            raise UsageError(
                f"--window {args.window}: starts before the start time {t_start:g} s "
                "(the co-simulation starts there with the plant at rest)"
            )
        if window[1] > t_last + 1e-9:
            raise UsageError(f"--window {args.window}: ends after the end of the cycle ({t_last:g} s, {cycle.name})")
    t_stop = window[1] if window else (float(args.stop_time) if args.stop_time is not None else t_last)
    if t_stop > t_last + 1e-9:
        raise UsageError(f"--stop-time {t_stop:g} s is after the end of the cycle ({t_last:g} s, {cycle.name})")
    if t_stop <= t_start:
        raise UsageError(f"the stop time {t_stop:g} s is not after the start time {t_start:g} s")
    h = float(args.step_size) if args.step_size is not None else STEP_DEFAULT_S
    if not h > 0 or h > t_stop - t_start:
        raise UsageError(f"--step-size {h:g} s: must be > 0 and at most the simulated span")
    dt_out = (
        float(args.output_interval)
        if args.output_interval is not None
        else h * max(1, round(OUTPUT_INTERVAL_DEFAULT_S / h))
    )
    ratio = dt_out / h
    if dt_out <= 0 or abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
        raise UsageError(f"--output-interval {dt_out:g} s: must be a whole multiple of the step size {h:g} s")
    if t_start > t_first + 1e-9 and cycle.v_target(t_start) > 0.01:
        warn(
            f"the plant starts at rest at {t_start:g} s, where the trace asks for "
            f"{3.6 * cycle.v_target(t_start):.1f} km/h"
        )
    return window, t_start, t_stop, h, dt_out


def _output_variables(args, controllers, plant_md, ctrl_mds) -> Optional[List[str]]:
    """The --output-variables, each recorded with every controller."""
    outvars = list(args.output_variables) if args.output_variables else None
    if outvars:
        for c, md in zip(controllers, ctrl_mds):
            cols = _expected_columns(plant_md, md)
            bad = [n for n in outvars if n not in cols]
            if bad:
                close = difflib.get_close_matches(bad[0], cols, 3)
                raise UsageError(
                    f"--output-variables: {', '.join(bad)} not recorded with {os.path.basename(c)}"
                    + (f" (did you mean {', '.join(close)}?)" if close else "")
                    + "; the outputs of both FMUs and v_target are recorded"
                )
    return outvars


def _split_start_values(args, plant_md, ctrl_mds):
    """--start-values NAME VALUE with plant. / controller. or a name only one side has:
    (plant's, controllers')."""
    p_names = {v.name for v in plant_md.modelVariables if v.causality == "parameter"}
    sv_plant, sv_ctrl = {}, {}
    for name, value in parse_start_values(args.start_values):
        if name.startswith("plant."):
            sv_plant[name[6:]] = value
        elif name.startswith("controller."):
            sv_ctrl[name[11:]] = value
        else:
            in_c = [
                md.modelName
                for md in ctrl_mds
                if any(v.name == name and v.causality == "parameter" for v in md.modelVariables)
            ]
            if name in p_names and in_c:
                raise UsageError(
                    f"--start-values {name}: both the plant and {', '.join(in_c)} have a parameter "
                    f"{name!r}; write plant.{name} or controller.{name} (or set both with --vehicle)"
                )
            (sv_ctrl if in_c else sv_plant)[name] = value
    return sv_plant, sv_ctrl


def _profile_values(args, profile, md, label, n_controllers, sv, warnings) -> None:
    """The --controller-params file's values into `sv` where they are all this controller's."""

    ppath, _, pparams, _ = profile
    names_md = {v.name for v in md.modelVariables}
    if all(p.name in names_md for p in pparams):
        sv.set(ssv_mod.check(ppath, pparams, md, "controller"), f"--controller-params {args.controller_params}")
    elif n_controllers == 1:
        missing = [p.name for p in pparams if p.name not in names_md]
        raise UsageError(
            f"--controller-params {args.controller_params}: {md.modelName} has no parameter {', '.join(missing)}"
        )
    else:
        warnings.append(
            f"--controller-params {args.controller_params}: not for {label} "
            "(it lacks some of its parameters); its defaults are used"
        )


def _controller_starts(args, controllers, ctrl_mds, labels, plant_md, pstart, cparams, sv_ctrl):
    """Each controller's start values (profile, vehicle links, --controller-param, --start-values),
    checked: (start values per controller, warnings)."""

    ctrl_given = {**cparams, **sv_ctrl}
    for name in ctrl_given:
        if not any(any(v.name == name for v in md.modelVariables) for md in ctrl_mds):
            _check_names(ctrl_mds[0], [name], "controller start value", "controller")
    profile = ssv_mod.read_for_controllers(args.controller_params) if getattr(args, "controller_params", None) else None
    starts, warnings = [], []
    for md, label in zip(ctrl_mds, labels):
        sv = StartValues()
        if profile:
            _profile_values(args, profile, md, label, len(controllers), sv, warnings)
        if pstart.vehicle:
            base = {
                k: v
                for k, v in pstart.values.items()
                if pstart.start.sources.get(k, "").startswith(("--plant-params", "--vehicle"))
            }
            sv.set(vehicle.controller_values(base, plant_md, md), f"--vehicle {args.vehicle} (linked copy)")
        names = {v.name for v in md.modelVariables}
        given = {k: v for k, v in cparams.items() if k in names}
        sv.set(given, "--controller-param")
        sv.set({k: v for k, v in sv_ctrl.items() if k in names}, "--start-values")
        _check_names(md, list(sv.values), f"start value of {label}", "controller")
        skipped = [k for k in ctrl_given if k not in names]
        if skipped:
            warnings.append(f"{label} has no parameter {', '.join(skipped)}; set for the other controllers only")
        warnings += vehicle.check_links(plant_md, pstart.values, md, sv.values, label)
        starts.append(sv)
    return starts, warnings


def _log_categories(args, plant_md, ctrl_mds):
    """The categories given (each FMU must declare them), else the default ones each FMU declares."""

    cats = parse_categories(args.log_categories if args.log_categories is not None else LOG_CATEGORIES_DEFAULT)
    if cats and args.log_categories is not None:
        for md in [plant_md, *ctrl_mds]:
            check_log_categories(md, cats)
    declared = lambda md: [c for c in (cats or []) if c in {x.name for x in md.logCategories or []}]  # noqa: E731
    return [{"plant": declared(plant_md), "controller": declared(md)} for md in ctrl_mds] if cats else None


def prepare(args, controllers: Sequence[str], labels: Optional[Sequence[str]] = None) -> Setup:
    """Check every input of a run before anything is simulated (UsageError and friends: exit status 2)."""

    plant = args.plant or find_fmu("plant", args.fmi_version)
    plant_md = model_description(plant, "plant")
    ctrl_mds = [model_description(c, "controller") for c in controllers]
    if args.fmi_version:  # an FMU given by path must be of the version asked for
        for path, md in [(plant, plant_md)] + list(zip(controllers, ctrl_mds)):
            if md.fmiVersion != f"{args.fmi_version}.0":
                raise UsageError(
                    f"{path}: an FMI {md.fmiVersion} FMU, not FMI {args.fmi_version}.0 as --fmi-version asks"
                )
    check_roles(plant, plant_md, controllers, ctrl_mds)  # a controller given as the plant, or the reverse
    models = [md.modelName for md in ctrl_mds]
    labels = list(labels) if labels else _labels(models)

    pstart = PlantStart(args, plant_md)  # a bad parameter or vehicle file stops here, before any run
    cycle = load_cycle(args.cycle)
    window, t_start, t_stop, h, dt_out = _times(args, cycle)
    outvars = _output_variables(args, controllers, plant_md, ctrl_mds)
    cparams = parse_params(args.controller_param)
    sv_plant, sv_ctrl = _split_start_values(args, plant_md, ctrl_mds)
    pstart.start.set(sv_plant, "--start-values")
    _check_names(plant_md, list(pstart.values), "plant start value", "plant")
    starts, warnings = _controller_starts(args, controllers, ctrl_mds, labels, plant_md, pstart, cparams, sv_ctrl)
    for w in warnings:
        warn(w)
    log_cats = _log_categories(args, plant_md, ctrl_mds)
    plots = "none" if args.no_plots else args.plots

    out = Path(check_out_dir(args.out))
    return Setup(
        args=args,
        plant=plant,
        controllers=list(controllers),
        labels=labels,
        models=models,
        cycle=cycle,
        t_start=t_start,
        t_stop=t_stop,
        window=window,
        h=h,
        output_interval=dt_out,
        output_variables=outvars,
        plant_start=pstart,
        controller_starts=starts,
        warnings=warnings,
        log_categories=log_cats,
        plots=plots,
        plot_format=args.plot_format,
        out=out,
    )


# ----------------------------------------------------------------------------- one co-simulation


class FmuLog:
    """Collects the FMUs' log messages of one run: counts by FMU, category and kind, and the lines."""

    def __init__(self):
        self.lines: List[str] = []
        self.dropped = 0
        self.kinds: Dict[Tuple[str, str], Dict[str, int]] = {}

    def __call__(self, role: str, status: str, category: str, message: str):
        if len(self.lines) < LOG_LINES_KEPT:
            self.lines.append(f"{role} [{status}] {category}: {message}")
        else:
            self.dropped += 1
        kind = re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", re.sub(r"^t\s*=\s*[-+0-9.e]+\s*s:\s*", "", message))
        d = self.kinds.setdefault((role, category or status), {})
        d[kind] = d.get(kind, 0) + 1

    @property
    def count(self) -> int:
        return len(self.lines) + self.dropped

    def text(self) -> str:
        tail = (
            [f"# {self.dropped} further messages not kept (the first {LOG_LINES_KEPT} are above)"]
            if self.dropped
            else []
        )
        return "\n".join(self.lines + tail) + "\n"

    def summary(self, indent: str = "  ") -> List[str]:
        out = []
        for (role, cat), kinds in sorted(self.kinds.items()):
            n = sum(kinds.values())
            top = sorted(kinds.items(), key=lambda kv: -kv[1])[:6]
            shown = "; ".join(f"{c} x {k}" for k, c in top) + ("; ..." if len(kinds) > len(top) else "")
            out.append(f"{indent}{role} {cat}: {n} message(s): {shown}")
        return out


@dataclass
class RunOutcome:
    label: str
    doc: Dict[str, object]
    res: object  # SimulationResult with the figure columns only (see plots.FIGURE_COLUMNS)
    jerk: object
    fmu_log: FmuLog
    files: List[str]


def _plot_params(res):
    """p_max and gear ratios from the plant's parameters (defaults where absent)."""
    ps = res.plant_start
    num = lambda k, d: float(ps[k]) if isinstance(ps.get(k), (int, float)) else d  # noqa: E731
    return num("p_clutch_max", 1.2e6), {1: num("i_g1", 1.553), 2: num("i_g2", 0.873)}


def _paper_ref(setup: Setup, model: str):

    return plots.paper_reference(model) if setup.wltc else None


def _focus_event(setup: Setup, m) -> Optional[dict]:
    """The event a report figure shows: the paper's on WLTC class 3b, else the one with the largest max |jerk|."""
    if m.get("paper_event"):
        return m["paper_event"]
    evs = [e for e in m["events"] if e.get("max_abs_jerk") is not None]
    return max(evs, key=lambda e: e["max_abs_jerk"]) if evs else (m["events"][0] if m["events"] else None)


def _provenance(setup: Setup, i: int):

    ctrl_sv = setup.controller_starts[i]
    fmus = {
        "plant": provenance.fmu_record(setup.plant, setup.plant_start.values, setup.plant_start.start.sources),
        "controller": provenance.fmu_record(setup.controllers[i], ctrl_sv.values, ctrl_sv.sources),
    }
    return provenance.collect(
        fmus, setup.cycle.record(), setup.experiment(), setup.warnings, argv=getattr(setup.args, "argv", None)
    )


def run_one(setup: Setup, i: int, name: str, quiet: bool, event_figure: bool = False) -> RunOutcome:
    """Simulate controller i, evaluate, write its CSV, figures and FMU log; returns the outcome.

    Figures: the overview, with event_figure the one of the report's event (:func:`_focus_event`),
    with --plots all one per event."""

    args = setup.args
    controller, label, model = setup.controllers[i], setup.labels[i], setup.models[i]
    # a window is simulated from the start time one step beyond its end, so that the record
    # includes t = T1, and cropped
    t_stop = setup.window[1] + setup.h if setup.window else setup.t_stop
    fmu_log = FmuLog()
    res = simulate(
        setup.plant,
        controller,
        setup.cycle.v_target,
        t_stop,
        h=setup.h,
        plant_params=setup.plant_start.values,
        controller_params=setup.controller_starts[i].values,
        progress=Progress(label, enabled=not quiet),
        debug_logging=args.debug_logging,
        jacobi=args.jacobi,
        t_start=setup.t_start,
        log_categories=setup.log_categories[i] if setup.log_categories else None,
        log_sink=fmu_log,
    )
    m = metrics.evaluate(
        res.data,
        res.h,
        res.road_load,
        setup.cycle.time_s,
        setup.cycle.speed_kmh,
        t_paper=metrics.PAPER_EVENT_TIME_S if setup.wltc else None,
        window=setup.window,
        drive={"comfort_mps3": args.comfort_jerk},
    )
    data = res.data
    jerk = metrics.jerk(data["v_veh"], res.h)
    if setup.window:
        data = data[(data["time"] >= setup.window[0] - 1e-9) & (data["time"] <= setup.window[1] + 1e-9)]
    _record_run(setup, i, res, m, data)
    files = []
    if not args.no_csv:
        files.append(_write_run_csv(setup, i, name, res, m, data))
    if setup.plots != "none":
        files += _run_figures(setup, name, model, res, m, data, jerk, event_figure)
    if fmu_log.count:
        files.append(report.write_text(fmu_log.text(), str(setup.out / f"{name}.fmu.log")))
    # keep only what a comparison figure needs
    cols = [c for c in plots.FIGURE_COLUMNS if c in res.data.dtype.names]
    res.data = res.data[cols].copy()
    return RunOutcome(label, m, res, jerk, fmu_log, files)


def _record_run(setup: Setup, i: int, res, m: dict, data) -> None:
    """The run's own entries of its metrics document ``m``: files, start values, stalls, times, log."""
    args = setup.args
    m["label"] = setup.labels[i]
    m["controller"] = res.controller_path
    m["controller_model"] = setup.models[i]
    m["plant"] = res.plant_path
    m["road_load_source"] = res.road_load_source
    setup.plant_start.record(m, args)
    m["controller_param_overrides"] = {
        k: v
        for k, v in setup.controller_starts[i].values.items()
        if setup.controller_starts[i].sources[k] == "--controller-param"
    }
    m["engine_stalls"] = int(data["n_stall"][-1] - data["n_stall"][0]) if "n_stall" in data.dtype.names else None
    m["wall_time_s"] = {"setup": res.setup_s, "stepping": res.elapsed_s, "steps": int(len(res.data))}
    m["fmu_log"] = {
        "categories": "every category (--debug-logging)"
        if args.debug_logging
        else (setup.log_categories[i] if setup.log_categories else None),
        "messages": res.fmu_log,
    }
    m["provenance"] = _provenance(setup, i)


def _write_run_csv(setup: Setup, i: int, name: str, res, m: dict, data) -> str:
    """<out>/<name>.csv: the recording every --output-interval, with the provenance in its header."""

    rows = report.every(data, setup.output_interval, setup.window[0] if setup.window else setup.t_start)
    if setup.output_variables:
        cols = ["time"] + [c for c in setup.output_variables if c != "time"]
        rows = rows[cols]
    head = [
        f"dht-harness result: {setup.labels[i]} ({os.path.basename(setup.controllers[i])}) with "
        f"{os.path.basename(setup.plant)} on {setup.cycle.name}; one row every {setup.output_interval:g} s "
        f"of a co-simulation at {setup.h:g} s"
    ] + provenance.header_lines(m["provenance"])
    return report.write_csv(rows, str(setup.out / f"{name}.csv"), comments=head, units=res.units)


def _run_figures(setup: Setup, name: str, model: str, res, m: dict, data, jerk, event_figure: bool) -> List[str]:
    """The figures of one run (see :func:`run_one`); returns their paths."""

    files, out = [], setup.out
    p_max, ratios = _plot_params(res)
    ext = setup.plot_format
    ref = _paper_ref(setup, model)
    focus = _focus_event(setup, m)
    evs = m["events"] if setup.plots == "all" else ([focus] if focus and event_figure else [])
    for em in evs:
        path = out / "plots" / f"{name}_event{em['index'] + 1:02d}_{em['t_start']:.0f}s.{ext}"
        plots.event_figure(res.data, jerk, em, name, str(path), p_max, ratios, paper_ref=ref)
        files.append(str(path))
    path = out / "plots" / f"{name}_overview.{ext}"
    # the whole-cycle overview at 0.1 s (a 14-inch figure shows no finer detail; 10 times faster)
    view = report.every(data, setup.h * max(1, round(0.1 / setup.h)))
    sel = (res.data["time"] >= data["time"][0] - 1e-9) & (res.data["time"] <= data["time"][-1] + 1e-9)
    plots.overview_figure(
        view,
        m["events"],
        name,
        str(path),
        cycle_name=setup.cycle.name,
        jerk_t=res.data["time"][sel],
        jerk=jerk[sel],
        drive=m.get("drive"),
    )
    files.append(str(path))
    return files


def _log_lines(outcome: RunOutcome) -> List[str]:
    if not outcome.fmu_log.count:
        return []
    return [f"  FMU log ({outcome.fmu_log.count} message(s)):"] + outcome.fmu_log.summary("    ")


def _files_line(out: Path, files: Sequence[str]) -> str:
    rel = [os.path.relpath(f, out) for f in files]
    return f"results in {out}: " + ", ".join(rel)


def _html_report(folder) -> str:
    """report.html of a result folder (the HTML page of :mod:`dht_harness.html_report`)."""

    return html_report.write(str(folder))


def cmd_report(args) -> int:

    path = html_report.write(args.folder, args.output)
    size = os.path.getsize(path)
    print(f"report: {os.path.abspath(path)} ({size / 1e6:.1f} MB, {html_report.folder_kind(args.folder)})")
    return 0


def cmd_run(args) -> int:

    controller = args.controller or find_fmu("coordinated", args.fmi_version)
    name = args.name or Path(controller).stem
    if not re.fullmatch(r"[^/\\\0]+", name) or name in (".", ".."):
        raise UsageError(f"--name {name!r}: must be a file name (no folder)")
    setup = prepare(args, [controller], [name])
    # the run's files are written into a staging folder and moved into place together at the end
    with report.ResultSet(str(setup.out), f"run {name}") as rs:
        setup.out = Path(rs.staging)
        o = run_one(setup, 0, name, args.quiet, event_figure=True)
        m = o.doc
        m["cycle"] = {"name": setup.cycle.name, "source": setup.cycle.source}
        files = o.files + [report.write_json(m, str(setup.out / f"{name}.metrics.json"))]
        files.append(_html_report(setup.out))
        files = [rs.final_path(f) for f in files]
        rs.commit()
    print(report.format_run_summary(name, m, o.res.elapsed_s))
    if m["paper_event"]:
        print(f"  event nearest {PAPER_EVENT_TIME_S} s (the paper's): {report.format_event(m['paper_event'])}")
    for line in _log_lines(o):
        print(line)
    print(_files_line(Path(rs.final), files))
    return 0


def _compare_doc(setup: Setup, outcomes: Sequence[RunOutcome], ref: int, prov: dict) -> dict:
    """metrics.json of compare."""

    doc = {
        "provenance": prov,
        "cycle": {
            "name": setup.cycle.name,
            "source": setup.cycle.source,
            "window_s": list(setup.window) if setup.window else None,
            "is_wltc_class3b": setup.wltc,
        },
        "plant_preset": setup.plant_start.preset.record() if setup.plant_start.preset else None,
        "vehicle": setup.plant_start.vehicle.record() if setup.plant_start.vehicle else None,
        "labels": {o.label: o.doc["controller"] for o in outcomes},
        "runs": {o.label: o.doc for o in outcomes},
    }
    if setup.wltc:
        r_ev = outcomes[ref].doc["paper_event"]
        doc["paper_event_comparison"] = {
            "reference": outcomes[ref].label,
            "paper": metrics.PAPER,
            "events": {o.label: o.doc["paper_event"] for o in outcomes},
            "ours": {
                o.label: metrics.compare_events(r_ev, o.doc["paper_event"])
                for k, o in enumerate(outcomes)
                if k != ref and r_ev and o.doc["paper_event"]
            },
        }
    return doc


def _comparison_figure(setup: Setup, outcomes: Sequence[RunOutcome], ref: int) -> Optional[str]:
    """The comparison of the reference's report event with the others' events within 2 s; its path."""

    focus = _focus_event(setup, outcomes[ref].doc)
    if focus is None:
        return None
    cols = []
    for o, model in zip(outcomes, setup.models):
        em = (
            focus
            if o is outcomes[ref]
            else min(o.doc["events"] or [None], key=lambda e: abs(e["t_start"] - focus["t_start"]) if e else 0)
        )
        if em is not None and abs(em["t_start"] - focus["t_start"]) <= 2.0:
            cols.append((o.label, o.res.data, o.jerk, em, _paper_ref(setup, model)))
    p_max, ratios = _plot_params(outcomes[ref].res)
    stem = "paper_event_comparison" if setup.wltc else "event_comparison"
    title = (
        (
            f"E-to-H switch nearest {PAPER_EVENT_TIME_S} s (the paper's event)"
            if setup.wltc
            else f"E-to-H switch at {focus['t_start']:.2f} s ({setup.cycle.name}, the largest max |jerk| of "
            f"{outcomes[ref].label})"
        )
        + ": "
        + " vs ".join(c[0] for c in cols)
    )
    path = setup.out / "plots" / f"{stem}.{setup.plot_format}"
    plots.comparison_figure(cols, str(path), p_max, ratios, title=title)
    return str(path)


def _summary_md(setup: Setup, prov: dict, doc: dict, text: str) -> str:
    """summary.md of compare: the command, the FMUs, the preset, the warnings and the tables."""
    return (
        f"# dht-harness compare\n\n`{prov['command']}` ({prov['created_utc']}, {prov['host']['name']}; "
        f"dht-harness {__version__}, FMPy {prov['versions']['fmpy']})\n\n"
        + "".join(
            f"- {k}: `{os.path.basename(f['file'])}` sha256 {f['sha256'][:16]}...\n" for k, f in prov["fmus"].items()
        )
        + (
            f"- plant parameters: {doc['plant_preset']['name']} ({doc['plant_preset']['file']})\n"
            if doc["plant_preset"]
            else ""
        )
        + "".join(f"- warning: {w}\n" for w in setup.warnings)
        + "\n"
        + text
        + "\n"
    )


def cmd_compare(args) -> int:

    controllers = args.controllers or [
        find_fmu("baseline", args.fmi_version),
        find_fmu("coordinated", args.fmi_version),
    ]
    setup = prepare(args, controllers)
    with report.ResultSet(str(setup.out), "compare") as rs:
        setup.out = Path(rs.staging)
        return _compare(args, setup, controllers, rs)


def _compare(args, setup: Setup, controllers: Sequence[str], rs) -> int:
    """compare, its set written into the staging folder of ``rs`` and committed."""

    n = len(controllers)
    if not args.quiet:
        for k, (label, c) in enumerate(zip(setup.labels, controllers), 1):
            print(f"==> {k}/{n} {label}: {c}", file=sys.stderr)
    outcomes = [run_one(setup, i, setup.labels[i], args.quiet) for i in range(n)]
    runs = [(o.label, o.doc) for o in outcomes]
    files = [f for o in outcomes for f in o.files]
    window = f", window {setup.window[0]:g}..{setup.window[1]:g} s" if setup.window else ""
    sections = [
        (
            f"Whole cycle ({setup.cycle.name}{window}), {n} controller{'s' if n > 1 else ''}",
            report.whole_cycle_table(runs),
        )
    ]
    sections.append(
        (
            f"Whole drive ({setup.cycle.name}{window}): jerk episodes by cause (docs/design.md section 5b)",
            report.whole_drive_table(runs),
        )
    )
    if setup.wltc:
        sections.append(
            (
                f"The paper's E-to-H event (WLTC class 3b, the event nearest {PAPER_EVENT_TIME_S} s)",
                report.paper_table([(o.label, m, o.doc["paper_event"]) for o, m in zip(outcomes, setup.models)]),
            )
        )
    sections.append(("Every E-to-H event (events within 2 s of each other side by side)", report.event_table(runs)))
    ref = report.reference_index(setup.models)
    prov = _provenance(setup, ref)
    prov["fmus"] = {
        "plant": prov["fmus"]["plant"],
        **{f"controller {o.label}": o.doc["provenance"]["fmus"]["controller"] for o in outcomes},
    }
    doc = _compare_doc(setup, outcomes, ref, prov)
    if setup.plots != "none":
        path = _comparison_figure(setup, outcomes, ref)
        if path is not None:
            files.append(path)
    text = "\n\n".join(f"## {title}\n\n{table}" for title, table in sections)
    md = _summary_md(setup, prov, doc, text)
    files.append(report.write_text(md, str(setup.out / "summary.md")))
    files.append(report.write_json(doc, str(setup.out / "metrics.json")))
    files.append(_html_report(setup.out))
    files = [rs.final_path(f) for f in files]
    rs.commit()
    print()
    print(text.replace("## ", ""))
    for o in outcomes:
        lines = _log_lines(o)
        if lines:
            print(f"\n{o.label}:" + "\n".join([""] + lines))
    print()
    print(_files_line(Path(rs.final), files))
    cosim = sum(o.res.elapsed_s for o in outcomes)
    print(f"wall time {time.perf_counter() - args.t0:.1f} s, of which co-simulation through FMPy {cosim:.1f} s")
    return 0


# ----------------------------------------------------------------------------- params


def cmd_params(args) -> int:

    paths = args.fmus or [find_fmu(r) for r in ("plant", "coordinated", "baseline")]
    if args.vehicle_template:
        plant = args.fmus[0] if args.fmus else find_fmu("plant")
        sys.stdout.write(vehicle.template(model_description(plant, "plant")))
        return 0
    for k, p in enumerate(paths):
        md = model_description(p)
        # the contract: a controller reads v_target, the plant does not
        side = (
            "controller" if any(v.name == "v_target" and v.causality == "input" for v in md.modelVariables) else "plant"
        )
        ps = [v for v in md.modelVariables if v.causality == "parameter"]
        if args.filter:
            ps = [v for v in ps if args.filter.lower() in (v.name + " " + (v.description or "")).lower()]
        rows = []
        for v in ps:
            links = vehicle.links_of(v.name, side)
            note = ""
            if links:
                note = f" [controllers' copies: {', '.join(links)}]" if side == "plant" else f" [{links[0]}]"
            lo = getattr(v, "min", None)
            hi = getattr(v, "max", None)
            rows.append(
                (
                    v.name,
                    v.type,
                    unit_of(v) or "-",
                    "-" if v.start is None else str(v.start),
                    "-" if lo is None else str(lo),
                    "-" if hi is None else str(hi),
                    (v.description or "") + note,
                )
            )
        head = ("name", "type", "unit", "start", "min", "max", "description")
        w = [max(len(r[i]) for r in rows + [head]) for i in range(6)]
        if k:
            print()
        print(
            f"{md.modelName} ({os.path.abspath(p)}, guid {md.guid}): {len(rows)} parameter(s)"
            + (f" matching {args.filter!r}" if args.filter else "")
        )
        for r in [head] + rows:
            print("  ".join(c.ljust(w[i]) for i, c in enumerate(r[:6])) + "  " + r[6])
    return 0


# ----------------------------------------------------------------------------- ssp


def cmd_ssp(args) -> int:

    plant = args.plant or find_fmu("plant")
    controller = args.controller or find_fmu("coordinated")
    preset = ssv.load(args.plant_params, plant) if args.plant_params else None
    profile = ssv.load_controller(args.controller_params, controller) if args.controller_params else None
    cycle_fmu = args.cycle_fmu or find_fmu("cycle")
    out = args.out or str(Path(default_dist()) / "DhtSystem.ssp")
    # a malformed or undrivable --cycle file: CycleError naming the file and the line (exit status 2)
    path = ssp.write_ssp(
        plant,
        controller,
        out,
        plant_preset=preset,
        controller_preset=profile,
        cycle_fmu=cycle_fmu,
        cycle_csv=args.cycle,
    )
    files = (("plant", preset), ("controller", profile))
    bound = [f"{who} parameters bound to {ssp.preset_resource(p)}" for who, p in files if p]
    trace = (
        f"trace {args.cycle} baked in as {ssp.BAKED_CYCLE_RESOURCE}" if args.cycle else "the cycle FMU's WLTC class 3b"
    )
    print(f"wrote {path} ({'; '.join(bound + [trace])})")
    if args.check:
        _ssp_check(args, path, plant, controller, (preset, profile))
    return 0


def _ssp_check(args, path, plant, controller, presets):
    """Run the archive with fmpy.ssp.simulate_ssp and compare the event nearest 606.85 s with the harness
    (runs with the same plant and controller parameters as the archive binds, ``presets``)."""

    cycle = load_cycle(args.cycle)
    t_stop = float(args.check)
    if not 0 < t_stop <= cycle.t_end:
        raise UsageError(f"--check {t_stop:g}: must be inside the cycle (0..{cycle.t_end:g} s)")
    preset, profile = presets
    values = preset.values if preset else {}
    ctrl_values = profile.values if profile else {}
    rows = []

    def add(label, rec, road, seconds):
        m = metrics.evaluate(rec, STEP_DEFAULT_S, road)
        e = m["paper_event"]
        rows.append(
            [label, f"{seconds:.1f}"]
            + (
                ["-"] * 4
                if e is None
                else [
                    f"{e['t_start']:.2f}",
                    f"{e['switch_time_s']:.2f}",
                    f"{e['slip_work_J']:.0f}",
                    f"{e['max_abs_jerk']:.2f}",
                ]
            )
        )

    road = None
    quiet = getattr(args, "quiet", False)
    for jacobi in (False, True):
        label = f"{'Jacobi' if jacobi else 'Gauss-Seidel'} 0..{t_stop:g} s"
        r = simulate(
            plant,
            controller,
            cycle.v_target,
            t_stop,
            plant_params=values,
            controller_params=ctrl_values,
            jacobi=jacobi,
            progress=Progress(label, enabled=not quiet),
        )
        road = r.road_load
        add(
            f"dht-harness, {'Jacobi (like simulate_ssp)' if jacobi else 'Gauss-Seidel'}, from 0 s",
            r.data,
            road,
            r.elapsed_s,
        )
    for t0 in [0.0] + [float(x) for x in (args.check_from or [])]:
        t = time.perf_counter()
        if not quiet:  # simulate_ssp reports no progress: say what runs
            print(f"==> fmpy.ssp.simulate_ssp {os.path.basename(path)} from {t0:g} to {t_stop:g} s", file=sys.stderr)
        res = ssp.simulate(path, cycle.v_target, t_stop, start_time=t0)
        if not quiet:
            print(f"    done in {time.perf_counter() - t:.1f} s", file=sys.stderr)
        add(f"fmpy.ssp.simulate_ssp from {t0:g} s", ssp.record_from_result(res), road, time.perf_counter() - t)
    print(
        f"\nEvent nearest {metrics.PAPER_EVENT_TIME_S} s, 0..{t_stop:g} s, {os.path.basename(controller)}"
        + (f", plant parameters {preset.name}" if preset else ", the plant's own start values")
        + (f", controller parameters {profile.name}" if profile else "")
        + ":\n"
    )
    print(
        report.md_table(
            ["run", "wall time [s]", "event start [s]", "switch time [s]", "slip work [J]", "max |jerk| [m/s^3]"], rows
        )
    )


# ----------------------------------------------------------------------------- study


def cmd_study(args) -> int:

    security = check_cluster_options(args)
    study = st.load(args.spec, args.engine)  # every check of the specification, before anything runs
    _prepare(study, args)
    if args.check:
        print(
            f"{study.path}: {len(study.tasks)} task(s) = {len(study.controllers)} controller(s) x "
            f"{len(study.scenarios)} scenario(s) x {len(study.samples)} sample(s) ({study.method})"
        )
        return 0
    doc = st.run(study, args.out, _cluster(args, security), getattr(args, "argv", None), fmt=args.format)
    c = doc["counts"]
    print(
        f"study {study.name}: {c['tasks']} task(s) on {study.engine}: {c['done']} run now, {c['cached']} "
        f"from the cache, {c['ok']} ok, {c['failed']} failed; {doc['wall_time_s']:.1f} s"
    )
    print(f"results in {os.path.abspath(args.out)}: {doc['results']}, summary.md, study.json, report.html, cache/")
    if c["failed"]:
        print(_failures_line(args.out, doc, c))
    if c["tasks"] and not c["ok"]:
        return 1
    return 0


def _failures_line(out: str, doc: Mapping, counts: Mapping) -> str:
    """The last line of a study with failed tasks: how many, and their messages by count."""

    messages: Dict[str, int] = {}
    path = os.path.join(out, doc["results"])
    if path.endswith(".csv"):
        with open(path, newline="") as fh:
            for r in csv.DictReader(fh):
                if r["status"] == "failed":
                    m = (r.get("message") or "").strip().splitlines()
                    # the same failure in several tasks: without the FMU's temporary folder in the text
                    key = re.sub(r"\s*\(/[^)]*\)", "", m[0])[:160] if m else "(no message)"
                    messages[key] = messages.get(key, 0) + 1
    what = "every task failed" if not counts["ok"] else f"{counts['failed']} of {counts['tasks']} task(s) failed"
    common = "; ".join(f"{n} x {m}" for m, n in sorted(messages.items(), key=lambda x: -x[1])[:3])
    return f"dht-harness study: {what} (status failed in {doc['results']})" + (f": {common}" if common else "")


def cmd_calibrate(args) -> int:

    security = check_cluster_options(args)
    if args.compare_front:
        cb.study_points(args.compare_front)  # a file that is no study's results: one line, exit 2
    cal = cb.load(args.spec, args.engine)  # every check of the specification, before anything runs
    _prepare(cal.study, args)
    per = len(cal.study.scenarios) * len(cal.study.samples)
    if args.check:
        print(
            f"{cal.study.path}: {len(cal.variables)} variable(s), {per} task(s) per candidate, "
            f"NSGA-II {cal.pop_size} x {cal.generations} generation(s): up to {per * cal.pop_size * cal.generations}"
            f" task(s) + {per} for the defaults + {2 * len(cal.heldout.scenarios) if cal.heldout else 0} held-out"
        )
        return 0
    doc = cb.run(
        cal, args.out, _cluster(args, security), compare_front=args.compare_front, argv=getattr(args, "argv", None)
    )
    names = [c for _, c in cb.OBJECTIVES]
    d, c = doc["defaults"]["objectives"], doc["chosen"]["objectives"]
    print(
        f"calibrate {cal.study.name}: {doc['candidates']} candidate(s), {doc['feasible']} feasible, front of "
        f"{doc['front_points']}; tasks {doc['task_counts']['run']} run, {doc['task_counts']['cached']} cached; "
        f"{doc['wall_time_s']:.1f} s"
    )
    print(
        f"  {cal.aggregate} over the scenario set: "
        + ", ".join(f"{n} {a:.4g} (defaults) -> {b:.4g} (chosen)" for n, a, b in zip(names, d, c))
    )
    print(
        f"  chosen by {doc['chosen']['rule']}: "
        + ", ".join(f"{k} = {v:.6g}" for k, v in doc["chosen"]["values"].items())
    )
    if doc["heldout"]:
        print(cb.heldout_table(doc["heldout"]))
    if doc["compare_front"]:
        cf = doc["compare_front"]
        print(
            f"  compared front: {cf['front_points_dominated']} of its {cf['front_points']} non-dominated point(s) "
            f"dominated in (max |jerk|, slip work) by the calibration front"
        )
    print(
        f"results in {os.path.abspath(args.out)}: front.csv, candidates.csv, front.png, chosen.ssv, heldout.csv, "
        "heldout.md, calibration.json, report.html, cache/"
    )
    return 0


def cmd_front(args) -> int:

    pts = cb.study_points(args.results, args.aggregate)
    labels = list(dict.fromkeys(p[0] for p in pts))
    if args.controller and args.controller not in labels:
        raise UsageError(
            f"--controller {args.controller!r}: no such controller in {args.results} (it has {', '.join(labels)})"
        )
    if args.controller:
        pts = [p for p in pts if p[0] == args.controller]
    ok = [p for p in pts if p[4] == 0]
    if not ok:
        raise UsageError(f"{args.results}: no point without a failed task or an incomplete switch")
    cal = cb.read_front_csv(args.calibration) if args.calibration else []
    # the non-dominated points of each controller
    per: Dict[str, Tuple[list, list, list]] = {}
    rows = []
    for label in dict.fromkeys(p[0] for p in ok):
        mine = [p for p in ok if p[0] == label]
        F = [p[3] for p in mine]
        nd = sorted(cb.non_dominated([f[:2] for f in F]), key=lambda i: F[i][0])
        texts = [", ".join(f"{k} = {v:.4g}" for k, v in p[2].items()) or f"sample {p[1]}" for p in mine]
        per[label] = (F, nd, texts)
        dom = cb.dominance_2d(cal, [F[i] for i in nd]) if cal else [None] * len(nd)
        rows += [
            [
                label,
                texts[i],
                f"{F[i][0]:.2f}",
                f"{F[i][1]:.0f}",
                f"{F[i][2]:.2f}",
                "" if d is None else ("yes" if d else "no"),
            ]
            for i, d in zip(nd, dom)
        ]
    table = md_table(
        [
            "controller",
            "non-dominated point (jerk, slip work)",
            f"max |jerk| [m/s^3] ({args.aggregate})",
            "slip work [J]",
            "switch time [s]",
            "dominated by the calibration front",
        ],
        rows,
    )
    print(table)
    if cal:
        n_dom = sum(r[-1] == "yes" for r in rows)
        print(
            f"{n_dom} of {len(rows)} non-dominated point(s) of {args.results} are dominated in "
            f"(max |jerk|, slip work) by {args.calibration} ({len(cal)} point(s))"
        )
    if args.out:
        page = html_report.front_page(args.results, per, cal, args.calibration, table)
        cb.front_figure(
            args.out,
            cal,
            None,
            None,
            [p[3] for p in ok],
            compare_label=cb._compare_label(ok, args.results),
            label="calibration front" if cal else "",
            groups=[p[0] for p in ok],
        )
        html = report.write_text(page, str(Path(args.out).with_suffix(".html")))
        print(f"figure: {os.path.abspath(args.out)}; report: {os.path.abspath(html)}")
    return 0


def _prepare(study, args):
    """The task timeout of the options on a loaded study; its warnings on stderr."""
    study.timeout_s = args.task_timeout
    for w in study.warnings:
        print(f"dht-harness: warning: {w}", file=sys.stderr)


def _cluster(args, security):
    """study.ClusterOptions from the cluster options."""

    return st.ClusterOptions(
        scheduler=args.scheduler,
        workers=args.workers,
        dashboard_address=args.dashboard_address,
        quiet=args.quiet,
        verbose=bool(args.verbose),
        security=security,
    )


def check_cluster_options(args):
    """The checks of the cluster options study and calibrate share (UsageError); Dask's Security or None."""

    if args.scheduler and not re.match(r"^(tcp|tls|inproc|ucx|ws|wss)://", args.scheduler):
        raise UsageError(f"--scheduler {args.scheduler!r}: expected an address such as tcp://HOST:PORT")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers {args.workers}: must be at least 1")
    if args.task_timeout is not None and not args.task_timeout > 0:
        raise UsageError(f"--task-timeout {args.task_timeout:g}: must be > 0 s")
    if getattr(args, "format", "csv") == "parquet":
        st.need_pyarrow()
    return st.security(args.scheduler, args.tls_ca_file, args.tls_cert, args.tls_key)


def cluster_options(p):
    """The options of a run on Dask (study, calibrate)."""

    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on an existing Dask cluster, e.g. tcp://10.0.0.5:8786 or tls://10.0.0.5:8786 "
        "(started with `dask scheduler` and `dask worker`); default: a LocalCluster on this machine",
    )
    p.add_argument("--tls-ca-file", metavar="PEM", help="with a tls:// scheduler: the CA certificate")
    p.add_argument("--tls-cert", metavar="PEM", help="with a tls:// scheduler: this client's certificate")
    p.add_argument(
        "--tls-key",
        metavar="PEM",
        help="with a tls:// scheduler: this client's private key "
        "(without the three options: Dask's configuration, distributed.comm.tls)",
    )
    p.add_argument("--workers", type=int, metavar="N", help="LocalCluster worker processes (default: one per core)")
    p.add_argument(
        "--dashboard-address",
        default="127.0.0.1:8787",
        metavar="HOST:PORT",
        help="LocalCluster dashboard address (default: %(default)s; another free port when taken)",
    )
    p.add_argument(
        "--engine",
        choices=("auto", "native", "fmpy"),
        help="co-simulation engine of the tasks (default: the SPEC's engine key, else auto): native "
        "= dht-master serve, one per worker (about 10x faster), fmpy = this harness's FMPy "
        "master (the reference); auto = native when the dht-master binary is found",
    )
    p.add_argument(
        "--task-timeout",
        type=float,
        metavar="S",
        help=f"a task that takes longer fails (native engine: its process is restarted; FMPy engine: "
        f"checked between steps) (default {TIMEOUT_DEFAULT_S:g} s)",
    )


# ----------------------------------------------------------------------------- the parser


def _global_options(p: argparse.ArgumentParser, top: bool):
    """-v, -q, --debug: on the main parser and on every command (defaults only on the main one)."""
    d = (lambda x: x) if top else (lambda x: argparse.SUPPRESS)
    p.add_argument(
        "-v",
        "--verbose",
        action="count",
        default=d(0),
        help="more log output (-v: the FMUs' log messages as they come, -vv: debug)",
    )
    p.add_argument("-q", "--quiet", action="store_true", default=d(False), help="no progress output")
    p.add_argument("--debug", action="store_true", default=d(False), help="show tracebacks and debug messages")


def _plant_opt(sp):
    sp.add_argument("--plant", metavar="FMU", help=f"plant FMU (default: {FMU_FILES['plant']} found as below)")


def _plant_params_opt(sp):
    sp.add_argument(
        "--plant-params",
        metavar="FILE_OR_NAME",
        help="SSP 1.0 parameter-value file (.ssv) whose values are set as plant start values "
        "before initialization, or the name of a preset shipped with the harness "
        "(ideal, realistic); checked against the plant's modelDescription first",
    )


def _controller_params_opt(sp, more: str = ""):
    sp.add_argument(
        "--controller-params",
        metavar="FILE_OR_NAME",
        help="SSP 1.0 parameter-value file (.ssv) of controller start values, or the name of one "
        "shipped with the harness (DhtCoordinatedController-paper, "
        f"DhtCoordinatedController-default){more}",
    )


def _cycle_opts(sp):
    """The options of the cycle and the experiment."""
    g = sp.add_argument_group("cycle and experiment (FMPy's option names)")
    g.add_argument(
        "--cycle",
        metavar="CSV",
        help="own speed trace (columns time_s, speed_kmh) instead of the "
        "WLTC class 3b trace shipped with the project; the paper's figures are shown only for "
        "WLTC class 3b, recognised by its samples' checksum",
    )
    g.add_argument(
        "--start-time",
        type=float,
        metavar="T0",
        help="start of the co-simulation [s]; the plant starts there at rest (default: the cycle's first sample, 0)",
    )
    g.add_argument("--stop-time", type=float, metavar="T1", help="end [s] (default: the cycle's last sample)")
    g.add_argument(
        "--window",
        metavar="T0:T1",
        help="simulate from the start time to T1 and record only T0..T1 [s] (events starting inside it)",
    )
    g.add_argument(
        "--step-size",
        type=float,
        metavar="H",
        help=f"communication step [s] (default {STEP_DEFAULT_S:g}; the FMUs accept any step: a controller "
        "runs every 10 ms sample due inside it, the plant integrates at 1 ms)",
    )
    g.add_argument(
        "--jacobi",
        action="store_true",
        help="exchange values Jacobi-style like fmpy.ssp.simulate_ssp (the plant gets the "
        "commands one step late) instead of controller-then-plant",
    )


def _start_value_opts(sp):
    """The options of the start values."""
    g = sp.add_argument_group(
        "start values (the last wins: --plant-params, --vehicle, --plant-param / --controller-param, --start-values)"
    )
    _plant_params_opt(g)
    g.add_argument(
        "--vehicle",
        metavar="TOML",
        help="vehicle description file: plant parameters, set together "
        "with the controllers' copies of them (mass, ratios, clutch, inertias); "
        "`dht-harness params --vehicle-template` writes one",
    )
    g.add_argument(
        "--plant-param",
        action="append",
        metavar="NAME=VALUE",
        help="plant start value set before initialization (repeatable)",
    )
    _controller_params_opt(g, "; in compare, for every controller that has all its parameters")
    g.add_argument(
        "--controller-param",
        action="append",
        metavar="NAME=VALUE",
        help="controller start value (repeatable; in compare, for every controller that has it)",
    )
    g.add_argument(
        "--start-values",
        nargs="+",
        metavar="NAME VALUE",
        help="FMPy style: name-value pairs, names as plant.NAME, controller.NAME or a name only one side has",
    )


def _positive_float(text: str) -> float:
    """An argparse type: a finite number above 0."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number above 0, not {text}")
    return x


def _output_opts(sp):
    """The options of the outputs and the FMU log."""
    g = sp.add_argument_group("outputs")
    g.add_argument(
        "--out",
        default="results",
        metavar="DIR",
        help="output folder, checked before the run (default: %(default)s)",
    )
    g.add_argument(
        "--output-interval",
        type=float,
        metavar="DT",
        help=f"CSV row interval [s], a multiple of the step size (default {OUTPUT_INTERVAL_DEFAULT_S:g}; "
        "the step size for every step); the metrics always use every step",
    )
    g.add_argument(
        "--output-variables",
        nargs="+",
        metavar="NAME",
        help="CSV columns (default: every output of both FMUs and v_target); time is always first",
    )
    g.add_argument("--no-csv", action="store_true", help="no CSV of the recording")
    g.add_argument(
        "--comfort-jerk",
        type=_positive_float,
        default=COMFORT_JERK_DEFAULT_MPS3,
        metavar="MPS3",
        help="comfort threshold of the whole-drive evaluation [m/s^3]: the episodes are the stretches with "
        "|jerk| above it (default: %(default)g; docs/design.md section 5b)",
    )
    g.add_argument(
        "--plots",
        choices=PLOT_SETS,
        default="report",
        help="figures: none; report (default: the whole-cycle overview per controller and the "
        "comparison of one event); all (plus one figure per E-to-H event and controller)",
    )
    g.add_argument("--no-plots", action="store_true", help="same as --plots none")
    g.add_argument(
        "--plot-format",
        choices=("png", "svg", "pdf"),
        default="png",
        help="figure file format (default: %(default)s)",
    )
    g.add_argument(
        "--log-categories",
        metavar="CATS",
        help="FMU log categories to enable with fmi2SetDebugLogging, comma-separated, or none "
        f"(default: those of {LOG_CATEGORIES_DEFAULT} that each FMU declares); the messages "
        "go to <out>/<name>.fmu.log and are summarised after the run",
    )
    g.add_argument(
        "--debug-logging",
        action="store_true",
        help="FMPy's switch: instantiate the FMUs with loggingOn (every category, including "
        "logAll's trace of every FMI call)",
    )
    g.add_argument("--fmu-debug", action="store_true", dest="debug_logging", help=argparse.SUPPRESS)


def _sim_opts(sp):
    """The options of run and compare."""
    sp.add_argument(
        "--fmi-version",
        type=int,
        choices=(2, 3),
        help="FMI version of the FMUs found by default (3: the FMI 3.0 ones in fmi3/ of the folders "
        "below); an FMU given by path runs through the version of its modelDescription, and one of "
        "another version than --fmi-version is refused",
    )
    _cycle_opts(sp)
    _start_value_opts(sp)
    _output_opts(sp)


def _run_compare_commands(command):
    """The commands run and compare."""
    r = command(
        "run",
        help="co-simulate one controller",
        description="Co-simulate the plant with one controller FMU; write <out>/<name>.csv, "
        "<name>.metrics.json, <name>.fmu.log and the figures.",
    )
    _plant_opt(r)
    r.add_argument(
        "--controller",
        metavar="FMU",
        help=f"controller FMU (default: {FMU_FILES['coordinated']} found as for the plant)",
    )
    r.add_argument("--name", help="name of the outputs (default: the controller file's stem)")
    _sim_opts(r)
    r.set_defaults(func=cmd_run)

    c = command(
        "compare",
        help="any number of controllers over the same cycle, side by side",
        description="Run each controller with the same plant, cycle and start values; write "
        "<out>/<label>.csv, <out>/metrics.json, <out>/summary.md (the printed tables) and "
        "the figures. Labels are the controllers' model names (-1, -2 when two coincide). "
        "On WLTC class 3b the paper's figures are compared too.",
    )
    _plant_opt(c)
    c.add_argument(
        "--controller",
        action="append",
        dest="controllers",
        metavar="FMU",
        help="a controller FMU (repeatable; default: the baseline and the coordinated controller; "
        "reductions are given against the baseline's model, else the first)",
    )
    c.add_argument("--baseline", "--coordinated", action="append", dest="controllers", help=argparse.SUPPRESS)
    _sim_opts(c)
    c.set_defaults(func=cmd_compare)


def _params_ssp_commands(command):
    """The commands params and ssp."""
    pa = command(
        "params",
        help="list the parameters of FMUs",
        description="Every parameter of each FMU with type, unit, start value, min, max and description "
        "(and, for values the plant and the controllers both carry, the linked copies).",
    )
    pa.add_argument("fmus", nargs="*", metavar="FMU", help="FMU files (default: the project's three)")
    pa.add_argument("--filter", metavar="TEXT", help="only parameters whose name or description contains TEXT")
    pa.add_argument(
        "--vehicle-template",
        action="store_true",
        help="print a vehicle file (TOML) with the plant's linked parameters at their defaults",
    )
    pa.set_defaults(func=cmd_params)

    s = command(
        "ssp",
        help="write the SSP system (plant + controller)",
        description="Write an SSP 1.0 archive wiring the plant, a controller and the drive-cycle FMU by "
        "name (the cycle feeds v_target): it drives itself in fmpy.ssp.simulate_ssp or OMSimulator.",
    )
    _plant_opt(s)
    s.add_argument("--controller", metavar="FMU", help=f"default: {FMU_FILES['coordinated']}")
    s.add_argument("--cycle-fmu", metavar="FMU", help=f"the drive-cycle FMU (default: {FMU_FILES['cycle']})")
    s.add_argument(
        "--cycle",
        metavar="CSV",
        help="bake this speed trace (time_s, speed_kmh; checked like every trace) into the archive's copy of the "
        "cycle FMU, which then plays it instead of WLTC class 3b",
    )
    s.add_argument("--out", metavar="FILE", help="default: DhtSystem.ssp next to the plant FMU found")
    s.add_argument(
        "--check",
        type=float,
        metavar="T_STOP",
        help="then run it with FMPy from 0 to T_STOP s and compare the event nearest 606.85 s with "
        "the harness's runs (both exchange orders)",
    )
    s.add_argument(
        "--check-from",
        type=float,
        action="append",
        metavar="T0",
        help="with --check: also run the archive from T0 (the plant at rest there; repeatable)",
    )
    _plant_params_opt(s)
    _controller_params_opt(s, "; checked against the controller's modelDescription and bound to the controller")
    s.set_defaults(func=cmd_ssp)


def _spec_opts(sp, what: str, out: str):
    """The SPEC.toml argument, --out (default results/<out>) and the cluster options of study and calibrate."""
    sp.add_argument("spec", metavar="SPEC.toml", help=f"the {what} specification (TOML)")
    sp.add_argument(
        "--out", default=os.path.join("results", out), metavar="DIR", help="output folder (default: %(default)s)"
    )
    cluster_options(sp)


def _study_commands(command):
    """The commands study, calibrate and front."""
    st = command(
        "study",
        help="a study (controllers x scenarios x parameter samples) on Dask distributed",
        description="Expand SPEC.toml into tasks (one co-simulation each), check them all, run them on a "
        "Dask LocalCluster (one worker process per core, on 127.0.0.1) or on an existing "
        "cluster (--scheduler), and write <out>/results.csv (one row per task), "
        "<out>/study.json (provenance, counts, the specification) and <out>/cache/ (a "
        "rerun recomputes no finished task). The SPEC format: python-harness/README.md, "
        "the examples in studies/.",
    )
    _spec_opts(st, "study", "study")
    st.add_argument(
        "--format",
        choices=("csv", "parquet"),
        default="csv",
        help="results.csv (default) or results.parquet (needs pyarrow)",
    )
    st.add_argument("--check", action="store_true", help="check the specification, print the task count, run nothing")
    st.set_defaults(func=cmd_study)

    cb = command(
        "calibrate",
        help="multi-objective calibration of a controller's parameters (NSGA-II) on Dask",
        description="Optimise the [calibration.variables] of the SPEC's one controller with pymoo's NSGA-II "
        "over its scenarios x plant samples (objectives max |jerk|, slip work, switch time, "
        "each the worst or the 95th percentile over the tasks), on the study machinery (same "
        "engines, cluster and cache), and write <out>/front.csv, front.png, chosen.ssv, "
        "heldout.csv, heldout.md, calibration.json. Format: python-harness/README.md.",
    )
    _spec_opts(cb, "calibration", "calibrate")
    cb.add_argument(
        "--compare-front",
        metavar="RESULTS.csv",
        help="a study's results.csv (e.g. studies/baseline-front.toml's) drawn with its non-dominated "
        "front on the axes of front.png",
    )
    cb.add_argument("--check", action="store_true", help="check the specification, print the task counts, run nothing")
    cb.set_defaults(func=cmd_calibrate)

    fr = command(
        "front",
        help="a study's jerk / slip-work points and their non-dominated front",
        description="Reduce a study's results.csv to one point per controller and sample (the worst, or "
        "the 95th percentile, over its scenarios, as calibrate does), print the non-dominated "
        "points in (max |jerk|, slip work) and, with --calibration, whether a calibration's "
        "front.csv dominates each; --out draws them.",
    )
    fr.add_argument("results", metavar="RESULTS.csv", help="a study's results.csv")
    fr.add_argument("--calibration", metavar="FRONT.csv", help="a calibration's front.csv")
    fr.add_argument("--aggregate", choices=("worst", "p95"), default="worst")
    fr.add_argument("--controller", metavar="LABEL", help="only this controller's rows")
    fr.add_argument(
        "--out",
        metavar="FIG.png",
        help="write the figure (png, svg or pdf) and beside it FIG.html (the interactive page: every "
        "controller's points and front, the calibration's front, the table)",
    )
    fr.set_defaults(func=cmd_front)

    rp = command(
        "report",
        help="write report.html for an existing result folder",
        description="Write DIR/report.html (one self-contained page: the tables, the interactive figures, "
        "the provenance, links to the files) for a folder of results of run, compare, study or "
        "calibrate. A folder without results, or a result file that does not read, is refused "
        "(exit 2) and nothing is written.",
    )
    rp.add_argument("folder", metavar="DIR", help="a result folder (--out of run, compare, study, calibrate)")
    rp.add_argument("--output", metavar="HTML", help="write the page there instead of DIR/report.html")
    rp.set_defaults(func=cmd_report)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="dht-harness",
        description="Co-simulate DhtPlant.fmu with DHT controller FMUs through FMPy over a drive cycle "
        "(WLTC class 3b by default), evaluate every electric-to-hybrid mode switch (jerk, slip work, "
        "switch time) and compare the controllers (and, on WLTC class 3b, the paper's figures).",
        epilog="Examples:\n"
        "  dht-harness compare                          both controllers, whole WLTC: tables, results/\n"
        "  dht-harness compare --plant-params ideal     ... on the idealised plant (the README's tables)\n"
        "  dht-harness compare --controller a.fmu --controller b.fmu --controller c.fmu\n"
        "  dht-harness run --window 590:620 --output-interval 0.01   one controller, the paper's event\n"
        "  dht-harness run --cycle ramp.csv --vehicle car.toml       own trace and vehicle\n"
        "  dht-harness run --start-values plant.m 2100 controller.m_veh 2100\n"
        "  dht-harness params dist/DhtPlant.fmu         every parameter with unit, start, min, max\n"
        "  dht-harness ssp --check 620 --plant-params ideal   write dist/DhtSystem.ssp, run it with FMPy\n\n"
        f"FMUs: --plant/--controller, else ${ENV_FMU_DIR}, ./dist, the checkout's dist/ or the package's "
        "copy. Exit status: 0 done, 1 a study whose every task failed, 2 bad input or an FMU error, "
        "130 interrupted, 143 terminated.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    _global_options(p, top=True)
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    def command(name, **kw):
        sp = sub.add_parser(name, formatter_class=argparse.RawDescriptionHelpFormatter, **kw)
        _global_options(sp, top=False)
        return sp

    _run_compare_commands(command)
    _params_ssp_commands(command)
    _study_commands(command)
    return p


def _preprocess(argv: Sequence[str]) -> List[str]:
    """'--window -5:10' as '--window=-5:10' (argparse would take the value for an option)."""
    out, argv, i = [], list(argv), 0
    while i < len(argv):
        a = argv[i]
        if (
            a == "--window"
            and i + 1 < len(argv)
            and argv[i + 1].startswith("-")
            and len(argv[i + 1]) > 1
            and argv[i + 1][1] in "0123456789."
        ):
            out.append(f"--window={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def main(argv: Optional[List[str]] = None) -> int:
    t0 = time.perf_counter()
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(_preprocess(argv))
    args.argv = ["dht-harness", *argv]
    args.t0 = t0
    level = logging.DEBUG if args.debug or args.verbose >= 2 else logging.INFO if args.verbose == 1 else logging.WARNING
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    logging.getLogger("dht_harness").setLevel(level)
    if args.command is None:
        parser.print_help()
        return 2

    def on_term(signum, frame):
        raise Terminated()

    previous = None
    try:
        previous = signal.signal(signal.SIGTERM, on_term)
    except ValueError:  # not the main thread
        pass
    try:
        return args.func(args)
    except Terminated:
        print("\ndht-harness: terminated (SIGTERM); results not complete were not written", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print("\ndht-harness: interrupted; results not complete were not written", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader of stdout went away (`dht-harness params | head`): nothing more to say
        with contextlib.suppress(OSError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (CycleError, FmuError, UsageError, FileNotFoundError, OSError, ValueError) as e:
        if args.debug:
            raise
        print(f"dht-harness: error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # anything unexpected: still a message, traceback with --debug
        if args.debug:
            raise
        print(f"dht-harness: error: {type(e).__name__}: {e} (run with --debug for the traceback)", file=sys.stderr)
        return 1
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
