"""Unpacked FMU folders: freed with their FMU, and what an ended process left behind removed by the next one."""

import os
import tempfile

import pytest

from _helpers import DIST
from dht_harness.cycle import load_wltc
from dht_harness.master import UNPACK_PREFIX, remove_stale_unpacked, simulate

#: a process id above the kernel's limit (2^22): no process has it
GONE = 4999999


@pytest.mark.skipif(os.name != "posix", reason="whether a process ended is known on POSIX only")
def test_folders_of_ended_processes_are_removed_and_no_other(tmp_path):
    gone = tmp_path / f"{UNPACK_PREFIX}{GONE}-abc"
    mine = tmp_path / f"{UNPACK_PREFIX}{os.getpid()}-abc"
    live = tmp_path / f"{UNPACK_PREFIX}1-abc"
    foreign = tmp_path / f"other-{GONE}-abc"
    for d in (gone, mine, live, foreign):
        (d / "binaries").mkdir(parents=True)
    remove_stale_unpacked(str(tmp_path))
    assert not gone.exists()
    assert mine.exists() and live.exists() and foreign.exists()
    remove_stale_unpacked(str(tmp_path / "absent"))  # a missing folder is no error


@pytest.mark.cosim
@pytest.mark.skipif(not (DIST / "DhtPlant.fmu").is_file(), reason=f"no FMUs in {DIST}: run the packaging tool")
def test_a_run_leaves_no_unpacked_folder():
    def mine():
        return {n for n in os.listdir(tempfile.gettempdir()) if n.startswith(f"{UNPACK_PREFIX}{os.getpid()}-")}

    before = mine()
    wltc = load_wltc()
    simulate(str(DIST / "DhtPlant.fmu"), str(DIST / "DhtCoordinatedController.fmu"), wltc.v_target, 1.0)
    assert mine() == before
