#!/usr/bin/env python3
"""Evaluate a pushbench controller on the real gym_pusht (PyPI gym-pusht 0.1.8).

The controller runs as `pushbench policy --controller NAME` and is driven over the JSON-lines
policy protocol (docs/contracts.md): one `{"reset": {"task": "push-t"}}` per episode, then one
`{"obs": [...]}` (or `{"pixels": "<base64 PNG>"}` with --obs pixels) per step, each answered
by `{"action": [x, y]}`. Episodes stop at gym_pusht's success (coverage > 0.95, from its
info) or after 300 steps, and the script prints the same summary as `pushbench eval`:
success rate, mean steps and mean pushes over successful episodes, mean final coverage.

gym_pusht does not count pushes, so this script does, with the simulator's Schmitt trigger:
contact starts when the pusher-block surface gap drops below 0.5 px and ends once it has
stayed above 3 px for 2 consecutive control steps; the gap is the shapely distance from the
pusher disc's centre to the block's MultiPolygon, minus the disc radius of 15 px.

    /work/venv/bin/python tools/run_on_gym_pusht.py --controller hold --seeds 0..199
    /work/venv/bin/python tools/run_on_gym_pusht.py --controller hold --obs pixels --seeds 0..9 --json

The binary is $PUSHBENCH, else target/release/pushbench of this repository, else `pushbench`
on PATH (`--pushbench PATH` overrides all).
"""

import argparse
import base64
import json
import math
import os
import shutil
import subprocess
import sys
import time

import cv2
import gymnasium as gym
import gym_pusht  # noqa: F401  (registers gym_pusht/PushT-v0)
import numpy as np
import shapely.geometry as sg
from gym_pusht.envs.pusht import pymunk_to_shapely

PUSHER_RADIUS_PX = 15.0
ENTER_GAP_PX = 0.5
EXIT_GAP_PX = 3.0
EXIT_STEPS = 2
MAX_STEPS = 300


class PushCounter:
    """The simulator's Schmitt trigger on the pusher-block surface gap (px)."""

    def __init__(self):
        self.in_contact = False
        self.steps_apart = 0
        self.pushes = 0

    def update(self, gap_px):
        if self.in_contact:
            if gap_px > EXIT_GAP_PX:
                self.steps_apart += 1
                if self.steps_apart >= EXIT_STEPS:
                    self.in_contact = False
                    self.steps_apart = 0
            else:
                self.steps_apart = 0
        elif gap_px < ENTER_GAP_PX:
            self.in_contact = True
            self.steps_apart = 0
            self.pushes += 1
        return self.pushes


def surface_gap(env):
    u = env.unwrapped
    block = pymunk_to_shapely(u.block, u.block.shapes)
    return block.distance(sg.Point(tuple(u.agent.position))) - PUSHER_RADIUS_PX


def parse_seeds(text):
    """`A..B` with both ends included, or one seed."""
    if ".." in text:
        a, b = text.split("..", 1)
        first, last = int(a), int(b)
    else:
        first = last = int(text)
    if first < 0 or first > last:
        raise argparse.ArgumentTypeError(f"{text!r}: need 0 <= A <= B (ranges include both ends)")
    return list(range(first, last + 1))


def find_pushbench(explicit):
    if explicit:
        return explicit
    if os.environ.get("PUSHBENCH"):
        return os.environ["PUSHBENCH"]
    here = os.path.dirname(os.path.abspath(__file__))
    local = os.path.join(here, "..", "target", "release", "pushbench")
    if os.path.exists(local):
        return local
    found = shutil.which("pushbench")
    if not found:
        sys.exit("run_on_gym_pusht.py: no pushbench binary (cargo build --release, or set PUSHBENCH)")
    return found


class Policy:
    """`pushbench policy` as a child process, one request and reply at a time."""

    def __init__(self, binary, controller, obs):
        cmd = [binary, "policy", "--obs", "vision" if obs == "pixels" else "state"]
        if controller:
            cmd += ["--controller", controller]
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)

    def call(self, request):
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"pushbench policy exited (status {self.proc.poll()})")
        return json.loads(line)

    def close(self):
        self.proc.stdin.close()
        self.proc.wait(timeout=10)


def png_base64(rgb):
    ok, png = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    if not ok:
        raise RuntimeError("PNG encoding failed")
    return base64.b64encode(png.tobytes()).decode("ascii")


