"""The arms environments: registration, spaces, reset draws, determinism, frames."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pushbench
from pushbench.registration import ARM_IDS


@pytest.mark.parametrize("env_id", sorted(ARM_IDS.values()))
def test_registered_with_the_planar_spaces(env_id):
    env = gym.make(env_id)
    planar = gym.make("pushbench/PushT-v0")
    assert env.observation_space == planar.observation_space
    assert env.action_space == planar.action_space
    obs, info = env.reset(seed=0)
    assert obs.shape == (5,) and env.observation_space.contains(obs)
    assert info["failure"] is None


def test_reset_draws_the_planar_state():
    arm = pushbench.PushArmEnv(robot="ur5e", task="push-t")
    planar = pushbench.PushTEnv()
    for seed in range(3):
        a, _ = arm.reset(seed=seed)
        p, _ = planar.reset(seed=seed)
        assert np.abs(a[2:4] - p[2:4]).max() < 1.0


def test_steps_are_deterministic():
    def run():
        env = pushbench.PushArmEnv(robot="franka", task="alphabet", letter="B")
        env.reset(seed=4)
        out = []
        for k in range(10):
            obs, reward, terminated, truncated, info = env.step([150 + 10 * k, 300])
            out.append(obs)
        return np.array(out)

    assert np.array_equal(run(), run())


def test_pixels_and_render():
    env = pushbench.PushArmEnv(robot="franka", obs_type="pixels")
    obs, _ = env.reset(seed=1)
    assert obs.shape == (96, 96, 3) and obs.dtype == np.uint8
    assert env.render().shape == (480, 480, 3)
    spec = env.task_spec()
    assert spec["embodiment"] == "franka" and spec["camera"]["width"] == 96


def test_gymnasium_checker_passes():
    check_env(pushbench.PushArmEnv(robot="ur5e"), skip_render_check=True)


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError):
        pushbench.PushArmEnv(robot="kuka")
    env = pushbench.PushArmEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError):
        env.step([np.nan, 1.0])
