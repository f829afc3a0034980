"""A study's summary tables (``OUT/summary.md``): the figures the README quotes, made from the study's rows.

Every table the README shows is the summary of a shipped study (``studies/``) run through the packaged FMUs;
``scripts/readme-figures.sh`` copies them in. The layout is the specification's ``[summary]`` table::

    [summary]
    layout = "columns"            # distribution (default) | columns | rows
    corner = "whole WLTC"         # columns: the text of the table's top-left cell
    sample_labels = ["damping off", "k_ad = 500"]   # optional: a label per sample (default "sample N")
    compare = ["coordinated", "baseline"]           # distribution: the paired table of two controllers
    jerk_limit = 7.54             # distribution: the share of runs below this max |jerk| [m/s^3]
    figures = ["event", "worst"]  # distribution: of the paper's event (default), of each run's worst switch

- ``columns``: one column per controller x scenario x sample (in that order of scenario, sample,
  controller), rows: the E-to-H events (complete), engine stalls, the median and worst max |jerk| over the
  events, and the paper's event (max |jerk|, slip work, switch time).
- ``rows``: one row per scenario x sample (the extra command delay, the master, the plant preset and the
  sample where they vary), the paper's event's max |jerk|, slip work and switch time per controller.
- ``distribution``: per controller (and scenario, where there are several) the runs, completed runs,
  runs with a stall, the share of all runs that completed below ``jerk_limit``, and the median, 95th
  percentile (linear interpolation, NumPy's default) and worst of max |jerk|, slip work and switch time
  over the completed runs; with ``compare = [A, B]`` a paired table over the samples where both
  completed: how often A's figure is smaller, the median and the smallest reduction 1 - A/B. One such
  pair of tables per entry of ``figures``: ``event``, the paper's event (a run completed: its switch
  did); ``worst``, each figure's worst over the run's E-to-H events (a run completed: every switch did).

Controllers are named by their short label (``coordinated`` for DhtCoordinatedController) in ``columns``
and ``rows``, by their model name in ``distribution``. The metrics are those of the study's rows
(:func:`dht_harness.study.results.result_values`: the paper's event on WLTC class 3b, else the first event).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Sequence

import numpy as np

LAYOUTS = ("distribution", "columns", "rows")
#: what a distribution is of: the paper's event, or each run's worst switch
FIGURES = {"event": "the paper's event", "worst": "each run's worst E-to-H switch"}
#: the paper's vehicle test: the coordinated switch's max |jerk| [m/s^3]
JERK_LIMIT_DEFAULT = 7.54
#: (result column, heading, format) of the paper's event's figures
EVENT_FIGURES = (
    ("event_max_abs_jerk", "max abs jerk [m/s3]", "{:.2f}"),
    ("event_slip_work_J", "slip work [J]", "{:.0f}"),
    ("event_switch_time_s", "switch time [s]", "{:.2f}"),
)
#: the paper's event's figures in the columns layout (slip work to 0.1 J)
COLUMN_FORMATS = ("{:.2f}", "{:.1f}", "{:.2f}")
MASTER_NAMES = {"gauss-seidel": "Gauss-Seidel", "jacobi": "Jacobi"}


class SummaryError(ValueError):
    """A [summary] table that cannot be used (the caller turns it into its own error type)."""


@dataclass
class Summary:
    layout: str = "distribution"
    corner: str = ""
    sample_labels: Optional[List[str]] = None
    compare: Optional[List[str]] = None
    jerk_limit: float = JERK_LIMIT_DEFAULT
    figures: List[str] = field(default_factory=lambda: ["event"])

    def record(self) -> Dict[str, object]:
        return dict(self.__dict__)


def short(label: str) -> str:
    """``coordinated`` for DhtCoordinatedController (a label without the prefix and suffix stays)."""
    s = label[3:] if label.startswith("Dht") else label
    s = s[: -len("Controller")] if s.endswith("Controller") and len(s) > len("Controller") else s
    return s.lower() if s != label else label


def parse(where: str, table, n_samples: int, labels: Sequence[str]) -> Summary:
    """The [summary] table of a specification, checked (SummaryError, one line)."""
    if table is None:
        return Summary()
    if not isinstance(table, dict):
        raise SummaryError(f"{where}: summary must be a table ([summary])")
    allowed = ("layout", "corner", "sample_labels", "compare", "jerk_limit", "figures")
    unknown = [k for k in table if k not in allowed]
    if unknown:
        raise SummaryError(f"{where}: summary: unknown key {unknown[0]!r} (known: {', '.join(allowed)})")
    out = Summary()
    layout = table.get("layout", out.layout)
    if layout not in LAYOUTS:
        raise SummaryError(f"{where}: summary: layout {layout!r}: expected one of {', '.join(LAYOUTS)}")
    out.layout = layout
    corner = table.get("corner", "")
    if not isinstance(corner, str):
        raise SummaryError(f"{where}: summary: corner must be a string")
    out.corner = corner
    sl = table.get("sample_labels")
    if sl is not None:
        if not isinstance(sl, list) or not all(isinstance(x, str) for x in sl) or len(sl) != n_samples:
            raise SummaryError(f"{where}: summary: sample_labels must be {n_samples} string(s), one per sample")
        out.sample_labels = sl
    cmp_ = table.get("compare")
    if cmp_ is not None:
        names = [short(x) for x in labels]
        if not isinstance(cmp_, list) or len(cmp_) != 2 or not all(isinstance(x, str) for x in cmp_):
            raise SummaryError(f"{where}: summary: compare must name two controllers, e.g. [coordinated, baseline]")
        for x in cmp_:
            if x not in names and x not in labels:
                raise SummaryError(f"{where}: summary: compare: no controller {x!r} (the study has {', '.join(names)})")
        out.compare = cmp_
    lim = table.get("jerk_limit", out.jerk_limit)
    if isinstance(lim, bool) or not isinstance(lim, (int, float)) or not np.isfinite(lim) or lim <= 0:
        raise SummaryError(f"{where}: summary: jerk_limit must be a positive number [m/s^3]")
    out.jerk_limit = float(lim)
    figs = table.get("figures", out.figures)
    if not isinstance(figs, list) or not figs or not all(f in FIGURES for f in figs):
        raise SummaryError(f"{where}: summary: figures must be a list of {', '.join(FIGURES)}")
    out.figures = figs
    return out


def _f(x, fmt: str) -> str:
    return "-" if x is None or not np.isfinite(x) else fmt.format(x)


def _table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "| " + " | ".join("---" for _ in head) + " |"]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows])


def _events(row: Mapping[str, object]) -> List[Mapping[str, object]]:
    return json.loads(row.get("events_json") or "[]") if row.get("status") == "ok" else []


def _sample_label(s: Summary, k: int) -> str:
    return s.sample_labels[k] if s.sample_labels else f"sample {k + 1}"


def _columns(study, s: Summary, rows: Sequence[Mapping[str, object]], tasks) -> str:
    """One column per controller x scenario x sample: the whole-cycle rows."""
    nc, ns, nk = len(study.controllers), len(study.scenarios), len(study.samples)
    order = sorted(range(len(tasks)), key=lambda i: (tasks[i].scenario, tasks[i].sample, tasks[i].controller))
    head, cells = [s.corner], [[] for _ in range(4)]
    for i in order:
        t, r = tasks[i], rows[i]
        parts = [short(study.labels[t.controller])] if nc > 1 else []
        parts += [study.scenarios[t.scenario].name] if ns > 1 else []
        parts += [_sample_label(s, t.sample)] if nk > 1 else []
        head.append(", ".join(parts) or short(study.labels[t.controller]))
        evs = _events(r)
        jerks = [e["max_abs_jerk"] for e in evs if e.get("max_abs_jerk") is not None]
        median = float(np.median(jerks)) if jerks else None
        worst = max(jerks) if jerks else None
        cells[0].append(f"{len(evs)} ({sum(1 for e in evs if e.get('complete'))})" if r["status"] == "ok" else "failed")
        cells[1].append(str(r.get("engine_stalls")) if r.get("engine_stalls") is not None else "-")
        cells[2].append(f"{_f(median, '{:.2f}')} / {_f(worst, '{:.2f}')}")
        cells[3].append(
            ", ".join(_f(r.get(c), fmt) for (c, _, _), fmt in zip(EVENT_FIGURES, COLUMN_FORMATS)) if r["event"] else "-"
        )
    labels = [
        "E-to-H events (complete)",
        "engine stalls",
        "max \\|jerk\\| median / worst [m/s^3]",
        "paper's event: max \\|jerk\\| [m/s^3], slip work [J], switch time [s]",
    ]
    return _table(head, [[label] + c for label, c in zip(labels, cells)])


def _rows(study, s: Summary, rows: Sequence[Mapping[str, object]], tasks) -> str:
    """One row per scenario x sample: the paper's event's figures per controller."""
    scs = study.scenarios
    keys = []
    if len({sc.extra_cmd_delay_s for sc in scs}) > 1:
        keys.append(("extra command delay [ms]", lambda sc, k: f"{sc.extra_cmd_delay_s * 1000:g}"))
    if len({sc.master for sc in scs}) > 1:
        keys.append(("master", lambda sc, k: MASTER_NAMES.get(sc.master, sc.master)))
    if len({sc.plant_params for sc in scs}) > 1:
        keys.append(("plant", lambda sc, k: sc.plant_params or "default"))
    if len(study.samples) > 1:
        keys.append(("sample", lambda sc, k: _sample_label(s, k)))
    if not keys:
        keys.append(("scenario", lambda sc, k: sc.name))
    names = [short(x) for x in study.labels]
    head = [h for h, _ in keys] + [f"{n} {h}" for _, h, _ in EVENT_FIGURES for n in names]
    by = {(t.scenario, t.sample, t.controller): rows[i] for i, t in enumerate(tasks)}
    out = []
    for si, sc in enumerate(scs):
        for k in range(len(study.samples)):
            line = [f(sc, k) for _, f in keys]
            for c, _, fmt in EVENT_FIGURES:
                for ci in range(len(names)):
                    r = by.get((si, k, ci))
                    line.append(_f(r.get(c), fmt) if r and r["status"] == "ok" and r["event"] else "-")
            out.append(line)
    return _table(head, out)


def _stats(xs: Sequence[float], fmt: str) -> str:
    if not xs:
        return "-"
    a = np.asarray(xs, dtype=float)
    return " / ".join(fmt.format(v) for v in (np.median(a), np.percentile(a, 95), a.max()))


def _run_figures(kind: str, r: Mapping[str, object]):
    """(completed, [max |jerk|, slip work, switch time]) of one row: its paper's event (``event``) or the
    worst of each figure over its E-to-H events (``worst``); completed False leaves the figures None."""
    if r["status"] != "ok":
        return False, None
    if kind == "event":
        ok = bool(r["event"]) and r.get("event_complete") is True
        return ok, [r[c] for c, _, _ in EVENT_FIGURES] if ok else None
    evs = _events(r)
    if not evs or not all(e.get("complete") for e in evs):
        return False, None
    keys = [c[len("event_") :] for c, _, _ in EVENT_FIGURES]
    return True, [max(e[k] for e in evs) for k in keys]


def _distribution(study, s: Summary, rows: Sequence[Mapping[str, object]], tasks) -> str:
    """Per figure kind: per controller (and scenario) the counts, the share below the jerk limit and
    median / p95 / worst; the paired table where asked for."""
    parts = []
    for kind in s.figures:
        figs = [_run_figures(kind, r) for r in rows]
        parts.append(f"Of {FIGURES[kind]}:\n\n" + _spread(study, s, rows, tasks, figs))
        if s.compare:
            parts.append(_paired(study, s, tasks, figs))
    return "\n\n".join(parts)


def _spread(study, s: Summary, rows, tasks, figs) -> str:
    ns = len(study.scenarios)
    head = ["controller"] + (["scenario"] if ns > 1 else [])
    head += [
        "runs",
        "completed",
        "stalls",
        f"max abs jerk < {s.jerk_limit:g} m/s3",
        "max abs jerk [m/s3] median / p95 / worst",
        "slip work [J] median / p95 / worst",
        "switch time [s] median / p95 / worst",
    ]
    out = []
    for si, sc in enumerate(study.scenarios):
        for ci, label in enumerate(study.labels):
            idx = [i for i, t in enumerate(tasks) if t.controller == ci and t.scenario == si]
            done = [figs[i][1] for i in idx if figs[i][0]]
            below = sum(1 for f in done if f[0] < s.jerk_limit)
            stalls = sum(1 for i in idx if (rows[i].get("engine_stalls") or 0) > 0)
            out.append(
                [label]
                + ([sc.name] if ns > 1 else [])
                + [str(len(idx)), str(len(done)), str(stalls), f"{100.0 * below / len(idx):.1f} %" if idx else "-"]
                + [_stats([f[j] for f in done], fmt) for j, (_, _, fmt) in enumerate(EVENT_FIGURES)]
            )
    return _table(head, out)


def _paired(study, s: Summary, tasks, figs) -> str:
    """Run by run (same scenario and sample), A against B where both completed."""
    names = [short(x) for x in study.labels]
    a, b = (names.index(short(x)) for x in s.compare)
    by = {(t.scenario, t.sample, t.controller): figs[i] for i, t in enumerate(tasks)}
    ns = len(study.scenarios)
    head = (["scenario"] if ns > 1 else []) + [
        "metric",
        "runs",
        f"{names[a]} smaller",
        "median reduction",
        "smallest reduction",
    ]
    out = []
    for si, sc in enumerate(study.scenarios):
        pairs = []
        for k in range(len(study.samples)):
            fa, fb = by.get((si, k, a)), by.get((si, k, b))
            if fa and fb and fa[0] and fb[0]:
                pairs.append((fa[1], fb[1]))
        for j, (_, heading, _) in enumerate(EVENT_FIGURES):
            red = [1.0 - xa[j] / xb[j] for xa, xb in pairs if xb[j]]
            smaller = sum(1 for xa, xb in pairs if xa[j] < xb[j])
            out.append(
                ([sc.name] if ns > 1 else [])
                + [heading.split(" [")[0], str(len(pairs)), str(smaller)]
                + ([f"{100 * np.median(red):.1f} %", f"{100 * min(red):.1f} %"] if red else ["-", "-"])
            )
    return _table(head, out)


def markdown(study, summary: Summary, rows: Sequence[Mapping[str, object]]) -> str:
    """The summary table(s) of a study's rows (:func:`dht_harness.study.results.result_values`, in task order)."""
    tasks = study.tasks
    if len(rows) != len(tasks):
        raise ValueError(f"{len(rows)} rows for {len(tasks)} tasks")
    fn = {"columns": _columns, "rows": _rows, "distribution": _distribution}[summary.layout]
    return fn(study, summary, rows, tasks) + "\n"
