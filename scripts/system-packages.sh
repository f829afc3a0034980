#!/usr/bin/env bash
# Sourced by scripts/test.sh (the README's test command) and .ci/run: finds
# which Debian packages the build and the tests need are missing, and puts
# their names into the array DHT_MISSING_PACKAGES. It installs nothing: only
# .ci/run installs them (with apt-get); scripts/test.sh names them and goes
# on, and the steps that need one then fail or skip, each saying why.
#   python3-venv     venv + ensurepip (missing on a bare Debian python3)
#   gcc              the stand-in FMUs of the Python tests, the C examples
#   valgrind         scripts/memcheck.sh
#   libclang-dev     bindgen in fmi-sys (dev-dependency of interop/) loads it at build time
#   chromium, chromium-driver
#                    the browser test of report.html (python-harness/tests/test_report_browser.py)
DHT_MISSING_PACKAGES=()
if ! "${PYTHON_BOOTSTRAP:-python3}" -c 'import venv, ensurepip' >/dev/null 2>&1; then DHT_MISSING_PACKAGES+=(python3-venv); fi
command -v cc >/dev/null 2>&1 || DHT_MISSING_PACKAGES+=(gcc)
command -v valgrind >/dev/null 2>&1 || DHT_MISSING_PACKAGES+=(valgrind)
if ! compgen -G "/usr/lib/llvm-*/lib/libclang.so*" >/dev/null && ! compgen -G "/usr/lib/*/libclang.so*" >/dev/null; then
    DHT_MISSING_PACKAGES+=(libclang-dev)
fi
command -v chromium >/dev/null 2>&1 || DHT_MISSING_PACKAGES+=(chromium)
command -v chromedriver >/dev/null 2>&1 || DHT_MISSING_PACKAGES+=(chromium-driver)
