#!/usr/bin/env bash
# Side-by-side: poise's vectorised assess (10^6 samples) vs the same margins in plain
# numpy, and gaitalytics' margin of stability on the same recording. Run by hand:
#
#   bash benches/peers/py/run.sh
#
# Creates its own venv (POISE_BENCH_VENV, default benches/peers/py/.venv), installs the
# wheel from crates/py and the peers from PyPI, prints a table with ratios.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="${POISE_BENCH_VENV:-$here/.venv}"
[[ -x "$venv/bin/python" ]] || python3 -m venv "$venv"
py="$venv/bin/python"
"$py" -m pip install --quiet --upgrade pip
"$py" -m pip install --quiet "maturin>=1.16,<2" numpy pandas
cd "$root"
"$py" -m pip install --quiet --no-build-isolation --force-reinstall --no-deps ./crates/py
if ! "$py" -m pip install --quiet gaitalytics; then
    echo "bench: gaitalytics could not be installed from PyPI; its row is skipped" >&2
fi
"$py" "$here/bench.py" "$@"
