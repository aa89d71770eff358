#!/usr/bin/env bash
# The firmware's CI steps, for scripts/test-all: build for the Cortex-M4F, print the
# section sizes, prove that no panic path reaches the tick, run the host twin.
# Needs: the thumbv7em-none-eabihf target and the llvm-tools component
# (`rustup component add llvm-tools`: llvm-size and llvm-objdump matching rustc's LLVM).
set -euo pipefail
cd "$(dirname "$0")/.."
: "${CARGO_TARGET_DIR:=target}"
export CARGO_TARGET_DIR
step() { printf '\n==> firmware: %s\n' "$*"; }

HOST=$(rustc -vV | sed -n 's/^host: //p')
TOOLS="$(rustc --print sysroot)/lib/rustlib/$HOST/bin"
ELF="$CARGO_TARGET_DIR/thumbv7em-none-eabihf/release/poise-firmware"

step "cargo fmt --check"
cargo fmt --check
step "cargo clippy (thumbv7em-none-eabihf, and the host twin) -D warnings"
cargo clippy --release -- -D warnings
cargo clippy --release --target "$HOST" --all-targets -- -D warnings
step "cargo build --release (thumbv7em-none-eabihf, no allocator)"
cargo build --release

step "sizes (flash = .vector_table + .text + .rodata + .data; RAM = .data + .bss + stack)"
SIZE="$TOOLS/llvm-size"
[ -x "$SIZE" ] || SIZE=$(command -v llvm-size || command -v arm-none-eabi-size || true)
if [ -n "$SIZE" ]; then
  "$SIZE" "$ELF"
  "$SIZE" -A "$ELF" | grep -E '^(section|\.vector_table|\.text|\.rodata|\.data|\.bss) '
else
  echo "!!!!!!!! WARNING: no llvm-size (rustup component add llvm-tools) and no arm-none-eabi-size: sizes NOT printed !!!!!!!!"
fi

step "host twin: the tick replays a real recording at 1 kHz, verdicts == Assessor"
out=$(cargo test --release --target "$HOST" -- --nocapture 2>&1) || { echo "$out"; exit 1; }
echo "$out" | grep -E '^(host twin|  +[A-Za-z]+: [0-9]+$|test |SKIPPED)|test result'

step "no panic path reachable from SysTick (call graph of the linked ELF)"
PATH="$TOOLS:$PATH" python3 scripts/check-no-panic.py "$ELF" SysTick | grep -v '^    '
