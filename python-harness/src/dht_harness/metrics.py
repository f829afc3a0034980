"""Mode-switch quality metrics (docs/design.md, "Metrics"; paper Section 3.4, equations 18-19).

All functions work on plain NumPy arrays sampled at the communication step h
(10 ms), so they can be tested on synthetic signals and applied to the
recording of :mod:`dht_harness.master` alike.

* jerk: the vehicle speed is low-pass filtered at 10 Hz (2nd-order
  Butterworth, forward and backward with ``scipy.signal.filtfilt``, so zero
  phase), then differentiated twice by the central second difference
  ``(v[k+1] - 2 v[k] + v[k-1]) / h^2``. The first and last sample are NaN.
* E-to-H event: from the first step with mode 2 to the first step with mode 7.
  While the event runs the mode stays in 2..6; any other mode (or the end of
  the record) ends it as *incomplete*.
* per event: min, max and max |j| over [start - 0.5 s, end + 1.0 s]; slip work
  W = integral of |T_clutch (w_eng - w_in)| dt over [start, end] (trapezoidal);
  switch time = end - start; max acceleration over [start, end].
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Dict, List, Mapping, Optional, Sequence

import numpy as np

MODE_ELECTRIC = 1
MODE_STAGES = (2, 3, 4, 5, 6)
MODE_HYBRID = 7

JERK_CUTOFF_HZ = 10.0
JERK_ORDER = 2
WINDOW_BEFORE_S = 0.5
WINDOW_AFTER_S = 1.0
PAPER_EVENT_TIME_S = 606.85
SPEED_BAND_KMH = 2.0

#: The paper's figures (Figure 13 baseline, Figure 14 coordinated, Table 3 vehicle test).
PAPER = {
    "baseline": {"t_start": 606.84, "max_abs_jerk": 20.61, "slip_work_J": 2185.2, "switch_time_s": 1.14},
    "coordinated": {
        "t_start": 606.85,
        "jerk_min": -2.65,
        "jerk_max": 5.39,
        "max_abs_jerk": 5.39,
        "slip_work_J": 1340.7,
        "switch_time_s": 1.16,
    },
    "reduction_pct": {"jerk": 73.8, "slip_work": 38.6},
    "vehicle_test": {"switch_time_s": 1.26, "slip_work_J": 1540.0, "max_accel": 2.59, "max_abs_jerk": 7.54},
}

#: Road-load parameters of the paper's vehicle (Table 2; docs/design.md).
DEFAULT_ROAD_LOAD = {"m": 1889.0, "Cd": 0.395, "A": 2.705, "f": 0.014, "rho": 1.2, "g": 9.81}


# ----------------------------------------------------------------------------- jerk


def lowpass(v: np.ndarray, h: float, cutoff_hz: float = JERK_CUTOFF_HZ, order: int = JERK_ORDER) -> np.ndarray:
    """Zero-phase Butterworth low-pass (filtfilt) of a signal sampled every h seconds."""
    v = np.asarray(v, dtype=float)
    nyquist = 0.5 / h
    if cutoff_hz >= nyquist:
        return v.copy()
    from scipy import signal  # here, not at import: the commands that compute no metric start faster

    b, a = signal.butter(order, cutoff_hz / nyquist)
    padlen = 3 * max(len(a), len(b))
    if len(v) <= padlen:
        return v.copy()
    return signal.filtfilt(b, a, v)


def second_difference(x: np.ndarray, h: float) -> np.ndarray:
    """Central second difference / h^2; NaN at the first and last sample."""
    x = np.asarray(x, dtype=float)
    out = np.full_like(x, np.nan)
    if len(x) >= 3:
        out[1:-1] = (x[2:] - 2.0 * x[1:-1] + x[:-2]) / (h * h)
    return out


def jerk(v: np.ndarray, h: float, cutoff_hz: float = JERK_CUTOFF_HZ, order: int = JERK_ORDER) -> np.ndarray:
    """Jerk [m/s^3] from the vehicle speed v [m/s] sampled every h [s] (filter, then second difference)."""
    return second_difference(lowpass(v, h, cutoff_hz, order), h)


# ----------------------------------------------------------------------------- events


@dataclass
class Event:
    """One E-to-H switch found in a mode trace (indices into the record)."""

    index: int  # number of the event in the record (0-based)
    k_start: int  # first step with mode 2
    k_end: int  # first step with mode 7 (complete) or the step that ended it
    complete: bool
    t_start: float
    t_end: float
    stage_times: Dict[int, float] = field(default_factory=dict)  # first time of each mode 2..7 reached
    end_reason: str = "mode 7"

    @property
    def switch_time(self) -> float:
        return self.t_end - self.t_start


def find_events(mode: Sequence[int], t: Sequence[float]) -> List[Event]:
    """E-to-H events in a mode trace: each runs from the first step with mode 2 to the first step with mode 7.

    An event that leaves 2..6 for a mode other than 7, or that is still running
    at the end of the record, is returned with complete=False.
    """
    mode = np.asarray(mode).astype(int)
    t = np.asarray(t, dtype=float)
    events: List[Event] = []
    n = len(mode)
    k = 0
    stages = set(MODE_STAGES)
    while k < n:
        if mode[k] == 2:
            start = k
            stage_times = {2: float(t[k])}
            j = k + 1
            while j < n and int(mode[j]) in stages:
                stage_times.setdefault(int(mode[j]), float(t[j]))
                j += 1
            if j < n and mode[j] == MODE_HYBRID:
                stage_times[MODE_HYBRID] = float(t[j])
                events.append(Event(len(events), start, j, True, float(t[start]), float(t[j]), stage_times))
                k = j + 1
            elif j < n:
                events.append(
                    Event(
                        len(events),
                        start,
                        j,
                        False,
                        float(t[start]),
                        float(t[j]),
                        stage_times,
                        end_reason=f"aborted: mode {int(mode[j])} at t = {t[j]:.2f} s",
                    )
                )
                k = j
            else:
                events.append(
                    Event(
                        len(events),
                        start,
                        n - 1,
                        False,
                        float(t[start]),
                        float(t[n - 1]),
                        stage_times,
                        end_reason="record ended before mode 7",
                    )
                )
                k = n
        else:
            k += 1
    return events


# ----------------------------------------------------------------------------- per-event metrics


def _trapz(y: np.ndarray, x: np.ndarray) -> float:
    if len(y) < 2:
        return 0.0
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def slip_work(T_clutch: np.ndarray, w_eng: np.ndarray, w_in: np.ndarray, t: np.ndarray) -> float:
    """W = integral of |T_clutch (w_eng - w_in)| dt [J] (trapezoidal over the given samples)."""
    p = np.abs(np.asarray(T_clutch, float) * (np.asarray(w_eng, float) - np.asarray(w_in, float)))
    return _trapz(p, np.asarray(t, float))


@dataclass
class EventMetrics:
    index: int
    complete: bool
    t_start: float
    t_end: float
    switch_time_s: float
    jerk_min: float
    jerk_max: float
    max_abs_jerk: float
    t_max_abs_jerk: float
    slip_work_J: float
    slip_work_plant_J: Optional[float]
    max_accel: float
    max_abs_accel: float
    v_start_kmh: float
    stage_times: Dict[str, float]
    end_reason: str

    def to_dict(self) -> dict:
        return asdict(self)


def _nanfix(x: float) -> float:
    return float("nan") if x is None else float(x)


def event_metrics(
    ev: Event,
    t: np.ndarray,
    v: np.ndarray,
    j: np.ndarray,
    T_clutch: np.ndarray,
    w_eng: np.ndarray,
    w_in: np.ndarray,
    a: Optional[np.ndarray] = None,
    E_slip: Optional[np.ndarray] = None,
) -> EventMetrics:
    """Metrics of one event from the whole-record arrays (j = jerk(v, h) over the whole record)."""
    t = np.asarray(t, float)
    win = (t >= ev.t_start - WINDOW_BEFORE_S - 1e-9) & (t <= ev.t_end + WINDOW_AFTER_S + 1e-9)
    jw = j[win]
    tw = t[win]
    finite = np.isfinite(jw)
    if finite.any():
        jmin, jmax = float(np.min(jw[finite])), float(np.max(jw[finite]))
        kmax = int(np.argmax(np.where(finite, np.abs(jw), -1.0)))
        jabs, tj = float(abs(jw[kmax])), float(tw[kmax])
    else:
        jmin = jmax = jabs = tj = float("nan")
    sl = slice(ev.k_start, ev.k_end + 1)
    W = slip_work(T_clutch[sl], w_eng[sl], w_in[sl], t[sl])
    W_plant = None if E_slip is None else float(E_slip[ev.k_end] - E_slip[ev.k_start])
    if a is None:
        a = np.gradient(np.asarray(v, float), t)
    a_ev = np.asarray(a, float)[sl]
    return EventMetrics(
        index=ev.index,
        complete=ev.complete,
        t_start=ev.t_start,
        t_end=ev.t_end,
        switch_time_s=ev.switch_time,
        jerk_min=jmin,
        jerk_max=jmax,
        max_abs_jerk=jabs,
        t_max_abs_jerk=tj,
        slip_work_J=W,
        slip_work_plant_J=W_plant,
        max_accel=float(np.max(a_ev)),
        max_abs_accel=float(np.max(np.abs(a_ev))),
        v_start_kmh=float(v[ev.k_start] * 3.6),
        stage_times={str(k): val for k, val in sorted(ev.stage_times.items())},
        end_reason=ev.end_reason,
    )


def nearest_event(events: Sequence, t_ref: float = PAPER_EVENT_TIME_S):
    """The event whose start is nearest t_ref (None when there is none)."""
    if not events:
        return None
    return min(events, key=lambda e: abs(e.t_start - t_ref))


def summarize(ems: Sequence[EventMetrics]) -> dict:
    """Count, complete count, worst and median of max|j|, slip work, switch time, max acceleration."""
    out = {
        "count": len(ems),
        "complete": sum(1 for e in ems if e.complete),
        "incomplete_at_s": [round(e.t_start, 2) for e in ems if not e.complete],
    }
    keys = ("max_abs_jerk", "slip_work_J", "switch_time_s", "max_accel")
    comp = [e for e in ems if e.complete]
    for key in keys:
        vals = np.array([getattr(e, key) for e in comp], dtype=float)
        if len(vals) == 0 or not np.isfinite(vals).any():
            out[key] = {"worst": None, "worst_at_s": None, "median": None}
            continue
        kw = int(np.nanargmax(vals))
        out[key] = {
            "worst": float(vals[kw]),
            "worst_at_s": round(comp[kw].t_start, 2),
            "median": float(np.nanmedian(vals)),
        }
    return out


# ----------------------------------------------------------------------------- whole-cycle checks


def speed_band(
    t: np.ndarray,
    v: np.ndarray,
    v_target: np.ndarray,
    band_kmh: float = SPEED_BAND_KMH,
    trace_t: Optional[np.ndarray] = None,
    trace_v_kmh: Optional[np.ndarray] = None,
    time_tol_s: float = 1.0,
) -> dict:
    """Deviation of the achieved speed from the target.

    ``max_dev_kmh`` is max |v - v_target| (both at the same instant).
    When the 1 Hz trace is given, the regulation's tolerance is also checked
    (UN GTR 15: +-2 km/h combined with +-1 s): at each instant the speed must
    lie within [min - 2, max + 2] km/h of the trace over [t - 1 s, t + 1 s];
    ``max_excess_kmh`` is the largest excursion beyond that band (0 inside).
    """
    t = np.asarray(t, float)
    dev = (np.asarray(v, float) - np.asarray(v_target, float)) * 3.6
    k = int(np.argmax(np.abs(dev)))
    out = {
        "max_dev_kmh": float(abs(dev[k])),
        "t_max_dev_s": float(t[k]),
        "band_kmh": band_kmh,
        "fraction_outside": float(np.mean(np.abs(dev) > band_kmh)),
        "inside": bool(abs(dev[k]) <= band_kmh),
    }
    if trace_t is not None and trace_v_kmh is not None:
        trace_t = np.asarray(trace_t, float)
        trace_v = np.asarray(trace_v_kmh, float)
        # the upper/lower envelope of the piecewise linear trace over [t-1, t+1]:
        # extremes occur at the window ends or at trace samples inside it
        lo = np.minimum(np.interp(t - time_tol_s, trace_t, trace_v), np.interp(t + time_tol_s, trace_t, trace_v))
        hi = np.maximum(np.interp(t - time_tol_s, trace_t, trace_v), np.interp(t + time_tol_s, trace_t, trace_v))
        dt = np.median(np.diff(trace_t))
        nwin = int(math.ceil(time_tol_s / dt))
        idx = np.searchsorted(trace_t, t)
        for off in range(-nwin - 1, nwin + 1):
            ii = np.clip(idx + off, 0, len(trace_t) - 1)
            inside = np.abs(trace_t[ii] - t) <= time_tol_s
            lo = np.where(inside, np.minimum(lo, trace_v[ii]), lo)
            hi = np.where(inside, np.maximum(hi, trace_v[ii]), hi)
        vk = np.asarray(v, float) * 3.6
        excess = np.maximum(np.maximum(vk - (hi + band_kmh), (lo - band_kmh) - vk), 0.0)
        ke = int(np.argmax(excess))
        out.update(
            {
                "max_excess_kmh": float(excess[ke]),
                "t_max_excess_s": float(t[ke]),
                "inside_regulation_band": bool(excess[ke] <= 1e-9),
            }
        )
    return out


def road_force(v: np.ndarray, p: Mapping[str, float]) -> np.ndarray:
    """Road load F = m g f + 0.5 rho Cd A v^2 [N] (rolling resistance only while moving)."""
    v = np.asarray(v, float)
    return p["m"] * p["g"] * p["f"] * (v > 1e-6) + 0.5 * p["rho"] * p["Cd"] * p["A"] * v * v


def positive_tractive_energy(t: np.ndarray, v: np.ndarray, p: Mapping[str, float] = DEFAULT_ROAD_LOAD) -> float:
    """Sum over steps of max(0, (m a + F_road) v) dt [kWh].

    Each step [t_k, t_k+1] uses a = (v_k+1 - v_k)/dt and the mean speed of the
    step (on the 1 s WLTC trace this gives 4.77 kWh, as data/README.md states).
    No rotating-mass factor.
    """
    t = np.asarray(t, float)
    v = np.asarray(v, float)
    dt = np.diff(t)
    a = np.diff(v) / dt
    vm = 0.5 * (v[1:] + v[:-1])
    P = (p["m"] * a + road_force(vm, p)) * vm
    return float(np.sum(np.maximum(P, 0.0) * dt) / 3.6e6)


# ----------------------------------------------------------------------------- all together


def evaluate(
    data: np.ndarray,
    h: float,
    road_load: Mapping[str, float] = DEFAULT_ROAD_LOAD,
    trace_t: Optional[np.ndarray] = None,
    trace_v_kmh: Optional[np.ndarray] = None,
    t_paper: Optional[float] = PAPER_EVENT_TIME_S,
    window: Optional[Sequence[float]] = None,
) -> dict:
    """All metrics of one recording (a structured array with time, v_veh, v_target, mode, T_clutch, w_eng, w_in).

    ``paper_event`` is the event nearest t_paper (the paper's event on WLTC class 3b); None when
    t_paper is None (any other cycle) or there is no event.

    The jerk filter and the event search run over the whole record; with a
    window (t_start, t_stop) only the events starting inside it are reported
    and the speed band and tractive energy are computed over the window.
    """
    names = data.dtype.names
    t = data["time"]
    v = data["v_veh"]
    j = jerk(v, h)
    a = data["a_veh"] if "a_veh" in names else None
    E_slip = data["E_slip"] if "E_slip" in names else None
    evs = find_events(data["mode"], t)
    ems = [event_metrics(e, t, v, j, data["T_clutch"], data["w_eng"], data["w_in"], a, E_slip) for e in evs]
    if window is not None:
        ems = [e for e in ems if window[0] - 1e-9 <= e.t_start <= window[1] + 1e-9]
        sel = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    else:
        sel = np.ones(len(t), dtype=bool)
    paper = nearest_event(ems, t_paper) if t_paper is not None else None
    ts, vs = t[sel], v[sel]
    out = {
        "step_s": h,
        "window_s": list(window) if window is not None else None,
        "t_first_s": float(ts[0]),
        "t_last_s": float(ts[-1]),
        "events": [e.to_dict() for e in ems],
        "paper_event": paper.to_dict() if paper is not None else None,
        "summary": summarize(ems),
        "road_load": dict(road_load),
        "positive_tractive_energy_kWh": positive_tractive_energy(ts, vs, road_load),
    }
    if "v_target" in names:
        out["speed_band"] = speed_band(ts, vs, data["v_target"][sel], trace_t=trace_t, trace_v_kmh=trace_v_kmh)
    if trace_t is not None and trace_v_kmh is not None:
        tt = np.asarray(trace_t, float)
        tsel = (tt >= ts[0] - 1e-9) & (tt <= ts[-1] + 1e-9)
        if tsel.sum() >= 2:
            out["positive_tractive_energy_trace_kWh"] = positive_tractive_energy(
                tt[tsel], np.asarray(trace_v_kmh, float)[tsel] / 3.6, road_load
            )
    return out


def reduction_pct(baseline: float, coordinated: float) -> float:
    """(baseline - coordinated) / baseline in percent."""
    if baseline is None or coordinated is None or not baseline:
        return float("nan")
    return 100.0 * (baseline - coordinated) / baseline


def compare_events(base: Mapping, coord: Mapping) -> dict:
    """Reductions of the coordinated vs the baseline strategy on one event (EventMetrics dicts)."""
    return {
        "jerk_reduction_pct": reduction_pct(base["max_abs_jerk"], coord["max_abs_jerk"]),
        "slip_work_reduction_pct": reduction_pct(base["slip_work_J"], coord["slip_work_J"]),
        "switch_time_increase_s": coord["switch_time_s"] - base["switch_time_s"],
    }
