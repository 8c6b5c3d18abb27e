#!/usr/bin/env bash
# The MPI third of the test suite (the README's test command runs it after the Rust and
# Python halves; docs/mpi.md): builds the `mpi_ranks` example and `grainflow` with the
# `mpi` feature and runs them under mpirun. Same physics: the dense sheared gas on 2 and 4 ranks (and a given
# grid) must give the serial engine's state bit for bit (the example exits 1 otherwise).
# Bad configurations: one error line on rank 0 and a non-zero exit of every rank, no hang.
# Another MPI than the default (docs/mpi.md): MPICC names its compiler wrapper for the
# build, MPIRUN its launcher, and CARGO_TARGET_DIR keeps its build apart, e.g.
#   MPICC=mpicc.mpich MPIRUN=mpirun.mpich CARGO_TARGET_DIR=target/mpich scripts/test-mpi.sh
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
cargo build --quiet -p grainflow --features mpi --release --example mpi_ranks
bin=$target/release/examples/mpi_ranks
if [ "$(id -u)" -eq 0 ]; then
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
# One thread per rank: the ranks share the machine's cores.
export RAYON_NUM_THREADS=1
mpirun=("${MPIRUN:-mpirun}")
if "${mpirun[0]}" --version 2>&1 | grep -q "Open MPI"; then
    mpirun+=(--oversubscribe)   # MPICH oversubscribes without being asked
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
shear=examples/mpi/dense-shear-4k.toml
sed 's/^\[run\]$/[run]\nranks = [2, 1, 2]/' "$shear" >"$work/given-grid.toml"

for case in "2 $shear" "4 $shear" "4 $work/given-grid.toml"; do
    set -- $case
    echo "== same physics: $1 ranks, $2"
    timeout 120 "${mpirun[@]}" -np "$1" "$bin" "$2"
done

# `grainflow run` itself under mpirun, with no other flag: rank 0 writes the serial run's
# files (the spheres bit for bit: final.data is compared byte for byte), and a checkpoint
# written on 2 ranks continues on 4 to the same state.
cargo build --quiet -p grainflow-cli --features mpi --release
cargo build --quiet -p grainflow-cli
gf=$target/release/grainflow
echo "== grainflow run: 1 process, 2 ranks, 2 then 4 ranks"
"$gf" run "$shear" -o "$work/serial" --quiet --threads 1
timeout 300 "${mpirun[@]}" -np 2 "$gf" run "$shear" -o "$work/two" --quiet
cmp "$work/serial/final.data" "$work/two/final.data"
test -s "$work/two/summary.json" && test -s "$work/two/thermo.csv"
sed 's/^steps = 200$/steps = 100/' "$shear" >"$work/half.toml"
timeout 300 "${mpirun[@]}" -np 2 "$gf" run "$work/half.toml" -o "$work/resumed" --quiet
timeout 300 "${mpirun[@]}" -np 4 "$gf" run "$shear" -o "$work/resumed" --resume --quiet
cmp "$work/serial/final.data" "$work/resumed/final.data"
echo "final.data of 2 ranks, and of 2 then 4 ranks, equal to the serial run's"

echo "== refused: a build without MPI under mpirun"
set +e
timeout 60 "${mpirun[@]}" -np 2 "$target/debug/grainflow" run "$shear" -o "$work/nompi" >"$work/out" 2>"$work/err"
status=$?
set -e
if [ "$status" -eq 0 ] || [ "$(grep -c 'built without MPI' "$work/err")" -ne 1 ]; then
    echo "FAIL: exit status $status, want one 'built without MPI' line"; cat "$work/err"; exit 1
fi
grep '^error: ' "$work/err"

# A box of 1.3 with walls and spheres of diameter 0.5, skin 0.2: the ghost width 0.7 fits
# once along each axis.
cat >"$work/tiny.toml" <<'TOML'
[run]
engine = "soft"
timestep = 1e-4
steps = 10
skin = 0.2

[domain]
lo = [0.0, 0.0, 0.0]
hi = [1.3, 1.3, 1.3]
periodic = [false, false, false]
wall_material = "grain"

[[materials]]
name = "grain"
density = 1.0

[[interactions]]
normal = { model = "linear", stiffness = 2e5, damping = 10.0 }

[[particles]]
kind = "random"
count = 2
diameter = 0.5
material = "grain"
TOML
sed 's/^\[run\]$/[run]\nranks = [2, 1, 1]/' "$work/tiny.toml" >"$work/thin.toml"
sed 's/^\[run\]$/[run]\nranks = [4, 1, 1]/' "$shear" >"$work/wrong-count.toml"

refused() { # ranks, scenario, expected text; RUN: the command before the scenario
    echo "== refused: $1 ranks, ${RUN:-$bin} $2"
    set +e
    timeout 60 "${mpirun[@]}" -np "$1" ${RUN:-$bin} "$2" >"$work/out" 2>"$work/err"
    status=$?
    set -e
    if [ "$status" -eq 0 ] || [ "$status" -eq 124 ]; then
        echo "FAIL: exit status $status (0: accepted, 124: hung)"; cat "$work/err"; exit 1
    fi
    if [ "$(grep -c '^error: ' "$work/err")" -ne 1 ] || ! grep -q "$3" "$work/err"; then
        echo "FAIL: want one error line with '$3'"; cat "$work/err"; exit 1
    fi
    grep '^error: ' "$work/err"
}
refused 2 "$work/wrong-count.toml" "the grid has 4 sub-boxes for 2 processes"
refused 2 "$work/thin.toml" "thinner than the ghost width 0.7"
refused 2 "$work/tiny.toml" "more processes than the 1 cells"
RUN="$gf run -o $work/refused" refused 2 "$work/wrong-count.toml" "the grid has 4 sub-boxes for 2 processes"
echo "MPI tests passed"
