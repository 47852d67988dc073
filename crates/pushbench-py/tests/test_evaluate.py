"""pushbench.evaluate with plain Python batch policies (no lerobot needed): the paper's
metrics against one-episode-at-a-time loops over the real gym_pusht, lerobot-eval's batching
and reward mask, and the errors. The LeRobot side is in tests_lerobot/."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import pushbench
from pushbench.evaluation import batches, parse_letters, parse_seeds

from conftest import needs_gym_pusht


class ContactBatch:
    """pushbench's `contact` controller, one per environment of the batch (deterministic)."""

    def __init__(self):
        self.controllers = []
        self.resets = 0

    def reset(self):
        self.controllers = []
        self.resets += 1

    def __call__(self, obs, info):
        if not self.controllers:
            self.controllers = [pushbench.Controller("contact") for _ in range(len(obs))]
        return np.stack([c.act(o) for c, o in zip(self.controllers, obs)])


def one_at_a_time(make_env, seed, max_steps):
    """One episode with its own `contact` controller: (success, steps, coverage, info)."""
    env = gym.wrappers.TimeLimit(make_env().unwrapped, max_episode_steps=max_steps)
    ctl = pushbench.Controller("contact")
    obs, info = env.reset(seed=seed)
    steps = 0
    while True:
        obs, reward, terminated, truncated, info = env.step(ctl.act(obs))
        steps += 1
        if terminated or truncated:
            return bool(info["is_success"]), steps, float(info["coverage"]), info


@needs_gym_pusht
def test_metrics_match_single_episodes_on_gym_pusht():
    policy = ContactBatch()
    seeds, max_steps = list(range(5)), 60
    summary = pushbench.evaluate(policy, seeds="0..4", batch_size=3, max_steps=max_steps,
                                 obs_type="state")
    episodes = summary["episode_results"]
    assert [e["seed"] for e in episodes] == seeds
    assert policy.resets == 2  # one reset per batch (3 + a padded batch of 3)
    for e in episodes:
        ok, steps, coverage, _ = one_at_a_time(
            lambda: gym.make("gym_pusht/PushT-v0", obs_type="state"), e["seed"], max_steps)
        assert (e["success"], e["steps"]) == (ok, steps), e["seed"]
        assert e["final_coverage"] == pytest.approx(coverage, abs=1e-9)
        _, _, _, pb_info = one_at_a_time(
            lambda: gym.make("pushbench/PushT-v0", obs_type="state"), e["seed"], max_steps)
        assert e["pushes"] == pb_info["pushes"]
        assert e["failure"] == (None if ok else "timeout")
    assert summary["successes"] == sum(e["success"] for e in episodes) > 0
    ok = [e for e in episodes if e["success"]]
    assert summary["mean_steps"] == pytest.approx(np.mean([e["steps"] for e in ok]))
    assert summary["mean_coverage"] == pytest.approx(np.mean([e["final_coverage"] for e in episodes]))
    # lerobot's success and pc_success agree with the simulator's here.
    assert [p["success"] for p in summary["lerobot"]["per_episode"]] == [e["success"] for e in episodes]
    assert summary["lerobot"]["overall"]["pc_success"] == pytest.approx(100 * summary["success_rate"])


@needs_gym_pusht
def test_an_escaped_block_runs_to_the_limit_as_on_gym_pusht():
    """gym_pusht (and so lerobot-eval) has no escape rule: an episode whose block left the
    arena runs on to the step limit, with gym_pusht's steps, coverage and rewards, and is
    reported as `escaped`. Seed 2 of fixtures/soaks.json escapes at action index 29."""
    seed, max_steps = 2, 60
    actions = np.random.default_rng(1000 + seed).uniform(0, 512, size=(max_steps, 2))
    step = {"i": 0}

    def wild(obs, info):
        a = actions[step["i"]][None, :].copy()
        step["i"] += 1
        return a

    e = pushbench.evaluate(wild, seeds=str(seed), batch_size=1, max_steps=max_steps)[
        "episode_results"][0]
    env = gym.make("gym_pusht/PushT-v0", obs_type="state").unwrapped
    env.reset(seed=seed)
    steps = [env.step(a) for a in actions]
    assert not any(terminated for _, _, terminated, _, _ in steps)
    assert (e["success"], e["steps"], e["failure"]) == (False, max_steps, "escaped")
    assert e["final_coverage"] == pytest.approx(steps[-1][4]["coverage"], abs=1e-9)
    assert e["sum_reward"] == pytest.approx(sum(r for _, r, _, _, _ in steps), abs=1e-9)


