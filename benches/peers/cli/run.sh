#!/usr/bin/env bash
# `poise assess` end to end (read, decode, assess, encode, write) on generated 10^6-sample
# logs, CDR and JSON input, against the Python `mcap` reader merely decoding the same
# input file, in the same run. Prints a table with ratios.
#
#   benches/peers/cli/run.sh [SAMPLES]      (default 1000000)
#
# poise rows, per input encoding:
#   default  -o OUT.mcap with the defaults: CDR verdicts (poise/msg/Verdict), a 30 Hz
#            Foxglove scene (BoS outline, support polygon), the default compression
#   lz4      the same with --compression lz4
#   zstd     the same with --compression zstd
#   none     the same with --compression none
#   json     the default with --verdict-encoding json
#   no-out   no output file (read, decode, assess, summary only)
# Python: iterate the raw messages (mcap's own record and chunk decoding), then the same
# with each payload decoded (json.loads for JSON; struct.unpack of the CDR fields).
# Times are CPU seconds (user + sys) of one process, single thread; ratio = Python decode
# CPU time / poise CPU time. Creates its own venv under $CARGO_TARGET_DIR/peers-cli-venv.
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

# CPU time (user + sys) and wall time of one command, seconds.
cpu() { /usr/bin/time -f "%U %S %e" "$@" 2>&1 >/dev/null | tail -1; }
sum() { echo "$1 + $2" | bc -l; }

echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-5s %-8s | %9s %9s %12s %8s | %9s %11s | %7s\n' input output "cpu s" "wall s" "samples/s" "out MB" "py raw s" "py decode s" "ratio"
for enc in cdr json; do
  IN="$WORK/in-$enc.mcap"
  "$POISE" synth -o "$IN" --samples "$N" --encoding "$enc" --scenario treadmill
  # Python: iterate the raw messages (the reader's own decoding of records and chunks) …
  read -r pu ps _ < <(cpu "$PY" -c "
import sys
from mcap.reader import make_reader
n = 0
with open(sys.argv[1], 'rb') as f:
    for _ in make_reader(f).iter_messages():
        n += 1
assert n == $N, n" "$IN")
  py_raw=$(sum "$pu" "$ps")
  # … and with the payload decoded (json.loads for JSON; struct.unpack of the CDR fields).
  read -r du ds _ < <(cpu "$PY" -c "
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
  py_dec=$(sum "$du" "$ds")
  for out in default lz4 zstd none json no-out; do
    OUT="$WORK/out-$enc-$out.mcap"
    case "$out" in
      default) args=(-o "$OUT") ;;
      lz4 | zstd | none) args=(-o "$OUT" --compression "$out") ;;
      json) args=(-o "$OUT" --verdict-encoding json) ;;
      no-out) args=() ;;
    esac
    read -r u s w < <(cpu "$POISE" assess "$IN" "${args[@]}" -q)
    poise_cpu=$(sum "$u" "$s")
    rate=$(echo "$N / $poise_cpu" | bc -l)
    mb=0
    [ -f "$OUT" ] && mb=$(echo "$(stat -c %s "$OUT") / 1000000" | bc -l)
    ratio=$(echo "$py_dec / $poise_cpu" | bc -l)
    printf '%-5s %-8s | %9.2f %9.2f %12.0f %8.0f | %9.2f %11.2f | %6.1fx\n' "$enc" "$out" "$poise_cpu" "$w" "$rate" "$mb" "$py_raw" "$py_dec" "$ratio"
    rm -f "$OUT"
  done
done
echo "poise: read + decode + assess + encode + write; CPU time of one process, single thread."
echo "python mcap $MCAP_VERSION on the same input: reading only (raw), and reading + payload decode. ratio = python(decode) / poise."
