"""A calibration: its specification, the objectives and the front, NSGA-II over the study machinery, the
held-out check and the outputs."""

from __future__ import annotations

import csv
import importlib.metadata
import io
import json
import math
import os
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .. import __version__, ssv
from ..report import html_report, outputs as report
from ..report.outputs import atomic_open, md_table
from ..study import spec
from ..study.checks import StudyError, _checked, _keys, _number, _variable
from ..study.cluster import ClusterOptions, Runner
from ..study.execute import provenance_of
from ..study.model import Study, Task
from ..study.results import _cell
from ..study.spec import _scenarios, add_tasks

AGGREGATES = ("worst", "p95")


CHOICES = ("utopia", "jerk-within-default-slip")


#: the objectives, in order: (key of the event metrics, column name with unit)
OBJECTIVES = (("max_abs_jerk", "max_abs_jerk_m_s3"), ("slip_work_J", "slip_work_J"), ("switch_time_s", "switch_time_s"))


@dataclass
class Calibration:
    study: Study  # the optimisation's scenarios x samples, the one controller
    heldout: Optional[Study]  # the held-out scenarios (nominal plant), or None
    variables: List[str]
    lower: List[float]
    upper: List[float]
    aggregate: str
    pop_size: int
    generations: int
    seed: int
    choice: str


def task_point(status: str, events: Sequence[Mapping[str, object]]) -> Tuple[List[float], int]:
    """(the worst max |jerk|, slip work and switch time over a task's complete events, the number of faults:
    1 for a failed task or one without an event, plus one per incomplete event)."""
    if status != "ok" or not events:
        return [math.nan] * len(OBJECTIVES), 1
    comp = [e for e in events if e.get("complete")]
    bad = len(events) - len(comp)
    out = []
    for key, _ in OBJECTIVES:
        xs = [float(e[key]) for e in comp if e.get(key) is not None and math.isfinite(float(e[key]))]
        out.append(max(xs) if xs else math.nan)
    return out, bad + (0 if comp else 1)


def aggregate(points: Sequence[Sequence[float]], how: str) -> List[float]:
    """Each objective over tasks: the worst (max) or the 95th percentile (NumPy's linear interpolation);
    NaN values (tasks without a complete event) are left out (they count as faults)."""

    out = []
    for j in range(len(OBJECTIVES)):
        xs = np.array([p[j] for p in points], dtype=float)
        xs = xs[np.isfinite(xs)]
        if not len(xs):
            out.append(math.nan)
        else:
            out.append(float(xs.max() if how == "worst" else np.percentile(xs, 95)))
    return out


def candidate_objectives(results: Sequence[Mapping[str, object]], how: str) -> Tuple[List[float], int]:
    """(aggregated objectives, faults) of a candidate's task results."""
    pts, bad = [], 0
    for r in results:
        p, b = task_point(r["status"], r.get("events") or [])
        pts.append(p)
        bad += b
    return aggregate(pts, how), bad


def non_dominated(F: Sequence[Sequence[float]]) -> List[int]:
    """Indices of the points no other point dominates (minimisation; equal points all kept)."""
    idx = []
    for i, a in enumerate(F):
        if not any(
            all(b[k] <= a[k] for k in range(len(a))) and any(b[k] < a[k] for k in range(len(a)))
            for j, b in enumerate(F)
            if j != i
        ):
            idx.append(i)
    return idx


def choose(F: Sequence[Sequence[float]], rule: str, default: Sequence[float]) -> Tuple[int, str]:
    """(index into F of the chosen point, the rule applied)."""
    if rule == "jerk-within-default-slip" and math.isfinite(default[1]):
        within = [i for i, f in enumerate(F) if f[1] <= default[1]]
        if within:
            return min(within, key=lambda i: F[i][0]), rule
        rule = "utopia (no front point with slip work at most the defaults')"
    lo = [min(f[k] for f in F) for k in range(len(OBJECTIVES))]
    hi = [max(f[k] for f in F) for k in range(len(OBJECTIVES))]

    def dist(f):
        return math.sqrt(sum(((f[k] - lo[k]) / (hi[k] - lo[k]) if hi[k] > lo[k] else 0.0) ** 2 for k in range(len(f))))

    return min(range(len(F)), key=lambda i: dist(F[i])), "utopia" if rule.startswith("utopia") else rule


def _int(where: str, x, lo: int) -> int:
    if isinstance(x, bool) or not isinstance(x, int) or x < lo:
        raise StudyError(f"{where}: {x!r}: expected a whole number >= {lo}")
    return x


