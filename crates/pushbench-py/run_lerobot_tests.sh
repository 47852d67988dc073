#!/usr/bin/env bash
# The LeRobot parity tests: run_tests.sh with its own venv holding lerobot + torch + gym_pusht
# (requirements-lerobot.txt; a few minutes to install the first time) and the tests of
# tests_lerobot/, which train tiny diffusion and ACT policies on a `pushbench demos` dataset
# and check that `pushbench eval --controller lerobot:...` and `pushbench.evaluate` give
# lerobot-eval's episodes on gym_pusht.
#
#   crates/pushbench-py/run_lerobot_tests.sh [pytest args...]
#
# Environment:
#   PUSHBENCH_LEROBOT_VENV  the venv (default: <repo>/.venv/lerobot, git-ignored)
#   PYTHON                  the interpreter that creates it (default: python3)
#   PUSHBENCH               the pushbench binary (default: <repo>/target/release/pushbench,
#                           built with `cargo build --release -p pushbench` when missing)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
export PUSHBENCH_VENV="${PUSHBENCH_LEROBOT_VENV:-$repo/.venv/lerobot}"
export PUSHBENCH_REQUIREMENTS="$here/requirements-lerobot.txt"

export PUSHBENCH="${PUSHBENCH:-$repo/target/release/pushbench}"
if [ ! -x "$PUSHBENCH" ]; then
    (cd "$repo" && cargo build --release -p pushbench)
fi
# `pushbench eval --controller lerobot:...` runs the policy in this venv's Python, and the
# tests call lerobot-train / lerobot-eval from it.
export PUSHBENCH_PYTHON="$PUSHBENCH_VENV/bin/python"
export PATH="$PUSHBENCH_VENV/bin:$PATH"
# Everything is local: no hub.
export HF_HUB_OFFLINE=1

exec "$here/run_tests.sh" tests_lerobot "$@"
