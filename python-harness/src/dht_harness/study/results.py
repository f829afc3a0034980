"""A task's result row and results.csv / results.parquet: the columns, typed values and writers."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence

from ..report.outputs import atomic_open, clean_value
from .checks import StudyError
from .model import Study, Task

#: the event metrics given as columns of results.csv
EVENT_COLUMNS = (
    "t_start",
    "t_end",
    "complete",
    "switch_time_s",
    "max_abs_jerk",
    "jerk_min",
    "jerk_max",
    "slip_work_J",
    "max_accel",
    "v_start_kmh",
    "end_reason",
)


WORST_KEYS = ("max_abs_jerk", "slip_work_J", "switch_time_s")
#: the whole-drive figures given as columns of results.csv (the metrics' drive block, docs/design.md 5b)
DRIVE_COLUMNS = ("max_abs_jerk", "rollback_kmh", "brake_chatter_per_s", "entries_abort", "entries_lost")
#: the causes of whole-drive episodes, each a column group (worst |jerk|, count) of results.csv
DRIVE_CLASSES = ("stop", "launch", "tip", "e2h", "h2e", "shift", "abort", "lost", "cruise")


def task_row(m: Mapping[str, object], engine_stalls, cosim_s, start: str = "t0") -> Dict[str, object]:
    """The result of a task that ran: its events, paper event and summary from the metrics ``m``."""
    return dict(
        start=start,
        status="ok",
        message="",
        events=m["events"],
        paper_event=m["paper_event"],
        summary=m["summary"],
        drive=_drive_row(m.get("drive")),
        engine_stalls=engine_stalls,
        cosim_s=cosim_s,
    )


def _drive_row(d: Optional[Mapping[str, object]]) -> Optional[Dict[str, object]]:
    """The whole-drive figures a study keeps of a task (the drive block without its episode list)."""
    if d is None:
        return None
    return {**{k: v for k, v in d.items() if k != "episodes"}, "episodes": len(d.get("episodes") or [])}


FORMATS = ("csv", "parquet")


def cell_text(x) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return "" if not math.isfinite(x) else repr(x)
    return str(x)


def result_columns(study: Study) -> List[str]:
    return (
        [
            "task",
            "key",
            "controller",
            "scenario",
            "cycle",
            "window",
            "plant_params",
            "extra_cmd_delay_s",
            "master",
            "sample",
        ]
        + list(study.parameters)
        + ["status", "message", "cached", "engine", "start", "event", "events"]
        + [f"event_{c}" for c in EVENT_COLUMNS]
        + [f"worst_{k}" for k in WORST_KEYS]
        + [f"drive_{k}" for k in DRIVE_COLUMNS]
        + [f"drive_{c}_{k}" for c in DRIVE_CLASSES for k in ("worst", "count")]
        + ["engine_stalls", "wall_s", "start_values_json", "events_json"]
    )


def result_values(study: Study, t: Task, r: Mapping[str, object], cached: bool) -> Dict[str, object]:
    """One row of results, typed (None where there is no value)."""

    sc = study.scenarios[t.scenario]
    smp = study.samples[t.sample]
    ev, which = r.get("paper_event"), "paper"
    if ev is None and r.get("events"):
        ev, which = r["events"][0], "first"
    if ev is None:
        which = ""
    else:
        ev = _tidy_times(ev)
    summ = r.get("summary") or {}
    drive = r.get("drive") or {}
    classes = drive.get("classes") or {}
    row = {
        "task": t.index,
        "key": t.key,
        "controller": study.labels[t.controller],
        "scenario": sc.name,
        "cycle": sc.cycle.name,
        "window": f"{sc.window[0]:g}:{sc.window[1]:g}" if sc.window else "whole",
        "plant_params": sc.plant_params or "",
        "extra_cmd_delay_s": sc.extra_cmd_delay_s,
        "master": sc.master,
        "sample": t.sample + 1,
        **{a: smp[a] for a in study.parameters},
        "status": r["status"],
        "message": r.get("message", ""),
        "cached": cached,
        "engine": r.get("engine", "fmpy"),
        "start": r.get("start", "t0") if r["status"] == "ok" else t.start,
        "event": which,
        "events": len(r.get("events") or []),
        **{f"event_{c}": (ev or {}).get(c) for c in EVENT_COLUMNS},
        **{f"worst_{k}": _tidy_times({k: (summ.get(k) or {}).get("worst")})[k] for k in WORST_KEYS},
        **{f"drive_{k}": drive.get(k) for k in DRIVE_COLUMNS},
        **{
            f"drive_{c}_{k}": (classes.get(c) or {}).get(k) if drive else None
            for c in DRIVE_CLASSES
            for k in ("worst", "count")
        },
        "engine_stalls": r.get("engine_stalls"),
        "wall_s": r.get("wall_s"),
        "start_values_json": json.dumps({"plant": t.plant_values, "controller": t.controller_values}, sort_keys=True),
        "events_json": json.dumps(clean_value([_tidy_times(e) for e in r.get("events") or []])),
    }
    for k, v in row.items():
        if isinstance(v, float) and not math.isfinite(v):
            row[k] = None
    return row


#: the time-valued keys of an event [s], written to the nanosecond (a difference of two times of the record,
#: 607.85 - 606.84, is 1.009999999999991 in floating point: written 1.01)
TIME_KEYS = ("t_start", "t_end", "switch_time_s", "t_max_abs_jerk")


def _tidy_times(ev: Mapping[str, object]) -> Dict[str, object]:
    out = dict(ev)
    for k in TIME_KEYS:
        if isinstance(out.get(k), float) and math.isfinite(out[k]):
            out[k] = round(out[k], 9)
    return out


def result_row(study: Study, t: Task, r: Mapping[str, object], cached: bool) -> Dict[str, str]:
    """One row of results.csv (text cells)."""
    return {k: cell_text(v) for k, v in result_values(study, t, r, cached).items()}


def write_results_csv(study: Study, rows: Sequence[Mapping[str, object]], path: str) -> str:

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=result_columns(study), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: cell_text(v) for k, v in r.items()})
    with atomic_open(path, "w", newline="") as fh:
        fh.write(buf.getvalue())
    return path


def need_pyarrow():
    """pyarrow, or a StudyError saying how to install it."""
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        raise StudyError(
            "--format parquet needs pyarrow: pip install pyarrow "
            "(or pip install './python-harness[parquet]'); --format csv needs nothing"
        ) from None


def write_results_parquet(study: Study, rows: Sequence[Mapping[str, object]], path: str) -> str:
    """results.parquet: the columns of results.csv, typed (a column of numbers with a float is float64)."""
    need_pyarrow()
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols = result_columns(study)
    data = {c: [r.get(c) for r in rows] for c in cols}
    for c, xs in data.items():
        nums = [x for x in xs if x is not None]
        if (
            nums
            and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in nums)
            and any(isinstance(x, float) for x in nums)
        ):
            data[c] = [None if x is None else float(x) for x in xs]
    table = pa.table(data)
    with atomic_open(path, "wb") as fh:
        pq.write_table(table, fh)
    return path


def write_results(study: Study, rows: Sequence[Mapping[str, object]], outdir: Path, fmt: str = "csv") -> str:
    if fmt == "parquet":
        return write_results_parquet(study, rows, str(outdir / "results.parquet"))
    return write_results_csv(study, rows, str(outdir / "results.csv"))
