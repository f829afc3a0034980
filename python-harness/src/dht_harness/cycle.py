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

The reader, its checks and messages, the :class:`Cycle` (its arrays as NumPy
arrays, ``v_target``, ``record()``, phases, checksums) and :class:`CycleError`
(a ``ValueError``) are the eval crate's (crate eval/, ``dht_eval.cycle``), the same
code that ``dht-master`` reads traces with, through the extension module
``dht_eval``; this module only finds the package's copy of the WLTC trace.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional, Union

import dht_eval
from dht_eval import Cycle, CycleError  # noqa: F401  (the harness's names)

KMH = dht_eval.KMH  # km/h -> m/s

#: Checksum facts of the WLTC class 3b trace (data/README.md).
WLTC_SAMPLES = dht_eval.WLTC_SAMPLES
WLTC_SPEED_SUM_KMH = dht_eval.WLTC_SPEED_SUM_KMH
WLTC_DT_S = dht_eval.WLTC_DT_S

#: Phases of WLTC class 3b as inclusive sample-index (= second) ranges.
WLTC_PHASES = dht_eval.WLTC_PHASES

WLTC_FILENAME = dht_eval.WLTC_FILENAME
WLTC_NAME = dht_eval.WLTC_NAME
#: SHA-256 of the trace's samples (:attr:`Cycle.values_sha256`) of data/wltc_class3b.csv
WLTC_VALUES_SHA256 = dht_eval.WLTC_VALUES_SHA256

#: Limits of a drivable trace (read_trace_csv refuses anything beyond).
MAX_SPEED_KMH = dht_eval.MAX_SPEED_KMH
MAX_ACCEL_MS2 = dht_eval.MAX_ACCEL_MS2

PathLike = Union[str, os.PathLike]


def read_trace_csv(path: PathLike, name: Optional[str] = None) -> Cycle:
    """Read and check a speed trace CSV (columns time_s, speed_kmh).

    Raises CycleError for a missing file, an empty file, missing columns, a
    row with too few fields, a value that is not a finite number, a negative
    speed or one above MAX_SPEED_KMH, a time that does not increase strictly,
    an acceleration or deceleration between two samples above MAX_ACCEL_MS2,
    or fewer than two samples.
    """
    return dht_eval.read_trace_csv(path, name)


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
    dht_eval.check_wltc(cycle)


def load_wltc(path: Optional[PathLike] = None) -> Cycle:
    """Load the WLTC class 3b trace and check its checksum (1801 samples, 1 Hz, sum 83758.6 km/h)."""
    return dht_eval.load_wltc(path if path is not None else locate_wltc_csv())


def load_cycle(path: Optional[PathLike] = None) -> Cycle:
    """The WLTC class 3b trace when path is None, else a user trace (checked for form and drivability).

    A user file whose samples are WLTC class 3b's (:attr:`Cycle.is_wltc_class3b`) is
    returned as that cycle (its name and phases), whatever the file is called.
    """
    return load_wltc() if path is None else dht_eval.load_cycle(path)
