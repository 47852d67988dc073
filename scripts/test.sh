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
if [ "${PUSHBENCH_FREE_DISK:-0}" = 1 ]; then
  # CI only (.ci/run sets it): the Rust test binaries (~2.5 GB) are not needed by the Python
  # steps, whose LeRobot venv (torch with its CUDA libraries, ~8.5 GB) is the largest thing on
  # the disk. The binaries in target/release/ are hard links and stay.
  find target/release/deps -maxdepth 1 -type f -executable ! -name '*.so' -delete
fi
df -h . | tail -1
if [ -x crates/pushbench-py/run_tests.sh ]; then
  crates/pushbench-py/run_tests.sh
fi
if [ -x crates/pushbench-py/run_lerobot_tests.sh ] && [ "${PUSHBENCH_SKIP_LEROBOT:-0}" != 1 ]; then
  crates/pushbench-py/run_lerobot_tests.sh
fi
