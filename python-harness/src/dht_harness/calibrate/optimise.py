"""A calibration's run: NSGA-II (pymoo) over the candidates on a study Runner, the shipped defaults and the
held-out scenarios, and the outputs (front.csv, candidates.csv, front.png, chosen.ssv, calibration.json)."""

from __future__ import annotations

import csv
import importlib.metadata
import io
import math
import os
import time
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .. import __version__, ssv
from ..report import html_report, outputs as report
from ..report.outputs import atomic_open, md_table
from ..study.checks import StudyError
from ..study.cluster import ClusterOptions, Runner
from ..study.execute import provenance_of
from ..study.model import Study
from ..study.results import cell_text
from .front import (
    OBJECTIVES,
    _compare_label,
    candidate_objectives,
    choose,
    dominance_2d,
    front_figure,
    non_dominated,
    study_points,
)
from .spec import Calibration, candidate_tasks


def _write_csv(path: Path, header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([cell_text(x) for x in r])
    with atomic_open(str(path), "w", newline="") as fh:
        fh.write(buf.getvalue())
    return str(path)


class _Candidates:
    """Evaluates candidates on the study's tasks through one runner; keeps every evaluated
    candidate (generation, x, objectives, faults) and the task counts."""

    def __init__(self, cal: Calibration, runner):
        self.cal, self.runner = cal, runner
        self.counts = {"tasks": 0, "run": 0, "cached": 0, "failed": 0}
        self.evaluated: List[Tuple[int, List[float], List[float], int]] = []

    def evaluate(self, X: Sequence[Sequence[float]], tag: str, record_gen: Optional[int]):
        study = self.cal.study
        cands = [dict(zip(self.cal.variables, map(float, x))) for x in X]
        tasks = [candidate_tasks(study, c) for c in cands]
        flat = [t for ts in tasks for t in ts]
        res, cached, done, failed = self.runner.results(study, flat, tag)
        self.counts["tasks"] += len(flat)
        self.counts["run"] += done
        self.counts["failed"] += failed
        self.counts["cached"] += sum(1 for t in flat if t.key in cached)
        out_ = []
        for x, ts in zip(X, tasks):
            f, bad = candidate_objectives([res[t.key] for t in ts], self.cal.aggregate)
            out_.append((f, bad))
            if record_gen is not None:
                self.evaluated.append((record_gen, [float(v) for v in x], f, bad))
        return out_


def _optimise(cal: Calibration, cands: _Candidates) -> None:
    """NSGA-II (pymoo, checked by :func:`run`) over the calibration's variables, every generation
    through `cands`."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.evaluator import Evaluator
    from pymoo.core.problem import Problem
    from pymoo.problems.static import StaticProblem

    problem = Problem(
        n_var=len(cal.variables),
        n_obj=len(OBJECTIVES),
        n_ieq_constr=1,
        xl=np.array(cal.lower),
        xu=np.array(cal.upper),
    )
    algo = NSGA2(pop_size=cal.pop_size)
    algo.setup(problem, termination=("n_gen", cal.generations), seed=cal.seed, verbose=False)
    gen = 0
    while algo.has_next():
        pop = algo.ask()
        X = pop.get("X")
        gen += 1
        fs = cands.evaluate(X, f"calibration: generation {gen}/{cal.generations}", gen)
        big = 1e9  # objectives of a candidate without a complete event: the constraint decides
        F = np.array([[x if math.isfinite(x) else big for x in f] for f, _ in fs])
        G = np.array([[float(b)] for _, b in fs])
        Evaluator().eval(StaticProblem(problem, F=F, G=G), pop)
        algo.tell(infills=pop)


def _front(study, evaluated):
    """(the feasible candidates, each once; the non-dominated ones, by max |jerk|)."""
    feas = [e for e in evaluated if e[3] == 0 and all(math.isfinite(v) for v in e[2])]
    if not feas:
        raise StudyError(
            f"SPEC {study.path}: no feasible candidate in {len(evaluated)} evaluated (every one "
            "had a failed task or an incomplete switch); widen the bounds or run longer"
        )
    # the front: non-dominated among every feasible candidate (a candidate met twice counts once)
    uniq: Dict[Tuple[float, ...], Tuple[int, List[float], List[float], int]] = {}
    for e in feas:
        uniq.setdefault(tuple(e[1]), e)
    feas = list(uniq.values())
    nd = non_dominated([e[2] for e in feas])
    return feas, sorted((feas[i] for i in nd), key=lambda e: e[2][0])


HELDOUT_COLUMNS = [
    "scenario",
    "point",
    "status",
    "events",
    "complete",
    "worst_max_abs_jerk_m_s3",
    "median_max_abs_jerk_m_s3",
    "worst_slip_work_J",
    "median_slip_work_J",
    "worst_switch_time_s",
    "median_switch_time_s",
]


def _write_outputs(outdir: Path, cal: Calibration, r: Dict[str, object], compare, compare_front) -> None:
    """front.csv, candidates.csv, front.png, chosen.ssv, heldout.csv, heldout.md and, with a compared
    front, compare.csv."""

    study, front, k = cal.study, r["front"], r["k"]
    cols = list(cal.variables) + [c for _, c in OBJECTIVES]
    _write_csv(
        outdir / "front.csv",
        cols + ["generation", "chosen"],
        [e[1] + e[2] + [e[0], i == k] for i, e in enumerate(front)],
    )
    _write_csv(
        outdir / "candidates.csv",
        cols + ["generation", "faults", "feasible"],
        [e[1] + e[2] + [e[0], e[3], e[3] == 0] for e in r["evaluated"]],
    )
    if compare:
        # the compared study's points (their non-dominated front on the axes of front.png and report.html)
        _write_csv(
            outdir / "compare.csv",
            ["label", "sample"] + [c for _, c in OBJECTIVES] + ["non_dominated"],
            _compare_rows(compare),
        )
    label = study.labels[0]
    front_figure(
        str(outdir / "front.png"),
        [e[2] for e in front],
        k,
        r["default_f"],
        [p[3] for p in compare] if compare else None,
        compare_label=_compare_label(compare, compare_front),
        label=f"{label} front",
        fmt_title=f"{study.name}: {cal.aggregate} over {len(study.scenarios)} scenario(s) x "
        f"{len(study.samples)} plant sample(s)",
    )
    ssv.write_ssv(
        str(outdir / "chosen.ssv"),
        f"{label}-calibrated",
        r["chosen"],
        study.ctrl_mds[0],
        role="controller",
        description=f"dht-harness calibrate {os.path.basename(study.path)}: rule {r['rule']}, "
        f"{cal.aggregate} over the scenario set",
        generation_tool=f"dht-harness {__version__}",
    )
    held = r["held"]
    _write_csv(outdir / "heldout.csv", HELDOUT_COLUMNS, [[h[c] for c in HELDOUT_COLUMNS] for h in held])
    with report.atomic_open(str(outdir / "heldout.md"), "w") as fh:
        fh.write(heldout_table(held) + "\n")


def _compare_rows(compare) -> List[List[object]]:
    """compare.csv: one row per point of the compared study (label, sample, objectives, on its front)."""
    nd = set(non_dominated([p[3][:2] for p in compare]))
    return [[p[0], p[1], *p[3], i in nd] for i, p in enumerate(compare)]


def _comparison(compare, front, compare_front) -> Optional[Dict[str, object]]:
    """How much of another study's (max |jerk|, slip work) front the calibration's front dominates."""
    if not compare:
        return None
    cf = [p[3] for p in compare]
    ndc = non_dominated([p[:2] for p in cf])
    dom = dominance_2d([e[2] for e in front], [cf[i] for i in ndc])
    return {
        "file": os.path.abspath(compare_front),
        "points": len(cf),
        "front_points": len(ndc),
        "front_points_dominated": int(sum(dom)),
        "not_dominated": [
            dict(zip(("max_abs_jerk_m_s3", "slip_work_J", "switch_time_s"), cf[i]), **compare[i][2])
            for i, d in zip(ndc, dom)
            if not d
        ],
    }


def _document(cal: Calibration, r: Dict[str, object], comparison, argv) -> Dict[str, object]:
    """calibration.json's content."""
    study = cal.study
    return {
        "provenance": provenance_of(study, r["cluster"], argv),
        "spec": {"file": study.path, "sha256": study.sha256, "content": study.doc},
        "scenarios": [s.record() for s in study.scenarios],
        "samples": study.samples,
        "heldout_scenarios": [s.record() for s in cal.heldout.scenarios] if cal.heldout else [],
        "optimizer": {
            "library": "pymoo",
            "version": _version("pymoo"),
            "algorithm": "NSGA2",
            "pop_size": cal.pop_size,
            "generations": cal.generations,
            "seed": cal.seed,
        },
        "variables": [{"name": n, "min": a, "max": b} for n, a, b in zip(cal.variables, cal.lower, cal.upper)],
        "objectives": [c for _, c in OBJECTIVES],
        "aggregate": cal.aggregate,
        "candidates": len(r["evaluated"]),
        "feasible": len(r["feasible"]),
        "front_points": len(r["front"]),
        "defaults": {
            "objectives": r["default_f"],
            "faults": r["default_bad"],
            "values": {n: _start(study.ctrl_mds[0], n) for n in cal.variables},
        },
        "chosen": {"rule": r["rule"], "values": r["chosen"], "objectives": r["front"][r["k"]][2]},
        "heldout": r["held"],
        "compare_front": comparison,
        "task_counts": r["counts"],
    }


def run(
    cal: Calibration,
    out: str,
    cluster: Optional[ClusterOptions] = None,
    compare_front: Optional[str] = None,
    argv=None,
    **cluster_kw,
) -> Dict[str, object]:
    """Optimise, choose, evaluate on the held-out scenarios, write OUT; return calibration.json's content.
    The cluster as `cluster`, or as ClusterOptions' fields by keyword."""

    try:
        import pymoo  # noqa: F401 (refused before any task runs)
    except ImportError:
        raise StudyError("dht-harness calibrate needs pymoo: pip install pymoo") from None
    t_start = time.perf_counter()
    compare = None
    if compare_front:
        compare = [p for p in study_points(compare_front, cal.aggregate) if p[4] == 0]
    outdir = Path(report.check_out_dir(out))
    study = cal.study
    runner = Runner(outdir / "cache", cluster or ClusterOptions(**cluster_kw))
    cands = _Candidates(cal, runner)
    try:
        default_f, default_bad = _defaults(runner, study, cal)
        _optimise(cal, cands)
        feas, front = _front(study, cands.evaluated)
        k, rule = choose([e[2] for e in front], cal.choice, default_f)
        chosen = dict(zip(cal.variables, front[k][1]))
        held = _heldout(runner, cal, chosen) if cal.heldout is not None else []
        cluster = dict(runner.info)
    finally:
        runner.close()
    r = {
        "evaluated": cands.evaluated,
        "counts": cands.counts,
        "feasible": feas,
        "front": front,
        "k": k,
        "rule": rule,
        "chosen": chosen,
        "held": held,
        "default_f": default_f,
        "default_bad": default_bad,
        "cluster": cluster,
    }
    # the set is written into a staging folder and moved into place together (cache/ stays)
    with report.ResultSet(str(outdir), "calibrate") as rs:
        stage = Path(rs.staging)
        _write_outputs(stage, cal, r, compare, compare_front)
        doc = _document(cal, r, _comparison(compare, front, compare_front), argv)
        doc["wall_time_s"] = time.perf_counter() - t_start
        report.write_json(doc, str(stage / "calibration.json"))
        html_report.write(str(stage))
        rs.commit()
    return doc


def _version(mod: str) -> Optional[str]:
    try:
        return importlib.metadata.version(mod)
    except Exception:
        return None


def _start(md, name: str) -> Optional[float]:
    v = {x.name: x for x in md.modelVariables}[name]
    return float(v.start) if v.start is not None else None


def _defaults(runner: Runner, study: Study, cal: Calibration) -> Tuple[List[float], int]:
    tasks = candidate_tasks(study, {})
    res, _, _, _ = runner.results(study, tasks, "calibration: shipped defaults")
    return candidate_objectives([res[t.key] for t in tasks], cal.aggregate)


def _heldout(runner: Runner, cal: Calibration, chosen: Mapping[str, float]) -> List[Dict[str, object]]:
    h = cal.heldout
    out = []
    points = (("shipped defaults", {}), ("chosen", chosen))
    tasks = {name: candidate_tasks(h, vals) for name, vals in points}
    res, _, _, _ = runner.results(h, [t for ts in tasks.values() for t in ts], "calibration: held-out scenarios")
    for si, sc in enumerate(h.scenarios):
        for name, _ in points:
            t = next(t for t in tasks[name] if t.scenario == si)
            r = res[t.key]
            summ = r.get("summary") or {}
            row = {
                "scenario": sc.name,
                "point": name,
                "status": r["status"],
                "events": summ.get("count"),
                "complete": summ.get("complete"),
            }
            for key, col in OBJECTIVES:
                m = summ.get(key) or {}
                row[f"worst_{col}"] = m.get("worst")
                row[f"median_{col}"] = m.get("median")
            out.append(row)
    return out


def heldout_table(held: Sequence[Mapping[str, object]]) -> str:

    rows = []
    for h in held:

        def g(k, fmt, h=h):
            x = h.get(k)
            return "" if x is None else format(x, fmt)

        rows.append(
            [
                h["scenario"],
                h["point"],
                f"{h['complete']} ({h['events']})" if h["events"] is not None else h["status"],
                f"{g('median_max_abs_jerk_m_s3', '.2f')} / {g('worst_max_abs_jerk_m_s3', '.2f')}",
                f"{g('median_slip_work_J', '.0f')} / {g('worst_slip_work_J', '.0f')}",
                f"{g('median_switch_time_s', '.2f')} / {g('worst_switch_time_s', '.2f')}",
            ]
        )
    return md_table(
        [
            "held-out scenario",
            "point",
            "complete (events)",
            "max |jerk| [m/s^3] median / worst",
            "slip work [J] median / worst",
            "switch time [s] median / worst",
        ],
        rows,
    )
