"""The arms environments: a Franka Panda or a UR5e pushes the task's block on a table in 3-D
(MuJoCo), with the planar task's spaces, reset draws, coverage, success rule and push counter.

Registered as ``pushbench/PushT-Franka-v0``, ``pushbench/PushT-UR5e-v0``,
``pushbench/PushAlphabet-Franka-v0`` and ``pushbench/PushAlphabet-UR5e-v0``.
"""

from __future__ import annotations

import json
from typing import Any, Dict, Optional, Tuple

import gymnasium as gym
import numpy as np

from pushbench import _pushbench
from pushbench._common import action_space, check_square, observation_space

ARM_OBS_TYPES = ("state", "pixels")


class PushArmEnv(gym.Env):
    """One arms environment.

    The action is the planar target ``[x, y]`` (px = mm, arena frame) at 10 Hz; the arm's
    Cartesian controller drives the stick's tip toward it. ``state`` is the planar
    ``[tip_x, tip_y, block_x, block_y, block_angle]`` projected on the table; ``pixels`` the
    calibrated camera's RGB frame. ``reset(seed=s)`` places the planar task's draw for seed
    ``s`` (the simulator's own numpy-exact generator; seedless resets continue it). An
    episode also ends (``terminated``) when the block tips over, leaves the table or the
    arena; ``info["failure"]`` says which.

    Args:
        robot: ``"franka"`` or ``"ur5e"``.
        task: ``"push-t"`` or ``"alphabet"``.
        letter: the capital of an alphabet task.
        obs_type: ``"state"`` or ``"pixels"``.
        render_mode: ``"rgb_array"`` or ``None``; ``render()`` shows the overview camera.
        random_goal: draw the goal pose from the episode's seed.
        observation_width, observation_height: pixel observation size (square), 96.
        visualization_width, visualization_height: ``render()`` size (square), 480.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        robot: str = "franka",
        task: str = "push-t",
        letter: Optional[str] = None,
        obs_type: str = "state",
        render_mode: Optional[str] = "rgb_array",
        random_goal: bool = False,
        observation_width: int = 96,
        observation_height: int = 96,
        visualization_width: int = 480,
        visualization_height: int = 480,
    ) -> None:
        super().__init__()
        if obs_type not in ARM_OBS_TYPES:
            raise ValueError(f"obs_type must be one of {ARM_OBS_TYPES}, got {obs_type!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, "
                f"got {render_mode!r}"
            )
        self.obs_type = obs_type
        self.render_mode = render_mode
        self._obs_size = check_square("observation", observation_width, observation_height)
        self._vis_size = check_square("visualization", visualization_width, visualization_height)
        self._sim = _pushbench.ArmSim(robot, task, letter, bool(random_goal), None)
        self.robot = self._sim.robot
        self.task = self._sim.task
        self.letter = self._sim.letter
        self.observation_space = observation_space(obs_type, 0, self._obs_size)
        self.action_space = action_space()
        self.success_threshold = self._sim.success_coverage
        self.control_hz = self.metadata["render_fps"]
        self._seeded = False

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Any, Dict[str, Any]]:
        """The planar task's draw for ``seed`` (or ``options["reset_to_state"]``)."""
        super().reset(seed=seed)
        sim_seed = None if seed is None else int(seed) % (1 << 64)
        if seed is None and not self._seeded:
            # A first seedless reset: seed the simulator's stream from gymnasium's.
            sim_seed = int(self.np_random.integers(0, (1 << 63) - 1))
        self._seeded = True
        if options is not None and options.get("reset_to_state") is not None:
            state = np.asarray(options["reset_to_state"], dtype=np.float64).reshape(-1)
            if state.shape != (5,):
                raise ValueError(
                    "reset_to_state must be [agent_x, agent_y, block_x, block_y, block_angle]"
                )
            self._sim.reset_to_state(state.tolist(), sim_seed)
        else:
            self._sim.reset(sim_seed)
        return self._get_obs(), self._sim.info()

    def step(self, action: Any) -> Tuple[Any, Any, bool, bool, Dict[str, Any]]:
        """One control step (0.1 s) toward ``action``; ``ValueError`` for a bad action."""
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.size != 2:
            raise ValueError(f"action must be two numbers [x, y], got {a.size} values")
        obs, reward, terminated, truncated, info = self._sim.step(float(a[0]), float(a[1]))
        if self.obs_type != "state":
            obs = self._get_obs()
        return obs, np.float64(reward), terminated, truncated, info

    def render(self) -> Optional[np.ndarray]:
        """An overview frame (the whole arm) of ``visualization_width`` px."""
        if self.render_mode is None:
            return None
        return self._sim.render(self._vis_size, True)

    def close(self) -> None:
        """Nothing to release."""

    @property
    def goal_pose(self) -> np.ndarray:
        """The goal pose ``[x, y, theta]``."""
        return self._sim.goal

    @property
    def coverage(self) -> float:
        """Coverage of the goal by the block's footprint, in [0, 1]."""
        return self._sim.coverage

    @property
    def pushes(self) -> int:
        """Pushes counted by the simulator since the reset."""
        return self._sim.pushes

    def task_spec(self, visibility: str = "full") -> Dict[str, Any]:
        """The task specification (with the arms additions) redacted to ``visibility``."""
        return json.loads(self._sim.task_spec(visibility))

    def _get_obs(self) -> Any:
        if self.obs_type == "state":
            return self._sim.obs()
        return self._sim.render(self._obs_size, False)
