"""Event replay on FMPy: the prefix to the checkpoint run once, its FMU states kept per worker and on disk."""

from __future__ import annotations

import hashlib
import json
import logging
import os
from pathlib import Path
from types import SimpleNamespace
from typing import Dict, Mapping, Optional, Tuple

from .. import metrics, native
from ..master import (
    Input,
    Recorder,
    SimulationOptions,
    Slave,
    connect_by_name,
    plan_exchange,
    record_table,
    resolve_road_load,
    step_loop,
)
from ..options import STEP_DEFAULT_S
from .results import task_row

log = logging.getLogger("dht_harness.study")
#: this worker process's FMPy instances of each (plant, controller) pair and checkpoint states
_FMPY_PAIRS: Dict[Tuple[str, str], object] = {}
_FMPY_STATES: Dict[str, Tuple[bytes, bytes]] = {}
#: the master's input (communication points, recorded times, v_target) of a replay, per (cycle, step,
#: steps): every task of a group has the same
_FMPY_INPUTS: Dict[Tuple[str, float, int], Input] = {}
STATE_FILE_FORMAT = "dht-harness-fmpy-checkpoint-1"


def _state_file_read(path: Path, key: str, plant_sha: str, ctrl_sha: str) -> Optional[Tuple[bytes, bytes]]:
    """The two states of a checkpoint file, None when there is none; a file that does not match (another
    key or FMU, content that differs from its SHA-256) is reported and None returned (recomputed)."""
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return None
    except OSError as e:
        log.warning("checkpoint file %s: %s; recomputed", path, e)
        return None
    head, nl, body = raw.partition(b"\n")
    try:
        h = json.loads(head) if nl else {}
    except ValueError:
        h = {}
    ok = (
        h.get("format") == STATE_FILE_FORMAT
        and h.get("key") == key
        and h.get("plant_sha256") == plant_sha
        and h.get("controller_sha256") == ctrl_sha
        and isinstance(h.get("plant_len"), int)
        and h["plant_len"] <= len(body)
    )
    if ok:
        p, c = body[: h["plant_len"]], body[h["plant_len"] :]
        ok = hashlib.sha256(p).hexdigest() == h.get("plant_state_sha256") and (
            hashlib.sha256(c).hexdigest() == h.get("controller_state_sha256")
        )
    if not ok:
        log.warning("checkpoint file %s: corrupt or written for other FMUs or another checkpoint; recomputed", path)
        return None
    return p, c