def run_episode(env, policy, seed, obs_type):
    obs, info = env.reset(seed=seed)
    counter = PushCounter()
    reply = policy.call({"reset": {"task": "push-t", "obs": "vision" if obs_type == "pixels" else "state"}})
    if "error" in reply:
        return {"seed": seed, "success": False, "steps": 0, "pushes": 0, "coverage": 0.0,
                "failure": "controller error: " + str(reply["error"])}
    coverage, success, failure, steps = 0.0, False, "timeout", 0
    for step in range(1, MAX_STEPS + 1):
        request = {"obs": [float(v) for v in obs]} if obs_type == "state" else {"pixels": png_base64(obs)}
        reply = policy.call(request)
        action = reply.get("action")
        if action is None or len(action) != 2 or not all(math.isfinite(float(v)) for v in action):
            failure = "controller error: " + str(reply.get("error", reply))
            break
        obs, _reward, terminated, _truncated, info = env.step(np.array(action, dtype=np.float64))
        steps = step
        counter.update(surface_gap(env))
        coverage = float(info["coverage"])
        if terminated:
            success, failure = bool(info["is_success"]), None
            break
    return {"seed": seed, "success": success, "steps": steps, "pushes": counter.pushes,
            "coverage": coverage, "failure": failure}


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else None


def summarise(episodes):
    ok = [e for e in episodes if e["success"]]
    return {
        "episodes": len(episodes),
        "success_rate": len(ok) / len(episodes) if episodes else None,
        "mean_steps": mean(e["steps"] for e in ok),
        "mean_steps_all": mean(e["steps"] for e in episodes),
        "mean_pushes": mean(e["pushes"] for e in ok),
        "mean_coverage": mean(e["coverage"] for e in episodes),
        "by_letter": {},
        "successes": len(ok),
    }


def fmt(v, pct=False, digits=1):
    if v is None:
        return "-"
    return f"{100 * v:.1f}%" if pct else f"{v:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--controller", help="pushbench controller name (default: the best state controller)")
    ap.add_argument("--seeds", type=parse_seeds, default=parse_seeds("0..199"), help="A..B, both ends included")
    ap.add_argument("--obs", choices=["state", "pixels"], default="state")
    ap.add_argument("--pushbench", help="path of the pushbench binary")
    ap.add_argument("--json", action="store_true", help="print only the summary JSON object")
    args = ap.parse_args()

    env = gym.make("gym_pusht/PushT-v0", obs_type=args.obs, max_episode_steps=MAX_STEPS)
    policy = Policy(find_pushbench(args.pushbench), args.controller, args.obs)
    start = time.perf_counter()
    episodes = []
    try:
        for seed in args.seeds:
            episodes.append(run_episode(env, policy, seed, args.obs))
            if not args.json and sys.stderr.isatty():
                done = len(episodes)
                wins = sum(e["success"] for e in episodes)
                print(f"\r{done}/{len(args.seeds)} episodes, success {wins}/{done}", end="", file=sys.stderr)
    finally:
        policy.close()
        env.close()
    wall_s = time.perf_counter() - start
    summary = summarise(episodes)
    failures = {}
    for e in episodes:
        if e["failure"]:
            kind = e["failure"].split(":")[0]
            failures[kind] = failures.get(kind, 0) + 1
    summary.update({"failures": failures, "wall_s": wall_s, "controller": args.controller, "obs": args.obs,
                    "seeds": f"{args.seeds[0]}..{args.seeds[-1]}", "env": "gym_pusht 0.1.8"})
    if args.json:
        print(json.dumps(summary))
        return
    if sys.stderr.isatty():
        print(file=sys.stderr)
    name = args.controller or "(default)"
    print(f"gym_pusht, seeds {summary['seeds']}, {len(episodes)} episodes, controller {name} ({args.obs} obs)\n")
    print("| Policy | Episodes | Success | Mean steps | Mean pushes | Coverage | Steps (all) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print(f"| {name} | {len(episodes)} | {fmt(summary['success_rate'], pct=True)} | {fmt(summary['mean_steps'])} | "
          f"{fmt(summary['mean_pushes'], digits=2)} | {fmt(summary['mean_coverage'], pct=True)} | "
          f"{fmt(summary['mean_steps_all'])} |")
    print("\nMean steps and pushes are over successful episodes; Steps (all) and Coverage over all.")
    if failures:
        print("Failures: " + ", ".join(f"{k} {n}" for k, n in sorted(failures.items())))
    print(f"Wall time {wall_s:.1f} s")


if __name__ == "__main__":
    main()
