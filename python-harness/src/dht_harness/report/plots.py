"""Figures (Matplotlib, Agg backend; PNG, SVG or PDF by the file's extension): per-event panels
after the paper's Figures 13/14, the whole-cycle overview, and the side-by-side comparison of one
event across controllers. Files are written atomically (:func:`dht_harness.report.outputs.atomic_open`).

The paper's jerk band (Fig. 13 / Fig. 14) is drawn only when the caller passes it
(:func:`paper_reference`): the command line does so for WLTC class 3b, for the controllers whose
modelName is one of the paper's two strategies."""

from __future__ import annotations

import os
from typing import Mapping, Optional, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..metrics import PAPER  # noqa: E402
from .outputs import BASELINE_MODEL, COORDINATED_MODEL, atomic_open  # noqa: E402

FORMATS = ("png", "svg", "pdf")
#: the recorded columns the event panels draw (the rest of a record may be dropped before plotting)
FIGURE_COLUMNS = (
    "time",
    "v_target",
    "v_veh",
    "mode",
    "w_eng",
    "w_in",
    "w_out",
    "w_isg",
    "w_tm",
    "sync_state",
    "sync_cmd",
    "T_eng",
    "T_isg",
    "T_tm",
    "T_clutch",
    "T_eng_req",
    "p_clutch_cmd",
    "p_clutch",
)

RPM = 30.0 / np.pi
GEAR_RATIOS = {1: 1.553, 2: 0.873}
COMFORT_JERK = 10.0  # m/s^3, a common comfort limit for longitudinal jerk
STAGE_NAMES = {1: "1 EV", 2: "2 crank", 3: "3 fired", 4: "4 C0 lock", 5: "5 S0 in", 6: "6 torque", 7: "7 HEV"}
PRE_S, POST_S = 1.0, 1.5

COLORS = {
    "eng": "tab:red",
    "in": "tab:blue",
    "out": "tab:green",
    "isg": "tab:orange",
    "tm": "tab:purple",
    "clutch": "black",
}


def _has(data, name):
    return name in data.dtype.names


def _gear_ratio(data, sel, ratios=None):
    ratios = ratios or GEAR_RATIOS
    key = "sync_state" if _has(data, "sync_state") else ("sync_cmd" if _has(data, "sync_cmd") else None)
    if key is None:
        return np.full(sel.sum(), ratios[1])
    s = data[key][sel]
    # while in neutral, show the ratio of the gear last engaged/commanded
    g = np.where(s == 2, ratios[2], np.where(s == 1, ratios[1], np.nan))
    if np.isnan(g).all():
        if _has(data, "sync_cmd"):
            c = data["sync_cmd"][sel]
            g = np.where(c == 2, ratios[2], ratios[1]).astype(float)
        else:
            g = np.full(sel.sum(), ratios[1])
    # fill neutral gaps with the nearest defined value
    idx = np.where(~np.isnan(g), np.arange(len(g)), 0)
    np.maximum.accumulate(idx, out=idx)
    g = g[idx]
    if np.isnan(g[0]):
        first = np.flatnonzero(~np.isnan(g))
        g[np.isnan(g)] = g[first[0]] if len(first) else ratios[1]
    return g


