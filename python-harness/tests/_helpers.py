"""What several test modules share: where the project's FMUs are and the command lines that run them."""

import os
from pathlib import Path

import pytest

from dht_harness import cli

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))
FMUS = ("DhtPlant.fmu", "DhtCoordinatedController.fmu", "DhtBaselineController.fmu")
PLANT, COORD, BASE = (DIST / name for name in FMUS)

#: The options of a one-second run without CSV and figures.
ONE_SECOND = ("--window", "0:1", "--no-csv", "--plots", "none")


def require_fmus():
    """Skip the calling test when one of the three FMUs is absent from DIST (fail it with DHT_REQUIRE_FMUS=1)."""
    missing = [n for n in FMUS if not (DIST / n).is_file()]
    if missing:
        msg = f"{', '.join(missing)} absent from {DIST}: cargo run --release -p packaging"
        if os.environ.get("DHT_REQUIRE_FMUS") == "1":
            pytest.fail(msg)
        pytest.skip(msg)
    return DIST


def run_args(plant, controller, *extra, command="run", quiet=True):
    """The arguments ``[-q] COMMAND --plant PLANT --controller CONTROLLER EXTRA...`` of dht-harness."""
    return [*(["-q"] if quiet else []), command, "--plant", str(plant), "--controller", str(controller), *extra]


def harness(plant, controller, *extra, command="run"):
    """The exit status of ``dht-harness -q COMMAND --plant PLANT --controller CONTROLLER EXTRA...`` (in process)."""
    return cli.main(run_args(plant, controller, *extra, command=command))


def named_run(plant, controller, out, *extra, window="0:1"):
    """The exit status of a quiet run over the window without CSV and figures, its outputs named r in out."""
    quick = ("--window", window, "--no-plots", "--no-csv", "--out", str(out), "--name", "r")
    return harness(plant, controller, *quick, *extra)
