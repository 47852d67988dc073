"""Perturbed worlds in the Python environments (``world=``, ``perturb=``): the same world,
latency and noise as ``pushbench eval``/``rollout`` (docs/perturbed.md), the nominal world
unchanged."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pushbench
from conftest import random_actions



def _cli() -> Path:
    """The workspace's release binary (built with the package; PUSHBENCH_BIN overrides)."""
    path = Path(
        os.environ.get(
            "PUSHBENCH_BIN", Path(__file__).resolve().parents[3] / "target/release/pushbench"
        )
    )
    if not path.exists():  # pragma: no cover - the workspace build makes it
        pytest.skip(f"no pushbench binary at {path} (cargo build --release -p pushbench)")
    return path


def _episode(env, seed, actions):
    """The observations and infos of a reset with ``seed`` followed by ``actions``."""
    obs, info = env.reset(seed=seed)
    seen, infos = [obs], [info]
    for a in actions:
        obs, _, terminated, truncated, info = env.step(a)
        seen.append(obs)
        infos.append(info)
        if terminated or truncated:
            break
    return np.array(seen), infos


def test_the_nominal_world_is_the_default_and_unchanged():
    actions = random_actions(1, 40)
    plain, plain_info = _episode(pushbench.PushTEnv(), 7, actions)
    nominal, nominal_info = _episode(pushbench.PushTEnv(world="nominal"), 7, actions)
    assert np.array_equal(plain, nominal)
    assert all("perturbation" not in i for i in plain_info + nominal_info)


def test_a_perturbed_python_episode_equals_the_cli_rollout(tmp_path):
    actions = random_actions(2, 60).astype(np.float64)
    seen, infos = _episode(pushbench.PushTEnv(world="perturbed"), 3, actions)
    path = tmp_path / "actions.json"
    path.write_text(json.dumps(actions[: len(seen) - 1].tolist()))
    out = subprocess.run(
        [str(_cli()), "rollout", "--seed", "3", "--world", "perturbed", "--actions", str(path)],
        check=True,
        capture_output=True,
        text=True,
    )
    lines = [json.loads(line) for line in out.stdout.splitlines()]
    assert len(lines) == len(seen)
    assert np.array_equal(np.array([l["obs"] for l in lines]), seen), "what a controller sees"
    truth = np.array([l["state"] for l in lines])
    pos = np.array([i["pos_agent"] for i in infos])
    assert np.array_equal(truth[:, :2], pos), "info stays the world's truth"
    assert infos[0]["perturbation"] == lines[0]["perturbation"]
    assert list(infos[0]["perturbation"]) == list(lines[0]["perturbation"]), "axis order"
    assert [i["coverage"] for i in infos] == [l["coverage"] for l in lines]


def test_latency_delays_the_actions_and_noise_reaches_the_observation_only():
    actions = random_actions(3, 30)
    nominal, nominal_info = _episode(pushbench.PushTEnv(), 4, actions)
    start = nominal[0][:2].astype(np.float32)
    delayed_truth, _ = _episode(pushbench.PushTEnv(), 4, np.vstack([start, start, actions]))
    delayed, _ = _episode(pushbench.PushTEnv(perturb={"latency_steps": 2}), 4, actions)
    assert np.array_equal(delayed, delayed_truth[: len(delayed)])
    noisy, noisy_info = _episode(pushbench.PushTEnv(perturb="obs_noise_px=1"), 4, actions)
    error = noisy[:, :4] - nominal[:, :4]
    assert np.all(error != 0) and np.all(np.abs(error) < 6)
    assert np.array_equal(noisy[:, 4], nominal[:, 4]), "no angle noise was asked for"
    for a, b in zip(noisy_info, nominal_info):
        assert np.array_equal(a["block_pose"], b["block_pose"])
    again, _ = _episode(pushbench.PushTEnv(perturb="obs_noise_px=1"), 4, actions)
    assert np.array_equal(again, noisy)


def test_seedless_resets_draw_reproducible_worlds():
    def worlds(env):
        env.reset(seed=11)
        return [env.reset()[1]["perturbation"] for _ in range(3)]

    a = worlds(pushbench.PushTEnv(world="perturbed"))
    assert a == worlds(pushbench.PushTEnv(world="perturbed"))
    assert a[0] != a[1] != a[2]


def test_the_vector_env_matches_the_single_envs():
    n, actions = 3, random_actions(5, 25)
    vec = pushbench.PushBenchVectorEnv(n, world="perturbed", perturb={"latency_steps": 1})
    obs, info = vec.reset(seed=20)
    rows, vec_infos = [obs], [info]
    for a in actions:
        obs, _, _, _, info = vec.step(np.tile(a, (n, 1)))
        rows.append(obs)
        vec_infos.append(info)
    for i in range(n):
        env = pushbench.PushTEnv(world="perturbed", perturb={"latency_steps": 1})
        seen, infos = _episode(env, 20 + i, actions)
        assert np.array_equal(np.array([r[i] for r in rows])[: len(seen)], seen), i
        for axis in infos[0]["perturbation"]:
            assert vec_infos[0]["perturbation"][axis][i] == infos[0]["perturbation"][axis]
    assert list(vec_infos[0]["perturbation"]["latency_steps"]) == [1] * n
    with pytest.raises(ValueError, match="needs a seed"):
        vec.reset(options={"reset_to_state": [100.0, 100.0, 200.0, 200.0, 0.0]})


def test_bad_worlds_are_clear_errors():
    with pytest.raises(ValueError, match="unknown world"):
        pushbench.PushTEnv(world="mars")
    with pytest.raises(ValueError, match=r"kp_factor: 2(\.0)? is out of range"):
        pushbench.PushTEnv(perturb={"kp_factor": 2})
    with pytest.raises(ValueError, match="unknown perturbation axis"):
        pushbench.PushAlphabetEnv(letter="B", perturb={"mass": 1})
    with pytest.raises(ValueError, match="whole number"):
        pushbench.PushBenchVectorEnv(2, perturb="latency_steps=0.5")
    with pytest.raises(TypeError, match="perturb must be"):
        pushbench.PushTEnv(perturb=5)
