#!/usr/bin/env bash
# Runs every test of satrise, Rust and Python, on a fresh machine with Rust and Python 3.
# Usage: bash scripts/test.sh
# It creates (or reuses) a virtual environment under target/test-venv with the Python
# packages the tests need; nothing is installed outside the repository's target/ folder.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

venv="$root/target/test-venv"
if [ ! -x "$venv/bin/python" ]; then
    echo "== creating $venv"
    mkdir -p "$root/target"
    python3 -m venv "$venv"
fi
py="$venv/bin/python"
reqs="$root/scripts/test-requirements.txt"
stamp="$venv/.requirements.stamp"
if [ ! -f "$stamp" ] || ! cmp -s "$reqs" "$stamp"; then
    echo "== installing test requirements into $venv"
    "$py" -m pip install --quiet --upgrade pip
    "$py" -m pip install --quiet -r "$reqs"
    cp "$reqs" "$stamp"
fi
export SATRISE_PYTHON="$py"

echo "== system BLAS/LAPACK for the sdp feature (Debian packages, if missing)"
bash "$root/scripts/sdp-deps.sh"

echo "== cargo test (workspace: unit, integration, doc tests; the SDP certificate included)"
cargo test --workspace --features satrise-sim/sdp

echo "== cargo test --benches (every criterion bench runs once, so benches cannot rot)"
cargo test --benches --workspace --features satrise-sim/sdp

if [ -d "$root/crates/satrise-py" ]; then
    echo "== python: build the package with the sdp feature into $venv and run pytest"
    # With `sdp` (Clarabel, the system OpenBLAS installed above) the certificate's pytest cases
    # run instead of being skipped; the plain wheel (`pip install ./crates/satrise-py`) has none.
    MATURIN_PEP517_ARGS="--features sdp" "$py" -m pip install --quiet "$root/crates/satrise-py"
    "$py" -c "import satrise, sys; sys.exit(0 if satrise.has_sdp() else 'the extension was built without sdp')"
    (cd "$root/crates/satrise-py" && "$py" -m pytest -q tests)
fi
echo "== all tests passed"
