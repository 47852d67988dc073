"""Fixtures of the LeRobot parity tests: a `pushbench demos` dataset, tiny diffusion and ACT
policies trained on it for a few steps with `lerobot-train` (their quality does not matter,
the plumbing does), and lerobot-eval's episodes on the real gym_pusht for them."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
PUSHBENCH = os.environ.get("PUSHBENCH", str(REPO / "target" / "release" / "pushbench"))
BIN = Path(sys.executable).parent

# The parity run: two batches of three environments (so batching, padding-free batches and
# the torch generator carried across batches all count), 40 steps.
SEED0, EPISODES, BATCH, STEPS = 1000, 6, 3, 40

TRAIN_COMMON = [
    "--policy.device=cpu", "--policy.push_to_hub=false", "--dataset.video_backend=pyav",
    "--steps=2", "--batch_size=4", "--num_workers=0", "--eval_freq=0", "--save_freq=2",
    "--wandb.enable=false", "--log_freq=1", "--seed=0",
]
# Small networks keep CPU training and inference to seconds (no pretrained backbone: the
# test machines have no hub).
POLICIES = {
    "diffusion": ["--policy.type=diffusion", "--policy.down_dims=[64,128]",
                  "--policy.diffusion_step_embed_dim=32", "--policy.num_inference_steps=10"],
    "act": ["--policy.type=act", "--policy.dim_model=64", "--policy.n_heads=2",
            "--policy.dim_feedforward=128", "--policy.n_encoder_layers=1",
            "--policy.n_decoder_layers=1", "--policy.n_vae_encoder_layers=1",
            "--policy.latent_dim=8", "--policy.chunk_size=10", "--policy.n_action_steps=10",
            "--policy.pretrained_backbone_weights=null"],
}


def run(cmd, **kw):
    """Runs a command; on failure shows its output."""
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    if p.returncode != 0:
        raise AssertionError(f"{cmd[0]} failed ({p.returncode}):\n{p.stdout[-3000:]}\n{p.stderr[-5000:]}")
    return p


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("lerobot")


@pytest.fixture(scope="session")
def dataset(work):
    out = work / "pusht_contact"
    run([PUSHBENCH, "demos", "--task", "push-t", "--controller", "contact", "--episodes", "4",
         "--seeds", "0..20", "--out", out])
    return out


def _train(kind, dataset, work):
    out = work / f"train_{kind}"
    run([BIN / "lerobot-train", *POLICIES[kind], *TRAIN_COMMON,
         f"--dataset.repo_id=local/{dataset.name}", f"--dataset.root={dataset}",
         f"--output_dir={out}"])
    return out / "checkpoints" / "000002" / "pretrained_model"


@pytest.fixture(scope="session")
def diffusion(dataset, work):
    return _train("diffusion", dataset, work)


@pytest.fixture(scope="session")
def act(dataset, work):
    return _train("act", dataset, work)


def lerobot_eval_args(policy, out):
    """lerobot-eval's arguments for the parity run."""
    return [f"--policy.path={policy}", "--env.type=pusht", f"--env.episode_length={STEPS}",
            f"--eval.batch_size={BATCH}", f"--eval.n_episodes={EPISODES}", f"--seed={SEED0}",
            "--policy.device=cpu", f"--output_dir={out}"]


def reference(policy, work, name):
    """lerobot-eval on gym_pusht with steps, coverage and pushes recorded per episode."""
    record = work / f"reference_{name}.json"
    if not record.exists():
        run([sys.executable, REPO / "tools" / "lerobot_eval_reference.py", "--record", record,
             "--", *lerobot_eval_args(policy, work / f"reference_{name}")])
    return json.loads(record.read_text())


def pushbench_eval(policy, out, *extra):
    """`pushbench eval --controller lerobot:POLICY` with --out; returns the process."""
    if out.exists():
        shutil.rmtree(out)
    return subprocess.run(
        [PUSHBENCH, "eval", "--controller", f"lerobot:{policy}", "--out", str(out), "--json",
         *map(str, extra)], capture_output=True, text=True)
