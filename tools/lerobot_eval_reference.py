#!/usr/bin/env python3
"""lerobot-eval on the real gym_pusht, with each episode's steps, final coverage and pushes.

lerobot-eval reports only success and rewards per episode. This runs lerobot's own
`eval_main` (the `lerobot-eval` entry point, same arguments, same `eval_info.json`) with one
addition: every gym_pusht environment it makes has its `step` and `reset` tapped (an instance
attribute wrapping the original, called by gymnasium's `SyncVectorEnv` before its autoreset),
recording for the first episode after each seeded reset the control steps to its end, its
final `info["coverage"]`, success, and the pushes counted with the simulator's Schmitt trigger
on the shapely surface gap (the counter of `tools/run_on_gym_pusht.py`). Nothing the policy or
the environment computes is changed.

    python tools/lerobot_eval_reference.py --record episodes.json -- \
        --policy.path=outputs/.../pretrained_model --env.type=pusht --eval.n_episodes=10 \
        --eval.batch_size=10 --seed=1000 --policy.device=cpu --output_dir=out/le

`episodes.json` holds `{"episodes": [{"seed", "success", "steps", "final_coverage",
"pushes"}...] (seed order), "eval_info": <lerobot's eval_info.json>}`.
"""

import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_on_gym_pusht import PushCounter, surface_gap  # noqa: E402


class EpisodeTap:
    """Records, per seeded episode of one gym_pusht env, what pushbench eval reports."""

    def __init__(self, env, episodes):
        self.env = env
        self.episodes = episodes
        self.current = None
        self._step = env.step
        self._reset = env.reset
        env.step = self.step
        env.reset = self.reset

    def reset(self, *args, **kwargs):
        out = self._reset(*args, **kwargs)
        seed = kwargs.get("seed")
        # Autoresets (seed None) start episodes lerobot-eval drops: not recorded.
        self.current = None if seed is None else {"seed": int(seed), "steps": 0, "counter": PushCounter()}
        return out

    def step(self, action):
        obs, reward, terminated, truncated, info = self._step(action)
        ep = self.current
        if ep is not None:
            ep["steps"] += 1
            ep["counter"].update(surface_gap(self.env))
            if terminated or truncated:
                self.episodes[ep["seed"]] = {
                    "seed": ep["seed"],
                    "success": bool(info["is_success"]),
                    "steps": ep["steps"],
                    "final_coverage": float(info["coverage"]),
                    "pushes": ep["counter"].pushes,
                }
                self.current = None
        return obs, reward, terminated, truncated, info


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--record", required=True, help="where to write the episodes JSON")
    p.add_argument("lerobot_args", nargs=argparse.REMAINDER, help="-- then lerobot-eval's arguments")
    args = p.parse_args()
    rest = args.lerobot_args[1:] if args.lerobot_args[:1] == ["--"] else args.lerobot_args

    from lerobot.scripts import lerobot_eval
    from lerobot.utils.import_utils import register_third_party_plugins
    from lerobot.utils.utils import init_logging

    episodes = {}
    original_make_env = lerobot_eval.make_env

    def make_env_tapped(*a, **kw):
        envs = original_make_env(*a, **kw)
        for group in envs.values():
            for vec in group.values():
                for sub in vec.envs:
                    EpisodeTap(sub, episodes)
        return envs

    lerobot_eval.make_env = make_env_tapped
    sys.argv = ["lerobot-eval", *rest]
    init_logging()
    register_third_party_plugins()
    lerobot_eval.eval_main()

    out_dir = next((a.split("=", 1)[1] for a in rest if a.startswith("--output_dir=")), None)
    if out_dir is None:
        sys.exit("lerobot_eval_reference.py: pass --output_dir=DIR to read eval_info.json back")
    info = json.loads((Path(out_dir) / "eval_info.json").read_text())
    seed = int(next((a.split("=", 1)[1] for a in rest if a.startswith("--seed=")), 1000))
    n = int(next((a.split("=", 1)[1] for a in rest if a.startswith("--eval.n_episodes=")), 50))
    missing = [s for s in range(seed, seed + n) if s not in episodes]
    if missing:
        sys.exit(f"lerobot_eval_reference.py: no recorded end for seeds {missing}")
    record = {"episodes": [episodes[s] for s in range(seed, seed + n)], "eval_info": info}
    Path(args.record).write_text(json.dumps(record, indent=1) + "\n")


if __name__ == "__main__":
    main()
