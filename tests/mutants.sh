#!/usr/bin/env bash
# Mutation testing of the physics core and the measures (docs/mutation.md):
# cargo-mutants changes one operator, constant or return value at a time in
# the files listed in .cargo/mutants.toml and runs the acceptance tests
# listed there; a mutant the tests pass is a "missed" one, a gap in the gate.
#
#   tests/mutants.sh            every mutant (about 2600: days on 2 cores)
#   tests/mutants.sh 0/40       a round-robin sample of one in 40 (66 mutants,
#                               2 hours on 2 cores shared with other work)
#   OUT=dir tests/mutants.sh    results in dir/mutants.out (default: target/)
#
# Needs cargo-mutants (cargo install cargo-mutants --locked; measured with
# 27.1.0). Not run by CI: too slow.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-target}"
shard=()
if [ $# -ge 1 ]; then shard=(--shard "$1" --sharding round-robin); fi
cargo mutants "${shard[@]}" --timeout 240 --build-timeout 900 -j 1 -o "$out"
