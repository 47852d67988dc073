#!/usr/bin/env bash
# The LeRobot parity tests: builds a venv with lerobot + torch + gym_pusht
# (requirements-lerobot.txt), installs the pushbench package into it, and runs
# tests_lerobot/ (trains tiny diffusion and ACT policies on a `pushbench demos` dataset, then
# checks that `pushbench eval --controller lerobot:...` and `pushbench.evaluate` give
# lerobot-eval's episodes on gym_pusht). Idempotent: the venv is reused, requirements are
# reinstalled only when requirements-lerobot.txt changes.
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
venv="${PUSHBENCH_LEROBOT_VENV:-$repo/.venv/lerobot}"
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
    echo "run_lerobot_tests.sh: creating $venv"
    mkdir -p "$(dirname "$venv")"
    "$python" -m venv "$venv"
fi

requirements="$here/requirements-lerobot.txt"
stamp="$venv/.pushbench-requirements"
if ! cmp -s "$requirements" "$stamp"; then
    echo "run_lerobot_tests.sh: installing lerobot, torch and gym_pusht (a few minutes)"
    "$venv/bin/python" -m pip install --quiet --upgrade pip
    "$venv/bin/python" -m pip install --quiet -r "$requirements"
    cp "$requirements" "$stamp"
fi

echo "run_lerobot_tests.sh: building and installing pushbench"
PATH="$venv/bin:$PATH" "$venv/bin/python" -m pip install --quiet --no-build-isolation \
    --no-deps --force-reinstall "$here"

export PUSHBENCH="${PUSHBENCH:-$repo/target/release/pushbench}"
if [ ! -x "$PUSHBENCH" ]; then
    (cd "$repo" && cargo build --release -p pushbench)
fi
# `pushbench eval --controller lerobot:...` runs the policy in this Python.
export PUSHBENCH_PYTHON="$venv/bin/python"
export PATH="$venv/bin:$PATH"
# No hub access in tests: everything is local.
export HF_HUB_OFFLINE=1

cd "$here"
exec "$venv/bin/python" -m pytest tests_lerobot "$@"
