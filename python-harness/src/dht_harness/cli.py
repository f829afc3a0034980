"""Command line: dht-harness run | compare | ssp."""
from __future__ import annotations

import argparse
import logging
import os
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from . import __version__

log = logging.getLogger("dht_harness")

PLANT = "dist/DhtPlant.fmu"
COORDINATED = "dist/DhtCoordinatedController.fmu"
BASELINE = "dist/DhtBaselineController.fmu"
SSP = "dist/DhtSystem.ssp"


class UsageError(Exception):
    pass


def repo_root() -> Optional[Path]:
    """The checkout this package lives in (a folder holding Cargo.toml and data/), if any."""
    for p in Path(__file__).resolve().parents:
        if (p / "Cargo.toml").is_file() and (p / "data").is_dir():
            return p
    return None


def default_path(rel: str) -> str:
    """rel under the current directory if it exists there, else under the repository root."""
    if os.path.exists(rel):
        return rel
    root = repo_root()
    if root is not None and (root / rel).exists():
        return str(root / rel)
    return rel


def parse_params(items: Optional[Sequence[str]]) -> Dict[str, object]:
    out: Dict[str, object] = {}
    for item in items or []:
        if "=" not in item:
            raise UsageError(f"parameter override {item!r} is not NAME=VALUE")
        k, v = item.split("=", 1)
        k, v = k.strip(), v.strip()
        if v.lower() in ("true", "false"):
            out[k] = v.lower() == "true"
        else:
            try:
                out[k] = int(v) if v.lstrip("+-").isdigit() else float(v)
            except ValueError:
                raise UsageError(f"parameter override {item!r}: {v!r} is not a number or true/false") from None
    return out


def parse_window(text: Optional[str]) -> Optional[Tuple[float, float]]:
    if text is None:
        return None
    parts = text.replace(",", ":").split(":")
    try:
        a, b = (float(p) for p in parts)
    except ValueError:
        raise UsageError(f"--window {text!r}: expected T_START:T_STOP in seconds, e.g. 590:620") from None
    if not (0 <= a < b):
        raise UsageError(f"--window {text!r}: need 0 <= T_START < T_STOP")
    return a, b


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


class PlantStart:
    """The plant's start values of a run: the preset of --plant-params, then the --plant-param overrides."""

    def __init__(self, args, plant):
        from . import ssv
        self.overrides = parse_params(getattr(args, "plant_param", None))
        file_or_name = getattr(args, "plant_params", None)
        self.preset = ssv.load(file_or_name, plant) if file_or_name else None
        self.values = dict(self.preset.values) if self.preset else {}
        self.values.update(self.overrides)       # explicit overrides win over the preset

    def record(self, m, args):
        """Record the preset (file, SHA-256, values) and the overrides in a metrics document."""
        m["plant_preset"] = self.preset.record() if self.preset else None
        m["plant_param_overrides"] = dict(self.overrides)
        m["controller_param_overrides"] = parse_params(args.controller_param)


def _simulate(plant, controller, cycle, t_stop, args, label, plant_values):
    from .master import simulate
    prog = Progress(label, enabled=not args.quiet)
    return simulate(plant, controller, cycle.v_target, t_stop,
                    plant_params=plant_values,
                    controller_params=parse_params(args.controller_param),
                    progress=prog, debug_logging=args.fmu_debug, jacobi=args.jacobi)


def plot_params(res):
    """p_max and gear ratios from the plant's parameters (defaults where absent)."""
    ps = res.plant_start
    num = lambda k, d: float(ps[k]) if isinstance(ps.get(k), (int, float)) else d  # noqa: E731
    return num("p_clutch_max", 1.2e6), {1: num("i_g1", 1.553), 2: num("i_g2", 0.873)}


def _run_one(plant, controller, cycle, window, args, name=None, start=None):
    """Simulate, evaluate, write CSV and plots for one controller; returns (result, metrics, jerk)."""
    from . import metrics, plots, report
    name = name or Path(controller).stem
    from .master import STEP_S
    start = start if start is not None else PlantStart(args, plant)
    # a window is simulated from 0 (the plant starts at rest) one step beyond its end, so that the
    # record includes t = T1, and cropped
    t_stop = window[1] + STEP_S if window else cycle.t_end
    res = _simulate(plant, controller, cycle, t_stop, args, name, start.values)
    m = metrics.evaluate(res.data, res.h, res.road_load, cycle.time_s, cycle.speed_kmh, window=window)
    m["controller"] = res.controller_path
    m["plant"] = res.plant_path
    m["road_load_source"] = res.road_load_source
    start.record(m, args)
    m["wall_time_s"] = {"setup": res.setup_s, "stepping": res.elapsed_s, "steps": int(len(res.data))}
    jerk = metrics.jerk(res.data["v_veh"], res.h)
    data, jj = res.data, jerk
    if window:
        sel = (data["time"] >= window[0] - 1e-9) & (data["time"] <= window[1] + 1e-9)
        data, jj = data[sel], jerk[sel]
    out = Path(args.out)
    if not args.no_csv:
        report.write_csv(data, str(out / f"{name}.csv"))
    if not args.no_plots:
        p_max, ratios = plot_params(res)
        pdir = out / "plots"
        for em in m["events"]:
            plots.event_figure(res.data, jerk, em, name,
                               str(pdir / f"{name}_event{em['index'] + 1:02d}_{em['t_start']:.0f}s.png"), p_max, ratios)
        plots.overview_figure(data, m["events"], name, str(pdir / f"{name}_overview.png"))
    return res, m, jerk


