#!/usr/bin/env bash
# Peer benchmark of poise-ik against pin-pink, mink and PlaCo on poise's own exported
# biped (same tasks: CoG/pelvis frame, both feet, posture; same start and goal; same
# run). Also checks that Pinocchio loads the URDF and that its FK matches poise's.
# Run by hand: bash benches/peers/ik/run.sh   (not in CI: it pip-installs the peers).
# POISE_PEER_VENV=/path/to/venv reuses a venv; the default lives outside the repository.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="${POISE_PEER_VENV:-${TMPDIR:-/tmp}/poise-peers-ik-venv}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
# Each peer separately, so one refusal does not hide the others; pip's words are kept.
for pkg in numpy pin pin-pink mujoco mink quadprog daqp; do
  if ! "$venv/bin/python" -m pip install -q "$pkg" >"$work/pip-$pkg.log" 2>&1; then
    echo "pip install $pkg FAILED:"; cat "$work/pip-$pkg.log"
  fi
done
# PlaCo gets its own venv: next to pin 4.x its wheel fails to import
# (libboost_python311.so.1.87.0 missing: pin 4 brings cmeel-boost 1.90); it imports with
# the cmeel libraries it was built against.
placo_venv="${POISE_PLACO_VENV:-${venv}-placo}"
if [ ! -x "$placo_venv/bin/python" ]; then
  python3 -m venv "$placo_venv"
fi
if ! "$placo_venv/bin/python" -m pip install -q numpy placo "cmeel-boost<1.88" "cmeel-urdfdom<5" "cmeel-tinyxml2<11" >"$work/pip-placo.log" 2>&1; then
  echo "pip install placo FAILED:"; cat "$work/pip-placo.log"
fi

export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
(cd "$root" && cargo build -q --release -p poise-ik --example urdf --example ik_scenario)
bin="$CARGO_TARGET_DIR/release/examples"
"$bin/urdf" --height 1.75 >"$work/biped14.urdf"
"$bin/urdf" --height 1.75 --no-toes >"$work/biped12.urdf"
"$bin/ik_scenario" >"$work/scenario.json"
"$placo_venv/bin/python" "$here/peers.py" --scenario "$work/scenario.json" \
  --urdf12 "$work/biped12.urdf" --only placo --rows-out "$work/placo.json" || true
"$venv/bin/python" "$here/peers.py" --scenario "$work/scenario.json" \
  --urdf14 "$work/biped14.urdf" --urdf12 "$work/biped12.urdf" --only pink,mink \
  --rows-in "$work/placo.json"