def test_lerobot_reward_mask_reaches_one_step_past_the_end():
    """lerobot-eval sums rewards up to one step past an episode's first done; a timed-out
    episode whose batch stops at the limit has nothing past it."""
    hold = lambda obs, info: info["pos_agent"].copy()  # noqa: E731
    s = pushbench.evaluate(hold, seeds="0..3", batch_size=4, max_steps=7)
    for e in s["episode_results"]:
        assert e["steps"] == 7 and e["failure"] == "timeout"
        # Holding still: every step's reward is the reset coverage's.
        r = min(e["reset_coverage"] / 0.95, 1.0)
        assert e["sum_reward"] == pytest.approx(7 * r, abs=1e-12)
        assert e["max_reward"] == pytest.approx(r, abs=1e-12)


def test_batches_pad_like_lerobot():
    assert batches([10, 11, 12, 13, 14], 2) == [([10, 11], 2), ([12, 13], 2), ([14, 15], 1)]
    assert parse_seeds("3..5") == [3, 4, 5] and parse_seeds(7) == [7]
    assert parse_letters("B,C") == ["B", "C"] and len(parse_letters(None)) == 26


def test_alphabet_by_letter_and_outputs(tmp_path):
    hold = lambda obs, info: info["pos_agent"].copy()  # noqa: E731
    s = pushbench.evaluate(hold, task="alphabet", letters="B,Q", seeds="0..1", max_steps=3,
                           out=tmp_path)
    assert sorted(s["by_letter"]) == ["B", "Q"]
    assert [(e["letter"], e["seed"]) for e in s["episode_results"]] == [
        ("B", 0), ("B", 1), ("Q", 0), ("Q", 1)]
    info = json.loads((tmp_path / "eval_info.json").read_text())
    assert [t["letter"] for t in info["per_task"]] == ["B", "Q"]
    assert set(info["overall"]) >= {"pc_success", "avg_sum_reward", "avg_max_reward"}
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["episodes"] == 4 and summary["config"]["task"] == "alphabet"


def test_recorded_trajectories():
    hold = lambda obs, info: info["pos_agent"].copy()  # noqa: E731
    s = pushbench.evaluate(hold, seeds="0..1", max_steps=4, record="all")
    e = s["episode_results"][0]
    assert len(e["states"]) == 5 and len(e["actions"]) == 4 and len(e["coverages"]) == 5
    assert e["states"][-1] == e["final_state"]


def test_invalid_actions_fail_that_episode_only():
    def nan_for_first(obs, info):
        a = info["pos_agent"].copy()
        a[0] = np.nan
        return a

    s = pushbench.evaluate(nan_for_first, seeds="0..1", max_steps=3)
    first, second = s["episode_results"]
    assert first["failure"].startswith("invalid action") and first["steps"] == 0
    assert second["failure"] == "timeout" and second["steps"] == 3
    assert s["failures"] == {"invalid action": 1, "timeout": 1}


@pytest.mark.parametrize(
    "policy, kwargs, message",
    [
        (lambda o, i: np.zeros((1, 2)), {}, "shape"),
        (lambda o, i: np.zeros((2, 2)), {"task": "pushy"}, "task"),
        (lambda o, i: np.zeros((2, 2)), {"seeds": "5..1"}, "empty"),
        (lambda o, i: np.zeros((2, 2)), {"letters": "B"}, "alphabet"),
        (lambda o, i: np.zeros((2, 2)), {"obs_type": "smell"}, "obs_type"),
        (42, {}, "cannot evaluate"),
        ("/no/such/policy/folder", {}, "no such policy folder"),
    ],
)
def test_bad_arguments_raise_clear_errors(policy, kwargs, message):
    args = {"seeds": "0..1", "max_steps": 2, **kwargs}
    with pytest.raises(pushbench.EvaluationError, match=message):
        pushbench.evaluate(policy, **args)


def test_a_folder_that_is_not_a_policy(tmp_path):
    (tmp_path / "config.json").write_text("{}")
    with pytest.raises(pushbench.EvaluationError, match="missing model.safetensors"):
        pushbench.evaluate(str(tmp_path), seeds="0..1", max_steps=2)
