#!/usr/bin/env bash
# Regenerates every LAMMPS reference dump. Needs network access to PyPI and
# Debian's packages (the tests only read the committed dumps).
# With arguments, only the cases named (for instance `regenerate.sh
# inertia-settle inertia-collision inertia-pile`) and not read-data: every
# rerun rewrites its case's log.lammps (the timings in it), so name only the
# cases you mean to regenerate.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
top="$(cd "$here/../.." && pwd)"
if ! dpkg -s libmpich12 >/dev/null 2>&1; then apt-get install -y libmpich12; fi
if [ ! -x "$top/.venv-lammps/bin/python" ]; then
  python3 -m venv "$top/.venv-lammps"
  "$top/.venv-lammps/bin/pip" install lammps==2025.7.22.4.0
fi
mkdir -p "$top/.mpishim"
ln -sf "$(dpkg -L libmpich12 | grep 'libmpich.so.12$')" "$top/.mpishim/libmpi.so.12"
lmp="$(ls "$top"/.venv-lammps/lib/python3.*/site-packages/lammps/lmp)"
python3 "$here/make_cases.py"
named=$#
if [ "$named" -eq 0 ]; then
  set -- pair side-cluster top-disk side-pile inertia-settle inertia-collision inertia-pile
fi
for case in "$@"; do
  (cd "$here/$case" && LD_LIBRARY_PATH="$top/.mpishim" "$lmp" -in deck.in -log log.lammps -screen none)
  echo "$case: $(grep -c 'ITEM: TIMESTEP' "$here/$case/dump.lammpstrj") frames"
  # inertia-pile's twin: the same run with its contact forces summed in
  # another order (INERTIA.md: how far a chaotic pile's round-off carries).
  if [ -f "$here/$case/deck-twin.in" ]; then
    (cd "$here/$case" && LD_LIBRARY_PATH="$top/.mpishim" "$lmp" -in deck-twin.in -log log-twin.lammps -screen none)
    echo "$case twin: $(grep -c 'ITEM: TIMESTEP' "$here/$case/dump-twin.lammpstrj") frames"
  fi
done
# The inertia cases against theory (INERTIA.md).
case " $* " in *" inertia-"*) python3 -B "$here/check_inertia.py" ;; esac
if [ "$named" -ne 0 ]; then exit 0; fi
# nadare writes a data file (one step of read-data/scene.toml) and LAMMPS
# reads it back; and the same spheres moving (moving.csv: side-cluster's
# positions with velocities made up of sines, up to 1 mm/s), with inertia
# (moving.toml), so the data file has its Velocities section.
python3 -B - "$here/side-cluster/particles.csv" "$here/read-data/moving.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
with open(sys.argv[2], "w") as out:
    out.write("x,y,z,radius,vx,vy,vz\n")
    for i, r in enumerate(rows):
        vy, vz = 1e-3 * math.sin(1.7 * i), 1e-3 * math.cos(0.9 * i)
        out.write(f"{r['x']},{r['y']},{r['z']},{r['radius']},0.0,{vy!r},{vz!r}\n")
PY
(cd "$here/read-data" && cargo run --release --quiet --manifest-path "$top/Cargo.toml" -- run scene.toml --allow-overlap --out "$here/read-data/run" >/dev/null \
  && cp run/initial.data nadare.data && rm -rf run \
  && cargo run --release --quiet --manifest-path "$top/Cargo.toml" -- run moving.toml --allow-overlap --out "$here/read-data/run" >/dev/null \
  && cp run/initial.data nadare-moving.data && rm -rf run \
  && LD_LIBRARY_PATH="$top/.mpishim" "$lmp" -in deck.in -log log.lammps -screen none)
echo "read-data: $(grep -c '^[0-9]' "$here/read-data/dump.lammpstrj") rows"
