"""Where the Python harness's time per step goes.

Runs, interleaved and on the real FMUs (DhtPlant + a controller), over the same steps:

* floor   - fmpy_floor.floor_run: the same calls on two DhtPassthrough instances;
* calls   - the harness's step loop (``master.step_loop``) on its own exchange plan without a
            recorder: its FMI calls (same functions, batches, vector lengths) on the row buffer,
            v_target = 0, no recording: the FMPy floor with the real models' compute in it;
* harness - ``dht_harness.master.simulate`` (elapsed_s / elapsed_cpu_s of its stepping loop;
            its loop is copy-free: the batches read and write one row buffer, recorded with
            one copy per step).

harness - calls is the harness's own work per step (the row copy into the recording);
calls - floor is the real models' compute seen from Python. Each is timed by the wall clock
and by the thread's CPU clock (``time.thread_time``).

    .venv/bin/python python-harness/benchmarks/harness_breakdown.py --dist dist --reps 3
"""

from __future__ import annotations

import json
import os
import statistics
import sys

from dht_harness.cycle import load_wltc
from dht_harness.master import STEP_S, communication_points, connect_by_name, plan_exchange, simulate, step_loop

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fmpy_floor import benchmark_parser, call_pattern, floor_run, slave_pair  # noqa: E402


def calls_only(plant_path, ctrl_path, cycle, n, h=STEP_S):
    """(wall s, thread CPU s) of the harness's step loop on the real FMUs without a recorder: the
    harness's batches on its row buffer (``master.plan_exchange``), v_target = 0."""
    with slave_pair(plant_path, ctrl_path) as (plant, ctrl):
        conns, _ = connect_by_name(plant, ctrl)
        ex = plan_exchange(plant, ctrl, conns)
        plant.initialize(0.0, n * h, {})
        ctrl.initialize(0.0, n * h, {})
        return step_loop(plant, ctrl, ex, communication_points(0.0, h, n), [0.0] * n, h)


def main(argv=None) -> int:
    a = benchmark_parser(__doc__.split("\n\n")[0], reps=3).parse_args(argv)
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
