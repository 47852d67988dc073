#!/usr/bin/env python3
"""Time gym_pusht's env.step like `pushbench bench` does: one process, random actions.

    python tools/bench_gym_pusht.py [--steps 20000] [--json]

Prints control steps/s with state observations (coverage is computed every step inside
gym_pusht's step) and with 96x96 pixel observations, per wall-clock second and per CPU second
of the process (all its threads: what a shared machine's other jobs do not inflate). Run it
beside `pushbench bench` on the same machine to get the speed ratio.
"""

import argparse
import json
import time

import gymnasium as gym
import gym_pusht  # noqa: F401  (registers gym_pusht/PushT-v0)
import numpy as np


def rate(obs_type, steps):
    """(steps per wall-clock s, steps per CPU s of the process)."""
    env = gym.make("gym_pusht/PushT-v0", obs_type=obs_type)
    rng = np.random.default_rng(12345)
    env.reset(seed=0)
    seed = 0
    start, start_cpu = time.perf_counter(), time.process_time()
    for i in range(steps):
        if i and i % 300 == 0:
            seed += 1
            env.reset(seed=seed)
        env.step(rng.uniform(0, 512, size=2))
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    return steps / wall, steps / cpu


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    state, state_cpu = rate("state", args.steps)
    pixels, pixels_cpu = rate("pixels", max(args.steps // 10, 1))
    if args.json:
        print(
            json.dumps(
                {
                    "state_steps_per_s": state,
                    "pixels_steps_per_s": pixels,
                    "state_steps_per_cpu_s": state_cpu,
                    "pixels_steps_per_cpu_s": pixels_cpu,
                }
            )
        )
    else:
        print(f"gym_pusht state observations: {state:10.0f} control steps/s", end="")
        print(f" ({state_cpu:.0f} per CPU s)")
        print(f"gym_pusht 96x96 pixels:       {pixels:10.0f} control steps/s", end="")
        print(f" ({pixels_cpu:.0f} per CPU s)")


if __name__ == "__main__":
    main()
