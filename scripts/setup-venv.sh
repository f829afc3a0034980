#!/usr/bin/env bash
# Sourced by scripts/main.sh, scripts/test.sh and .ci/run: makes sure the
# Python virtual environment $DHT_VENV (default .venv at the repository root)
# exists and holds the harness with its test extras (FMPy, NumPy, SciPy,
# Matplotlib, Dask distributed, pymoo, pytest, ruff). Sets PYTHON to its interpreter unless PYTHON is set.
DHT_VENV="${DHT_VENV:-.venv}"
if [[ -z "${PYTHON:-}" ]]; then
    # present? (found without importing them: importing FMPy, SciPy and pytest takes a second)
    if ! "$DHT_VENV/bin/python" -c 'import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in ("dht_harness", "fmpy", "pytest", "ruff", "distributed", "pymoo")))' >/dev/null 2>&1; then
        echo "==> setting up the Python harness in $DHT_VENV"
        [[ -x "$DHT_VENV/bin/python" ]] || "${PYTHON_BOOTSTRAP:-python3}" -m venv "$DHT_VENV"
        "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check --quiet --upgrade pip setuptools wheel
        "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check --quiet -e 'python-harness[test]'
    fi
    PYTHON="$DHT_VENV/bin/python"
fi
export PYTHON
