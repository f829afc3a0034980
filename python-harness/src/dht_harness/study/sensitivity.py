"""Sensitivity analysis of a study with SALib: Morris screening and Sobol indices.

A study whose ``[samples]`` has ``method = "morris"`` or ``method = "sobol"`` draws its samples with SALib
over the factors' ranges (``{min = .., max = ..}`` or ``{factor = [LO, HI]}``, as for ``lhs``) and, once
every task has run, computes the indices of each metric per controller and scenario:

* Morris (elementary effects; ``n`` trajectories, ``levels`` grid levels, default 4): ``n * (k + 1)``
  samples for k factors; per factor mu* (the mean absolute elementary effect, in the metric's unit), its
  95 % bootstrap confidence half-width mu*_conf, sigma (the effects' standard deviation: interaction or
  non-linearity) and mu.
* Sobol (Saltelli's scheme; ``n`` the base sample, a power of two): ``n * (k + 2)`` samples; per factor
  the first-order index S1 and the total index ST with their 95 % confidence half-widths.

``seed`` (default 0) fixes the draws. The metrics are those of the report's event of each task (the
paper's event on WLTC class 3b, else the first event): max |jerk|, slip work and switch time. A metric with
a task without a value (a failed task, no event) is not analysed for that controller and scenario; the
study says which in its note.
"""

from __future__ import annotations

import csv
import io
import math
from typing import Dict, List, Mapping, Sequence, Tuple

import numpy as np

from ..report.outputs import atomic_open, md_table

METHODS = ("morris", "sobol")
#: the metrics analysed: results column -> name in sensitivity.csv
METRICS = (
    ("event_max_abs_jerk", "max_abs_jerk"),
    ("event_slip_work_J", "slip_work_J"),
    ("event_switch_time_s", "switch_time_s"),
)
COLUMNS = {
    "morris": ("mu_star", "mu_star_conf", "sigma", "mu"),
    "sobol": ("S1", "S1_conf", "ST", "ST_conf"),
}
MORRIS_LEVELS_DEFAULT = 4


class SensitivityError(ValueError):
    pass


def _salib():
    try:
        import SALib  # noqa: F401
    except ImportError:
        raise SensitivityError('method = "morris" / "sobol" needs SALib: pip install SALib') from None


def _int(w: str, key: str, x, lo: int) -> int:
    if isinstance(x, bool) or not isinstance(x, int) or x < lo:
        raise SensitivityError(f"{w}: {key} = {x!r}: must be a whole number >= {lo}")
    return x


def options(w: str, method: str, s: Mapping) -> Dict[str, object]:
    """The checked sampling options of a sensitivity method (SensitivityError on a bad one)."""
    n = _int(w, "n", s.get("n"), 1 if method == "morris" else 2)
    seed = _int(w, "seed", s.get("seed", 0), 0)
    if method == "morris":
        levels = _int(w, "levels", s.get("levels", MORRIS_LEVELS_DEFAULT), 2)
        if levels % 2:
            raise SensitivityError(f"{w}: levels = {levels}: Morris needs an even number of grid levels (e.g. 4)")
        return {"n": n, "seed": seed, "levels": levels}
    if n & (n - 1):
        lower = 1 << (n.bit_length() - 1)
        raise SensitivityError(
            f"{w}: n = {n}: Sobol's base sample must be a power of two (Saltelli's scheme on the Sobol "
            f"sequence), e.g. {lower} or {lower * 2}"
        )
    return {"n": n, "seed": seed}


def problem(names: Sequence[str], ranges: Sequence[Tuple[float, float]]) -> Dict[str, object]:
    return {"num_vars": len(names), "names": list(names), "bounds": [[float(a), float(b)] for a, b in ranges]}


def sample(method: str, names: Sequence[str], ranges: Sequence[Tuple[float, float]], opts: Mapping) -> np.ndarray:
    """The SALib sample: one row per sample, one column per factor."""
    _salib()
    prob = problem(names, ranges)
    if method == "morris":
        from SALib.sample import morris

        return morris.sample(prob, opts["n"], num_levels=opts["levels"], seed=opts["seed"])
    from SALib.sample import sobol

    return sobol.sample(prob, opts["n"], calc_second_order=False, scramble=True, seed=opts["seed"])


