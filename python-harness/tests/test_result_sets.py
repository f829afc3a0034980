"""Result sets whole or absent: run and compare write into a staging folder and move the set into place
at the end; SIGINT, SIGTERM or an error at any point before leaves the previous set untouched (same
files, same bytes) and no staging folder; a completed rerun replaces the set of the same command as a
whole and leaves other files alone.

Uses the stand-in FMUs of tests/mock_fmu (skipped without a C compiler).
"""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from dht_harness import cli
from dht_harness.report import html_report

SETS = ".dht-harness-sets.json"


def tree(folder: Path):
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def args_of(mocks, out, command, *extra):
    ctrl = ["--controller", mocks[1]] + (["--controller", mocks[1]] if command == "compare" else [])
    return [command, "--plant", mocks[0], *ctrl, "--out", str(out), *extra]


def staged(out: Path, pattern: str):
    """Files matching pattern inside a staging folder of out."""
    return [p for d in out.glob(".*.staging-*") for p in d.rglob(pattern)]


def interrupt_when(argv, out: Path, ready, sig=signal.SIGINT, timeout_s=120.0):
    """Start dht-harness, send sig once ready() holds; (exit status, stderr)."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "dht_harness", *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    t0 = time.monotonic()
    hit = False
    while time.monotonic() - t0 < timeout_s and proc.poll() is None:
        if ready():
            hit = True
            break
        time.sleep(0.002)
    assert hit, "the point of interruption was never reached (or the command ended first)"
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    return proc.returncode, err


@pytest.fixture(scope="module")
def made(mocks, tmp_path_factory):
    out = tmp_path_factory.mktemp("sets") / "out"
    assert cli.main(["-q", *args_of(mocks, out, "run", "--window", "0:60")]) == 0
    assert cli.main(["-q", *args_of(mocks, out, "compare", "--window", "0:60")]) == 0
    (out / "notes.txt").write_text("mine")
    return out


@pytest.fixture()
def previous(made, tmp_path):
    """A folder holding a complete run and compare (the previous sets) and a file of the user."""
    return Path(shutil.copytree(made, tmp_path / "out"))


# the points of interruption of a rerun (every step in the CSV of the whole cycle: seconds of writing)
RUN_POINTS = {
    "co-simulation": lambda out: bool(list(out.glob(".run-MockController.staging-*"))),
    "writing the CSV": lambda out: bool(staged(out, ".MockController.csv.*.partial")),
    "writing the metrics or the report": lambda out: bool(staged(out, "MockController.metrics.json")),
}
COMPARE_POINTS = {
    "the first controller's CSV": lambda out: bool(staged(out, ".MockController-1.csv.*.partial")),
    "between the controllers": lambda out: bool(staged(out, "MockController-1.csv")),
    "the second controller's CSV": lambda out: bool(staged(out, ".MockController-2.csv.*.partial")),
    "the tables, metrics or report": lambda out: bool(staged(out, "summary.md")),
}


@pytest.mark.parametrize("point", list(RUN_POINTS))
def test_interrupted_run_leaves_the_previous_set(mocks, previous, point):
    before = tree(previous)
    argv = ["-q", *args_of(mocks, previous, "run", "--output-interval", "0.01", "--plots", "all", "--stop-time", "900")]
    rc, err = interrupt_when(argv, previous, lambda: RUN_POINTS[point](previous))
    assert rc == 130, err
    assert "interrupted" in err and "Traceback" not in err, err
    assert tree(previous) == before, f"interrupted at {point}: the folder changed"
    assert not list(previous.glob(".*.staging-*"))


@pytest.mark.parametrize("point", list(COMPARE_POINTS))
def test_interrupted_compare_leaves_the_previous_set(mocks, previous, point):
    before = tree(previous)
    argv = ["-q", *args_of(mocks, previous, "compare", "--output-interval", "0.01", "--stop-time", "600")]
    rc, err = interrupt_when(argv, previous, lambda: COMPARE_POINTS[point](previous))
    assert rc == 130, err
    assert tree(previous) == before, f"interrupted at {point}: the folder changed"
    assert not list(previous.glob(".*.staging-*"))


def test_sigterm_during_compare_leaves_the_previous_set(mocks, previous):
    before = tree(previous)
    argv = ["-q", *args_of(mocks, previous, "compare", "--output-interval", "0.01", "--stop-time", "600")]
    rc, err = interrupt_when(
        argv, previous, lambda: COMPARE_POINTS["between the controllers"](previous), signal.SIGTERM
    )
    assert rc == 143, err
    assert tree(previous) == before and not list(previous.glob(".*.staging-*"))


def test_error_before_the_commit_leaves_the_previous_set(mocks, previous, monkeypatch, capsys):
    before = tree(previous)

    def broken(folder, path=None):
        raise OSError(f"{folder}: disk full")

    monkeypatch.setattr(html_report, "write", broken)
    assert cli.main(["-q", *args_of(mocks, previous, "compare", "--window", "0:30")]) == 2
    assert "disk full" in capsys.readouterr().err
    assert tree(previous) == before and not list(previous.glob(".*.staging-*"))


def test_rerun_replaces_its_set_as_a_whole(mocks, previous):
    run_files = {f for f in tree(previous) if f.startswith(("MockController.", "plots/MockController_"))}
    # a rerun with every event figure, then one without figures: the figures of the first go
    assert cli.main(["-q", *args_of(mocks, previous, "run", "--window", "0:60", "--plots", "all")]) == 0
    with_all = set(tree(previous))
    assert any("_event01_" in f for f in with_all)
    assert cli.main(["-q", *args_of(mocks, previous, "run", "--window", "0:60", "--plots", "none", "--no-csv")]) == 0
    now = set(tree(previous))
    assert not any(f.startswith("plots/MockController_") for f in now)
    assert "MockController.csv" not in now and "MockController.metrics.json" in now
    # the compare's set and the user's file are untouched
    assert {"notes.txt", "summary.md", "metrics.json", "MockController-1.csv", "MockController-2.csv"} <= now
    assert run_files - now == {f for f in run_files if f.endswith(".csv") or f.startswith("plots/")}


def test_staging_left_by_a_killed_command_is_removed_by_the_next(mocks, previous):
    """SIGKILL leaves its staging folder (nothing can run then); the next run of the same set removes it,
    and leaves alone the staging folder of a process that still runs."""
    before = tree(previous)
    argv = ["-q", *args_of(mocks, previous, "run", "--output-interval", "0.01", "--stop-time", "900")]
    rc, _ = interrupt_when(argv, previous, lambda: RUN_POINTS["writing the CSV"](previous), signal.SIGKILL)
    assert rc == -signal.SIGKILL
    left = list(previous.glob(".run-MockController.staging-*"))
    assert len(left) == 1 and tree(previous) != before  # the staging folder (with a partial CSV)
    assert {k: v for k, v in tree(previous).items() if not k.startswith(".run-")} == before
    alive = previous / f".run-MockController.staging-{os.getpid()}-x"
    alive.mkdir()
    assert cli.main(["-q", *args_of(mocks, previous, "run", "--window", "0:30")]) == 0
    assert not left[0].exists() and alive.is_dir()
