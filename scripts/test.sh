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
df -h . | tail -1
if [ -x crates/pushbench-py/run_tests.sh ]; then
  crates/pushbench-py/run_tests.sh
fi
if [ -x crates/pushbench-py/run_lerobot_tests.sh ] && [ "${PUSHBENCH_SKIP_LEROBOT:-0}" != 1 ]; then
  if [ "${PUSHBENCH_FREE_DISK:-0}" = 1 ]; then
    # CI only (.ci/run sets it): the LeRobot venv (torch with its CUDA libraries, ~8.5 GB and
    # ~4 GB of wheels while installing) is the largest thing on a fresh machine's disk, and
    # all it needs of the Rust build is the pushbench binary and the Python package's wheel.
    # Keep those two and drop target/ (~7 GB) and the package tests' venv.
    keep=.ci-keep
    rm -rf "$keep" && mkdir -p "$keep"
    .venv/pushbench-py/bin/maturin build --quiet --release --auditwheel skip -m crates/pushbench-py/Cargo.toml \
      -i .venv/pushbench-py/bin/python -o "$keep"
    cp target/release/pushbench "$keep/"
    rm -rf target .venv/pushbench-py
    df -h . | tail -1
    wheel=("$keep"/pushbench-*.whl)
    PUSHBENCH="$PWD/$keep/pushbench" PUSHBENCH_WHEEL="$PWD/${wheel[0]}" \
      crates/pushbench-py/run_lerobot_tests.sh
  else
    crates/pushbench-py/run_lerobot_tests.sh
  fi
fi
