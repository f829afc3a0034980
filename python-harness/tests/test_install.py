"""A regular (not editable) install of the harness from another folder, offline: the wheels pip builds for
``pip install ./eval/python ./python-harness`` (``pip wheel`` of both folders, run elsewhere, no build isolation,
no index), installed into a fresh virtual environment, hold no path of the build tree (the checkout) in any
installed file or in the dist-info, and the harness requires the extension by name and version, which the
installed extension satisfies (no ``file://`` reference, which pip would record with the checkout's path).

Needs cargo (maturin builds the extension; cached builds take seconds) and maturin in this environment.
"""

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
        return "cargo is not on PATH (maturin builds the dht_eval extension with it)"
    bin_dir = Path(sys.executable).parent
    if shutil.which("maturin", path=f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}") is None:
        return "maturin is not installed here (scripts/setup-venv.sh installs it)"
    return None


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(site-packages of a fresh venv holding both wheels, the venv, the wheel folder)."""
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
        + [str(ROOT / "eval" / "python"), str(ROOT / "python-harness")],
        cwd=work,
        env=env,
        check=True,
    )
    fresh = work / "fresh"
    venv.create(fresh, with_pip=False)
    py = fresh / "bin" / "python"
    whls = sorted(str(p) for p in wheels.glob("*.whl"))
    assert len(whls) == 2, whls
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
    """The files of the two distributions: their packages, dist-info folders and the dht-harness script."""
    tops = [p for p in site.iterdir() if p.name.startswith(("dht_harness", "dht_eval"))]
    assert {p.name.split("-")[0] for p in tops} >= {"dht_harness", "dht_eval", "dht_eval_python"}, tops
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


def test_the_extension_is_required_by_name_and_version(installed):
    site, _ = installed
    from packaging.requirements import Requirement

    meta = next(site.glob("dht_harness-*.dist-info")) / "METADATA"
    prefix = "Requires-Dist:"
    lines = [line[len(prefix) :].strip() for line in meta.read_text().splitlines() if line.startswith(prefix)]
    assert not any("file:" in line or "@" in line for line in lines), lines
    reqs = [r for r in map(Requirement, lines) if r.name == "dht-eval-python"]
    assert len(reqs) == 1 and reqs[0].url is None, reqs
    ext_meta = (next(site.glob("dht_eval_python-*.dist-info")) / "METADATA").read_text()
    version = next(line.split(":", 1)[1].strip() for line in ext_meta.splitlines() if line.startswith("Version:"))
    assert str(reqs[0].specifier) == f"=={version}", "the harness should pin the extension of its checkout"
    assert reqs[0].specifier.contains(version)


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
