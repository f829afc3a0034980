#!/usr/bin/env bash
# Sourced by scripts/main.sh, scripts/test.sh and .ci/run: makes sure the
# Python virtual environment $DHT_VENV (default .venv at the repository root)
# exists and holds the harness with its test extras (FMPy, NumPy, SciPy,
# Matplotlib, Dask distributed, pymoo, pytest, ruff) and maturin, and that its
# dht_eval extension (the drive cycle reader and the metrics, crate eval,
# built by maturin from eval/python) is built from this checkout's Rust
# sources. Sets PYTHON to its interpreter unless PYTHON is set.
DHT_VENV="${DHT_VENV:-.venv}"
if [[ -z "${PYTHON:-}" ]]; then
    # present? (found without importing them: importing FMPy, SciPy and pytest takes a second)
    if ! "$DHT_VENV/bin/python" -c 'import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in ("dht_harness", "dht_eval", "fmpy", "pytest", "ruff", "distributed", "pymoo", "maturin", "plotly", "SALib", "selenium")))' >/dev/null 2>&1; then
        echo "==> setting up the Python harness in $DHT_VENV"
        [[ -x "$DHT_VENV/bin/python" ]] || "${PYTHON_BOOTSTRAP:-python3}" -m venv "$DHT_VENV"
        "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check --quiet --upgrade pip setuptools wheel 'maturin>=1.13,<2'
        # the harness as an editable install, with its dependency dht-eval-python (eval/python, required by
        # name and version) in the same command: pip builds it with maturin and installs it first
        "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check --quiet ./eval/python -e 'python-harness[test]'
    fi
    # the extension is an ordinary (non-editable) install: rebuilt and reinstalled on every call, so
    # that no run tests an extension older than the Rust sources (cargo rebuilds only what changed:
    # seconds when nothing did)
    echo "==> dht_eval extension (eval/python): maturin build into $DHT_VENV"
    # (maturin's build backend runs the maturin executable of the venv: its bin/ first on PATH)
    PATH="$(cd "$DHT_VENV/bin" && pwd):$PATH" "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check \
        --quiet --no-deps --no-build-isolation --force-reinstall ./eval/python
    PYTHON="$DHT_VENV/bin/python"
fi
export PYTHON
