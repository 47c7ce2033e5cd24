#!/usr/bin/env bash
# dem2d beside LAMMPS (docs/PERFORMANCE.md, "dem2d beside LAMMPS").
#
# Installs LAMMPS (Debian package `lammps`, binary `lmp`) when it is missing,
# builds examples/lammps_compare in release and runs it with both engines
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
# With `--out DIR/NAME.csv` the other files follow the name (see the
# example's doc comment) and the report goes to DIR/NAME.txt; the 10^6-disk
# run of docs/PERFORMANCE.md is
#   DEM2D_CORE=1 tools/lammps-compare.sh --sizes 1024000 --repeats 3 \
#     --min-steps 200 --out docs/charts/lammps_compare_1m.csv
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
out=docs/charts/lammps_compare.csv
args=("$@")
for ((i = 0; i + 1 < ${#args[@]}; i++)); do
  [ "${args[i]}" = --out ] && out=${args[i + 1]}
done
mkdir -p "$(dirname "$out")" target/lammps-compare
OMP_NUM_THREADS=1 "${pin[@]}" target/release/examples/lammps_compare "$@" \
  | tee "${out%.csv}.txt"
