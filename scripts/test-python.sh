#!/usr/bin/env bash
# The Python package `sslplan` (crates/python): builds and installs it into a virtual
# environment of its own (maturin, numpy and pytest from PyPI) and runs its pytest suite,
# which compares it with the CLI.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="$(pwd)/target/python-venv"
python3 -m venv --clear "$venv"
export PATH="$venv/bin:$PATH"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "maturin>=1.8,<2" numpy pytest
# The CLI the tests compare against (already built by cargo test).
cargo build -p sslplan --locked --quiet
# The README's install command; built once, in the dev profile the tests above compiled
# (optimized dependencies), to keep CI short.
MATURIN_PEP517_ARGS="--profile dev --locked" \
    "$venv/bin/python" -m pip install --quiet --no-build-isolation ./crates/python
cd crates/python/tests
SSLPLAN_CLI="$(pwd)/../../../target/debug/sslplan" "$venv/bin/python" -m pytest -q -p no:cacheprovider .
