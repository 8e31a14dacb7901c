#!/usr/bin/env bash
# Mutation testing of the physics core and the measures (docs/mutation.md):
# cargo-mutants changes one operator, constant or return value at a time in
# the files listed in .cargo/mutants.toml and runs the acceptance tests
# listed there; a mutant the tests pass is a "missed" one, a gap in the gate.
#
#   tests/mutants.sh            every mutant (about 2600: days on 2 cores)
#   tests/mutants.sh 0/40       a round-robin sample of one in 40 (66 mutants,
#                               2 hours on 2 cores shared with other work)
#   tests/mutants.sh GROUP 0/10 one group of modules (inertia, implicit,
#                               side or fmm, below) against the tests that
#                               hold them, in a sample of one in 10
#   OUT=dir tests/mutants.sh    results in dir/mutants.out (default: target/)
#
# A group mutates its files in place in a copy of this tree (OUT/tree) with
# an incremental release build kept between mutants and groups: a mutant
# then costs one small rebuild (about 16 s here) and its group's tests,
# instead of a fresh non-incremental release build of every test.
#
# Needs cargo-mutants (cargo install cargo-mutants --locked; measured with
# 27.1.0). Not run by CI: too slow.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-target}"

# The groups: the modules written since the first sample (issue 33), each
# with the acceptance tests that hold it.
group_files() {
    case "$1" in
    inertia) echo "src/system/inertia.rs src/forces/dashpot.rs src/mobility/resistance.rs src/integrators/exponential.rs src/integrators/verlet.rs" ;;
    implicit) echo "src/integrators/implicit/** src/integrators/qp.rs" ;;
    side) echo "src/measures/side/**" ;;
    fmm) echo "src/mobility/fmm/**" ;;
    *) return 1 ;;
    esac
}
group_tests() {
    case "$1" in
    inertia) echo "inertia references conformance" ;;
    implicit) echo "conformance implicit_fmm" ;;
    side) echo "side_view" ;;
    fmm) echo "far_field far_field_wall" ;;
    esac
}

if [ $# -ge 1 ] && group_files "$1" >/dev/null; then
    group="$1"
    args=(--no-config --in-place --profile release --timeout 240 --cargo-arg=--lib)
    for f in $(group_files "$group"); do args+=(-f "$f"); done
    for t in $(group_tests "$group"); do args+=("--cargo-arg=--test=$t"); done
    if [ $# -ge 2 ]; then args+=(--shard "$2" --sharding round-robin); fi
    mkdir -p "$out"
    tree="$(realpath "$out")/tree"
    if [ ! -d "$tree" ]; then git clone -q . "$tree"; fi
    git -C "$tree" fetch -q "$PWD" HEAD
    git -C "$tree" checkout -q --detach FETCH_HEAD
    cd "$tree"
    CARGO_PROFILE_RELEASE_INCREMENTAL=true CARGO_PROFILE_RELEASE_DEBUG=0 \
        cargo mutants "${args[@]}" -o "../$group"
    exit
fi

shard=()
if [ $# -ge 1 ]; then shard=(--shard "$1" --sharding round-robin); fi
cargo mutants "${shard[@]}" --timeout 240 --build-timeout 900 -j 1 -o "$out"
