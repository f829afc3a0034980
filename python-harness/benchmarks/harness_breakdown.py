"""Where the Python harness's time per step goes.

Runs, interleaved and on the real FMUs (DhtPlant + a controller), over the same steps:

* floor   - fmpy_floor.floor_run: the same calls on two DhtPassthrough instances;
* calls   - only the harness's FMI calls (same functions, batches, vector lengths), no copies,
            no recording: the FMPy floor with the real models' compute in it;
* harness - ``dht_harness.master.simulate`` (elapsed_s / elapsed_cpu_s of its stepping loop;
            its loop is copy-free: the batches read and write one row buffer, recorded with
            one copy per step).

harness - calls is the harness's own work per step (the row copy, v_target, the loop);
calls - floor is the real models' compute seen from Python. Each is timed by the wall clock
and by the thread's CPU clock (``time.thread_time``).

    .venv/bin/python python-harness/benchmarks/harness_breakdown.py --dist dist --reps 3
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys

import numpy as np

from dht_harness.cycle import load_wltc
from dht_harness.master import STEP_S, TYPES, Slave, connect_by_name, simulate

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fmpy_floor import call_pattern, floor_run, timed_call_loop  # noqa: E402


def _setup(plant_path, ctrl_path, t_stop):
    plant = Slave(plant_path, "plant")
    ctrl = Slave(ctrl_path, "controller")
    conns, _ = connect_by_name(plant, ctrl)
    plant.initialize(0.0, t_stop, {})
    ctrl.initialize(0.0, t_stop, {})
    return plant, ctrl, conns


def _times(n, h):
    tl, acc = [], 0.0
    for _ in range(n):
        tl.append(acc)
        acc += h
    return tl, np.round(np.arange(n) * h, 9)


def calls_only(plant_path, ctrl_path, cycle, n, h=STEP_S):
    plant, ctrl, conns = _setup(plant_path, ctrl_path, n * h)
    try:
        p_out = plant.by_type(plant.names("output"))
        c_in = ctrl.by_type([c.name for c in conns if c.target == "controller"])
        c_out = ctrl.by_type(ctrl.names("output"))
        p_in = plant.by_type([c.name for c in conns if c.target == "plant"])
        mk = lambda s, names, kind: [
            (
                (s.f_get if kind == "get" else s.f_set)[t],
                s.batch(t, names[t]).vr,  # noqa: E731
                len(names[t]),
                s.batch(t, names[t]).buf,
            )
            for t in TYPES
            if names[t]
        ]
        p_gets, c_sets = mk(plant, p_out, "get"), mk(ctrl, c_in, "set")
        c_gets, p_sets = mk(ctrl, c_out, "get"), mk(plant, p_in, "set")
        tl, _ = _times(n, h)
        return timed_call_loop(plant, ctrl, p_gets, c_sets, c_gets, p_sets, tl, h)
    finally:
        ctrl.free()
        plant.free()


def main(argv=None) -> int:
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--dist", default=os.path.join(root, "dist"))
    p.add_argument("--controller", default="DhtCoordinatedController.fmu")
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--steps", type=int, default=None, help="default: the whole WLTC (180000)")
    a = p.parse_args(argv)
    plant, ctrl = os.path.join(a.dist, "DhtPlant.fmu"), os.path.join(a.dist, a.controller)
    cyc = load_wltc()
    n = a.steps or int(round(cyc.t_end / STEP_S))
    res = {"floor": [], "calls": [], "harness": []}
    cpu = {"floor": [], "calls": [], "harness": []}
    pattern = call_pattern(plant, ctrl)
    pt = os.path.join(a.dist, "DhtPassthrough.fmu")
    kinds = ["floor", "calls", "harness"]
    for r in range(a.reps):
        for what in kinds[r % 3 :] + kinds[: r % 3]:
            if what == "floor":
                wall, c = floor_run(pt, pattern, n)
            elif what == "calls":
                wall, c = calls_only(plant, ctrl, cyc, n)
            else:
                hr = simulate(plant, ctrl, cyc.v_target, n * STEP_S)
                wall, c = hr.elapsed_s, hr.elapsed_cpu_s
            res[what].append(wall)
            cpu[what].append(c)
        print(
            f"  rep {r + 1}/{a.reps}: "
            + ", ".join(f"{k} {v[-1]:.3f} s (CPU {cpu[k][-1]:.3f} s)" for k, v in res.items()),
            file=sys.stderr,
        )
    out = {k + "_median_s": statistics.median(v) for k, v in res.items()}
    out.update({k + "_cpu_median_s": statistics.median(v) for k, v in cpu.items()})
    out.update(
        {k + "_over_floor": statistics.median(v) / out["floor_median_s"] for k, v in res.items() if k != "floor"}
    )
    out.update(
        {
            k + "_cpu_over_floor": statistics.median(v) / out["floor_cpu_median_s"]
            for k, v in cpu.items()
            if k != "floor"
        }
    )
    out.update({"steps": n, "reps": a.reps, "runs_s": res, "runs_cpu_s": cpu})
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
