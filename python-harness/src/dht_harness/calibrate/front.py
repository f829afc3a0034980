"""The objectives of a task and of a candidate, the non-dominated front and the chosen point, a study's
points (front), and the front's figure."""

from __future__ import annotations

import csv
import json
import math
import os
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from ..report.outputs import atomic_open
from ..study.checks import StudyError

#: the objectives, in order: (key of the event metrics, column name with unit)
OBJECTIVES = (("max_abs_jerk", "max_abs_jerk_m_s3"), ("slip_work_J", "slip_work_J"), ("switch_time_s", "switch_time_s"))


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


def _compare_label(compare, path) -> str:
    if not compare:
        return ""
    labels = sorted({p[0] for p in compare})
    return ", ".join(labels) + f" ({os.path.basename(os.path.dirname(os.path.abspath(path)))})"