def cmd_run(args) -> int:
    from . import report
    from .cycle import load_cycle
    start = PlantStart(args, args.plant)      # a bad parameter file stops here, before any run
    cycle = load_cycle(args.cycle)
    window = parse_window(args.window)
    res, m, _ = _run_one(args.plant, args.controller, cycle, window, args, args.name, start)
    m["cycle"] = {"name": cycle.name, "source": cycle.source}
    name = args.name or Path(args.controller).stem
    report.write_json(m, str(Path(args.out) / f"{name}.metrics.json"))
    print(report.format_run_summary(name, m, res.elapsed_s))
    if m["paper_event"]:
        pe = m["paper_event"]
        print(f"  event nearest 606.85 s: start {pe['t_start']:.2f} s, switch {pe['switch_time_s']:.2f} s, "
              f"jerk [{pe['jerk_min']:.2f}, {pe['jerk_max']:.2f}] m/s^3, slip work {pe['slip_work_J']:.1f} J, "
              f"max accel {pe['max_accel']:.2f} m/s^2")
    print(f"  results in {Path(args.out).resolve()}")
    return 0


def cmd_compare(args) -> int:
    from . import plots, report
    from .cycle import load_cycle
    start = PlantStart(args, args.plant)      # a bad parameter file stops here, before any run
    cycle = load_cycle(args.cycle)
    window = parse_window(args.window)
    runs = {}
    for kind, path in (("baseline", args.baseline), ("coordinated", args.coordinated)):
        runs[kind] = _run_one(args.plant, path, cycle, window, args, start=start)
    names = {k: Path(p).stem for k, p in (("baseline", args.baseline), ("coordinated", args.coordinated))}
    pb, pc = runs["baseline"][1]["paper_event"], runs["coordinated"][1]["paper_event"]
    doc = {
        "cycle": {"name": cycle.name, "source": cycle.source, "window_s": list(window) if window else None},
        "plant_preset": start.preset.record() if start.preset else None,
        "runs": {names[k]: runs[k][1] for k in runs},
        "paper_event_comparison": {"baseline": pb, "coordinated": pc, **report.comparison(pb, pc)},
    }
    out = Path(args.out)
    report.write_json(doc, str(out / "metrics.json"))
    if not args.no_plots and pb and pc:
        p_max, ratios = plot_params(runs["coordinated"][0])
        plots.comparison_figure([(names["baseline"], runs["baseline"][0].data, runs["baseline"][2], pb),
                                 (names["coordinated"], runs["coordinated"][0].data, runs["coordinated"][2], pc)],
                                str(out / "plots" / "paper_event_comparison.png"), p_max, ratios)
    print()
    for k in ("baseline", "coordinated"):
        print(report.format_run_summary(names[k], runs[k][1], runs[k][0].elapsed_s))
    print()
    print(report.format_table(pb, pc, title="Paper's E-to-H event (WLTC class 3b, nearest 606.85 s)"))
    print(f"\nresults in {out.resolve()} (CSV per controller, metrics.json, plots/)")
    return 0


