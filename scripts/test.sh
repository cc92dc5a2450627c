#!/usr/bin/env bash
# Every test of the workspace: formatting, lints, unit, property, integration and doc tests.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked --no-fail-fast
# The trajectory crate must build without std for the robot's microcontroller.
cargo build -p sslplan-trajectory --no-default-features --locked
./scripts/test-python.sh
./scripts/test-browser.sh
./scripts/test-c.sh
