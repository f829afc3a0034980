"""Fixtures shared by the test modules."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("DHT_DIST", os.environ.get("DHT_FMU_DIR", ROOT / "dist")))
FMUS = ("DhtPlant.fmu", "DhtCoordinatedController.fmu", "DhtBaselineController.fmu")


@pytest.fixture(scope="session")
def dist_fmus():
    """The folder of the three FMUs; the test is skipped when one is absent (failed with DHT_REQUIRE_FMUS=1)."""
    missing = [n for n in FMUS if not (DIST / n).is_file()]
    if missing:
        msg = f"{', '.join(missing)} absent from {DIST}: cargo run --release -p packaging"
        if os.environ.get("DHT_REQUIRE_FMUS") == "1":
            pytest.fail(msg)
        pytest.skip(msg)
    return DIST


@pytest.fixture(scope="session")
def master_bin():
    env = os.environ.get("DHT_MASTER")
    if env:
        return env
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("cargo not found and DHT_MASTER not set")
    out = subprocess.run(
        [
            cargo,
            "build",
            "--release",
            "-q",
            "-p",
            "dht-master",
            "--message-format=json",
            "--manifest-path",
            str(ROOT / "Cargo.toml"),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    for line in out.stdout.splitlines():
        try:
            msg = json.loads(line)
        except ValueError:
            continue
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and msg["target"]["name"] == "dht-master":
            return msg["executable"]
    pytest.fail("cargo build -p dht-master produced no dht-master executable")
