"""Build hook: ship the project's WLTC class 3b trace (and the FMUs, when built) inside the wheel,
and depend on the dht_eval extension of the same checkout.

The single copy of the trace lives in the repository's data/ folder. When a
wheel or a regular (non-editable) install is built from a checkout, the file is
copied into dht_harness/data/ of the build, so the installed package is self
contained. Editable installs and runs from the source tree find ../data/
directly (see dht_harness.cycle.locate_wltc_csv).

The project's three FMUs, when `cargo run --release -p packaging` has put them
into ../dist/, are copied into dht_harness/fmus/: the installed package's
default FMUs (dht_harness.fmus.fmu_search_path; $DHT_FMU_DIR and ./dist come
first).

The drive cycle reader and the metrics are the eval crate's (crate eval/), used through the
Python extension module dht_eval: the distribution dht-eval-python of ../eval/python/,
built by maturin (cargo). It is required by name and version (the workspace's version,
read from ../Cargo.toml in a checkout), not by a file:// reference: such a reference
would be recorded in the installed package's metadata with the path of the build tree,
and would tie the wheel to that folder. Install both from the checkout in one command,
from any folder (pip builds the extension first and satisfies the requirement with it):

    pip install ./eval/python ./python-harness

(scripts/setup-venv.sh does so). The other dependencies are listed here too
(pyproject.toml declares them dynamic).
"""

import os
import re
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
WORKSPACE_MANIFEST = Path(HERE).resolve().parent / "Cargo.toml"


def extension_requirement() -> str:
    """dht-eval-python==<the Cargo workspace's version> in a checkout, else unpinned."""
    if WORKSPACE_MANIFEST.is_file():
        text = WORKSPACE_MANIFEST.read_text(encoding="utf-8")
        section = re.search(r"^\[workspace\.package\]\s*$(.*?)(?=^\[|\Z)", text, re.M | re.S)
        version = section and re.search(r'^version\s*=\s*"([^"]+)"', section.group(1), re.M)
        if version:
            return f"dht-eval-python=={version.group(1)}"
    return "dht-eval-python"


DEPENDENCIES = [
    "fmpy>=0.3.20",
    "numpy>=1.22",
    # scipy.stats.qmc: the studies' quasi-random samples (the metrics are dht_eval's)
    "scipy>=1.8",
    "matplotlib>=3.5",
    "dask[distributed]>=2024.1; python_version >= '3.10'",
    "pymoo>=0.6.1",
    # report.html: plotly.js, inlined from the package (no network when the report is opened)
    "plotly>=5.0",
    # the studies' sensitivity analysis (method = "morris" / "sobol")
    "SALib>=1.4.7",
    # the drive cycle reader and the metrics (crate eval): pip install ./eval/python ./python-harness
    extension_requirement(),
]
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


setup(cmdclass={"build_py": BuildPyWithCycle}, install_requires=DEPENDENCIES)