def _stage_lines(axes, em, t0=0.0):
    st = {int(k): v for k, v in (em.get("stage_times") or {}).items()}
    last, level = None, 0
    for k, tv in sorted(st.items(), key=lambda kv: kv[1]):
        for ax in axes:
            ax.axvline(tv - t0, color="0.6", lw=0.7, ls=":", zorder=0)
        # stagger the labels of stages that follow each other closely
        level = (level + 1) % 3 if last is not None and tv - last < 0.08 else 0
        last = tv
        axes[0].annotate(
            str(k),
            (tv - t0, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(2, -10 - 9 * level),
            textcoords="offset points",
            fontsize=8,
            color="0.3",
        )


def _event_panels(axes, data, j, em, sel, t0=0.0, p_max=1.2e6, paper_ref=None, legend=True, ratios=None):
    t = data["time"][sel] - t0
    ax = axes[0]
    ax.plot(t, data["w_eng"][sel] * RPM, color=COLORS["eng"], label="engine")
    ax.plot(t, data["w_in"][sel] * RPM, color=COLORS["in"], lw=2.2, label="input shaft")
    if _has(data, "w_out"):
        ax.plot(
            t,
            data["w_out"][sel] * _gear_ratio(data, sel, ratios) * RPM,
            color=COLORS["out"],
            ls="--",
            label="output shaft x ig",
        )
    if _has(data, "w_isg"):
        ax.plot(t, data["w_isg"][sel] * RPM, color=COLORS["isg"], label="ISG")
    if _has(data, "w_tm"):
        ax.plot(t, data["w_tm"][sel] * RPM, color=COLORS["tm"], label="TM")
    ax.set_ylabel("speed [r/min]")

    ax = axes[1]
    for name, key, lab in (
        ("T_eng", "eng", "engine"),
        ("T_isg", "isg", "ISG"),
        ("T_tm", "tm", "TM"),
        ("T_clutch", "clutch", "clutch C0"),
    ):
        if _has(data, name):
            ax.plot(t, data[name][sel], color=COLORS[key], label=lab)
    if _has(data, "T_eng_req"):
        ax.plot(t, data["T_eng_req"][sel], color=COLORS["eng"], lw=0.8, ls=":", label="engine request")
    ax.set_ylabel("torque [N.m]")

    ax = axes[2]
    if _has(data, "p_clutch_cmd"):
        ax.plot(t, 100 * data["p_clutch_cmd"][sel] / p_max, color="0.4", ls="--", label="command")
    if _has(data, "p_clutch"):
        ax.plot(t, 100 * data["p_clutch"][sel] / p_max, color="black", label="actual")
    ax.set_ylabel("C0 pressure\n[% of p_max]")

    ax = axes[3]
    ax.step(t, data["mode"][sel], where="post", color="tab:brown")
    ax.set_yticks(range(1, 8))
    ax.set_yticklabels([STAGE_NAMES[k] for k in range(1, 8)], fontsize=6.5)
    ax.set_ylim(0.5, max(7.5, float(np.max(data["mode"][sel])) + 0.5))
    ax.set_ylabel("mode\n(stage)")

    ax = axes[4]
    ax.plot(t, j[sel], color="tab:blue", label="jerk (10 Hz filtered)")
    ax.axhline(COMFORT_JERK, color="tab:red", lw=0.8, ls="--", label=f"±{COMFORT_JERK:.0f} m/s³ comfort limit")
    ax.axhline(-COMFORT_JERK, color="tab:red", lw=0.8, ls="--")
    if paper_ref:
        for i, y in enumerate(paper_ref["lines"]):
            ax.axhline(y, color="tab:green", lw=0.9, ls="-.", label=paper_ref["label"] if i == 0 else None)
    lim = max(
        COMFORT_JERK,
        *(abs(y) for y in (paper_ref or {}).get("lines", ())),
        float(np.nanmax(np.abs(j[sel]))) if np.isfinite(j[sel]).any() else 0.0,
    )
    ax.set_ylim(-1.15 * lim, 1.15 * lim)
    ax.set_ylabel("jerk [m/s³]")

    ax = axes[5]
    ax.plot(t, data["v_veh"][sel] * 3.6, color="black", label="vehicle")
    if _has(data, "v_target"):
        ax.plot(t, data["v_target"][sel] * 3.6, color="0.5", ls="--", label="target")
    ax.set_ylabel("speed [km/h]")
    for a in axes:
        a.grid(True, lw=0.3, alpha=0.6)
        if legend and a.get_legend_handles_labels()[0]:
            a.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.005, 0.5), frameon=False)
    _stage_lines(axes, em, t0)


