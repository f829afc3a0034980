"""Outputs of a run: result files (written atomically), the CSV of the recording, the tables.

Every result file is written to a temporary file in its folder and renamed to
its final name only once complete (:func:`atomic_open`): an interrupted run
(Ctrl-C, SIGTERM, a full disk) leaves no file under a final name that looks
complete, only what earlier runs wrote.

The CSV of a recording (:func:`write_csv`) starts with ``#`` comment lines (the
provenance block, then ``# units: ...`` with the unit of each column), then one
header line with the FMI names and one row per output interval.
:func:`read_csv` reads it back into a NumPy structured array of FMPy's layout
(``fmpy.util.plot_result(read_csv(path)[0])`` works); pandas reads it with
``pandas.read_csv(path, comment="#")``.

Tables are Markdown (pipe tables, padded so they read in a terminal too):
:func:`whole_cycle_table` (one column per controller), :func:`event_table`
(every E-to-H event, events matched across controllers by start time) and,
for WLTC class 3b only, :func:`paper_table` (the paper's figures against ours
on the event nearest 606.85 s).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import signal
import tempfile
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from ..metrics import PAPER, PAPER_EVENT_TIME_S, drive_summary, reduction_pct

_UMASK = os.umask(0)
os.umask(_UMASK)

#: model names of the paper's two strategies (the FMUs' modelName, not their file names)
BASELINE_MODEL = "DhtBaselineController"
COORDINATED_MODEL = "DhtCoordinatedController"


# ----------------------------------------------------------------------------- atomic files


@contextlib.contextmanager
def atomic_open(path: str, mode: str = "w", **kw):
    """Open a temporary file next to ``path``; rename it to ``path`` when the block completes.

    On any exception (KeyboardInterrupt included) the temporary file is removed and
    ``path`` is left as it was.
    """
    path = os.path.abspath(path)
    folder = os.path.dirname(path)
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=".partial", dir=folder)
    try:
        with os.fdopen(fd, mode, **kw) as fh:
            yield fh
        os.chmod(tmp, 0o666 & ~_UMASK)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def check_out_dir(path: str) -> str:
    """Create the output folder (and plots/) and prove it writable, before anything runs."""
    p = os.path.abspath(path)
    for d in (p, os.path.join(p, "plots")):
        if os.path.exists(d) and not os.path.isdir(d):
            raise OSError(f"output folder {d}: exists and is not a folder")
    try:
        os.makedirs(p, exist_ok=True)
        with tempfile.TemporaryFile(dir=p):
            pass
    except OSError as e:
        raise OSError(f"output folder {p}: cannot write there ({e.strerror or e})") from None
    return p


#: the record of the result sets in an output folder: set key -> the files of the set (relative paths)
SETS_FILE = ".dht-harness-sets.json"


@contextlib.contextmanager
def _signals_deferred():
    """SIGINT and SIGTERM held back (delivered when the block ends): the block runs to its end."""

    sigs = {signal.SIGINT, signal.SIGTERM}
    try:
        old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    except (AttributeError, ValueError, OSError):  # no pthread_sigmask (Windows) or not the main thread
        old = None
    try:
        yield
    finally:
        if old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _remove_stale(folder: str, prefix: str) -> None:
    """Remove the staging folders of this set left by a command that was killed (SIGKILL, a power cut):
    those whose process (the number after the prefix) no longer runs."""

    for name in os.listdir(folder):
        if not name.startswith(prefix):
            continue
        pid = name[len(prefix) :].split("-", 1)[0]
        if not pid.isdigit():
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            shutil.rmtree(os.path.join(folder, name), ignore_errors=True)
        except OSError:  # it runs (another user's process): not ours to remove
            pass


class ResultSet:
    """The files of one command, whole or absent in the output folder.

    The command writes into :attr:`staging` (a hidden folder inside the output folder, on the same file
    system); :meth:`commit` moves every file of it into place, removes the files of the previous set of
    the same key (``run NAME``, ``compare``, ``study``, ``calibrate``) that the new set does not have,
    and records the set in ``.dht-harness-sets.json``. The commit runs with SIGINT and SIGTERM held
    back. Until it, the output folder is untouched: an interrupted command (Ctrl-C, SIGTERM, an error)
    leaves the previous set whole, and :meth:`discard` (or leaving the ``with`` block by an exception)
    removes the staging folder. Files of other sets and any other file in the folder are left alone.
    """

    def __init__(self, out: str, key: str):
        self.final = check_out_dir(out)
        self.key = key
        stem = "".join(c if c.isalnum() or c in "-_" else "-" for c in key)
        _remove_stale(self.final, f".{stem}.staging-")
        self.staging = tempfile.mkdtemp(prefix=f".{stem}.staging-{os.getpid()}-", dir=self.final)
        os.makedirs(os.path.join(self.staging, "plots"), exist_ok=True)

    def __enter__(self) -> ResultSet:
        return self

    def __exit__(self, exc_type, exc, tb):
        self.discard()
        return False

    def final_path(self, path: str) -> str:
        """Where a file written under the staging folder ends up."""
        rel = os.path.relpath(os.path.abspath(path), self.staging)
        return path if rel.startswith(os.pardir) else os.path.join(self.final, rel)

    def _files(self) -> List[str]:
        out = []
        for root, _, names in os.walk(self.staging):
            for n in names:
                out.append(os.path.relpath(os.path.join(root, n), self.staging))
        return sorted(out)

    def sets(self) -> Dict[str, List[str]]:
        path = os.path.join(self.final, SETS_FILE)
        try:
            with open(path) as fh:
                doc = json.load(fh)
            return {str(k): [str(f) for f in v] for k, v in doc.get("sets", {}).items()}
        except (OSError, ValueError, AttributeError, TypeError):
            return {}

    def commit(self) -> List[str]:
        """Move the new set into place (returns its files' final paths)."""
        new = self._files()
        with _signals_deferred():
            sets = self.sets()
            for rel in new:
                dst = os.path.join(self.final, rel)
                os.makedirs(os.path.dirname(dst), exist_ok=True)
                os.replace(os.path.join(self.staging, rel), dst)
            keep = set(new)
            for rel in sets.get(self.key, []):
                if rel not in keep and not os.path.isabs(rel) and os.pardir not in rel.split(os.sep):
                    with contextlib.suppress(OSError):
                        os.unlink(os.path.join(self.final, rel))
            sets[self.key] = new
            write_json({"sets": sets}, os.path.join(self.final, SETS_FILE))
            self.discard()
        return [os.path.join(self.final, rel) for rel in new]

    def discard(self) -> None:

        shutil.rmtree(self.staging, ignore_errors=True)


# ----------------------------------------------------------------------------- CSV


def _csv_table(data: np.ndarray):
    names = data.dtype.names
    fmts = []
    for n in names:
        kind = data.dtype[n].kind
        fmts.append("%d" if kind in "iub" else ("%.3f" if n == "time" else "%.7g"))
    cols = [data[n].astype(np.int64) if data.dtype[n].kind in "ub" else data[n] for n in names]
    table = np.empty(len(data), dtype=[(n, c.dtype) for n, c in zip(names, cols)])
    for n, c in zip(names, cols):
        table[n] = c
    return names, fmts, table


def write_csv(
    data: np.ndarray, path: str, comments: Sequence[str] = (), units: Optional[Mapping[str, str]] = None
) -> str:
    """The recorded signals (header = FMI names), written atomically.

    comments: lines written first, each prefixed with '# '; units: column -> unit, written
    as a '# units: ...' line (one field per column) just before the header.
    """
    names, fmts, table = _csv_table(data)
    with atomic_open(path, "w") as fh:
        for line in comments:
            fh.write(f"# {line}\n")
        if units is not None:
            fh.write("# units: " + ",".join(units.get(n, "") for n in names) + "\n")
        fh.write(",".join(names) + "\n")
        np.savetxt(fh, table, fmt=fmts, delimiter=",")
    return path


def read_csv(path: str) -> Tuple[np.ndarray, Dict[str, object]]:
    """A result CSV of :func:`write_csv`: (structured array of float64 columns, {"units": {...}, "comments": [...]})."""
    comments, header, body_start = [], None, 0
    with open(path) as fh:
        for i, line in enumerate(fh):
            if line.startswith("#"):
                comments.append(line[1:].strip())
                continue
            header = line.rstrip("\n").split(",")
            body_start = i + 1
            break
    if header is None:
        raise ValueError(f"{path}: no header line")
    rows = np.loadtxt(path, delimiter=",", skiprows=body_start, ndmin=2)
    data = np.empty(len(rows), dtype=[(n, np.float64) for n in header])
    for j, n in enumerate(header):
        data[n] = rows[:, j]
    units = {}
    for c in comments:
        if c.startswith("units:"):
            units = dict(zip(header, (u.strip() for u in c[len("units:") :].strip().split(","))))
    return data, {"units": units, "comments": comments}


def every(data: np.ndarray, interval: float, t0: Optional[float] = None) -> np.ndarray:
    """The rows at t0 + k*interval (t0: the first row's time)."""
    t = data["time"]
    if len(t) == 0:
        return data
    t0 = float(t[0]) if t0 is None else t0
    q = (t - t0) / interval
    return data[np.abs(q - np.round(q)) < 1e-6]


# ----------------------------------------------------------------------------- JSON


def clean_value(obj):
    """JSON-safe copy: NaN/inf -> None, NumPy scalars -> Python."""
    if isinstance(obj, dict):
        return {str(k): clean_value(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean_value(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        x = float(obj)
        return None if not math.isfinite(x) else x
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_json(obj, path: str, indent: Optional[int] = 2) -> str:
    """``obj`` as JSON (NaN and infinities as null), written whole or not at all; ``indent`` None: compact."""
    with atomic_open(path, "w") as fh:
        json.dump(clean_value(obj), fh, indent=indent)
        fh.write("\n")
    return path


def write_text(text: str, path: str) -> str:
    with atomic_open(path, "w") as fh:
        fh.write(text)
    return path


# ----------------------------------------------------------------------------- tables


def _f(x, fmt="{:.2f}"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return fmt.format(x)


def md_table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A Markdown pipe table, columns padded to their widest cell (first column left, others right)."""
    esc = lambda c: str(c).replace("|", "\\|")  # noqa: E731
    cells = [[esc(c) for c in head]] + [[esc(c) for c in r] for r in rows]
    w = [max(3, *(len(r[i]) for r in cells)) for i in range(len(head))]
    line = lambda r: "| " + " | ".join(c.ljust(w[i]) if i == 0 else c.rjust(w[i]) for i, c in enumerate(r)) + " |"  # noqa: E731
    sep = "| " + " | ".join(("-" * w[i]) if i == 0 else ("-" * (w[i] - 1) + ":") for i in range(len(head))) + " |"
    return "\n".join([line(cells[0]), sep] + [line(r) for r in cells[1:]])


def reference_index(models: Sequence[str]) -> int:
    """The run the others are compared with: the first running the paper's baseline, else the first."""
    for i, m in enumerate(models):
        if m == BASELINE_MODEL:
            return i
    return 0


def _jr(d):
    return "-" if not d else f"[{d['jerk_min']:.2f}, {d['jerk_max']:.2f}]"


def paper_table(runs: Sequence[Tuple[str, str, Optional[Mapping]]]) -> str:
    """The paper's figures against ours on its event (WLTC class 3b only).

    runs: (label, model name, EventMetrics dict of the event nearest 606.85 s or None), in
    column order; reductions are given for every run against the reference (:func:`reference_index`).
    """
    pb, pc, pr, pt = PAPER["baseline"], PAPER["coordinated"], PAPER["reduction_pct"], PAPER["vehicle_test"]
    ref = reference_index([m for _, m, _ in runs])
    rl, _, rev = runs[ref]
    others = [i for i in range(len(runs)) if i != ref]
    g = lambda d, k: (d or {}).get(k)  # noqa: E731

    def red(i, key, kind):
        a, b = g(rev, key), g(runs[i][2], key)
        if a is None or b is None:
            return "-"
        return f"{b - a:+.2f} s" if kind == "time" else _f(reduction_pct(a, b), "{:.1f} %")

    def paper(d, key, fmt="{:.2f}"):
        return _f(d.get(key), fmt) if key in d else ""

    spec = [
        ("event start [s]", (paper(pb, "t_start"), paper(pc, "t_start"), "", ""), lambda d: _f(g(d, "t_start")), None),
        ("jerk range [m/s^3]", ("", _jr(pc), "", ""), _jr, None),
        (
            "max |jerk| [m/s^3]",
            (paper(pb, "max_abs_jerk"), paper(pc, "max_abs_jerk"), f"{pr['jerk']:.1f} %", paper(pt, "max_abs_jerk")),
            lambda d: _f(g(d, "max_abs_jerk")),
            ("max_abs_jerk", "pct"),
        ),
        (
            "slip work [J]",
            (
                paper(pb, "slip_work_J", "{:.1f}"),
                paper(pc, "slip_work_J", "{:.1f}"),
                f"{pr['slip_work']:.1f} %",
                paper(pt, "slip_work_J", "{:.0f}"),
            ),
            lambda d: _f(g(d, "slip_work_J"), "{:.1f}"),
            ("slip_work_J", "pct"),
        ),
        (
            "switch time [s]",
            (
                paper(pb, "switch_time_s"),
                paper(pc, "switch_time_s"),
                f"{pc['switch_time_s'] - pb['switch_time_s']:+.2f} s",
                paper(pt, "switch_time_s"),
            ),
            lambda d: _f(g(d, "switch_time_s")),
            ("switch_time_s", "time"),
        ),
        ("max acceleration [m/s^2]", ("", "", "", paper(pt, "max_accel")), lambda d: _f(g(d, "max_accel")), None),
    ]
    head = [
        f"paper's event (nearest {PAPER_EVENT_TIME_S} s)",
        "paper baseline (Fig. 13)",
        "paper coordinated (Fig. 14)",
        "paper reduction",
        "paper vehicle test (Table 3)",
    ]
    head += [label for label, _, _ in runs]
    head += [f"{runs[i][0]} vs {rl}" for i in others]
    rows = []
    for label, paper, cell, redspec in spec:
        row = [label, *paper, *(cell(ev) for _, _, ev in runs)]
        row += [red(i, *redspec) if redspec else "" for i in others]
        rows.append(row)
    return md_table(head, rows)


def _median_worst(s: Mapping, key: str, fmt: str) -> str:
    d = s.get(key) or {}
    return f"{_f(d.get('median'), fmt)} / {_f(d.get('worst'), fmt)}"


def whole_cycle_table(runs: Sequence[Tuple[str, Mapping]]) -> str:
    """One column per run (label, run document with the metrics of :func:`metrics.evaluate`)."""

    def band(m):
        b = m.get("speed_band") or {}
        if not b:
            return "-"
        txt = f"{b['max_dev_kmh']:.2f}"
        if "inside_regulation_band" in b:
            txt += (
                ", inside"
                if b["inside_regulation_band"]
                else f", outside by {b['max_excess_kmh']:.2f} at {b['t_max_excess_s']:.1f} s"
            )
        return txt

    def energy(m):
        e, ref = m.get("positive_tractive_energy_kWh"), m.get("positive_tractive_energy_trace_kWh")
        if e is None:
            return "-"
        return f"{e:.3f}" + (f" ({100 * (e / ref - 1):+.1f} %)" if ref else "")

    trace = next(
        (m.get("positive_tractive_energy_trace_kWh") for _, m in runs if m.get("positive_tractive_energy_trace_kWh")),
        None,
    )
    rows = [
        ["E-to-H events (complete)"] + [f"{m['summary']['count']} ({m['summary']['complete']})" for _, m in runs],
    ]
    if any(m.get("engine_stalls") is not None for _, m in runs):
        rows.append(["engine stalls"] + [_f(m.get("engine_stalls"), "{:d}") for _, m in runs])
    rows += [
        ["max |jerk| [m/s^3], median / worst"]
        + [_median_worst(m["summary"], "max_abs_jerk", "{:.2f}") for _, m in runs],
        ["slip work [J], median / worst"] + [_median_worst(m["summary"], "slip_work_J", "{:.0f}") for _, m in runs],
        ["switch time [s], median / worst"] + [_median_worst(m["summary"], "switch_time_s", "{:.2f}") for _, m in runs],
        ["max |v - v_target| [km/h] (band +-2 km/h, +-1 s)"] + [band(m) for _, m in runs],
        [f"positive tractive energy at the wheels [kWh] (trace: {_f(trace, '{:.2f}')})"] + [energy(m) for _, m in runs],
        ["co-simulation wall time through FMPy [s]"]
        + [_f((m.get("wall_time_s") or {}).get("stepping"), "{:.1f}") for _, m in runs],
    ]
    return md_table([""] + [label for label, _ in runs], rows)


#: the causes of a whole-drive episode in the order of the table (dht_eval's classes, docs/design.md 5b)
DRIVE_CLASSES = (
    ("stop", "stop"),
    ("launch", "launch"),
    ("tip", "tip-in/tip-out"),
    ("e2h", "E-to-H switch"),
    ("h2e", "H-to-E"),
    ("shift", "gear shift"),
    ("abort", "abort (mode 11)"),
    ("lost", "lost measurements (mode 12)"),
    ("cruise", "cruise"),
)


def whole_drive_table(runs: Sequence[Tuple[str, Mapping]]) -> str:
    """The whole-drive driveability of each run (the ``drive`` block of the metrics), one column per run."""
    drives = [(label, m.get("drive") or {}) for label, m in runs]
    comfort = next((d["options"]["comfort_mps3"] for _, d in drives if d), 2.5)

    def worst(d):
        if not d:
            return "-"
        return f"{_f(d['max_abs_jerk'])} at {_f(d['t_max_abs_jerk'], '{:.1f}')} s ({d['class_max_abs_jerk']})"

    def above(d):
        sa = d.get("seconds_above") or {}
        return " / ".join(_f(sa.get(k)) for k in ("2.5", "5.39", "10")) if d else "-"

    def cls(d, c):
        st = (d.get("classes") or {}).get(c)
        if not st or not st["count"]:
            return "0" if st else "-"
        return f"{st['count']}: {_f(st['worst'])} / {_f(st['median'])} / {_f(st['p95'])}"

    rows = [
        ["worst |jerk| [m/s^3] (where, cause)"] + [worst(d) for _, d in drives],
        ["seconds above 2.5 / 5.39 / 10 m/s^3 [s]"] + [above(d) for _, d in drives],
        [f"episodes above {comfort:g} m/s^3"] + [_f(len(d["episodes"]), "{:d}") if d else "-" for _, d in drives],
    ]
    rows += [
        [f"{label}: count: worst / median / p95 [m/s^3]"] + [cls(d, c) for _, d in drives] for c, label in DRIVE_CLASSES
    ]
    rows += [
        ["roll-back: lowest speed [km/h]"] + [_f(d.get("rollback_kmh")) for _, d in drives],
        ["brake chatter at rest [reversals/s] (time at rest [s])"]
        + [f"{_f(d.get('brake_chatter_per_s'), '{:.1f}')} ({_f(d.get('rest_s'), '{:.0f}')})" for _, d in drives],
        ["entries into mode 11 / mode 12"]
        + [f"{d['entries_abort']} / {d['entries_lost']}" if d else "-" for _, d in drives],
    ]
    return md_table([""] + [label for label, _ in drives], rows)


def match_events(runs: Sequence[Tuple[str, Mapping]], tol_s: float = 2.0) -> List[List[Optional[Mapping]]]:
    """Rows of events, one column per run: events whose starts lie within tol_s of the row's first."""
    allev = sorted(((e["t_start"], j, e) for j, (_, m) in enumerate(runs) for e in m["events"]), key=lambda x: x[0])
    rows: List[List[Optional[Mapping]]] = []
    starts: List[float] = []
    for t, j, e in allev:
        if rows and t - starts[-1] <= tol_s and rows[-1][j] is None:
            rows[-1][j] = e
            continue
        row: List[Optional[Mapping]] = [None] * len(runs)
        row[j] = e
        rows.append(row)
        starts.append(t)
    return rows


def event_table(runs: Sequence[Tuple[str, Mapping]]) -> str:
    """Every E-to-H event, side by side: start, then max |jerk|, slip work, switch time per run."""
    head = ["event", "start [s]"]
    for label, _ in runs:
        head += [f"{label}: max |jerk| [m/s^3]", f"{label}: slip work [J]", f"{label}: switch time [s]"]
    rows = []
    for k, row in enumerate(match_events(runs), 1):
        first = next(e for e in row if e is not None)
        cells = [str(k), f"{first['t_start']:.2f}"]
        for e in row:
            if e is None:
                cells += ["-", "-", "-"]
            else:
                mark = "" if e["complete"] else " (incomplete)"
                cells += [_f(e["max_abs_jerk"]), _f(e["slip_work_J"], "{:.0f}"), _f(e["switch_time_s"]) + mark]
        rows.append(cells)
    if not rows:
        return "(no E-to-H event)"
    return md_table(head, rows)


# ----------------------------------------------------------------------------- text summaries


def format_run_summary(name: str, m: Mapping, elapsed_s: Optional[float] = None) -> str:
    s = m["summary"]
    lines = [
        f"{name}: {s['count']} E-to-H events, {s['complete']} complete"
        + (f" (incomplete at {s['incomplete_at_s']} s)" if s["incomplete_at_s"] else "")
    ]
    if m.get("engine_stalls"):
        lines[0] += f", {m['engine_stalls']} engine stall(s)"
    for key, label, fmt in (
        ("max_abs_jerk", "max |jerk| [m/s^3]", "{:.2f}"),
        ("slip_work_J", "slip work [J]", "{:.0f}"),
        ("switch_time_s", "switch time [s]", "{:.2f}"),
    ):
        d = s.get(key) or {}
        lines.append(
            f"  {label}: median {_f(d.get('median'), fmt)}, worst {_f(d.get('worst'), fmt)}"
            f" (event at {_f(d.get('worst_at_s'), '{:.2f}')} s)"
        )
    b = m.get("speed_band")
    if b:
        txt = (
            f"  speed: max |v - v_target| = {b['max_dev_kmh']:.2f} km/h at {b['t_max_dev_s']:.2f} s, "
            f"{100 * b['fraction_outside']:.1f} % of the time outside +-{b['band_kmh']:g} km/h"
        )
        if "max_excess_kmh" in b:
            txt += "; regulation band (+-2 km/h, +-1 s): " + (
                "inside"
                if b["inside_regulation_band"]
                else f"OUTSIDE by {b['max_excess_kmh']:.2f} km/h at {b['t_max_excess_s']:.2f} s"
            )
        lines.append(txt)
    e = m.get("positive_tractive_energy_kWh")
    if e is not None:
        ref = m.get("positive_tractive_energy_trace_kWh")
        lines.append(
            f"  positive tractive energy at the wheels: {e:.3f} kWh"
            + (f" (target trace {ref:.3f} kWh, {100 * (e / ref - 1):+.1f} %)" if ref else "")
        )
    if m.get("drive"):
        lines.append(drive_summary(m["drive"]))
    if elapsed_s is not None:
        lines.append(f"  co-simulation wall time: {elapsed_s:.2f} s")
    return "\n".join(lines)


def format_event(em: Mapping) -> str:
    return (
        f"start {em['t_start']:.2f} s, switch {em['switch_time_s']:.2f} s, "
        f"jerk [{em['jerk_min']:.2f}, {em['jerk_max']:.2f}] m/s^3, slip work {em['slip_work_J']:.1f} J, "
        f"max accel {em['max_accel']:.2f} m/s^2" + ("" if em["complete"] else f" (incomplete: {em['end_reason']})")
    )
