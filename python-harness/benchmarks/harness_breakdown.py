"""Where the Python harness's time per step goes, and what a copy-free loop would reach.

Runs, interleaved and on the real FMUs (DhtPlant + a controller), over the same steps:

* floor   - fmpy_floor.floor_run: the same calls on two DhtPassthrough instances;
* calls   - only the harness's FMI calls (same functions, batches, vector lengths), no copies,
            no recording: the FMPy floor with the real models' compute in it;
* harness - ``dht_harness.master.simulate`` (elapsed_s of its stepping loop);
* shared  - a prototype of a copy-free loop: the batches are ordered so that every connected
            signal sits in a buffer the receiving FMU reads directly (plant outputs fill the
            controller's input array behind v_target, controller outputs fill the plant's input
            array), Reals and Integers of both FMUs share one row buffer each, and a row is
            recorded with two NumPy slice assignments. Its record is compared with the
            harness's (bit for bit).

    .venv/bin/python python-harness/benchmarks/harness_breakdown.py --dist dist --reps 3
"""
from __future__ import annotations

import argparse
import ctypes
import json
import os
import statistics
import sys
import time

import numpy as np

from dht_harness.cycle import load_wltc
from dht_harness.master import STEP_S, TYPES, V_TARGET, Slave, connect_by_name, simulate

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fmpy_floor import call_pattern, floor_run  # noqa: E402

_CT = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int}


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
        mk = lambda s, names, kind: [((s.f_get if kind == "get" else s.f_set)[t], s.batch(t, names[t]).vr,  # noqa: E731
                                      len(names[t]), s.batch(t, names[t]).buf) for t in TYPES if names[t]]
        p_gets, c_sets = mk(plant, p_out, "get"), mk(ctrl, c_in, "set")
        c_gets, p_sets = mk(ctrl, c_out, "get"), mk(plant, p_in, "set")
        pc, cc = plant.fmu.component, ctrl.fmu.component
        ps, cs = plant.f_doStep, ctrl.f_doStep
        tl, _ = _times(n, h)
        t0 = time.perf_counter()
        for tk in tl:
            for f, vr, m, buf in p_gets:
                if f(pc, vr, m, buf):
                    plant.fail("get", 3)
            for f, vr, m, buf in c_sets:
                if f(cc, vr, m, buf):
                    ctrl.fail("set", 3)
            if cs(cc, tk, h, 1):
                ctrl.fail("doStep", 3)
            for f, vr, m, buf in c_gets:
                if f(cc, vr, m, buf):
                    ctrl.fail("get", 3)
            for f, vr, m, buf in p_sets:
                if f(pc, vr, m, buf):
                    plant.fail("set", 3)
            if ps(pc, tk, h, 1):
                plant.fail("doStep", 3)
        return time.perf_counter() - t0
    finally:
        ctrl.free()
        plant.free()