def load(path: str, engine_override: Optional[str] = None) -> Calibration:
    """Read and check a calibration SPEC (StudyError, one line, on anything wrong)."""
    study = spec.load(path, engine_override, extra_keys=("calibration", "heldout"))
    where = f"SPEC {path}"
    if len(study.controllers) != 1:
        raise StudyError(f"{where}: a calibration tunes one controller; controllers lists {len(study.controllers)}")
    cal = study.doc.get("calibration")
    if not isinstance(cal, dict):
        raise StudyError(f"{where}: no [calibration] table (variables, aggregate, pop_size, generations, ...)")
    w = f"{where}: calibration"
    _keys(w, cal, ("variables", "aggregate", "pop_size", "generations", "seed", "choice"))
    how = cal.get("aggregate", "worst")
    if how not in AGGREGATES:
        raise StudyError(f"{w}: aggregate {how!r}: expected one of {', '.join(AGGREGATES)}")
    rule = cal.get("choice", "utopia")
    if rule not in CHOICES:
        raise StudyError(f"{w}: choice {rule!r}: expected one of {', '.join(CHOICES)}")
    pop = _int(f"{w}: pop_size", cal.get("pop_size", 16), 2)
    gens = _int(f"{w}: generations", cal.get("generations", 10), 1)
    seed = _int(f"{w}: seed", cal.get("seed", 1), 0)
    var = cal.get("variables")
    if not isinstance(var, dict) or not var:
        raise StudyError(f"{w}: no [calibration.variables] (controller parameter = {{min = .., max = ..}})")
    md = study.ctrl_mds[0]
    names, lo, hi = [], [], []
    for n, b in var.items():
        v = _variable(f"{w}: variables", md, n, "controller")
        if v.type != "Real":
            raise StudyError(f"{w}: variables: {n} is a {v.type}; the optimiser tunes Real parameters")
        if not isinstance(b, dict):
            raise StudyError(f"{w}: variables: {n} = {b!r}: give {{min = .., max = ..}}")
        _keys(f"{w}: variables: {n}", b, ("min", "max"))
        if "min" not in b or "max" not in b:
            raise StudyError(f"{w}: variables: {n}: give min and max")
        a, z = (
            _number(f"{w}: variables: {n}: min", b["min"]),
            _number(f"{w}: variables: {n}: max", b["max"]),
        )
        if not a < z:
            raise StudyError(f"{w}: variables: {n}: min {a:g} must be below max {z:g}")
        for x in (a, z):
            _checked(f"{w}: variables: {n}", v, x)
        names.append(n)
        lo.append(a)
        hi.append(z)
    # window scenarios replay from a checkpoint unless they say start = "t0": every candidate meets the
    # event from the same state; the held-out scenarios run from t = 0
    for sc in study.scenarios:
        if sc.window is not None and sc.start is None:
            sc.start = "checkpoint"
    heldout = None
    if "heldout" in study.doc:
        items = study.doc["heldout"]
        sc = _scenarios(f"{where}: heldout", Path(study.path).parent, items, study.plant_md, study.ctrl_mds)
        heldout = replace(study, scenarios=sc, samples=[{}], columns=[], parameters=[], tasks=[], method="none")
    return Calibration(study, heldout, names, lo, hi, how, pop, gens, seed, rule)


def candidate_tasks(study: Study, values: Mapping[str, float]) -> List[Task]:
    """The tasks of one candidate: every scenario x sample of the study with the values set."""
    out: List[Task] = []
    for si in range(len(study.scenarios)):
        for ki in range(len(study.samples)):
            add_tasks(study, si, ki, values, into=out)
    return out