def analyze(
    method: str,
    names: Sequence[str],
    ranges: Sequence[Tuple[float, float]],
    opts: Mapping,
    x: np.ndarray,
    rows: Sequence[Mapping[str, object]],
) -> Dict[str, object]:
    """The indices of each metric per (controller, scenario) from the study's typed result rows (each with
    ``sample`` 1-based, ``controller``, ``scenario`` and the event columns). Returns the document's block."""
    _salib()
    if method == "morris":
        from SALib.analyze import morris as an
    else:
        from SALib.analyze import sobol as an
    prob = problem(names, ranges)
    groups: Dict[Tuple[str, str], Dict[int, Mapping]] = {}
    for r in rows:
        groups.setdefault((str(r["controller"]), str(r["scenario"])), {})[int(r["sample"]) - 1] = r
    indices: List[Dict[str, object]] = []
    skipped: List[str] = []
    for (ctrl, scen), by_sample in groups.items():
        for col, metric in METRICS:
            y = np.array([_value(by_sample.get(i), col) for i in range(len(x))], dtype=float)
            bad = int(np.sum(~np.isfinite(y)))
            if bad:
                skipped.append(f"{ctrl}, {scen}, {metric}: {bad} of {len(y)} task(s) without a value")
                continue
            if method == "sobol" and float(np.ptp(y)) == 0.0:
                skipped.append(f"{ctrl}, {scen}, {metric}: the same value in every task (no variance to share)")
                continue
            if method == "morris":
                si = an.analyze(
                    prob, x, y, num_levels=opts["levels"], conf_level=0.95, num_resamples=1000, seed=opts["seed"]
                )
            else:
                si = an.analyze(
                    prob, y, calc_second_order=False, conf_level=0.95, num_resamples=1000, seed=opts["seed"]
                )
            for j, factor in enumerate(names):
                rec = {"controller": ctrl, "scenario": scen, "metric": metric, "factor": factor}
                for k in COLUMNS[method]:
                    v = float(np.asarray(si[k])[j])
                    rec[k] = v if math.isfinite(v) else None
                indices.append(rec)
    key = COLUMNS[method][0] if method == "morris" else "ST"
    return {
        "method": method,
        "options": dict(opts),
        "factors": [{"name": n, "min": a, "max": b} for n, (a, b) in zip(names, ranges)],
        "metrics": [m for _, m in METRICS],
        "indices": indices,
        "ranking": ranking(indices, key),
        "skipped": skipped,
        "note": (
            "Morris elementary effects: mu* the mean |effect| over the trajectories (the metric's unit, per "
            "the factor's whole range), mu*_conf its 95 % bootstrap half-width, sigma their spread"
            if method == "morris"
            else "Sobol indices (Saltelli): S1 first order, ST total, each with its 95 % bootstrap half-width"
        )
        + (f"; not analysed: {'; '.join(skipped)}" if skipped else ""),
    }


def _value(r, col: str) -> float:
    if r is None or r.get("status") != "ok":
        return math.nan
    v = r.get(col)
    return math.nan if v is None else float(v)


def ranking(indices: Sequence[Mapping[str, object]], key: str) -> Dict[str, Dict[str, List[str]]]:
    """controller -> metric -> the factors by decreasing index (first scenario of each controller)."""
    out: Dict[str, Dict[str, List[str]]] = {}
    first: Dict[str, str] = {}
    for r in indices:
        first.setdefault(str(r["controller"]), str(r["scenario"]))
    for ctrl, scen in first.items():
        for metric in dict.fromkeys(str(r["metric"]) for r in indices):
            sel = [r for r in indices if r["controller"] == ctrl and r["scenario"] == scen and r["metric"] == metric]
            if sel:
                sel.sort(key=lambda r: -(r.get(key) if r.get(key) is not None else -math.inf))
                out.setdefault(ctrl, {})[metric] = [str(r["factor"]) for r in sel]
    return out


def write_csv(block: Mapping[str, object], path: str) -> str:
    """sensitivity.csv: one row per controller, scenario, metric and factor."""

    cols = ["controller", "scenario", "metric", "factor", *COLUMNS[str(block["method"])]]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in block["indices"]:
        w.writerow(["" if r.get(c) is None else (repr(r[c]) if isinstance(r[c], float) else r[c]) for c in cols])
    with atomic_open(path, "w", newline="") as fh:
        fh.write(buf.getvalue())
    return path


def ranking_markdown(block: Mapping[str, object], metrics: Sequence[str] = ("max_abs_jerk", "slip_work_J")) -> str:
    """A Markdown table of the factors ranked per controller for the given metrics (mu* or ST, with its value)."""

    method = str(block["method"])
    key = "mu_star" if method == "morris" else "ST"
    conf = f"{key}_conf"
    unit = {"max_abs_jerk": "m/s^3", "slip_work_J": "J", "switch_time_s": "s"}
    rows = []
    for ctrl, per in block["ranking"].items():
        for metric in metrics:
            order = per.get(metric)
            if not order:
                continue
            vals = {r["factor"]: r for r in block["indices"] if r["controller"] == ctrl and r["metric"] == metric}
            cells = []
            for f in order:
                v, c = vals[f].get(key), vals[f].get(conf)
                u = f" {unit.get(metric, '')}" if method == "morris" else ""
                cells.append(f"{f} {v:.3g} +- {c:.2g}{u}" if v is not None and c is not None else f"{f} -")
            rows.append([ctrl, metric, *cells])
    n = max((len(r) - 2 for r in rows), default=0)
    head = ["controller", "metric", *(f"{i + 1}." for i in range(n))]
    return md_table(head, [r + [""] * (n + 2 - len(r)) for r in rows])
