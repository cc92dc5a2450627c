#!/usr/bin/env bash
# Every test of the workspace: formatting, lints, unit, property, integration and doc tests.
set -euo pipefail
cd "$(dirname "$0")/.."
# The property tests draw their cases from this seed, so a run is reproducible; set
# PROPTEST_RNG_SEED to another number to explore other cases (plain `cargo test` draws new ones).
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-1}"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked --no-fail-fast
# The trajectory crate must build without std for the robot's microcontroller.
cargo build -p sslplan-trajectory --no-default-features --locked
# The Python package: builds it with maturin into its own venv and runs its pytest suite.
./scripts/test-python.sh
# The field view in headless Chromium (Debian's package, installed when missing).
./scripts/test-browser.sh
# The C and C++ tests of libsslplan (C99/C++17, -Werror, ASan) with CMake and ctest.
./scripts/test-c.sh