def _write_csv(path: Path, header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([_cell(x) for x in r])
    with atomic_open(str(path), "w", newline="") as fh:
        fh.write(buf.getvalue())
    return str(path)


def read_front_csv(path: str) -> List[List[float]]:
    """(max |jerk|, slip work, switch time) of every row of a front.csv."""
    with open(path, newline="") as fh:
        return [[float(r[c]) for _, c in OBJECTIVES] for r in csv.DictReader(fh)]


def study_points(path: str, how: str = "worst", controller: Optional[str] = None):
    """The points of a study's results.csv, one per (controller, sample): the objectives of
    :func:`candidate_objectives` over the sample's tasks (every scenario), its faults and its parameters.
    Returns [(label, sample, {parameter: value}, objectives, faults)]."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise StudyError(f"{path}: no rows")
    missing = {"controller", "sample", "status", "events_json"} - set(rows[0])
    if missing:
        raise StudyError(f"{path}: not a study's results.csv (no column {sorted(missing)[0]})")
    head = list(rows[0])
    params = head[head.index("sample") + 1 : head.index("status")] if "sample" in head and "status" in head else []
    groups: Dict[Tuple[str, str], List[dict]] = {}
    for r in rows:
        if controller and r["controller"] != controller:
            continue
        groups.setdefault((r["controller"], r["sample"]), []).append(r)
    out = []
    for (label, sample), rs in groups.items():
        pts, bad = [], 0
        for r in rs:
            p, b = task_point(r["status"], json.loads(r["events_json"] or "[]"))
            pts.append(p)
            bad += b
        values = {k: float(rs[0][k]) for k in params if rs[0][k] not in ("", None)}
        out.append((label, int(sample), values, aggregate(pts, how), bad))
    return out


def dominance_2d(front: Sequence[Sequence[float]], other: Sequence[Sequence[float]]) -> List[bool]:
    """For each point of ``other``: is it dominated in (max |jerk|, slip work) by a point of ``front``?"""
    return [any(f[0] <= o[0] and f[1] <= o[1] and (f[0] < o[0] or f[1] < o[1]) for f in front) for o in other]


def front_figure(
    path: str,
    F: Sequence[Sequence[float]],
    chosen: Optional[int] = None,
    default: Optional[Sequence[float]] = None,
    compare: Optional[Sequence[Sequence[float]]] = None,
    compare_label: str = "study",
    label: str = "calibration front",
    fmt_title: str = "",
    groups: Optional[Sequence[str]] = None,
):
    """max |jerk| against slip work (see :func:`front_axes`), written to ``path``."""
    import matplotlib.pyplot as plt

    fig = front_axes(F, chosen, default, compare, compare_label, label, fmt_title, groups)
    fmt = os.path.splitext(path)[1].lstrip(".") or "png"
    with atomic_open(path, "wb") as fh:
        fig.savefig(fh, format=fmt, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def front_axes(
    F: Sequence[Sequence[float]],
    chosen: Optional[int] = None,
    default: Optional[Sequence[float]] = None,
    compare: Optional[Sequence[Sequence[float]]] = None,
    compare_label: str = "study",
    label: str = "calibration front",
    fmt_title: str = "",
    groups: Optional[Sequence[str]] = None,
):
    """The figure of a front: the front's points coloured by switch time, the defaults and the chosen point
    marked; a study's points (``compare``) and their non-dominated front in (jerk, slip work), one series
    and one legend entry per controller when ``groups`` gives each point's controller (else in grey). The
    legend stands beside the axes, clear of every point."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9.5, 5.0))
    if compare:
        names = list(dict.fromkeys(groups)) if groups else [None]
        for k, g in enumerate(names):
            pts = [p for i, p in enumerate(compare) if g is None or groups[i] == g]
            who = compare_label if g is None else g
            color = "0.6" if g is None else f"C{k % 10}"
            ax.scatter(
                [p[0] for p in pts],
                [p[1] for p in pts],
                s=14,
                c=color,
                marker="s",
                alpha=0.6,
                label=f"{who}: every point",
            )
            nd = sorted(non_dominated([p[:2] for p in pts]), key=lambda i: pts[i][0])
            ax.plot(
                [pts[i][0] for i in nd],
                [pts[i][1] for i in nd],
                "-",
                color="0.3" if g is None else color,
                marker="s",
                ms=5,
                label=f"{who}: non-dominated (jerk, slip work)",
            )
    if F:
        sc = ax.scatter(
            [f[0] for f in F], [f[1] for f in F], c=[f[2] for f in F], cmap="viridis", s=30, label=label, zorder=3
        )
        fig.colorbar(sc, ax=ax, label="switch time [s]", pad=0.02)
    if default is not None and all(math.isfinite(x) for x in default[:2]):
        ax.scatter([default[0]], [default[1]], marker="*", s=160, c="tab:red", label="shipped defaults", zorder=4)
    if chosen is not None and F:
        ax.scatter(
            [F[chosen][0]],
            [F[chosen][1]],
            marker="o",
            s=140,
            facecolors="none",
            edgecolors="k",
            linewidths=1.8,
            label="chosen",
            zorder=5,
        )
    ax.set_xlabel("max |jerk| [m/s^3]")
    ax.set_ylabel("slip work [J]")
    if fmt_title:
        ax.set_title(fmt_title, fontsize=9)
    ax.grid(True, alpha=0.3)
    # beside the axes (and the colour bar): never over a point
    anchor = 1.25 if F else 1.02
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(anchor, 1.0), borderaxespad=0.0)
    return fig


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


def _compare_label(compare, path) -> str:
    if not compare:
        return ""
    labels = sorted({p[0] for p in compare})
    return ", ".join(labels) + f" ({os.path.basename(os.path.dirname(os.path.abspath(path)))})"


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