def paper_reference(model_name: Optional[str]):
    """The paper's jerk band for one of its two strategies (by the FMU's modelName), else None."""
    if model_name == BASELINE_MODEL:
        v = PAPER["baseline"]["max_abs_jerk"]
        return {"lines": (v, -v), "label": f"paper Fig. 13: max |j|\n{v} m/s³"}
    if model_name == COORDINATED_MODEL:
        c = PAPER["coordinated"]
        return {
            "lines": (c["jerk_min"], c["jerk_max"]),
            "label": f"paper Fig. 14:\n[{c['jerk_min']}, {c['jerk_max']}] m/s³",
        }
    return None


def _title_metrics(em):
    return (
        f"switch {em['switch_time_s']:.2f} s, jerk [{em['jerk_min']:.2f}, {em['jerk_max']:.2f}] m/s³ "
        f"(max |j| {em['max_abs_jerk']:.2f}), slip work {em['slip_work_J']:.0f} J, "
        f"max accel {em['max_accel']:.2f} m/s²" + ("" if em["complete"] else "  [INCOMPLETE]")
    )


def _short_metrics(em):
    return (
        f"switch {em['switch_time_s']:.2f} s, jerk [{em['jerk_min']:.2f}, {em['jerk_max']:.2f}] m/s³, "
        f"W {em['slip_work_J']:.0f} J" + ("" if em["complete"] else " [INCOMPLETE]")
    )


def event_figure(data, j, em: Mapping, name: str, path: str, p_max: float = 1.2e6, ratios=None, paper_ref=None):
    """Stacked panels for one E-to-H event, time axis shared; paper_ref: :func:`paper_reference` or None."""
    t = data["time"]
    sel = (t >= em["t_start"] - PRE_S) & (t <= em["t_end"] + POST_S)
    fig, axes = plt.subplots(
        6, 1, sharex=True, figsize=(10, 12.5), gridspec_kw={"height_ratios": [1.3, 1.3, 0.8, 0.8, 1.1, 0.9]}
    )
    _event_panels(axes, data, j, em, sel, 0.0, p_max, paper_ref, ratios=ratios)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(
        f"{name}: E-to-H event {em['index'] + 1} at {em['t_start']:.2f} s "
        f"({em['v_start_kmh']:.1f} km/h)\n{_title_metrics(em)}",
        fontsize=10,
    )
    fig.subplots_adjust(left=0.09, right=0.80, bottom=0.045, top=0.93, hspace=0.12)
    _save(fig, path)


def comparison_figure(runs: Sequence, path: str, p_max: float = 1.2e6, ratios=None, title: str = ""):
    """Side by side (one column per run) for one event; time relative to the event start.

    runs: sequence of (name, data, jerk, event-metrics dict, paper_ref or None).
    """
    n = len(runs)
    fig, axes = plt.subplots(
        6,
        n,
        sharex=True,
        sharey="row",
        figsize=(6.5 * n, 12.5),
        squeeze=False,
        gridspec_kw={"height_ratios": [1.3, 1.3, 0.8, 0.8, 1.1, 0.9]},
    )
    tmax = max(em["t_end"] - em["t_start"] for _, _, _, em, _ in runs)
    jerk_lim = 0.0
    for c, (name, data, j, em, paper_ref) in enumerate(runs):
        t = data["time"]
        sel = (t >= em["t_start"] - PRE_S) & (t <= em["t_start"] + tmax + POST_S)
        if np.isfinite(j[sel]).any():
            jerk_lim = max(jerk_lim, float(np.nanmax(np.abs(j[sel]))))
        jerk_lim = max(jerk_lim, *(abs(y) for y in (paper_ref or {}).get("lines", (0.0,))))
        _event_panels(axes[:, c], data, j, em, sel, em["t_start"], p_max, paper_ref, legend=(c == n - 1), ratios=ratios)
        axes[0, c].set_title(f"{name}: event at {em['t_start']:.2f} s\n{_short_metrics(em)}", fontsize=9)
        axes[-1, c].set_xlabel("time from switch trigger [s]")
        if c > 0:
            for a in axes[:, c]:
                a.set_ylabel("")
    # the jerk row is shared: scale it to the largest jerk (and paper band) of all columns, not the last drawn
    lo, hi = axes[4, 0].get_ylim()
    lim = max(abs(lo), abs(hi), 1.15 * jerk_lim)
    axes[4, 0].set_ylim(-lim, lim)
    fig.suptitle(title or "E-to-H switch: " + " vs ".join(r[0] for r in runs), fontsize=11)
    width = 6.5 * n  # inches: 1.0 for the y labels on the left, 1.9 for the legends on the right
    fig.subplots_adjust(left=1.0 / width, right=1 - 1.9 / width, bottom=0.045, top=0.92, hspace=0.12, wspace=0.06)
    _save(fig, path)


