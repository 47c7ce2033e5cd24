#!/usr/bin/env bash
# dem2d beside LAMMPS (docs/PERFORMANCE.md, "dem2d beside LAMMPS").
#
# Installs LAMMPS (Debian package `lammps`, binary `lmp`) when it is missing,
# builds examples/lammps_compare.rs in release and runs it with both engines
# pinned to one core (DEM2D_CORE, default 0; OMP_NUM_THREADS=1). Writes
#   docs/charts/lammps_compare.csv       medians and ratios per scene and size
#   docs/charts/lammps_compare_runs.csv  every timed run
#   docs/charts/lammps_agreement.csv     two-disk collision and force checks
#   docs/charts/lammps_compare.txt       the printed report
# Built states, LAMMPS inputs and logs go to target/lammps-compare/ (the
# states are cached there: delete it to rebuild them).
#
# Arguments are passed to the example, e.g.
#   tools/lammps-compare.sh --sizes 4000 --repeats 1      (a quick look)
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v lmp >/dev/null; then
  sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq lammps
fi

cargo build --release --example lammps_compare

pin=()
if command -v taskset >/dev/null; then
  pin=(taskset -c "${DEM2D_CORE:-0}")
fi
mkdir -p docs/charts target/lammps-compare
OMP_NUM_THREADS=1 "${pin[@]}" target/release/examples/lammps_compare "$@" \
  | tee docs/charts/lammps_compare.txt
