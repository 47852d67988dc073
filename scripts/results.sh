#!/usr/bin/env bash
# Re-runs every row of the README's results table and prints the table in the README's
# format (the rows and their commands: `target/release/pushbench results --list`).
# The rows on the real gym_pusht need a Python with gym-pusht 0.1.8, shapely and OpenCV:
# $GYM_PUSHT_PYTHON, else the active virtualenv's python, else python3; without one they are
# printed as skipped, with the reason. Extra arguments go to `pushbench results`
# (e.g. `--only vision`, `--jobs 2`). Takes a while: thousands of episodes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cargo build --release -q -p pushbench
if [ -z "${GYM_PUSHT_PYTHON:-}" ] && [ -n "${VIRTUAL_ENV:-}" ]; then
  export GYM_PUSHT_PYTHON="$VIRTUAL_ENV/bin/python"
fi
exec target/release/pushbench results "$@"