#: colour of each cause of a whole-drive episode (dht_eval's classes)
EPISODE_COLOURS = {
    "stop": "tab:red",
    "launch": "tab:purple",
    "tip": "tab:blue",
    "e2h": "tab:orange",
    "h2e": "tab:olive",
    "shift": "tab:cyan",
    "abort": "black",
    "lost": "tab:gray",
    "cruise": "tab:pink",
}


def _envelope(t, j, n: int):
    """|j| as the largest value of each block of n samples (at the block's first time): no peak lost."""
    a = np.abs(np.nan_to_num(np.asarray(j, float), nan=0.0))
    m = len(a) // n * n
    if n <= 1 or m == 0:
        return np.asarray(t, float), a
    return np.asarray(t, float)[:m:n], a[:m].reshape(-1, n).max(axis=1)


def _jerk_panel(ax, jerk_t, jerk, drive: Optional[Mapping], block: int) -> None:
    """|jerk| (envelope over blocks of samples), the comfort threshold, the episodes coloured by cause."""
    te, je = _envelope(jerk_t, jerk, block)
    ax.plot(te, je, color="black", lw=0.5)
    comfort = (drive or {}).get("options", {}).get("comfort_mps3", 2.5)
    ax.axhline(comfort, color="tab:green", lw=0.8, ls="--")
    ax.set_ylabel("|jerk|\n[m/s^3]")
    if not drive:
        return
    seen = set()
    for ep in drive["episodes"]:
        c = EPISODE_COLOURS.get(ep["class"], "tab:pink")
        label = None if ep["class"] in seen else ep["class"]
        seen.add(ep["class"])
        ax.axvspan(ep["t_start"] - 0.5, ep["t_end"] + 0.5, color=c, alpha=0.45, lw=0, label=label)
    worst = sorted(drive["episodes"], key=lambda e: -e["max_abs_jerk"])[:4]
    for ep in worst:
        ax.annotate(
            f"{ep['class']} {ep['max_abs_jerk']:.1f}",
            (ep["t_max_abs_jerk"], ep["max_abs_jerk"]),
            xytext=(3, -2),
            textcoords="offset points",
            fontsize=7,
            va="top",
        )
    if seen:
        ax.legend(fontsize=7, loc="upper left", ncol=len(seen), framealpha=0.8)


