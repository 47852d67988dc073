#!/usr/bin/env bash
# Builds the pushbench Python package into a virtual environment and runs its pytest suite
# (which compares against the real gym_pusht). Idempotent and incremental: the venv is reused
# (requirements are reinstalled only when the requirements file changes) and maturin builds in
# the workspace's target/ directory.
#
#   crates/pushbench-py/run_tests.sh [pytest args...]
#
# Environment:
#   PUSHBENCH_VENV          the venv to use (default: <repo>/.venv/pushbench-py, git-ignored)
#   PUSHBENCH_REQUIREMENTS  what it installs (default: requirements-test.txt beside this script)
#   PYTHON                  the interpreter that creates it (default: python3)
#   PUSHBENCH_WHEEL         a built pushbench wheel to install instead of building from source
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
venv="${PUSHBENCH_VENV:-$repo/.venv/pushbench-py}"
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
    echo "run_tests.sh: creating $venv"
    mkdir -p "$(dirname "$venv")"
    "$python" -m venv "$venv"
fi

requirements="${PUSHBENCH_REQUIREMENTS:-$here/requirements-test.txt}"
stamp="$venv/.pushbench-requirements"
if ! cmp -s "$requirements" "$stamp"; then
    echo "run_tests.sh: installing test requirements"
    # No wheel cache: the LeRobot requirements' torch brings ~4 GB of CUDA wheels, which a
    # cache would keep a second copy of on a CI machine's disk.
    "$venv/bin/python" -m pip install --quiet --no-cache-dir --upgrade pip
    "$venv/bin/python" -m pip install --quiet --no-cache-dir -r "$requirements"
    cp "$requirements" "$stamp"
fi

if [ -n "${PUSHBENCH_WHEEL:-}" ]; then
    echo "run_tests.sh: installing $PUSHBENCH_WHEEL"
    "$venv/bin/python" -m pip install --quiet --no-cache-dir --no-deps --force-reinstall \
        "$PUSHBENCH_WHEEL"
else
    echo "run_tests.sh: building and installing pushbench"
    # maturin (the build backend) must be on PATH for pip's build hooks.
    PATH="$venv/bin:$PATH" "$venv/bin/python" -m pip install --quiet --no-build-isolation \
        --no-cache-dir --no-deps --force-reinstall "$here"
fi

cd "$here"
exec "$venv/bin/python" -m pytest "$@"
