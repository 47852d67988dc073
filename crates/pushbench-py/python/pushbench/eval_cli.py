"""``python -m pushbench.eval_cli``: evaluate a LeRobot policy on pushbench from the shell.

This is what ``pushbench eval --controller lerobot:PATH`` runs (it passes ``--result FILE``
and reads the episodes back, then writes its own table, files, figures and videos); it is
also usable on its own::

    python -m pushbench.eval_cli --policy outputs/train/.../pretrained_model \\
        --seeds 1000..1049 --batch-size 50 --out out/dp

The options mirror ``pushbench eval`` (``--task``, ``--letters``, ``--seeds``,
``--max-steps``, ``--random-goal``, ``--camera-size``, ``--obs``) and lerobot-eval
(``--batch-size`` = ``--eval.batch_size``, ``--device`` = ``--policy.device``,
``--torch-seed`` = ``--seed``, whose default here is the first seed, as lerobot-eval's
``--seed`` is both). Progress goes to stderr; a bad argument or a policy that cannot be
loaded ends with ``error: ...`` on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from typing import List, Optional

from pushbench.evaluation import EvaluationError, evaluate


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m pushbench.eval_cli",
        description="Evaluate a LeRobot pretrained policy on pushbench (lerobot-eval's rollout, "
        "the paper's metrics).",
    )
    p.add_argument("--policy", required=True,
                   help="pretrained-policy folder (…/pretrained_model) or hub id")
    p.add_argument("--task", choices=["push-t", "alphabet"], default="push-t")
    p.add_argument("--letters", help="alphabet letters, e.g. B,C,G [default: A-Z]")
    p.add_argument("--seeds", help="A..B (both ends included) or one seed "
                   "[default: 0..199 Push-T, 0..24 per letter]")
    p.add_argument("--batch-size", type=int, help="environments per batch [default: min(50, seeds)]")
    p.add_argument("--max-steps", type=int, help="step limit [default: 300 Push-T, 720 alphabet]")
    p.add_argument("--random-goal", action="store_true", help="draw goals from the seeds")
    p.add_argument("--camera-size", type=int, default=96, help="image side, px")
    p.add_argument("--obs", choices=["auto", "state", "vision"], default="auto",
                   help="check the policy's observation kind [default: what it takes]")
    p.add_argument("--device", help="torch device [default: the policy config's]")
    p.add_argument("--torch-seed", type=int,
                   help="seed of lerobot's set_seed before loading [default: the first seed; "
                   "negative: do not seed]")
    p.add_argument("--record", choices=["none", "failures", "all"], default="none",
                   help="episodes whose trajectories go into --result")
    p.add_argument("--threads", type=int, help="vector-environment worker threads")
    p.add_argument("--out", help="folder for summary.json and eval_info.json")
    p.add_argument("--result", help="write the whole result (summary with episode_results) here")
    p.add_argument("--json", action="store_true", help="print the summary JSON on stdout")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    """Runs the command line; returns the exit status."""
    args = _parser().parse_args(argv)

    def progress(line: str) -> None:
        print(f"pushbench: {line}", file=sys.stderr, flush=True)

    try:
        # lerobot prints to stdout while loading; keep stdout for --json.
        with contextlib.redirect_stdout(sys.stderr):
            summary = evaluate(
                args.policy,
                task=args.task,
                seeds=args.seeds,
                letters=args.letters,
                batch_size=args.batch_size,
                max_steps=args.max_steps,
                random_goal=args.random_goal,
                camera_size=args.camera_size,
                obs_type=None if args.obs == "auto" else args.obs,
                device=args.device,
                torch_seed=args.torch_seed,
                record=args.record,
                out=args.out,
                num_threads=args.threads,
                progress=progress,
            )
    except EvaluationError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.result:
        tmp = f"{args.result}.tmp-{os.getpid()}"
        with open(tmp, "w") as f:
            json.dump(summary, f)
        os.replace(tmp, args.result)
    short = {k: v for k, v in summary.items() if k not in ("lerobot", "episode_results")}
    if args.json:
        print(json.dumps(short))
    else:
        o = summary["lerobot"]["overall"]
        sr = summary["success_rate"]
        ms, mp = summary["mean_steps"], summary["mean_pushes"]
        print(
            f"{summary['config']['controller']}: {summary['episodes']} episodes, "
            f"success {sr * 100:.1f}%, mean steps {'-' if ms is None else f'{ms:.1f}'}, "
            f"mean pushes {'-' if mp is None else f'{mp:.2f}'}, "
            f"coverage {summary['mean_coverage'] * 100:.1f}% | lerobot: pc_success "
            f"{o['pc_success']:.1f}, avg_sum_reward {o['avg_sum_reward']:.4f}, "
            f"avg_max_reward {o['avg_max_reward']:.4f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