def overview_figure(
    data,
    ems: Sequence[Mapping],
    name: str,
    path: str,
    band_kmh: float = 2.0,
    cycle_name: str = "",
    jerk_t=None,
    jerk=None,
    drive: Optional[Mapping] = None,
):
    """Whole cycle: target and achieved speed with the band, deviation, |jerk| with the whole-drive episodes
    (when ``jerk`` at its times ``jerk_t`` is given; ``drive`` the metrics' drive block), mode, the E-to-H events
    marked."""
    t = data["time"]
    with_jerk = jerk is not None
    ratios = [2.2, 1, 1.2, 1] if with_jerk else [2.2, 1, 1]
    fig, axes = plt.subplots(
        len(ratios), 1, sharex=True, figsize=(14, 9 if with_jerk else 8), gridspec_kw={"height_ratios": ratios}
    )
    vt = data["v_target"] * 3.6
    vv = data["v_veh"] * 3.6
    ax = axes[0]
    ax.fill_between(
        t, vt - band_kmh, vt + band_kmh, color="tab:green", alpha=0.25, lw=0, label=f"target ±{band_kmh:g} km/h"
    )
    ax.plot(t, vt, color="tab:green", lw=0.8, label="target")
    ax.plot(t, vv, color="black", lw=0.7, label="vehicle")
    ax.set_ylabel("speed [km/h]")
    ax = axes[1]
    dev = vv - vt
    ax.plot(t, dev, color="black", lw=0.6)
    ax.axhline(band_kmh, color="tab:red", lw=0.8, ls="--")
    ax.axhline(-band_kmh, color="tab:red", lw=0.8, ls="--")
    ax.set_ylabel("v - v_target\n[km/h]")
    if with_jerk:
        dt = float(np.median(np.diff(jerk_t))) if len(jerk_t) > 1 else 1.0
        step = float(np.median(np.diff(t))) if len(t) > 1 else dt
        _jerk_panel(axes[2], jerk_t, jerk, drive, max(1, round(step / dt)))
    ax = axes[-1]
    ax.step(t, data["mode"], where="post", color="tab:brown", lw=0.7)
    ax.set_yticks(range(0, int(max(8, data["mode"].max() + 1))))
    ax.set_ylabel("mode")
    ax.set_xlabel("time [s]")
    span = float(t[-1] - t[0]) if len(t) > 1 else 1.0
    level, last = 0, None
    for em in ems:
        for a in (axes[0], axes[1], axes[-1]):
            a.axvspan(em["t_start"], em["t_end"], color="tab:orange" if em["complete"] else "tab:red", alpha=0.35, lw=0)
            a.axvline(em["t_start"], color="tab:orange", lw=0.6, alpha=0.8)
        # the event's number inside the speed panel, below its top edge (clear of the title); events closer
        # than 1.5 % of the span apart take the next of four rows, so that no two labels overlap
        level = (level + 1) % 4 if last is not None and em["t_start"] - last < 0.015 * span else 0
        last = em["t_start"]
        axes[0].annotate(
            f"{em['index'] + 1}",
            (em["t_start"], 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(2, -3 - 10 * level),
            textcoords="offset points",
            fontsize=7,
            va="top",
            color="tab:orange",
            bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8},
        )
    for a in axes:
        a.grid(True, lw=0.3, alpha=0.6)
    axes[0].legend(fontsize=8, loc="lower right")
    ncomp = sum(1 for e in ems if e["complete"])
    worst = f", worst |jerk| {drive['max_abs_jerk']:.1f} m/s^3" if drive else ""
    fig.suptitle(
        f"{name}: {cycle_name + ', ' if cycle_name else ''}{len(ems)} E-to-H events ({ncomp} complete), "
        f"max |v - v_target| {np.max(np.abs(dev)):.2f} km/h{worst} (E-to-H events numbered, shaded)",
        fontsize=11,
        y=0.995,
    )
    fig.subplots_adjust(left=0.06, right=0.99, bottom=0.07, top=0.93, hspace=0.08)
    _save(fig, path)


def _save(fig, path):
    fmt = os.path.splitext(path)[1].lstrip(".").lower() or "png"
    if fmt not in FORMATS:
        plt.close(fig)
        raise ValueError(f"{path}: figure format {fmt!r}, expected one of {', '.join(FORMATS)}")
    try:
        with atomic_open(path, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=110)
    finally:
        plt.close(fig)
