#!/usr/bin/env bash
# dem2d against LAMMPS gran/hooke/history on one scene for every pair of
# skins (docs/PERFORMANCE.md, "Skin against LAMMPS"): each cell is an
# interleaved lammps_compare run of nine pairs of blocks on core 1.
#
#   tools/skin-sweep.sh [out.csv]   (default docs/charts/lammps_skin_dilute_4k.csv)
#
# Env: SCENE (dilute), N (4000), DEM2D_SKINS ("0.03 0.05 0.07 0.1 0.15 0.2"),
# LAMMPS_SKINS ("0.05 0.1 0.15 0.2 0.3"), REPEATS (2). Needs `lmp` (Debian
# package lammps). About 5 s per cell at 4 000 disks.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/charts/lammps_skin_dilute_4k.csv}
work=target/skin-sweep
mkdir -p "$work"
cargo build -q --release --example lammps_compare
echo "repeat,dem2d_skin,lammps_skin,pairs,dem2d_pps_median,lammps_pps_median,ratio_q1,ratio_median,ratio_q3" >"$out"
for rep in $(seq "${REPEATS:-2}"); do
  for a in ${DEM2D_SKINS:-0.03 0.05 0.07 0.1 0.15 0.2}; do
    for b in ${LAMMPS_SKINS:-0.05 0.1 0.15 0.2 0.3}; do
      OMP_NUM_THREADS=1 taskset -c 1 target/release/examples/lammps_compare \
        --sizes "${N:-4000}" --scenes "${SCENE:-dilute}" --styles hooke --agreement-max 0 \
        --interleave 9 --particle-steps 6e6 --skin "$a" --lammps-skin "$b" \
        --out "$work/cell.csv" >"$work/cell.log" 2>&1
      # The medians row: pairs and on (columns 6-11 of lammps_compare's CSV).
      tail -n 1 "$work/cell.csv" | cut -d, -f6-11 | sed "s/^/$rep,$a,$b,/" >>"$out"
      tail -n 2 "$work/cell.log" | head -n 1
    done
  done
done
echo "wrote $out"
