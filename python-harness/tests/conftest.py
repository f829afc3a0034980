"""Fixtures shared by the test modules."""
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def master_bin():
    env = os.environ.get("DHT_MASTER")
    if env:
        return env
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("cargo not found and DHT_MASTER not set")
    out = subprocess.run([cargo, "build", "--release", "-q", "-p", "dht-master", "--message-format=json",
                          "--manifest-path", str(ROOT / "Cargo.toml")],
                         capture_output=True, text=True, check=True)
    for line in out.stdout.splitlines():
        try:
            msg = json.loads(line)
        except ValueError:
            continue
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and \
                msg["target"]["name"] == "dht-master":
            return msg["executable"]
    pytest.fail("cargo build -p dht-master produced no dht-master executable")