def cmd_ssp(args) -> int:
    from . import ssp, ssv
    preset = ssv.load(args.plant_params, args.plant) if args.plant_params else None
    path = ssp.write_ssp(args.plant, args.controller, args.out, plant_preset=preset)
    print(f"wrote {path}" + (f" (plant parameters bound to {ssp.preset_resource(preset)})" if preset else ""))
    if args.check:
        from .cycle import load_cycle
        cycle = load_cycle(None)
        t0 = time.perf_counter()
        res = ssp.simulate(path, cycle.v_target, args.check)
        print(f"fmpy.ssp.simulate_ssp ran 0..{args.check:g} s in {time.perf_counter() - t0:.1f} s "
              f"({len(res)} rows, {len(res.dtype.names)} columns"
              + (", the parameter binding passed as its parameter_set)" if preset else ")"))
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="dht-harness",
        description="Co-simulate DhtPlant.fmu with a DHT controller FMU over WLTC class 3b through FMPy, "
                    "evaluate the E-to-H mode switches (jerk, slip work, switch time) and compare with the paper.",
        epilog="Examples:\n"
               "  dht-harness compare                      both controllers, whole cycle, table + plots\n"
               "  dht-harness run --window 590:620         coordinated controller, record 590..620 s\n"
               "  dht-harness run --controller dist/DhtBaselineController.fmu\n"
               "  dht-harness compare --plant-params ideal  both controllers on the idealised plant\n"
               "  dht-harness ssp --check 620              write dist/DhtSystem.ssp and run it with FMPy",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    p.add_argument("--debug", action="store_true", help="show tracebacks and debug log messages")
    p.add_argument("-v", "--verbose", action="count", default=0, help="more log output (FMU messages at -v)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress line")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    def common(sp, controller=True):
        sp.add_argument("--plant", default=default_path(PLANT), help="plant FMU (default: %(default)s)")
        if controller:
            sp.add_argument("--controller", default=default_path(COORDINATED),
                            help="controller FMU (default: %(default)s)")

    def plant_params_opt(sp):
        sp.add_argument("--plant-params", metavar="FILE_OR_NAME",
                        help="SSP 1.0 parameter-value file (.ssv) whose values are set as plant start values "
                             "before initialization, or the name of a preset shipped with the harness "
                             "(ideal, realistic); checked against the plant's modelDescription first")

    def sim_opts(sp, default_out="results"):
        sp.add_argument("--cycle", metavar="CSV", help="own speed trace (columns time_s, speed_kmh) "
                        "instead of the WLTC class 3b trace shipped with the project")
        sp.add_argument("--window", metavar="T0:T1", help="record only T0..T1 s (the run starts at t = 0 "
                        "with the plant at rest and is cropped afterwards)")
        sp.add_argument("--out", default=default_out, help="output folder (default: %(default)s)")
        plant_params_opt(sp)
        sp.add_argument("--plant-param", action="append", metavar="NAME=VALUE",
                        help="plant start value set before initialization (repeatable; wins over --plant-params)")
        sp.add_argument("--controller-param", action="append", metavar="NAME=VALUE",
                        help="controller start value set before initialization (repeatable)")
        sp.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
        sp.add_argument("--no-csv", action="store_true", help="skip the CSV of the recording")
        sp.add_argument("--fmu-debug", action="store_true", help="instantiate the FMUs with loggingOn")
        sp.add_argument("--jacobi", action="store_true",
                        help="exchange values Jacobi-style like fmpy.ssp.simulate_ssp (the plant gets the "
                             "commands one step late) instead of controller-then-plant")

    r = sub.add_parser("run", help="co-simulate one controller", description="Co-simulate the plant with one "
                       "controller FMU; write <out>/<name>.csv, <name>.metrics.json and plots.")
    common(r)
    sim_opts(r)
    r.add_argument("--name", help="name of the outputs (default: the controller file's stem)")
    r.set_defaults(func=cmd_run)

    c = sub.add_parser("compare", help="both controllers over the whole cycle, table vs the paper",
                       description="Run the baseline and the coordinated controller, write <out>/<name>.csv, "
                                   "<out>/metrics.json, <out>/plots/*.png and print the comparison table.")
    common(c, controller=False)
    c.add_argument("--coordinated", default=default_path(COORDINATED), help="default: %(default)s")
    c.add_argument("--baseline", default=default_path(BASELINE), help="default: %(default)s")
    sim_opts(c)
    c.set_defaults(func=cmd_compare)

    s = sub.add_parser("ssp", help="write the SSP system (plant + controller)",
                       description="Write an SSP 1.0 archive wiring the plant and a controller by name, with a "
                                   "top-level input v_target, runnable by fmpy.ssp.simulate_ssp.")
    common(s)
    s.add_argument("--out", default=default_path("dist") + "/DhtSystem.ssp", help="default: %(default)s")
    s.add_argument("--check", type=float, metavar="T_STOP", help="then run it with FMPy from 0 to T_STOP s")
    plant_params_opt(s)
    s.set_defaults(func=cmd_ssp)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    level = logging.DEBUG if args.debug or args.verbose >= 2 else logging.INFO if args.verbose == 1 else logging.WARNING
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    if args.command is None:
        parser.print_help()
        return 2
    from .cycle import CycleError
    from .master import FmuError
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print("\ndht-harness: interrupted", file=sys.stderr)
        return 130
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


if __name__ == "__main__":
    sys.exit(main())
