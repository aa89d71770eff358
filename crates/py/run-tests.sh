#!/usr/bin/env bash
# Builds the `poise` wheel into a venv and runs the Python tests (crates/py/tests).
#
#   bash crates/py/run-tests.sh [extra pytest args]
#   bash crates/py/run-tests.sh --deps-only   # only make the venv and install the test deps
#
# POISE_PY_VENV   venv to use or create (default: crates/py/.venv)
# PYTHON          interpreter that creates the venv (default: python3)
# Exits non-zero when a test fails, and also when pytest collected no test (exit 5).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${POISE_PY_VENV:-$here/.venv}"
python="${PYTHON:-python3}"
start=$SECONDS

if [[ ! -x "$venv/bin/python" ]]; then
    echo "run-tests: creating venv $venv"
    "$python" -m venv "$venv"
fi
py="$venv/bin/python"
"$py" -m pip install --quiet --upgrade pip
"$py" -m pip install --quiet "maturin>=1.16,<2" pytest numpy pandas "dask[distributed]" matplotlib mcap mcap-ros2-support
if [[ "${1:-}" == "--deps-only" ]]; then
    echo "run-tests: venv $venv ready (test dependencies only, no wheel)"
    exit 0
fi

echo "run-tests: building and installing the wheel (pip install ./crates/py)"
cd "$root"
# maturin is already in the venv: skip the isolated build env (saves a download).
"$py" -m pip install --quiet --no-build-isolation --force-reinstall --no-deps ./crates/py

echo "run-tests: pytest crates/py/tests"
set +e
"$py" -m pytest -q -rs "$here/tests" "$@"
rc=$?
set -e
echo "run-tests: pytest exit $rc after $((SECONDS - start)) s"
if [[ $rc -eq 5 ]]; then
    echo "run-tests: FAILED: pytest collected no tests" >&2
    exit 1
fi
exit $rc
