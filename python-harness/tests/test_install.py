"""A regular (not editable) install of the harness from another folder, offline: the one wheel pip builds for
``pip install ./python-harness`` (``pip wheel`` of the folder, run elsewhere, no build isolation, no index),
installed into a fresh virtual environment, holds the dht_eval extension (built by setuptools-rust), and no
installed file and nothing in the dist-info names the build tree (the checkout); the harness requires no other
distribution of this project.

Needs cargo (setuptools-rust builds the extension with it; cached builds take seconds) and setuptools-rust in
this environment.
"""

import importlib.util
import os
import shutil
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _needs():
    if shutil.which("cargo") is None:
        return "cargo is not on PATH (setuptools-rust builds the dht_eval extension with it)"
    if importlib.util.find_spec("setuptools_rust") is None:
        return "setuptools-rust is not installed here (scripts/setup-venv.sh installs it)"
    return None


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(site-packages of a fresh venv holding the harness's wheel, the venv)."""
    why = _needs()
    if why:
        pytest.skip(why)
    work = tmp_path_factory.mktemp("install")
    wheels = work / "wheels"
    # setuptools' build folder outside the checkout (python-harness/build/ would keep files between builds)
    cfg = work / "setup.cfg"
    cfg.write_text(f"[build]\nbuild_base = {work / 'build'}\n")
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"
    env = dict(os.environ, PATH=path, DIST_EXTRA_CONFIG=str(cfg))
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check"]
    subprocess.run(
        [*pip, "wheel", "-q", "--no-deps", "--no-build-isolation", "--no-index", "--wheel-dir", str(wheels)]
        + [str(ROOT / "python-harness")],
        cwd=work,
        env=env,
        check=True,
    )
    fresh = work / "fresh"
    venv.create(fresh, with_pip=False)
    py = fresh / "bin" / "python"
    whls = sorted(str(p) for p in wheels.glob("*.whl"))
    assert len(whls) == 1 and "-abi3-" in whls[0], whls
    # the fresh venv sees no checkout: without PYTHONPATH (pip would take a source tree's egg-info on it
    # for an installed dht-harness)
    fresh_env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    subprocess.run(
        [*pip, "--python", str(py), "install", "-q", "--no-deps", "--no-index", *whls],
        cwd=work,
        env=fresh_env,
        check=True,
    )
    site = subprocess.run(
        [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        env=fresh_env,
        check=True,
    ).stdout.strip()
    return Path(site), fresh


def _installed_files(site: Path, fresh: Path):
    """The files of the distribution: its package, the extension, the dist-info folder and the dht-harness script."""
    tops = [p for p in site.iterdir() if p.name.startswith(("dht_harness", "dht_eval"))]
    assert {p.name.split("-")[0].split(".")[0] for p in tops} == {"dht_harness", "dht_eval"}, tops
    files = [f for t in tops for f in ([t] if t.is_file() else t.rglob("*")) if f.is_file()]
    return files + [fresh / "bin" / "dht-harness"]


def test_no_path_of_the_build_tree_is_installed(installed):
    site, fresh = installed
    needles = {str(ROOT).encode(), str(ROOT.resolve()).encode(), ROOT.resolve().as_uri().encode()}
    files = _installed_files(site, fresh)
    assert any(f.name == "wltc_class3b.csv" for f in files), "the trace is not in the package"
    assert any(f.suffix == ".so" for f in files), "no compiled dht_eval extension"
    assert any(f.name == "METADATA" for f in files) and any(f.name == "RECORD" for f in files)
    hits = [str(f.relative_to(fresh)) for f in files if any(n in f.read_bytes() for n in needles)]
    assert not hits, f"installed files naming the build tree {ROOT}: {hits}"


def test_the_extension_is_in_the_wheel_and_nothing_else_is_required(installed):
    site, fresh = installed
    from packaging.requirements import Requirement

    meta = next(site.glob("dht_harness-*.dist-info")) / "METADATA"
    prefix = "Requires-Dist:"
    lines = [line[len(prefix) :].strip() for line in meta.read_text().splitlines() if line.startswith(prefix)]
    assert not any("file:" in line or "@" in line for line in lines), lines
    names = {Requirement(line).name for line in lines}
    assert not {n for n in names if n.startswith("dht")}, names
    assert [p.name for p in site.glob("dht_eval*.so")] == ["dht_eval.abi3.so"]
    # the module loads in the fresh environment (its functions need NumPy, which --no-deps left out)
    out = subprocess.run(
        [str(fresh / "bin" / "python"), "-c", "import dht_eval; print(dht_eval.__file__)"],
        capture_output=True,
        text=True,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
        cwd=fresh,
    )
    assert out.returncode == 0 and out.stdout.strip().startswith(str(site)), out


def test_every_module_and_preset_is_installed(installed):
    """The subpackages (run/, study/, calibrate/, report/) and the presets are in the wheel."""
    site, _ = installed
    src = ROOT / "python-harness" / "src"
    shipped = lambda base: {  # noqa: E731
        p.relative_to(base).as_posix()
        for p in (base / "dht_harness").rglob("*")
        if p.suffix in (".py", ".ssv") and "__pycache__" not in p.parts
    }
    want = shipped(src)
    assert {"dht_harness/study/spec.py", "dht_harness/run/setup.py", "dht_harness/presets/ideal.ssv"} <= want
    assert want - shipped(site) == set()
