#!/usr/bin/env bash
# Times LAMMPS on the top-disk case (2000 spheres, 10000 steps, no
# hydrodynamics) serially and with OpenMP on 1 and 2 threads, and nadare on
# the same scene; prints particle-steps per second. Needs regenerate.sh's
# LAMMPS install and a release build of nadare.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
top="$(cd "$here/../.." && pwd)"
lmp="$(ls "$top"/.venv-lammps/lib/python3.*/site-packages/lammps/lmp)"
work="$(mktemp -d)"
cp "$here/top-disk/deck.in" "$here/top-disk/data.lmp" "$work/"
sed -i 's/^dump .*//; s/^dump_modify .*//' "$work/deck.in"
cd "$work"
for mode in "" "-sf omp -pk omp 1" "-sf omp -pk omp 2"; do
  # shellcheck disable=SC2086
  LD_LIBRARY_PATH="$top/.mpishim" "$lmp" -in deck.in -log log -screen none $mode
  t=$(grep 'Loop time' log | awk '{print $4}')
  echo "LAMMPS ${mode:-serial}: loop $t s, $(python3 -c "print(f'{2000*10000/$t:.3e}')") particle-steps/s"
done
for threads in 1 2; do
  start=$(date +%s.%N)
  "$top/target/release/nadare" --threads $threads run "$here/top-disk/scene.toml" --out "$work/out" --checkpoint-every 0 > /dev/null 2>&1
  t=$(python3 -c "import time; print($(date +%s.%N) - $start)")
  echo "nadare $threads thread(s): $t s wall (whole run, with output), $(python3 -c "print(f'{2000*10000/$t:.3e}')") particle-steps/s"
done
rm -rf "$work"
