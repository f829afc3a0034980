"""Driving cycles: the WLTC class 3b trace shipped with the project and user traces.

A trace is a CSV file with a header line holding the columns ``time_s`` and
``speed_kmh`` (other columns are ignored), one sample a line. Lines that are
blank or start with ``#`` are skipped. The loader refuses a malformed file with
a :class:`CycleError` whose message names the problem and the line number
(line 1 is the header).

A trace must also be drivable: no speed above 250 km/h and no acceleration
or deceleration between two samples above 10 m/s^2 (about 1 g, more than
any tyre transmits); anything beyond is refused naming the line and value.

The target speed between samples is the linear interpolation of the trace
(the regulation's trace is piecewise linear), in m/s; before the first and
after the last sample it is held.

WLTC class 3b is recognised by its content, not by a file name: a trace whose
samples are the project's trace (same times and speeds, whatever the file
is called, the column order or the comments) is :attr:`Cycle.is_wltc_class3b`,
and only then do the harness's outputs compare with the paper.
"""

from __future__ import annotations

import csv
import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple, Union

import numpy as np

KMH = 1.0 / 3.6  # km/h -> m/s

#: Checksum facts of the WLTC class 3b trace (data/README.md).
WLTC_SAMPLES = 1801
WLTC_SPEED_SUM_KMH = 83758.6
WLTC_DT_S = 1.0

#: Phases of WLTC class 3b as inclusive sample-index (= second) ranges.
WLTC_PHASES: Dict[str, Tuple[int, int]] = {
    "low": (0, 589),
    "medium": (590, 1022),
    "high": (1023, 1477),
    "extra-high": (1478, 1800),
}

WLTC_FILENAME = "wltc_class3b.csv"
WLTC_NAME = "WLTC class 3b"
#: SHA-256 of the trace's samples (:attr:`Cycle.values_sha256`) of data/wltc_class3b.csv
WLTC_VALUES_SHA256 = "17e58f0639f3ae03d597a25317cce21bfbbd70dc82450c29f961db716970d118"

#: Limits of a drivable trace (read_trace_csv refuses anything beyond).
MAX_SPEED_KMH = 250.0
MAX_ACCEL_MS2 = 10.0


class CycleError(ValueError):
    """A trace file is missing or malformed, or fails its checksum."""


@dataclass(frozen=True)
class Cycle:
    """A speed trace: sample times [s] and speeds [km/h]."""

    name: str
    time_s: np.ndarray
    speed_kmh: np.ndarray
    source: str = ""
    phases: Dict[str, Tuple[int, int]] = field(default_factory=dict)
    file_sha256: str = ""  # of the file's bytes ("" when not read from a file)

    @property
    def values_sha256(self) -> str:
        """SHA-256 of the samples (times, then speeds, as little-endian float64)."""
        return hashlib.sha256(
            np.ascontiguousarray(self.time_s, "<f8").tobytes() + np.ascontiguousarray(self.speed_kmh, "<f8").tobytes()
        ).hexdigest()

    @property
    def is_wltc_class3b(self) -> bool:
        """The samples are those of WLTC class 3b (by checksum, not by name)."""
        return len(self.time_s) == WLTC_SAMPLES and self.values_sha256 == WLTC_VALUES_SHA256

    def record(self) -> Dict[str, object]:
        """What a result's provenance records of the cycle."""
        return {
            "name": self.name,
            "source": self.source,
            "file_sha256": self.file_sha256 or None,
            "values_sha256": self.values_sha256,
            "is_wltc_class3b": self.is_wltc_class3b,
            "samples": int(len(self.time_s)),
            "t_start_s": float(self.time_s[0]),
            "t_end_s": self.t_end,
        }

    @property
    def duration(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    @property
    def t_end(self) -> float:
        return float(self.time_s[-1])

    @property
    def speed_ms(self) -> np.ndarray:
        return self.speed_kmh * KMH

    def v_target(self, t):
        """Target speed [m/s] at time(s) t by linear interpolation (held outside the trace)."""
        res = np.interp(t, self.time_s, self.speed_ms)
        return float(res) if np.ndim(res) == 0 else res

    def phase_times(self) -> Dict[str, Tuple[float, float]]:
        """Phase boundaries in seconds (start of first sample, time of last sample)."""
        return {k: (float(self.time_s[a]), float(self.time_s[b])) for k, (a, b) in self.phases.items()}

    def phase_of(self, t: float) -> Optional[str]:
        """Name of the phase holding time t (the interval between two phases belongs to the later one)."""
        if not self.phases or t < self.time_s[0] or t > self.time_s[-1]:
            return None
        for name, (_a, b) in self.phases.items():
            if t <= self.time_s[b]:
                return name
        return None

    def speed_sum_kmh(self) -> float:
        return float(np.sum(self.speed_kmh))

    def distance_km(self) -> float:
        v = self.speed_ms
        return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(self.time_s)) / 1000.0)


