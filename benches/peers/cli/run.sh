#!/usr/bin/env bash
# poise assess end to end on generated 10^6-sample logs (CDR and JSON input), against the
# Python `mcap` reader merely decoding the same files, in the same run. Prints a table.
#
#   benches/peers/cli/run.sh [SAMPLES]      (default 1000000)
#
# Creates its own venv under target/peers-cli-venv and pip-installs `mcap` there.
set -euo pipefail
cd "$(dirname "$0")/../../.."
N="${1:-1000000}"
TARGET="${CARGO_TARGET_DIR:-target}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

cargo build --release -p poise-cli >/dev/null
POISE="$TARGET/release/poise"

VENV="$TARGET/peers-cli-venv"
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q mcap
fi
PY="$VENV/bin/python"
MCAP_VERSION="$("$PY" -c 'import importlib.metadata as m; print(m.version("mcap"))')"

# CPU time (user + sys) of one command, in seconds; wall time too.
cpu() { /usr/bin/time -f "%U %S %e" "$@" 2>&1 >/dev/null | tail -1; }

printf '%-6s %10s | %12s %10s %12s | %12s %12s | %8s\n' input samples "poise cpu s" "wall s" "samples/s" "py raw s" "py+decode s" "ratio"
for enc in cdr json; do
  IN="$WORK/in-$enc.mcap"
  "$POISE" synth -o "$IN" --samples "$N" --encoding "$enc" --scenario treadmill
  read -r u s w < <(cpu "$POISE" assess "$IN" -o "$WORK/out-$enc.mcap" -q)
  poise_cpu=$(echo "$u + $s" | bc -l)
  rate=$(echo "$N / $poise_cpu" | bc -l)
  # Python: iterate the raw messages (the reader's own decoding of records and chunks) …
  read -r pu ps pw < <(cpu "$PY" -c "
import sys
from mcap.reader import make_reader
n = 0
with open(sys.argv[1], 'rb') as f:
    for _ in make_reader(f).iter_messages():
        n += 1
assert n == $N, n" "$IN")
  py_raw=$(echo "$pu + $ps" | bc -l)
  # … and with the payload decoded (json.loads for JSON; struct.unpack of the CDR fields).
  read -r du ds dw < <(cpu "$PY" -c "
import sys, json, struct
from mcap.reader import make_reader
enc = sys.argv[2]
n = 0
with open(sys.argv[1], 'rb') as f:
    for _, _, m in make_reader(f).iter_messages():
        if enc == 'json':
            json.loads(m.data)
        else:
            d = m.data
            flen = struct.unpack_from('<I', d, 12)[0]
            off = 16 + flen
            off += (-(off - 4)) % 8
            struct.unpack_from('<12d', d, off)
        n += 1
assert n == $N, n" "$IN" "$enc")
  py_dec=$(echo "$du + $ds" | bc -l)
  ratio=$(echo "$py_dec / $poise_cpu" | bc -l)
  printf '%-6s %10d | %12.2f %10.2f %12.0f | %12.2f %12.2f | %7.1fx\n' "$enc" "$N" "$poise_cpu" "$w" "$rate" "$py_raw" "$py_dec" "$ratio"
done
echo "poise: read + decode + assess + encode + write (lz4 verdict MCAP + scene); CPU time, single thread."
echo "python mcap $MCAP_VERSION: reading only (raw), and reading + payload decode. ratio = python(decode) / poise."
