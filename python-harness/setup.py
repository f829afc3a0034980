"""Build hook: ship the project's WLTC class 3b trace (and the FMUs, when built) inside the wheel.

The single copy of the trace lives in the repository's data/ folder. When a
wheel or a regular (non-editable) install is built from a checkout, the file is
copied into dht_harness/data/ of the build, so the installed package is self
contained. Editable installs and runs from the source tree find ../data/
directly (see dht_harness.cycle.locate_wltc_csv).

The project's three FMUs, when `cargo run --release -p packaging` has put them
into ../dist/, are copied into dht_harness/fmus/: the installed package's
default FMUs (dht_harness.cli.fmu_search_path; $DHT_FMU_DIR and ./dist come
first).
"""

import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
TRACE = os.path.join(HERE, os.pardir, "data", "wltc_class3b.csv")
README = os.path.join(HERE, os.pardir, "data", "README.md")
DIST = os.path.join(HERE, os.pardir, "dist")
FMUS = ("DhtPlant.fmu", "DhtCoordinatedController.fmu", "DhtBaselineController.fmu")


class BuildPyWithCycle(build_py):
    def run(self):
        super().run()
        target = os.path.join(self.build_lib, "dht_harness", "data")
        if os.path.isfile(TRACE):
            os.makedirs(target, exist_ok=True)
            shutil.copyfile(TRACE, os.path.join(target, "wltc_class3b.csv"))
            if os.path.isfile(README):
                shutil.copyfile(README, os.path.join(target, "README.md"))
        fmus = [f for f in FMUS if os.path.isfile(os.path.join(DIST, f))]
        if fmus:
            target = os.path.join(self.build_lib, "dht_harness", "fmus")
            os.makedirs(target, exist_ok=True)
            for f in fmus:
                shutil.copyfile(os.path.join(DIST, f), os.path.join(target, f))


setup(cmdclass={"build_py": BuildPyWithCycle})