def _parse_float(text: str, line: int, column: str, path: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CycleError(f"{path}, line {line}: column '{column}' is not a number: {text.strip()!r}") from None
    if math.isnan(value):
        raise CycleError(f"{path}, line {line}: column '{column}' is NaN")
    if math.isinf(value):
        raise CycleError(f"{path}, line {line}: column '{column}' is infinite")
    return value


def _open_trace(path: str):
    """The trace file opened for reading as CSV text; CycleError when it is missing, a folder or unreadable."""
    if not os.path.exists(path):
        raise CycleError(f"{path}: file not found")
    if os.path.isdir(path):
        raise CycleError(f"{path}: is a directory, not a CSV file")
    try:
        return open(path, newline="", encoding="utf-8-sig")
    except OSError as e:
        raise CycleError(f"{path}: cannot open: {e.strerror}") from None


def _is_blank_or_comment(row: List[str]) -> bool:
    """A row without content, or one whose first field starts with ``#`` (both skipped)."""
    return not row or all(not c.strip() for c in row) or row[0].lstrip().startswith("#")


def _header_columns(row: List[str], line_no: int, path: str) -> Tuple[List[str], int, int]:
    """The header's column names and the positions of time_s and speed_kmh; CycleError when one is missing."""
    header = [c.strip() for c in row]
    missing = [c for c in ("time_s", "speed_kmh") if c not in header]
    if missing:
        raise CycleError(
            f"{path}, line {line_no}: header {','.join(header)!r} lacks column(s) "
            f"{', '.join(missing)} (expected time_s,speed_kmh)"
        )
    return header, header.index("time_s"), header.index("speed_kmh")


def _check_speed(v: float, line_no: int, path: str) -> None:
    """Refuse a negative speed or one above MAX_SPEED_KMH."""
    if v < 0.0:
        raise CycleError(f"{path}, line {line_no}: negative speed {v} km/h")
    if v > MAX_SPEED_KMH:
        raise CycleError(
            f"{path}, line {line_no}: speed {v} km/h is above {MAX_SPEED_KMH:g} km/h (not a drivable trace)"
        )


def _check_step(t: float, v: float, line_no: int, previous: Tuple[float, float, int], path: str) -> None:
    """Refuse a time that does not increase after the previous sample, or a change of speed above MAX_ACCEL_MS2."""
    t0, v0, line0 = previous
    if t <= t0:
        raise CycleError(
            f"{path}, line {line_no}: time {t} s does not increase (previous sample {t0} s on line {line0})"
        )
    a = (v - v0) / 3.6 / (t - t0)
    if abs(a) > MAX_ACCEL_MS2:
        raise CycleError(
            f"{path}, line {line_no}: {'acceleration' if a > 0 else 'deceleration'} of "
            f"{abs(a):.3g} m/s^2 from line {line0} ({v0} km/h at {t0} s to {v} km/h at {t} s) "
            f"is above {MAX_ACCEL_MS2:g} m/s^2 (not a drivable trace)"
        )


def _read_samples(fh, path: str) -> Tuple[Optional[List[str]], List[Tuple[float, float, int]]]:
    """The header (None when there is none) and the samples (time, speed, line number), each checked as read."""
    header: Optional[List[str]] = None
    i_t = i_v = -1
    samples: List[Tuple[float, float, int]] = []
    for line_no, row in enumerate(csv.reader(fh), start=1):
        if _is_blank_or_comment(row):
            continue
        if header is None:
            header, i_t, i_v = _header_columns(row, line_no, path)
            continue
        if len(row) <= max(i_t, i_v):
            raise CycleError(f"{path}, line {line_no}: expected {len(header)} fields, found {len(row)}")
        t = _parse_float(row[i_t], line_no, "time_s", path)
        v = _parse_float(row[i_v], line_no, "speed_kmh", path)
        _check_speed(v, line_no, path)
        if samples:
            _check_step(t, v, line_no, samples[-1], path)
        samples.append((t, v, line_no))
    return header, samples


def read_trace_csv(path: Union[str, os.PathLike], name: Optional[str] = None) -> Cycle:
    """Read and check a speed trace CSV (columns time_s, speed_kmh).

    Raises CycleError for a missing file, an empty file, missing columns, a
    row with too few fields, a value that is not a finite number, a negative
    speed or one above MAX_SPEED_KMH, a time that does not increase strictly,
    an acceleration or deceleration between two samples above MAX_ACCEL_MS2,
    or fewer than two samples.
    """
    path = os.fspath(path)
    with _open_trace(path) as fh:
        try:
            header, samples = _read_samples(fh, path)
        except UnicodeDecodeError:
            raise CycleError(f"{path}: not a text (UTF-8) file") from None
        except csv.Error as e:
            raise CycleError(f"{path}: CSV syntax error: {e}") from None
    if header is None:
        raise CycleError(f"{path}: empty file (expected a header time_s,speed_kmh and samples)")
    with open(path, "rb") as fh:
        digest = hashlib.sha256(fh.read()).hexdigest()
    if len(samples) < 2:
        raise CycleError(f"{path}: {len(samples)} sample(s); a trace needs at least two")
    return Cycle(
        name=name or Path(path).stem,
        time_s=np.array([t for t, _, _ in samples], dtype=float),
        speed_kmh=np.array([v for _, v, _ in samples], dtype=float),
        source=os.path.abspath(path),
        file_sha256=digest,
    )


def locate_wltc_csv() -> Path:
    """Find the project's copy of the WLTC class 3b trace.

    Order: the copy inside the installed package (put there by the build), then
    the repository's data/ folder found by walking up from this file (source
    tree and editable installs).
    """
    here = Path(__file__).resolve().parent
    candidate = here / "data" / WLTC_FILENAME
    if candidate.is_file():
        return candidate
    for parent in here.parents:
        candidate = parent / "data" / WLTC_FILENAME
        if candidate.is_file():
            return candidate
    raise CycleError(
        f"cannot find {WLTC_FILENAME}: neither in the package (dht_harness/data/) nor in a data/ "
        f"folder above {here}; reinstall the package from the repository checkout"
    )


def check_wltc(cycle: Cycle) -> None:
    """Check a trace against the WLTC class 3b checksum facts (data/README.md)."""
    where = cycle.source or cycle.name
    n = len(cycle.time_s)
    if n != WLTC_SAMPLES:
        raise CycleError(f"{where}: WLTC class 3b has {WLTC_SAMPLES} samples, found {n}")
    dt = np.diff(cycle.time_s)
    if not np.allclose(dt, WLTC_DT_S, rtol=0, atol=1e-9) or cycle.time_s[0] != 0.0:
        k = int(np.argmax(np.abs(dt - WLTC_DT_S) > 1e-9))
        raise CycleError(
            f"{where}: WLTC class 3b is sampled at 1 Hz from t = 0; sample {k + 1} is at {cycle.time_s[k + 1]} s"
        )
    s = cycle.speed_sum_kmh()
    if abs(s - WLTC_SPEED_SUM_KMH) > 0.05:
        raise CycleError(f"{where}: checksum mismatch: sum of speeds {s:.1f} km/h, expected {WLTC_SPEED_SUM_KMH} km/h")


def load_wltc(path: Union[str, os.PathLike, None] = None) -> Cycle:
    """Load the WLTC class 3b trace and check its checksum (1801 samples, 1 Hz, sum 83758.6 km/h)."""
    p = Path(path) if path is not None else locate_wltc_csv()
    cyc = read_trace_csv(p, name=WLTC_NAME)
    check_wltc(cyc)
    return _as_wltc(cyc)


def _as_wltc(cyc: Cycle) -> Cycle:
    return Cycle(
        name=WLTC_NAME,
        time_s=cyc.time_s,
        speed_kmh=cyc.speed_kmh,
        source=cyc.source,
        phases=dict(WLTC_PHASES),
        file_sha256=cyc.file_sha256,
    )


def load_cycle(path: Union[str, os.PathLike, None] = None) -> Cycle:
    """The WLTC class 3b trace when path is None, else a user trace (checked for form and drivability).

    A user file whose samples are WLTC class 3b's (:attr:`Cycle.is_wltc_class3b`) is
    returned as that cycle (its name and phases), whatever the file is called.
    """
    if path is None:
        return load_wltc()
    cyc = read_trace_csv(path)
    return _as_wltc(cyc) if cyc.is_wltc_class3b else cyc
