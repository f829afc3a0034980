"""Reading a specification (TOML): its scenarios and engine, checked, expanded into keyed tasks."""

from __future__ import annotations

import hashlib
import itertools
import os
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

from .. import native, ssv, vehicle
from ..cycle import load_cycle
from ..fmus import find_fmu, labels as _model_labels
from ..master import FmuError, check_roles, model_description
from ..options import UsageError, parse_window
from . import summary as tables
from .cache import task_key
from .checks import (
    StudyError,
    check_fmu,
    check_keys,
    check_number,
    check_str,
    check_value,
    check_variable,
    resolve_file,
    sha256_of,
)
from .model import Column, Scenario, Study, Task
from .sampling import parse_samples

MASTERS = ("gauss-seidel", "jacobi")
ENGINES = ("auto", "native", "fmpy")
STARTS = ("t0", "checkpoint")


def _start(w: str, s: Mapping, window, cycle) -> Tuple[Optional[str], Optional[float]]:
    """A scenario's start ("t0", "checkpoint" or None) and checkpoint time, checked."""
    start, cp = s.get("start"), s.get("checkpoint_s")
    if start is not None and start not in STARTS:
        raise StudyError(f"{w}: start {start!r}: expected {' or '.join(STARTS)}")
    if cp is not None:
        cp = check_number(f"{w}: checkpoint_s", cp)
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
    cp = check_str(f"{w}: controller_params", cp)
    given = resolve_file(base, cp)
    try:
        return cp, [ssv.load_controller(given if os.path.isfile(given) else cp, md) for md in ctrl_mds]
    except ssv.PresetError as e:
        raise StudyError(f"{w}: controller_params: {str(e).replace('--controller-params ', '')}") from None


def parse_scenarios(where: str, base: Path, items, plant_md, ctrl_mds) -> List[Scenario]:

    if items is None:
        items = [{}]
    if not isinstance(items, list) or not items or not all(isinstance(s, dict) for s in items):
        raise StudyError(f"{where}: scenarios must be one or more [[scenarios]] tables")
    out = []
    cycles: Dict[Optional[str], object] = {}
    for k, s in enumerate(items, 1):
        w = f"{where}: scenario {k}"
        check_keys(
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
        name = check_str(f"{w}: name", s["name"]) if "name" in s else f"scenario{k}"
        c = s.get("cycle", "wltc")
        c = None if check_str(f"{w}: cycle", c).lower() == "wltc" else resolve_file(base, c)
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
                window = parse_window(check_str(f"{w}: window", win))
            except UsageError as e:
                raise StudyError(
                    f"{w}: window {win!r}: expected T0:T1 in seconds ({e})".replace("--window ", "")
                ) from None
            if window[1] > cycle.t_end + 1e-9:
                raise StudyError(f"{w}: window {win!r} ends after the end of the cycle ({cycle.t_end:g} s)")
        start, cp = _start(w, s, window, cycle)
        preset, pp = None, s.get("plant_params")
        if pp is not None:
            pp = check_str(f"{w}: plant_params", pp)
            given = resolve_file(base, pp)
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
            d = check_number(f"{w}: extra_cmd_delay_s", d)
            suffix = (f"+{d * 1000:g}ms" if len(delays) > 1 else "") + (f"-{m}" if len(masters) > 1 else "")
            out.append(Scenario(name + suffix, c, cycle, window, pp, preset, d, m, start, cp, cparams, cpresets))
    return out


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
    check_keys(
        where,
        doc,
        ("name", "description", "plant", "controllers", "engine", "scenarios", "samples", "summary")
        + tuple(extra_keys),
    )
    base = p.resolve().parent
    for k in ("name", "description"):
        if k in doc:
            check_str(f"{where}: {k}", doc[k])
    try:
        plant = (
            check_fmu(f"{where}: plant", base, doc["plant"], "plant")
            if "plant" in doc
            else os.path.abspath(find_fmu("plant"))
        )
        ctrls = doc.get("controllers", ["baseline", "coordinated"])
        if not isinstance(ctrls, list) or not ctrls:
            raise StudyError(
                f"{where}: controllers must be a list of FMU files or shipped names (baseline, coordinated)"
            )
        controllers = [
            check_fmu(f"{where}: controllers", base, check_str(f"{where}: controllers", c), "controller") for c in ctrls
        ]
        plant_md = model_description(plant, "plant")
        ctrl_mds = [model_description(c, "controller") for c in controllers]
        check_roles(plant, plant_md, controllers, ctrl_mds)
    except FmuError as e:
        raise StudyError(f"{where}: {e}") from None
    except UsageError as e:
        raise StudyError(f"{where}: {str(e).splitlines()[0]}") from None
    scenarios = parse_scenarios(where, base, doc.get("scenarios"), plant_md, ctrl_mds)
    method, columns, samples = parse_samples(where, doc.get("samples"), plant_md, ctrl_mds)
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
        plant_sha256=sha256_of(plant),
        controllers=controllers,
        controller_sha256=[sha256_of(c) for c in controllers],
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
        return check_value(f"{w}: {how}: {v.name}", v, y)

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
        delay = check_variable(w, plant_md, "t_cmd_delay", "plant")
        base_delay = float(plant_values.get("t_cmd_delay", delay.start))
        plant_values["t_cmd_delay"] = check_value(
            f"{w}: t_cmd_delay {base_delay:g} s + extra_cmd_delay_s", delay, base_delay + sc.extra_cmd_delay_s
        )
    # the scenario's own values (no sample, no candidate): a checkpoint's prefix runs with them
    base_plant = dict(base)
    if "t_cmd_delay" in plant_values and sc.extra_cmd_delay_s:
        base_plant["t_cmd_delay"] = check_value(
            f"{w}: t_cmd_delay + extra_cmd_delay_s",
            pvars["t_cmd_delay"],
            float(base.get("t_cmd_delay", pvars["t_cmd_delay"].start)) + sc.extra_cmd_delay_s,
        )
    for ci, md in enumerate(ctrl_mds):
        # the scenario's profile, then the copies of the plant's values, then the sampled values
        profile = dict(sc.controller_presets[ci].values) if sc.controller_presets else {}
        cv = dict(profile)
        for nm, v in vehicle.controller_values(plant_values if study.link_copies else base, plant_md, md).items():
            cv[nm] = check_value(f"{w}: {study.labels[ci]}'s {nm} (the copy of the plant's value)", cvars[ci][nm], v)
        cv.update(ctrl_set[ci])
        for nm, v in (extra or {}).items():
            cv[nm] = check_value(f"{w}: controller.{nm} of {study.labels[ci]}", cvars[ci][nm], v)
        t = Task(len(into), ci, si, ki, plant_values, cv)
        if sc.replay:
            base_ctrl = dict(profile)
            base_ctrl.update(
                {
                    nm: check_value(f"{w}: {study.labels[ci]}'s {nm}", cvars[ci][nm], v)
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
            f"{where}: engine native: no dht-master binary (cargo build --release -p master); "
            f"looked at {native.where_looked()}"
        )
    if e == "auto":
        if binary is None:
            return (
                "fmpy",
                None,
                (
                    "engine auto: no dht-master binary found, the study runs on FMPy "
                    "(cargo build --release -p master for the native engine)"
                ),
            )
        return "native", binary, ""
    return e, binary, ""
