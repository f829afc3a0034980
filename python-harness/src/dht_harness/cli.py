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
import logging
import math
import os
import signal
import sys
import time
from typing import List, Optional, Sequence

from . import __version__
from .calibrate.commands import cmd_calibrate, cmd_front
from .cycle import CycleError
from .fmus import ENV_FMU_DIR, FMU_FILES
from .master import FmuError
from .native import TIMEOUT_DEFAULT_S
from .options import (
    COMFORT_JERK_DEFAULT_MPS3,
    LOG_CATEGORIES_DEFAULT,
    OUTPUT_INTERVAL_DEFAULT_S,
    PLOT_SETS,
    STEP_DEFAULT_S,
    UsageError,
)
from .report.commands import cmd_report
from .run.commands import cmd_compare, cmd_params, cmd_run, cmd_ssp
from .study.commands import cmd_study


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C (results not complete are not left behind)."""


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
