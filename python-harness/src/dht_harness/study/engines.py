"""Running a task on a worker: the native engine (dht-master serve) and FMPy, in chunks."""

from __future__ import annotations

import logging
import os
import time
from functools import lru_cache
from typing import Dict, List, Mapping, Optional, Sequence

from .. import metrics, native
from ..master import model_description, simulate
from ..options import STEP_DEFAULT_S
from .checks import sha256_of
from .model import Study, Task
from .replay import run_fmpy_replay
from .results import task_row

log = logging.getLogger("dht_harness.study")
#: FMU log categories enabled in every task (where the FMU declares them): a failed task's row carries
#: the FMU's own message
LOG_CATEGORIES = ("logStatusError", "logStatusWarning")


@lru_cache(maxsize=16)
def _fmu_on_worker(path: str, sha256: str) -> str:
    """The FMU file as this worker process sees it, checked once per process against the client's hash (a
    worker on another machine must see the same file)."""
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: not found on worker host {os.uname().nodename}")
    got = sha256_of(path)
    if got != sha256:
        raise ValueError(f"{path}: SHA-256 {got[:16]}... on this worker, {sha256[:16]}... on the client")
    return path


def run_task(spec: Mapping[str, object]) -> Dict[str, object]:
    """One co-simulation and its metrics; failures are returned as status 'failed' with the message."""
    t0 = time.perf_counter()
    out: Dict[str, object] = {
        "key": spec["key"],
        "host": os.uname().nodename,
        "pid": os.getpid(),
        "engine": spec.get("engine", "fmpy"),
    }
    try:
        plant = _fmu_on_worker(spec["plant"], spec["plant_sha256"])
        ctrl = _fmu_on_worker(spec["controller"], spec["controller_sha256"])
        if out["engine"] == "native":
            out.update(_run_native(spec, plant, ctrl))
        else:
            out.update(_run_fmpy(spec, plant, ctrl))
    except Exception as e:  # the FMU's (or the master's) message, recorded with the task
        out.update(
            status="failed",
            message=f"{type(e).__name__}: {e}" if not str(e) else str(e),
            events=[],
            paper_event=None,
            summary=None,
            drive=None,
            engine_stalls=None,
            cosim_s=None,
        )
    out["wall_s"] = time.perf_counter() - t0
    return out


def run_tasks(specs: Sequence[Mapping[str, object]]) -> List[Dict[str, object]]:
    """The tasks of one chunk, one after the other on this worker (each as :func:`run_task`)."""
    return [run_task(s) for s in specs]


#: tasks per Dask task at most, and chunks per worker at least (for balance): a chunk of several tasks
#: pays the scheduler's and the transfer's cost per task once
CHUNK_MAX = 16
CHUNKS_PER_WORKER = 4


