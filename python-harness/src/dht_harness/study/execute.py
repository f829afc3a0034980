"""A study's run: its tasks on a Runner, then results, study.json, summary.md and report.html, atomically."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Dict, Mapping, Optional

from .. import provenance
from ..options import STEP_DEFAULT_S
from ..provenance import sha256_file
from ..report import html_report, outputs as report
from . import sensitivity, summary as tables
from .checks import StudyError
from .cluster import ClusterOptions, Runner
from .model import Study
from .results import FORMATS, need_pyarrow, result_values, write_results
from .sampling import sensitivity_design


def engine_record(study: Study) -> Dict[str, object]:
    """What study.json records of the engine."""

    rec: Dict[str, object] = {"engine": study.engine}
    if study.engine == "native" and study.master_binary:
        rec["dht_master"] = {"path": study.master_binary, "sha256": sha256_file(study.master_binary)}
        rec["task_timeout_s"] = study.timeout_s
    return rec


def provenance_of(study: Study, cluster_info: Mapping[str, object], argv=None) -> Dict[str, object]:

    fmus = {"plant": provenance.fmu_record(study.plant)}
    for label, c in zip(study.labels, study.controllers):
        fmus[f"controller {label}"] = provenance.fmu_record(c)
    cycles = {s.cycle.values_sha256: s.cycle for s in study.scenarios}
    return provenance.collect(
        fmus,
        next(iter(cycles.values())).record() if len(cycles) == 1 else None,
        {"step_size_s": STEP_DEFAULT_S, "cluster": dict(cluster_info), **engine_record(study)},
        study.warnings,
        argv=argv,
    )


def run(
    study: Study,
    out: str,
    cluster: Optional[ClusterOptions] = None,
    argv=None,
    fmt: str = "csv",
    **cluster_kw,
) -> Dict[str, object]:
    """Run the study's tasks not in the cache; write results.csv (or .parquet) and study.json; return
    study.json's content. The cluster as `cluster`, or as ClusterOptions' fields by keyword."""

    if fmt not in FORMATS:
        raise StudyError(f"--format {fmt!r}: expected one of {', '.join(FORMATS)}")
    if fmt == "parquet":
        need_pyarrow()
    t_start = time.perf_counter()
    outdir = Path(report.check_out_dir(out))
    runner = Runner(outdir / "cache", cluster or ClusterOptions(**cluster_kw))
    try:
        results, from_cache, done, _ = runner.results(study, study.tasks, f"study {study.name}")
    finally:
        runner.close()
    rows = [result_values(study, t, results[t.key], t.key in from_cache) for t in study.tasks]
    failed_total = sum(1 for t in study.tasks if results[t.key]["status"] == "failed")
    n_cached = sum(1 for t in study.tasks if t.key in from_cache)
    # the set (results, study.json, report.html) is written into a staging folder and moved into place
    # together; cache/ stays where it is (one file per task, each written whole)
    with report.ResultSet(str(outdir), "study") as rs:
        doc = _write_set(study, Path(rs.staging), rows, runner, argv, fmt, t_start, (done, failed_total, n_cached))
        rs.commit()
    return doc


def _write_set(study: Study, stage: Path, rows, runner, argv, fmt: str, t_start: float, counts) -> Dict[str, object]:
    """results.csv (or .parquet), study.json and report.html of a study into the folder ``stage``."""

    done, failed_total, n_cached = counts
    path = write_results(study, rows, stage, fmt)
    doc = {
        "provenance": provenance_of(study, runner.info, argv),
        "counts": {
            "tasks": len(study.tasks),
            "done": done,
            "failed": failed_total,
            "cached": n_cached,
            "ok": len(study.tasks) - failed_total,
        },
        "wall_time_s": time.perf_counter() - t_start,
        "spec": {"file": study.path, "sha256": study.sha256, "content": study.doc},
        "scenarios": [s.record() for s in study.scenarios],
        "sampling": study.method,
        "parameters": study.parameters,
        "columns": [c.record() for c in study.columns],
        "link_copies": study.link_copies,
        "samples": study.samples,
        "results": os.path.relpath(path, stage),
        "summary": {**study.summary.record(), "file": "summary.md"},
    }
    if study.method in ("morris", "sobol"):
        names, ranges, opts, x = sensitivity_design(study)
        doc["sensitivity"] = sensitivity.analyze(study.method, names, ranges, opts, x, rows)
        sensitivity.write_csv(doc["sensitivity"], str(stage / "sensitivity.csv"))
    with report.atomic_open(str(stage / "summary.md")) as fh:
        fh.write(tables.markdown(study, study.summary, rows))
    report.write_json(doc, str(stage / "study.json"))
    html_report.write(str(stage))
    return doc
