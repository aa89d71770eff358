#!/usr/bin/env bash
# Worst-case instructions per tick of the host twin over the whole recording, with
# callgrind: collection on only inside poise_host_tick (resp. poise_host_fk), one cost
# dump after every call, then the maximum over the dumps. Also the average number of
# double-precision operations per tick (valgrind lackey, tick run minus prepare-only
# run), for the Cortex-M4F estimate (its FPU is single precision: f64 is soft-float).
# Run from examples/firmware/. Needs valgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
: "${CARGO_TARGET_DIR:=target}"
HOST=$(rustc -vV | sed -n 's/^host: //p')
cargo build --release --target "$HOST" --example replay
EXE="$CARGO_TARGET_DIR/$HOST/release/examples/replay"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
per_call() { # $1 = function, $2 = mode
  valgrind --tool=callgrind --collect-atstart=no --toggle-collect="$1" --dump-after="$1" \
    --dump-instr=no --callgrind-out-file="$OUT/$2.cg" "$EXE" "$2" >/dev/null 2>"$OUT/$2.log"
  # Each dump's "summary:" (or "totals:") line is the Ir of one call.
  cat "$OUT/$2".cg.* 2>/dev/null | awk -v what="$1" '
    /^summary: / { n++; v = $2; s += v; if (v > max) max = v; if (min == "" || v < min) min = v }
    END { if (n) printf "%s: %d calls, instructions per call: max %d, mean %.0f, min %d\n", what, n, max, s / n, min }'
  rm -f "$OUT/$2".cg.*
}
per_call poise_host_tick tick
per_call poise_host_fk fk
f64ops() { # $1 = mode: F64 ALU ops (IR level) of the whole run
  valgrind --tool=lackey --detailed-counts=yes "$EXE" "$1" 2>&1 >/dev/null | awk '/F64/ && /alu/ { print }' | head -1
}
echo "lackey (prepare):"; valgrind --tool=lackey --detailed-counts=yes "$EXE" prepare 2>&1 >/dev/null | grep -E "F64|total:|guest instrs" | head -8
echo "lackey (tick):";    valgrind --tool=lackey --detailed-counts=yes "$EXE" tick    2>&1 >/dev/null | grep -E "F64|total:|guest instrs" | head -8
