#!/usr/bin/env bash
# Runs every test of pushbench: formatting, lints, the Rust test suite (release profile,
# since controller tests run real episodes), the Python package's tests, and the LeRobot
# parity tests (their own venv with lerobot + torch: a few minutes the first time;
# PUSHBENCH_SKIP_LEROBOT=1 skips them locally).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings
cargo test --workspace --release
if [ -x crates/pushbench-py/run_tests.sh ]; then
  crates/pushbench-py/run_tests.sh
fi
if [ -x crates/pushbench-py/run_lerobot_tests.sh ] && [ "${PUSHBENCH_SKIP_LEROBOT:-0}" != 1 ]; then
  crates/pushbench-py/run_lerobot_tests.sh
fi
