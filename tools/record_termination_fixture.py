#!/usr/bin/env python3
"""Record successful Push-T episodes from the real gym_pusht (PyPI gym-pusht 0.1.8), so the
Rust world's termination (coverage > 0.95 on the same step, reward and all) is checked
against the reference, not only on steps that never terminate.

Usage (in a venv with gym-pusht==0.1.8, outside the repository or git-ignored; the action
source is a built pushbench binary, $PUSHBENCH or target/release/pushbench):
    python tools/record_termination_fixture.py fixtures/

The script pushing the block is pushbench's `contact` controller served over the policy
protocol (`pushbench policy --controller contact`): it only chooses the actions. Everything
recorded is gym_pusht's own: for each seed the reset, then every step's observation, reward,
coverage and `terminated`, up to and including the step gym_pusht terminates on. Writes
fixtures/terminations.json. Floats use repr(), which round-trips exactly.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from gym_pusht.envs import PushTEnv

SEEDS = range(300, 312)
MAX_STEPS = 300


def binary():
    env = os.environ.get("PUSHBENCH")
    if env:
        return env
    return str(Path(__file__).resolve().parent.parent / "target" / "release" / "pushbench")


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "fixtures")
    proc = subprocess.Popen([binary(), "policy", "--controller", "contact"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)

    def call(request):
        proc.stdin.write(json.dumps(request) + "\n")
        proc.stdin.flush()
        return json.loads(proc.stdout.readline())

    env = PushTEnv(obs_type="state")
    episodes = []
    for seed in SEEDS:
        obs, _ = env.reset(seed=seed)
        assert call({"reset": {"task": "push-t"}}).get("ok"), "reset refused"
        actions, steps = [], []
        for _ in range(MAX_STEPS):
            action = call({"obs": [float(x) for x in obs]})["action"]
            obs, reward, terminated, truncated, info = env.step(np.array(action))
            actions.append([float(a) for a in action])
            steps.append({"obs": [float(x) for x in obs], "reward": float(reward),
                          "coverage": float(info["coverage"]), "terminated": bool(terminated)})
            if terminated:
                break
        if steps[-1]["terminated"]:
            episodes.append({"seed": seed, "actions": actions, "steps": steps})
    proc.stdin.close()
    proc.wait()
    (out / "terminations.json").write_text(json.dumps({"episodes": episodes}))
    print(f"recorded {len(episodes)} terminating episodes of {len(SEEDS)} seeds, "
          f"{sum(len(e['steps']) for e in episodes)} steps")


if __name__ == "__main__":
    main()