def shared_buffers(plant_path, ctrl_path, cycle, n, h=STEP_S):
    """Copy-free prototype; returns (seconds, record dict name -> column)."""
    plant, ctrl, conns = _setup(plant_path, ctrl_path, n * h)
    try:
        to_c = [c.name for c in conns if c.target == "controller" and c.name != V_TARGET]
        to_p = [c.name for c in conns if c.target == "plant"]
        p_out = plant.by_type(plant.names("output"))
        c_out = ctrl.by_type(ctrl.names("output"))
        # order: connected signals first, in the receiver's order; then the rest
        def order(names, first):
            return [x for x in first if x in names] + [x for x in names if x not in first]
        po = {t: order(p_out[t], to_c) for t in TYPES}
        co = {t: order(c_out[t], to_p) for t in TYPES}
        # Real row: [v_target | plant outputs | controller outputs]; Integer row: plant Int, plant Bool,
        # controller Int, controller Bool (Booleans as C int)
        nr = 1 + len(po["Real"]) + len(co["Real"])
        ni = sum(len(po[t]) + len(co[t]) for t in ("Integer", "Boolean"))
        rbuf = (ctypes.c_double * nr)()
        ibuf = (ctypes.c_int * max(ni, 1))()
        rb, ib = ctypes.addressof(rbuf), ctypes.addressof(ibuf)

        def view(base, ctype, off, m):
            return (ctype * max(m, 1)).from_address(base + off * ctypes.sizeof(ctype))

        def vrs(s, names):
            return (ctypes.c_uint * max(len(names), 1))(*[s.vars[x].valueReference for x in names])

        calls = []   # (function, component, vr array, n, buffer view, slave)
        pc, cc = plant.fmu.component, ctrl.fmu.component
        # plant gets
        off_r = 1
        calls_pg = [(plant.f_get["Real"], pc, vrs(plant, po["Real"]), len(po["Real"]), view(rb, ctypes.c_double, off_r, len(po["Real"])), plant)]
        off_pi = 0
        calls_pg.append((plant.f_get["Integer"], pc, vrs(plant, po["Integer"]), len(po["Integer"]), view(ib, ctypes.c_int, off_pi, len(po["Integer"])), plant))
        off_pb = off_pi + len(po["Integer"])
        if po["Boolean"]:
            calls_pg.append((plant.f_get["Boolean"], pc, vrs(plant, po["Boolean"]), len(po["Boolean"]), view(ib, ctypes.c_int, off_pb, len(po["Boolean"])), plant))
        off_ci = off_pb + len(po["Boolean"])
        off_cb = off_ci + len(co["Integer"])
        off_cr = 1 + len(po["Real"])
        # controller sets: v_target + connected plant outputs (a prefix of the plant block)
        c_in_r = [V_TARGET] + [x for x in to_c if ctrl.vars[x].type == "Real"]
        c_in_i = [x for x in to_c if ctrl.vars[x].type in ("Integer", "Enumeration")]
        assert po["Real"][:len(c_in_r) - 1] == c_in_r[1:] and po["Integer"][:len(c_in_i)] == c_in_i
        calls_cs = [(ctrl.f_set["Real"], cc, vrs(ctrl, c_in_r), len(c_in_r), view(rb, ctypes.c_double, 0, len(c_in_r)), ctrl),
                    (ctrl.f_set["Integer"], cc, vrs(ctrl, c_in_i), len(c_in_i), view(ib, ctypes.c_int, off_pi, len(c_in_i)), ctrl)]
        calls_cg = [(ctrl.f_get[t], cc, vrs(ctrl, co[t]), len(co[t]),
                     view(rb, ctypes.c_double, off_cr, len(co[t])) if t == "Real" else
                     view(ib, ctypes.c_int, off_ci if t == "Integer" else off_cb, len(co[t])), ctrl)
                    for t in TYPES if co[t]]
        calls_ps = []
        for t in TYPES:
            names = [x for x in to_p if plant.vars[x].type == t or (t == "Integer" and plant.vars[x].type == "Enumeration")]
            if not names:
                continue
            assert co[t][:len(names)] == names
            buf = (view(rb, ctypes.c_double, off_cr, len(names)) if t == "Real" else
                   view(ib, ctypes.c_int, off_ci if t == "Integer" else off_cb, len(names)))
            calls_ps.append((plant.f_set[t], pc, vrs(plant, names), len(names), buf, plant))
        tl, times = _times(n, h)
        vtl = cycle.v_target(times).tolist()
        rec_r = np.empty((n, nr))
        rec_i = np.empty((n, ni), dtype=np.int32)
        rnp = np.ctypeslib.as_array(rbuf)
        inp = np.ctypeslib.as_array(ibuf)[:ni]
        ps, cs = plant.f_doStep, ctrl.f_doStep
        t0 = time.perf_counter()
        for k in range(n):
            tk = tl[k]
            for f, c, vr, m, buf, s in calls_pg:
                if f(c, vr, m, buf):
                    s.fail("get", 3)
            rbuf[0] = vtl[k]
            for f, c, vr, m, buf, s in calls_cs:
                if f(c, vr, m, buf):
                    s.fail("set", 3)
            if cs(cc, tk, h, 1):
                ctrl.fail("doStep", 3)
            for f, c, vr, m, buf, s in calls_cg:
                if f(c, vr, m, buf):
                    s.fail("get", 3)
            for f, c, vr, m, buf, s in calls_ps:
                if f(c, vr, m, buf):
                    s.fail("set", 3)
            if ps(pc, tk, h, 1):
                plant.fail("doStep", 3)
            rec_r[k] = rnp
            rec_i[k] = inp
        el = time.perf_counter() - t0
        cols = {V_TARGET: rec_r[:, 0]}
        for i, x in enumerate(po["Real"]):
            cols[x] = rec_r[:, 1 + i]
        for i, x in enumerate(co["Real"]):
            cols.setdefault(x, rec_r[:, off_cr + i])
        for off, names in ((off_pi, po["Integer"]), (off_pb, po["Boolean"]), (off_ci, co["Integer"]), (off_cb, co["Boolean"])):
            for i, x in enumerate(names):
                cols.setdefault(x, rec_i[:, off + i])
        return el, cols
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
    res = {"floor": [], "calls": [], "harness": [], "shared": []}
    same = None
    pattern = call_pattern(plant, ctrl)
    pt = os.path.join(a.dist, "DhtPassthrough.fmu")
    kinds = ["floor", "calls", "harness", "shared"]
    for r in range(a.reps):
        for what in kinds[r % 4:] + kinds[:r % 4]:
            if what == "floor":
                res["floor"].append(floor_run(pt, pattern, n))
            elif what == "calls":
                res["calls"].append(calls_only(plant, ctrl, cyc, n))
            elif what == "harness":
                hr = simulate(plant, ctrl, cyc.v_target, n * STEP_S)
                res["harness"].append(hr.elapsed_s)
            else:
                el, cols = shared_buffers(plant, ctrl, cyc, n)
                res["shared"].append(el)
                if same is None:
                    ref = simulate(plant, ctrl, cyc.v_target, n * STEP_S).data
                    same = all(np.array_equal(ref[k], v) for k, v in cols.items() if k in ref.dtype.names)
        print(f"  rep {r + 1}/{a.reps}: " + ", ".join(f"{k} {v[-1]:.3f} s" for k, v in res.items()), file=sys.stderr)
    out = {k + "_median_s": statistics.median(v) for k, v in res.items()}
    out.update({k + "_over_floor": statistics.median(v) / out["floor_median_s"] for k, v in res.items() if k != "floor"})
    out.update({"steps": n, "reps": a.reps, "runs_s": res, "shared_record_identical_to_harness": same})
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
