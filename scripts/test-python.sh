#!/usr/bin/env bash
# Builds the Python package (crates/tablog-py) into a fresh virtual environment and runs its
# pytest suite. Needs python3 and the package registry (pip installs maturin and pytest).
# The extension is built in the dev profile, so it reuses the dependencies `cargo build` made.
# Usage: scripts/test-python.sh [VENV_DIR]   (default: target/python-venv)
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${1:-target/python-venv}"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.5,<2" pytest
VIRTUAL_ENV="$(cd "$venv" && pwd)" PATH="$(cd "$venv" && pwd)/bin:$PATH" \
    "$venv/bin/maturin" develop --quiet --locked --manifest-path crates/tablog-py/Cargo.toml
"$venv/bin/python" -m pytest -q crates/tablog-py/tests
