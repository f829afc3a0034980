"""A run's set-up: every input of run and compare (FMUs, cycle, times, start values, log categories)
checked before the first co-simulation."""

from __future__ import annotations

import argparse
import difflib
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

from .. import ssv, ssv as ssv_mod, vehicle
from ..cycle import load_cycle
from ..fmus import find_fmu, labels as _labels
from ..master import check_log_categories, check_roles, model_description
from ..options import (
    LOG_CATEGORIES_DEFAULT,
    OUTPUT_INTERVAL_DEFAULT_S,
    STEP_DEFAULT_S,
    UsageError,
    parse_categories,
    parse_params,
    parse_start_values,
    parse_window,
)
from ..report.outputs import check_out_dir


def warn(message: str) -> None:
    """A warning about the input, on stderr (also recorded in the results' provenance by the caller)."""
    print(f"dht-harness: warning: {message}", file=sys.stderr)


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