def chunks(items: Sequence, workers: Optional[int]) -> List[List]:
    """``items`` cut into runs of consecutive items of decreasing size (one each when the worker count is
    unknown): each run is the items left over CHUNKS_PER_WORKER per worker, at most CHUNK_MAX and at least
    one, so that there are at least CHUNKS_PER_WORKER runs per worker and the last runs are single items.
    Dask starts the runs in the order they are submitted, so the workers run out of work within about one
    task of each other (with runs of one size, the last run can keep one worker busy alone)."""
    if not workers:
        return [[x] for x in items]
    out, i = [], 0
    while i < len(items):
        size = max(1, min(CHUNK_MAX, (len(items) - i) // (CHUNKS_PER_WORKER * workers)))
        out.append(list(items[i : i + size]))
        i += size
    return out


def _run_native(spec: Mapping[str, object], plant: str, ctrl: str) -> Dict[str, object]:
    """One task on this process's ``dht-master serve`` (:mod:`dht_harness.native`)."""

    binary = spec.get("master_binary")
    if not binary or not os.path.isfile(binary):
        binary = native.find_master()
        if binary is None:
            raise native.NativeError(
                f"no dht-master binary on worker host {os.uname().nodename}; looked at {native.where_looked()}"
            )
    cycle, window = spec["cycle"], spec["window"]
    wltc = cycle.is_wltc_class3b
    req = {
        "id": spec["key"],
        "plant": plant,
        "controller": ctrl,
        "cycle": None if wltc else cycle.source,
        "window": list(window) if window else None,
        "jacobi": spec["jacobi"],
        "h": STEP_DEFAULT_S,
        "plant_values": spec["plant_values"],
        "controller_values": spec["controller_values"],
        "paper_event": wltc,
    }
    cp = spec.get("checkpoint")
    if cp:
        req.update(
            checkpoint_s=cp["t_s"],
            plant_values=cp["plant_values"],
            controller_values=cp["controller_values"],
            tune_plant_values=cp["tune_plant_values"],
            tune_controller_values=cp["tune_controller_values"],
            state_dir=cp.get("state_dir"),
        )
    r = native.evaluate(binary, req, float(spec.get("timeout_s") or native.TIMEOUT_DEFAULT_S))
    if r.get("status") != "ok":
        raise RuntimeError(r.get("message") or f"dht-master serve: {r}")
    for w in r.get("warnings") or []:
        if "checkpoint" in w:
            log.warning("%s", w)
    return task_row(r["metrics"], r.get("engine_stalls"), r.get("cosim_s"), r.get("start", "t0"))


def _run_fmpy(spec: Mapping[str, object], plant: str, ctrl: str) -> Dict[str, object]:
    """One task through FMPy (:func:`dht_harness.master.simulate`) and :func:`dht_harness.metrics.evaluate`."""

    if spec.get("checkpoint"):
        return run_fmpy_replay(spec, plant, ctrl)
    cycle = spec["cycle"]
    window = spec["window"]
    h = STEP_DEFAULT_S
    t_stop = window[1] + h if window else cycle.t_end
    res = simulate(
        plant,
        ctrl,
        cycle.v_target,
        t_stop,
        h=h,
        plant_params=spec["plant_values"],
        controller_params=spec["controller_values"],
        jacobi=spec["jacobi"],
        log_categories=spec.get("log_categories"),
        timeout_s=float(spec.get("timeout_s") or native.TIMEOUT_DEFAULT_S),
    )
    m = metrics.evaluate(
        res.data,
        res.h,
        res.road_load,
        cycle.time_s,
        cycle.speed_kmh,
        t_paper=metrics.PAPER_EVENT_TIME_S if cycle.is_wltc_class3b else None,
        window=window,
    )
    data = res.data
    if window:
        data = data[(data["time"] >= window[0] - 1e-9) & (data["time"] <= window[1] + 1e-9)]
    stalls = int(data["n_stall"][-1] - data["n_stall"][0]) if "n_stall" in data.dtype.names else None
    return task_row(m, stalls, res.elapsed_s)


def _log_categories(path: str) -> List[str]:

    declared = {c.name for c in model_description(path).logCategories or []}
    return [c for c in LOG_CATEGORIES if c in declared]


def task_payload(study: Study, t: Task, state_dir: Optional[str] = None) -> Dict[str, object]:
    sc = study.scenarios[t.scenario]
    checkpoint = None
    if t.start == "checkpoint":
        checkpoint = {
            "t_s": sc.checkpoint_time,
            "plant_values": t.base_plant_values,
            "controller_values": t.base_controller_values,
            "tune_plant_values": t.tune_plant_values,
            "tune_controller_values": t.tune_controller_values,
            "state_dir": state_dir,
        }
    return {
        "checkpoint": checkpoint,
        "log_categories": {
            "plant": _log_categories(study.plant),
            "controller": _log_categories(study.controllers[t.controller]),
        },
        "key": t.key,
        "plant": study.plant,
        "plant_sha256": study.plant_sha256,
        "controller": study.controllers[t.controller],
        "controller_sha256": study.controller_sha256[t.controller],
        "cycle": sc.cycle,
        "window": sc.window,
        "jacobi": sc.master == "jacobi",
        "plant_values": t.plant_values,
        "controller_values": t.controller_values,
        "engine": study.engine,
        "master_binary": study.master_binary,
        "timeout_s": study.timeout_s,
    }
