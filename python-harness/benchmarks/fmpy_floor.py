"""FMPy floor benchmark: the whole WLTC class 3b through the Python harness against the
cheapest loop FMPy allows for the same call pattern.

* harness: ``dht_harness.master.simulate`` of DhtPlant.fmu + a controller FMU over the whole
  cycle (180,000 steps of 10 ms); its ``elapsed_s`` (the stepping loop, recording included) and
  ``elapsed_cpu_s`` (the same loop in CPU time of the thread).
* floor: two DhtPassthrough.fmu instances stepped by the harness's own step loop
  (``dht_harness.master.step_loop``) without a recorder, making per step exactly the FMI calls
  the harness makes (the same functions, the same number of fmi2Get/fmi2Set calls per FMU and
  type, the same vector lengths, two fmi2DoStep), through the same raw ctypes functions of FMPy's
  FMU2Slave, into ctypes arrays allocated once, checking every status; nothing else (no copies
  between the FMUs, no recording; v_target, 0, is stored into a one-value row). The vector
  lengths come from the real FMUs' model descriptions with the harness's own exchange plan
  (``master.plan_exchange``), and the value references of the pass-through are repeated to
  reach them.

The two are interleaved in one process (harness, floor, harness, floor, ...; the order
alternates) and the median of N repetitions is reported, by the wall clock and by the
thread's CPU clock (``time.thread_time``, which does not count the time spent waiting for a
core on a loaded machine). Prints a JSON document on stdout.

    .venv/bin/python python-harness/benchmarks/fmpy_floor.py --dist dist --reps 5
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import statistics
import sys
from contextlib import contextmanager
from itertools import cycle as _cycle, islice

from dht_harness.cycle import load_wltc
from dht_harness.master import (
    STEP_S,
    Exchange,
    Slave,
    communication_points,
    connect_by_name,
    plan_exchange,
    simulate,
    step_loop,
)

# value references of DhtPassthrough (tests/passthrough-fmu/src/lib.rs)
PT_OUT = {"Real": [20, 21, 22, 23, 26, 27], "Integer": [24, 28], "Boolean": [25]}
PT_IN = {"Real": [10, 11, 12], "Integer": [13], "Boolean": [14]}
_CT = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int}
DEFAULT_DIST = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "dist")


def benchmark_parser(description: str, reps: int) -> argparse.ArgumentParser:
    """The command line the benchmarks share: --dist, --controller, --reps (default reps) and --steps."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--dist", default=DEFAULT_DIST, help="folder of the .fmu files (default: %(default)s)")
    p.add_argument("--controller", default="DhtCoordinatedController.fmu", help="controller FMU in --dist")
    p.add_argument("--reps", type=int, default=reps, help="repetitions of each (default: %(default)s)")
    p.add_argument("--steps", type=int, default=None, help="steps per run (default: the whole WLTC, 180000)")
    return p


@contextmanager
def slave_pair(plant_path: str, controller_path: str):
    """The two FMUs instantiated as the roles plant and controller, freed (controller first) on leaving."""
    plant = Slave(plant_path, "plant")
    ctrl = Slave(controller_path, "controller")
    try:
        yield plant, ctrl
    finally:
        ctrl.free()
        plant.free()


def call_pattern(plant_path: str, controller_path: str) -> dict:
    """Vector lengths per step of the harness: {direction: {type: n}} (empty types are not called)."""
    with slave_pair(plant_path, controller_path) as (plant, ctrl):
        conns, _ = connect_by_name(plant, ctrl)
        return plan_exchange(plant, ctrl, conns).pattern


def _batch(slave: Slave, kind: str, typ: str, n: int):
    src = PT_OUT if kind == "get" else PT_IN
    vr = (ctypes.c_uint * n)(*islice(_cycle(src[typ]), n))
    buf = (_CT[typ] * n)()
    f = slave.f_get[typ] if kind == "get" else slave.f_set[typ]
    return f, vr, n, buf


def floor_run(passthrough: str, pattern: dict, n_steps: int, h: float = STEP_S):
    """(wall s, thread CPU s) of the harness's step loop (``master.step_loop``, without a recorder)
    over n_steps with the harness's call pattern on two pass-through FMUs: each batch has its own
    buffer, so nothing passes between the FMUs but v_target's store into the row."""
    with slave_pair(passthrough, passthrough) as (a, b):
        a.initialize(0.0, n_steps * h, {})
        b.initialize(0.0, n_steps * h, {})
        ex = Exchange(
            p_gets=[_batch(a, "get", t, n) for t, n in pattern["plant_get"].items()],
            c_sets=[_batch(b, "set", t, n) for t, n in pattern["controller_set"].items()],
            c_gets=[_batch(b, "get", t, n) for t, n in pattern["controller_get"].items()],
            p_sets=[_batch(a, "set", t, n) for t, n in pattern["plant_set"].items()],
            row=(ctypes.c_double * 1)(),
        )
        return step_loop(a, b, ex, communication_points(0.0, h, n_steps), [0.0] * n_steps, h)


def main(argv=None) -> int:
    args = benchmark_parser(__doc__.split("\n\n")[0], reps=5).parse_args(argv)
    plant = os.path.join(args.dist, "DhtPlant.fmu")
    ctrl = os.path.join(args.dist, args.controller)
    pt = os.path.join(args.dist, "DhtPassthrough.fmu")
    for f in (plant, ctrl, pt):
        if not os.path.isfile(f):
            print(
                f"fmpy_floor: {f} not found (cargo run --release -p packaging -- --include-test-fmus)", file=sys.stderr
            )
            return 2
    cyc = load_wltc()
    t_stop = cyc.t_end if args.steps is None else args.steps * STEP_S
    n_steps = int(round(t_stop / STEP_S))
    pattern = call_pattern(plant, ctrl)
    harness, floor, harness_cpu, floor_cpu = [], [], [], []
    for r in range(args.reps):
        order = ("harness", "floor") if r % 2 == 0 else ("floor", "harness")
        for what in order:
            if what == "harness":
                res = simulate(plant, ctrl, cyc.v_target, t_stop)
                harness.append(res.elapsed_s)
                harness_cpu.append(res.elapsed_cpu_s)
            else:
                wall, cpu = floor_run(pt, pattern, n_steps)
                floor.append(wall)
                floor_cpu.append(cpu)
        print(
            f"  rep {r + 1}/{args.reps}: harness {harness[-1]:.3f} s (CPU {harness_cpu[-1]:.3f} s), "
            f"floor {floor[-1]:.3f} s (CPU {floor_cpu[-1]:.3f} s)",
            file=sys.stderr,
        )
    calls = sum(len(v) for v in pattern.values()) + 2
    out = {
        "steps": n_steps,
        "reps": args.reps,
        "call_pattern": pattern,
        "calls_per_step": calls,
        "harness_s": harness,
        "floor_s": floor,
        "harness_median_s": statistics.median(harness),
        "floor_median_s": statistics.median(floor),
        "ratio": statistics.median(harness) / statistics.median(floor),
        "harness_cpu_s": harness_cpu,
        "floor_cpu_s": floor_cpu,
        "harness_cpu_median_s": statistics.median(harness_cpu),
        "floor_cpu_median_s": statistics.median(floor_cpu),
        "ratio_cpu": statistics.median(harness_cpu) / statistics.median(floor_cpu),
        "python": sys.version.split()[0],
    }
    try:
        import fmpy

        out["fmpy"] = fmpy.__version__
    except Exception:
        pass
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
