#!/usr/bin/env bash
# Sourced by scripts/test.sh (the README's test command) and .ci/run: finds
# the Debian packages the build and the tests need that are missing and
# installs them with apt-get (as root, else through sudo):
#   python3-venv     venv + ensurepip (missing on a bare Debian python3)
#   gcc              the stand-in FMUs of the Python tests, the C examples
#   valgrind         scripts/memcheck.sh
#   libclang-dev     bindgen in fmi-sys (dev-dependency of interop/) loads it at build time
#   chromium, chromium-driver
#                    the browser test of report.html (python-harness/tests/test_report_browser.py)
# Without apt-get, or without root and sudo, it names what is missing and
# goes on (the tests that need it then fail or skip, each saying why).
# DHT_SYSTEM_PACKAGES=0 skips the check.
if [[ "${DHT_SYSTEM_PACKAGES:-1}" != "0" ]]; then
    _dht_missing=()
    if ! "${PYTHON_BOOTSTRAP:-python3}" -c 'import venv, ensurepip' >/dev/null 2>&1; then _dht_missing+=(python3-venv); fi
    command -v cc >/dev/null 2>&1 || _dht_missing+=(gcc)
    command -v valgrind >/dev/null 2>&1 || _dht_missing+=(valgrind)
    if ! compgen -G "/usr/lib/llvm-*/lib/libclang.so*" >/dev/null && ! compgen -G "/usr/lib/*/libclang.so*" >/dev/null; then
        _dht_missing+=(libclang-dev)
    fi
    command -v chromium >/dev/null 2>&1 || _dht_missing+=(chromium)
    command -v chromedriver >/dev/null 2>&1 || _dht_missing+=(chromium-driver)
    if ((${#_dht_missing[@]})); then
        _dht_sudo=""
        if [[ "$(id -u)" -ne 0 ]]; then _dht_sudo="sudo"; fi
        if command -v apt-get >/dev/null 2>&1 && { [[ -z "$_dht_sudo" ]] || command -v sudo >/dev/null 2>&1; }; then
            echo "==> installing the missing system packages: ${_dht_missing[*]}"
            $_dht_sudo apt-get update -qq
            DEBIAN_FRONTEND=noninteractive $_dht_sudo apt-get install -y -qq --no-install-recommends "${_dht_missing[@]}"
        else
            echo "==> warning: missing system packages (install them, e.g. apt-get install ${_dht_missing[*]}): ${_dht_missing[*]}" >&2
        fi
        unset _dht_sudo
    fi
    unset _dht_missing
fi
