"""Mode-switch quality metrics (docs/design.md, "Metrics"; paper Section 3.4, equations 18-19).

The metrics are the eval crate's (crate eval/: ``eval::metrics`` and ``eval::evaluate``),
the one implementation that ``dht-master`` computes them with too, used here through the
extension module ``dht_eval``; the functions of this module are thin wrappers over it. They
take plain NumPy arrays sampled at the communication step h (10 ms), so they apply to
synthetic signals and to the recording of :mod:`dht_harness.master` alike.

* jerk: the vehicle speed is low-pass filtered at 10 Hz (2nd-order
  Butterworth, forward and backward as ``scipy.signal.filtfilt`` does, so zero
  phase), then differentiated twice by the central second difference
  ``(v[k+1] - 2 v[k] + v[k-1]) / h^2``. The first and last sample are NaN.
* E-to-H event: from the first step with mode 2 to the first step with mode 7.
  While the event runs the mode stays in 2..6; any other mode (or the end of
  the record) ends it as *incomplete*.
* per event: min, max and max |j| over [start - 0.5 s, end + 1.0 s]; slip work
  W = integral of |T_clutch (w_eng - w_in)| dt over [start, end] (trapezoidal);
  switch time = end - start; max acceleration over [start, end].

What stays here is the paper's own figures (:data:`PAPER`) and the reductions
against them (:func:`reduction_pct`, :func:`compare_events`).
"""

from __future__ import annotations

from typing import Dict, List, Mapping, Optional, Sequence

import dht_eval
import numpy as np

JERK_CUTOFF_HZ = dht_eval.JERK_CUTOFF_HZ
WINDOW_BEFORE_S = dht_eval.WINDOW_BEFORE_S
WINDOW_AFTER_S = dht_eval.WINDOW_AFTER_S
PAPER_EVENT_TIME_S = dht_eval.PAPER_EVENT_TIME_S
SPEED_BAND_KMH = dht_eval.SPEED_BAND_KMH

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
DEFAULT_ROAD_LOAD: Dict[str, float] = dht_eval.DEFAULT_ROAD_LOAD

#: One E-to-H switch found in a mode trace (indices into the record): index, k_start, k_end,
#: complete, t_start, t_end, stage_times {mode: first time}, end_reason, switch_time.
Event = dht_eval.Event


def lowpass(v: np.ndarray, h: float, cutoff_hz: float = JERK_CUTOFF_HZ) -> np.ndarray:
    """Zero-phase 2nd-order Butterworth low-pass (filtfilt) of a signal sampled every h seconds."""
    return dht_eval.lowpass(v, h, cutoff_hz)


def second_difference(x: np.ndarray, h: float) -> np.ndarray:
    """Central second difference / h^2; NaN at the first and last sample."""
    return dht_eval.second_difference(x, h)


def jerk(v: np.ndarray, h: float) -> np.ndarray:
    """Jerk [m/s^3] from the vehicle speed v [m/s] sampled every h [s] (filter, then second difference)."""
    return dht_eval.jerk(v, h)


def find_events(mode: Sequence[int], t: Sequence[float]) -> List[Event]:
    """E-to-H events in a mode trace (complete=False for one that leaves 2..6 for another mode or is
    still running at the end of the record)."""
    return dht_eval.find_events(mode, t)


def event_metrics(ev: Event, t, v, j, T_clutch, w_eng, w_in, a, E_slip=None) -> dict:
    """Metrics of one event (dict) from the whole-record arrays (j = jerk(v, h) over the whole record)."""
    return dht_eval.event_metrics(ev, t, v, j, T_clutch, w_eng, w_in, a, E_slip)


def summarize(ems: Sequence[Mapping]) -> dict:
    """Count, complete count, worst and median of max|j|, slip work, switch time, max acceleration."""
    return dht_eval.summarize(list(ems))


def slip_work(T_clutch, w_eng, w_in, t) -> float:
    """W = integral of |T_clutch (w_eng - w_in)| dt [J] (trapezoidal over the given samples)."""
    return dht_eval.slip_work(T_clutch, w_eng, w_in, t)


def speed_band(t, v, v_target, trace_t=None, trace_v_kmh=None) -> dict:
    """Deviation of the achieved speed from the target: ``max_dev_kmh`` = max |v - v_target| at the
    same instant; with the 1 Hz trace also the regulation's tolerance (UN GTR 15: +-2 km/h combined
    with +-1 s), ``max_excess_kmh`` being the largest excursion beyond it (0 inside)."""
    return dht_eval.speed_band(t, v, v_target, trace_t, trace_v_kmh)


def road_force(v, p: Mapping[str, float] = DEFAULT_ROAD_LOAD):
    """Road load F = m g f + 0.5 rho Cd A v^2 [N] (rolling resistance only while moving)."""
    return dht_eval.road_force(v, p)


def positive_tractive_energy(t, v, p: Mapping[str, float] = DEFAULT_ROAD_LOAD) -> float:
    """Sum over steps of max(0, (m a + F_road) v) dt [kWh] (step acceleration, mean speed of the step,
    no rotating-mass factor; 4.77 kWh on the 1 s WLTC trace, as data/README.md states)."""
    return dht_eval.positive_tractive_energy(t, v, p)


def evaluate(
    data: np.ndarray,
    h: float,
    road_load: Mapping[str, float] = DEFAULT_ROAD_LOAD,
    trace_t: Optional[np.ndarray] = None,
    trace_v_kmh: Optional[np.ndarray] = None,
    t_paper: Optional[float] = PAPER_EVENT_TIME_S,
    window: Optional[Sequence[float]] = None,
    drive: Optional[Mapping[str, float]] = None,
) -> dict:
    """All metrics of one recording (a structured array with time, v_veh, a_veh, v_target, mode, T_clutch,
    w_eng, w_in, T_dem, T_brake_req and optionally E_slip), as the eval crate's ``evaluate`` computes them.

    ``paper_event`` is the event nearest t_paper (the paper's event on WLTC class 3b); None when
    t_paper is None (any other cycle) or there is no event.

    The jerk filter and the event search run over the whole record; with a
    window (t_start, t_stop) only the events starting inside it are reported
    and the speed band, the tractive energy and the whole-drive block are
    computed over the window. ``drive`` sets the whole-drive evaluation (docs/design.md 5b: any of
    comfort_mps3, merge_gap_s, v_rest_kmh, tip_delta_nm; the eval crate's defaults otherwise). ValueError for a
    record that cannot be evaluated (a missing column, a NaN in time, v_veh, T_dem or T_brake_req, a time
    that does not increase).
    """
    # the structured record itself: the extension reads the columns it needs in one pass over its rows
    return dht_eval.evaluate(
        data, h, road_load, trace_t, trace_v_kmh, t_paper, None if window is None else list(window), drive
    )


def drive_summary(drive: Mapping) -> str:
    """The lines ``run`` prints of a metrics document's whole-drive block (as dht-master prints them)."""
    return dht_eval.drive_summary(drive)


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
