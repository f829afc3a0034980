"""The values of the command line that the commands and the study specifications share: the usage error,
the defaults, and the parsers of a value, a parameter override, FMPy's --start-values, a window and log
categories."""

from __future__ import annotations

from typing import Dict, List, Optional, Sequence, Tuple

import dht_eval

STEP_DEFAULT_S = 0.01
OUTPUT_INTERVAL_DEFAULT_S = 0.1
#: the comfort threshold of the whole-drive episodes [m/s^3] (the eval crate's default)
COMFORT_JERK_DEFAULT_MPS3 = dht_eval.DRIVE_COMFORT_MPS3
LOG_CATEGORIES_DEFAULT = "logEvents,logStatusWarning,logStatusError"
PLOT_SETS = ("none", "report", "all")
#: messages kept in memory for the FMU log file of a run (the rest are counted)
LOG_LINES_KEPT = 200_000


class UsageError(Exception):
    pass


def parse_value(text: str, what: str):
    v = text.strip()
    if v.lower() in ("true", "false"):
        return v.lower() == "true"
    try:
        return int(v) if v.lstrip("+-").isdigit() else float(v)
    except ValueError:
        raise UsageError(f"{what}: {v!r} is not a number or true/false") from None


def parse_params(items: Optional[Sequence[str]]) -> Dict[str, object]:
    out: Dict[str, object] = {}
    for item in items or []:
        if "=" not in item:
            raise UsageError(f"parameter override {item!r} is not NAME=VALUE")
        k, v = item.split("=", 1)
        out[k.strip()] = parse_value(v, f"parameter override {item!r}")
    return out


def parse_start_values(items: Optional[Sequence[str]]) -> List[Tuple[str, object]]:
    """FMPy's --start-values NAME VALUE [NAME VALUE ...]."""
    items = list(items or [])
    if len(items) % 2:
        raise UsageError(f"--start-values takes NAME VALUE pairs; {items[-1]!r} has no value")
    return [(n, parse_value(v, f"--start-values {n}")) for n, v in zip(items[::2], items[1::2])]


def parse_window(text: Optional[str]) -> Optional[Tuple[float, float]]:
    if text is None:
        return None
    parts = text.replace(",", ":").split(":")
    try:
        a, b = (float(p) for p in parts)
    except ValueError:
        raise UsageError(f"--window {text!r}: expected T_START:T_STOP in seconds, e.g. 590:620") from None
    if not (0 <= a < b):
        raise UsageError(f"--window {text!r}: need 0 <= T_START < T_STOP")
    return a, b


def parse_categories(text: Optional[str]) -> Optional[List[str]]:
    if text is None or text.strip().lower() in ("", "none"):
        return None
    return [c.strip() for c in text.split(",") if c.strip()]
