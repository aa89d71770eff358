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
# FP share: lackey's IR-level ALU op counts of the tick run minus the prepare-only run.
# On x86-64 scalar f64 arithmetic is SSE2, which VEX types as V128 (plus F64 for
# conversions), so (ΔV128 + ΔF64) ALU ops per tick bounds the f64 operations that are
# soft-float calls on the Cortex-M4F.
lackey() { # $1 = mode → "guest_instrs f64_alu v128_alu"
  valgrind --tool=lackey --detailed-counts=yes "$EXE" "$1" 2>&1 >/dev/null | awk '
    /guest instrs:/ { gsub(",", "", $NF); g = $NF }
    $2 == "F64"  { gsub(",", "", $NF); f = $NF }
    $2 == "V128" { gsub(",", "", $NF); v = $NF }
    END { print g, f, v }'
}
read -r g0 f0 v0 < <(lackey prepare)
read -r g1 f1 v1 < <(lackey tick)
ticks=$(grep -o '^ticked [0-9]*' <("$EXE" tick) | cut -d' ' -f2)
awk -v g="$((g1 - g0))" -v fp="$((f1 - f0 + v1 - v0))" -v n="$ticks" 'BEGIN {
  printf "lackey: %d ticks, %.0f guest instructions and %.0f FP/SIMD ALU ops per tick (%.1f%% FP)\n", n, g / n, fp / n, 100 * fp / g }'
