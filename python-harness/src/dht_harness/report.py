"""Outputs of a run: CSV of the recording, JSON of the metrics, the comparison table."""
from __future__ import annotations

import json
import math
import os
from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from .metrics import PAPER, compare_events


def write_csv(data: np.ndarray, path: str) -> str:
    """Every recorded signal at every communication step (header = FMI names)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    names = data.dtype.names
    fmts = []
    for n in names:
        kind = data.dtype[n].kind
        fmts.append("%d" if kind in "iub" else ("%.3f" if n == "time" else "%.7g"))
    cols = [data[n].astype(np.int64) if data.dtype[n].kind in "ub" else data[n] for n in names]
    table = np.empty(len(data), dtype=[(n, c.dtype) for n, c in zip(names, cols)])
    for n, c in zip(names, cols):
        table[n] = c
    with open(path, "w") as fh:
        fh.write(",".join(names) + "\n")
        np.savetxt(fh, table, fmt=fmts, delimiter=",")
    return path


def _clean(obj):
    """JSON-safe copy: NaN/inf -> None, NumPy scalars -> Python."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        x = float(obj)
        return None if not math.isfinite(x) else x
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_json(obj, path: str) -> str:
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as fh:
        json.dump(_clean(obj), fh, indent=2)
        fh.write("\n")
    return path


def comparison(base_event: Optional[Mapping], coord_event: Optional[Mapping]) -> dict:
    """Our reductions on the paper's event next to the paper's."""
    out = {"paper": PAPER}
    if base_event and coord_event:
        out["ours"] = compare_events(base_event, coord_event)
    return out


def _f(x, fmt="{:.2f}"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return fmt.format(x)


def format_table(base: Optional[Mapping], coord: Optional[Mapping], title: str = "") -> str:
    """The comparison table: paper (simulation, vehicle test) vs ours, baseline vs coordinated.

    base / coord: EventMetrics dicts of the paper's event (either may be None).
    """
    pb, pc, pr, pt = PAPER["baseline"], PAPER["coordinated"], PAPER["reduction_pct"], PAPER["vehicle_test"]
    ours = compare_events(base, coord) if (base and coord) else {}
    g = lambda d, k: (d or {}).get(k)  # noqa: E731

    def jr(d):
        if not d:
            return "-"
        return f"[{d['jerk_min']:.2f}, {d['jerk_max']:.2f}]"

    rows = [
        ("event start [s]", "606.84", "606.85", "-", "-", _f(g(base, "t_start")), _f(g(coord, "t_start")), "-"),
        ("jerk range [m/s^3]", "-", "[-2.65, 5.39]", "-", "-", jr(base), jr(coord), "-"),
        ("max |jerk| [m/s^3]", "20.61", "5.39", "73.8 %", "7.54", _f(g(base, "max_abs_jerk")),
         _f(g(coord, "max_abs_jerk")), _f(ours.get("jerk_reduction_pct"), "{:.1f} %")),
        ("slip work [J]", "2185.2", "1340.7", "38.6 %", "1540", _f(g(base, "slip_work_J"), "{:.1f}"),
         _f(g(coord, "slip_work_J"), "{:.1f}"), _f(ours.get("slip_work_reduction_pct"), "{:.1f} %")),
        ("switch time [s]", "1.14", "1.16", "+0.02 s", "1.26", _f(g(base, "switch_time_s")),
         _f(g(coord, "switch_time_s")), _f(ours.get("switch_time_increase_s"), "{:+.2f} s")),
        ("max accel [m/s^2]", "-", "-", "-", "2.59", _f(g(base, "max_accel")), _f(g(coord, "max_accel")), "-"),
    ]
    head = ("metric (paper's event)", "paper base", "paper coord", "paper red.", "veh. test",
            "our base", "our coord", "our red.")
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    line = lambda r: "  ".join(str(c).ljust(w) if i == 0 else str(c).rjust(w) for i, (c, w) in enumerate(zip(r, widths)))  # noqa: E731
    out = []
    if title:
        out.append(title)
    out.append(line(head))
    out.append("  ".join("-" * w for w in widths))
    out += [line(r) for r in rows]
    out.append("paper: simulation Figures 13 (baseline) / 14 (coordinated), reductions from Section 3.4; "
               "vehicle test Table 3 (coordinated)")
    return "\n".join(out)


def format_run_summary(name: str, m: Mapping, elapsed_s: Optional[float] = None) -> str:
    s = m["summary"]
    lines = [f"{name}: {s['count']} E-to-H events, {s['complete']} complete"
             + (f" (incomplete at {s['incomplete_at_s']} s)" if s["incomplete_at_s"] else "")]
    for key, label, fmt in (("max_abs_jerk", "max |jerk| [m/s^3]", "{:.2f}"), ("slip_work_J", "slip work [J]", "{:.0f}"),
                            ("switch_time_s", "switch time [s]", "{:.2f}")):
        d = s.get(key) or {}
        lines.append(f"  {label}: median {_f(d.get('median'), fmt)}, worst {_f(d.get('worst'), fmt)}"
                     f" (event at {_f(d.get('worst_at_s'), '{:.2f}')} s)")
    b = m.get("speed_band")
    if b:
        txt = f"  speed: max |v - v_target| = {b['max_dev_kmh']:.2f} km/h at {b['t_max_dev_s']:.2f} s"
        if "max_excess_kmh" in b:
            txt += (f"; regulation band (+-2 km/h, +-1 s): "
                    f"{'inside' if b['inside_regulation_band'] else 'OUTSIDE by %.2f km/h at %.2f s' % (b['max_excess_kmh'], b['t_max_excess_s'])}")
        lines.append(txt)
    e = m.get("positive_tractive_energy_kWh")
    if e is not None:
        ref = m.get("positive_tractive_energy_trace_kWh")
        lines.append(f"  positive tractive energy at the wheels: {e:.3f} kWh"
                     + (f" (target trace {ref:.3f} kWh, {100 * (e / ref - 1):+.1f} %)" if ref else ""))
    if elapsed_s is not None:
        lines.append(f"  co-simulation wall time: {elapsed_s:.2f} s")
    return "\n".join(lines)
