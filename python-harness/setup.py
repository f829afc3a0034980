"""Build hook: ship the project's WLTC class 3b trace (and the FMUs, when built) inside the wheel,
and build the dht_eval extension of the same checkout into it.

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
Python extension module dht_eval (crate eval-python of ../eval/python/, PyO3). It is built by
setuptools-rust (cargo) into this package's wheel, so that `pip install ./python-harness` from
any folder installs the harness whole; an editable install builds it in place (src/). The other
dependencies are listed here too (pyproject.toml declares them dynamic).
"""

import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools_rust import Binding, RustExtension, Strip

HERE = os.path.dirname(os.path.abspath(__file__))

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


#: the dht_eval extension: a release build, stripped (no debug information, which would name the
#: build folder), one module for CPython 3.9 and later (pyo3's abi3-py39 feature)
EXTENSION = RustExtension(
    "dht_eval",
    path=os.path.join(os.pardir, "eval", "python", "Cargo.toml"),
    binding=Binding.PyO3,
    debug=False,
    strip=Strip.All,
    py_limited_api="auto",
)

setup(
    cmdclass={"build_py": BuildPyWithCycle},
    install_requires=DEPENDENCIES,
    rust_extensions=[EXTENSION],
    # the wheel's tag says so: cp39-abi3
    options={"bdist_wheel": {"py_limited_api": "cp39"}},
)
