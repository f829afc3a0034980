#!/usr/bin/env bash
# Sourced by scripts/main.sh, scripts/test.sh and .ci/run: makes sure the
# Python virtual environment $DHT_VENV (default .venv at the repository root)
# exists and holds the harness with its test extras (FMPy, NumPy, SciPy,
# Matplotlib, Dask distributed, pymoo, pytest, ruff) and setuptools-rust, and
# that its dht_eval extension (the drive cycle reader and the metrics, crate
# eval-python of eval/python, which setuptools-rust builds into the harness's
# package) is built from this checkout's Rust sources. Sets PYTHON to its
# interpreter unless PYTHON is set.
DHT_VENV="${DHT_VENV:-.venv}"
if [[ -z "${PYTHON:-}" ]]; then
    # present? (found without importing them: importing FMPy, SciPy and pytest takes a second)
    if ! "$DHT_VENV/bin/python" -c 'import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in ("dht_harness", "dht_eval", "fmpy", "pytest", "ruff", "distributed", "pymoo", "setuptools_rust", "plotly", "SALib", "selenium")))' >/dev/null 2>&1; then
        echo "==> setting up the Python harness in $DHT_VENV"
        [[ -x "$DHT_VENV/bin/python" ]] || "${PYTHON_BOOTSTRAP:-python3}" -m venv "$DHT_VENV"
        "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check --quiet --upgrade pip setuptools wheel \
            'setuptools-rust>=1.9'
        # the harness as an editable install: setuptools-rust builds its extension into python-harness/src/
        "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check --quiet -e 'python-harness[test]'
    fi
    # the extension is rebuilt on every call (the editable install again, without dependencies), so that no
    # run tests an extension older than the Rust sources (cargo rebuilds only what changed: seconds when
    # nothing did)
    echo "==> dht_eval extension (eval/python): setuptools-rust build into python-harness/src"
    # a venv made when the extension was a distribution of its own (dht-eval-python): that one goes
    if "$DHT_VENV/bin/python" -m pip show -q dht-eval-python >/dev/null 2>&1; then
        "$DHT_VENV/bin/python" -m pip uninstall --disable-pip-version-check -q -y dht-eval-python
    fi
    "$DHT_VENV/bin/python" -m pip install --disable-pip-version-check --quiet --no-deps --no-build-isolation \
        -e python-harness
    PYTHON="$DHT_VENV/bin/python"
fi
export PYTHON
