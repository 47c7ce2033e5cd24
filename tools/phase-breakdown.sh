#!/usr/bin/env bash
# Where a step's time goes, phase by phase (as LAMMPS's timing breakdown
# after a run): builds `examples/step_profile` with tools/phase-clock.patch
# applied in a scratch worktree of HEAD, so the library itself keeps no
# global state, and runs it on core 1.
#
#   tools/phase-breakdown.sh [scene ...]   (default: dense gas dilute)
#
# Env: N (disks, 4000), STEPS (20000), LAW (frictional), CORE (1).
# Prints time-stamp-counter ticks per disk and step for the rebuild test
# and rebuild, the drift, the force loop (its distance pass, roots and law
# pass) and the kick. The counter ticks at a fixed rate (`grep MHz
# /proc/cpuinfo` for the nominal one); the reading adds about 40 ticks per
# chunk of 32 pairs, a few per cent of the force loop.
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(uname -m)" = x86_64 ] || { echo "the phase clock reads the x86_64 time-stamp counter" >&2; exit 1; }
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(dense gas dilute)
work=target/phase-breakdown
rm -rf "$work/tree"
git worktree prune
git worktree add -q --detach "$work/tree" HEAD
trap 'git worktree remove --force "$work/tree"' EXIT
if ! git -C "$work/tree" apply "$PWD/tools/phase-clock.patch"; then
  echo "tools/phase-clock.patch no longer applies to HEAD: renew it where the step or the force loop changed" >&2
  exit 1
fi
CARGO_TARGET_DIR="$PWD/$work/target" cargo build -q --release --example step_profile \
  --manifest-path "$work/tree/Cargo.toml"
for s in "${scenes[@]}"; do
  taskset -c "${CORE:-1}" "$work/target/release/examples/step_profile" "$s" "${LAW:-frictional}" \
    "${N:-4000}" "${STEPS:-20000}"
done