def _state_file_write(path: Path, key: str, plant_sha: str, ctrl_sha: str, states: Tuple[bytes, bytes]):
    p, c = states
    head = {
        "format": STATE_FILE_FORMAT,
        "key": key,
        "plant_sha256": plant_sha,
        "controller_sha256": ctrl_sha,
        "plant_len": len(p),
        "plant_state_sha256": hashlib.sha256(p).hexdigest(),
        "controller_state_sha256": hashlib.sha256(c).hexdigest(),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(json.dumps(head).encode() + b"\n" + p + c)
    os.replace(tmp, path)


def _fmpy_pair(spec: Mapping[str, object], plant: str, ctrl: str):
    """(plant Slave, controller Slave, Exchange) kept in this worker process for replays."""

    k = (plant, ctrl)
    if k not in _FMPY_PAIRS:
        cats = spec.get("log_categories") or {}
        ps = Slave(plant, "plant", False, cats.get("plant"))
        try:
            cs = Slave(ctrl, "controller", False, cats.get("controller"))
        except Exception:
            ps.free()
            raise
        conns, _ = connect_by_name(ps, cs)
        _FMPY_PAIRS[k] = (ps, cs, plan_exchange(ps, cs, conns))
    return _FMPY_PAIRS[k]


def _input(cycle, h: float, n: int) -> Input:
    """The master's input of the n steps from 0 (kept per process)."""
    key = (cycle.values_sha256, h, n)
    inp = _FMPY_INPUTS.get(key)
    if inp is None:
        if len(_FMPY_INPUTS) >= 8:
            _FMPY_INPUTS.clear()
        inp = _FMPY_INPUTS[key] = Input(cycle.v_target, 0.0, h, n)
    return inp


def run_fmpy_replay(spec: Mapping[str, object], plant: str, ctrl: str) -> Dict[str, object]:
    """One task replayed from its checkpoint on FMPy: the prefix run once per checkpoint key in this
    process (or read from the state file), both states restored (fmi2DeSerializeFMUstate +
    fmi2SetFMUstate), the tuned values set in step mode, the steps to the window's end."""

    cycle, window, cp = spec["cycle"], spec["window"], spec["checkpoint"]
    h = STEP_DEFAULT_S
    opt = SimulationOptions.of(None, h=h)
    n, k = opt.steps(window[1] + h), opt.steps(cp["t_s"]) if cp["t_s"] > 0 else 0
    jacobi = spec["jacobi"]
    key = hashlib.sha256(
        json.dumps(
            {
                "format": STATE_FILE_FORMAT,
                "plant_sha256": spec["plant_sha256"],
                "controller_sha256": spec["controller_sha256"],
                "plant_values": cp["plant_values"],
                "controller_values": cp["controller_values"],
                "cycle_values_sha256": cycle.values_sha256,
                "jacobi": jacobi,
                "step_s": h,
                "checkpoint_step": k,
            },
            sort_keys=True,
        ).encode()
    ).hexdigest()
    ps, cs, ex = _fmpy_pair(spec, plant, ctrl)
    try:
        inp = _input(cycle, h, n)
        states = _FMPY_STATES.get(key)
        path = Path(cp["state_dir"]) / f"fmpy-{key}.fmustate" if cp.get("state_dir") else None
        if states is None and path is not None:
            states = _state_file_read(path, key, spec["plant_sha256"], spec["controller_sha256"])
        if states is None:
            for sl, vals in ((ps, cp["plant_values"]), (cs, cp["controller_values"])):
                if sl.initialized:
                    sl.call(f"{sl.fmi}Reset", sl.fmu.reset)
                sl.initialize(0.0, cycle.t_end + h, vals)
            step_loop(ps, cs, ex, inp.points[:k], inp.list[:k], h, jacobi)
            states = (ps.serialized_state(), cs.serialized_state())
            if path is not None:
                _state_file_write(path, key, spec["plant_sha256"], spec["controller_sha256"], states)
        if len(_FMPY_STATES) >= 64:
            _FMPY_STATES.clear()
        _FMPY_STATES[key] = states
        for sl, b in ((ps, states[0]), (cs, states[1])):
            sl.restore_state(b)
        ps.set_start_values(cp["tune_plant_values"])
        cs.set_start_values(cp["tune_controller_values"])
        rec = Recorder(ex.row, n - k)
        elapsed, _ = step_loop(
            ps,
            cs,
            ex,
            inp.points[k:],
            inp.list[k:],
            h,
            jacobi,
            rec,
            timeout_s=float(spec.get("timeout_s") or native.TIMEOUT_DEFAULT_S),
        )
        data, _ = record_table(ex, rec, SimpleNamespace(times=inp.times[k:], values=inp.values[k:]))
    except Exception:
        _FMPY_PAIRS.pop((plant, ctrl), None)
        for sl in (cs, ps):
            sl.free()
        raise
    road, _ = resolve_road_load(ps, {**cp["plant_values"], **cp["tune_plant_values"]})
    m = metrics.evaluate(
        data,
        h,
        road,
        cycle.time_s,
        cycle.speed_kmh,
        t_paper=metrics.PAPER_EVENT_TIME_S if cycle.is_wltc_class3b else None,
        window=window,
    )
    data = data[(data["time"] >= window[0] - 1e-9) & (data["time"] <= window[1] + 1e-9)]
    stalls = int(data["n_stall"][-1] - data["n_stall"][0]) if "n_stall" in data.dtype.names else None
    return task_row(m, stalls, elapsed, "checkpoint")
