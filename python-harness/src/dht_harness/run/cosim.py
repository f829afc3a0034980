"""One co-simulation of a run: simulated through FMPy, evaluated, and its CSV, figures and FMU log written."""

from __future__ import annotations

import os
import re
import sys
import time
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

from .. import metrics, provenance
from ..master import simulate
from ..options import LOG_LINES_KEPT
from ..report import outputs as report, plots
from .setup import Setup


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


def plot_params(res):
    """p_max and gear ratios from the plant's parameters (defaults where absent)."""
    ps = res.plant_start
    num = lambda k, d: float(ps[k]) if isinstance(ps.get(k), (int, float)) else d  # noqa: E731
    return num("p_clutch_max", 1.2e6), {1: num("i_g1", 1.553), 2: num("i_g2", 0.873)}


def paper_reference_of(setup: Setup, model: str):

    return plots.paper_reference(model) if setup.wltc else None


def focus_event(setup: Setup, m) -> Optional[dict]:
    """The event a report figure shows: the paper's on WLTC class 3b, else the one with the largest max |jerk|."""
    if m.get("paper_event"):
        return m["paper_event"]
    evs = [e for e in m["events"] if e.get("max_abs_jerk") is not None]
    return max(evs, key=lambda e: e["max_abs_jerk"]) if evs else (m["events"][0] if m["events"] else None)


def run_provenance(setup: Setup, i: int):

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

    Figures: the overview, with event_figure the one of the report's event (:func:`focus_event`),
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
    m["provenance"] = run_provenance(setup, i)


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
    p_max, ratios = plot_params(res)
    ext = setup.plot_format
    ref = paper_reference_of(setup, model)
    focus = focus_event(setup, m)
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
