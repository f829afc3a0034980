"""Fixtures shared by the test modules."""

import json
import os
import shutil
import subprocess
import sys

import pytest

from _helpers import ROOT, require_fmus

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "mock_fmu"))
import build as mock_build  # noqa: E402


@pytest.fixture(scope="session")
def dist_fmus():
    """The folder of the three FMUs; the test is skipped when one is absent (failed with DHT_REQUIRE_FMUS=1)."""
    return require_fmus()


@pytest.fixture(scope="module")
def mocks(tmp_path_factory):
    """The stand-in FMUs of tests/mock_fmu, (plant, controller), built for each module; skipped without a C compiler."""
    if not (shutil.which("cc") or shutil.which("gcc")):
        pytest.skip("no C compiler to build the stand-in FMUs")
    return mock_build.build(str(tmp_path_factory.mktemp("mock_fmus")))


@pytest.fixture(scope="session")
def master_bin():
    """The dht-master executable: $DHT_MASTER, else built with cargo (skipped without cargo)."""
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
            "master",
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
    pytest.fail("cargo build -p master produced no dht-master executable")
