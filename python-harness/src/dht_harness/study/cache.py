"""The task cache: the key of a task (SHA-256 of its inputs) and the cached result under OUT/cache/."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Dict, Optional

from .. import __version__
from ..options import STEP_DEFAULT_S
from .model import Study, Task

#: bumped when a cached result's content changes
CACHE_FORMAT = 2


def task_key(study: Study, t: Task) -> str:
    """SHA-256 of everything a task's result depends on."""
    sc = study.scenarios[t.scenario]
    doc = {
        "format": CACHE_FORMAT,
        "harness": __version__,
        "plant_sha256": study.plant_sha256,
        "controller_sha256": study.controller_sha256[t.controller],
        "plant_values": t.plant_values,
        "controller_values": t.controller_values,
        "cycle_values_sha256": sc.cycle.values_sha256,
        "window_s": list(sc.window) if sc.window else None,
        "jacobi": sc.master == "jacobi",
        "step_s": STEP_DEFAULT_S,
    }
    if t.start == "checkpoint":  # the prefix's values and the checkpoint make another result
        doc["start"] = {
            "checkpoint_s": sc.checkpoint_time,
            "plant_values": t.base_plant_values,
            "controller_values": t.base_controller_values,
        }
    if study.engine != "fmpy":  # the engines agree to 1e-9, not bit for bit: each has its own results
        doc["engine"] = study.engine
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


def read_cache(folder: Path, key: str) -> Optional[Dict[str, object]]:
    f = folder / f"{key}.json"
    try:
        with open(f) as fh:
            r = json.load(fh)
    except (OSError, ValueError):
        return None
    return r if isinstance(r, dict) and r.get("key") == key and r.get("status") in ("ok", "failed") else None
