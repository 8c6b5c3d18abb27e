#!/usr/bin/env bash
# The Python half of the test suite (the README's test command runs it after
# `cargo test --workspace`): the Python package (crates/grainflow-py + python/) built in
# release into a virtual environment and its pytest tests, which compare it against the
# `grainflow` binary that `cargo test --workspace` built.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${GRAINFLOW_VENV:-target/python-venv}"
# System site packages: maturin, pytest and numpy installed for the machine are reused.
[ -x "$venv/bin/python" ] || python3 -m venv --system-site-packages "$venv"
venv="$(cd "$venv" && pwd)"
export PATH="$venv/bin:$PATH"   # maturin's build hook calls the `maturin` executable
"$venv/bin/python" -m pip install --quiet maturin pytest numpy
"$venv/bin/python" -m pip install --quiet --no-build-isolation ./python
GRAINFLOW_BIN="$PWD/target/debug/grainflow" "$venv/bin/python" -m pytest python/tests -q
