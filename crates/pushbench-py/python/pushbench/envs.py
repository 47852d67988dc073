"""The single gymnasium environments: :class:`PushTEnv` and :class:`PushAlphabetEnv`."""

from __future__ import annotations

import json
from typing import Any, Dict, Optional, Tuple

import gymnasium as gym
import numpy as np

from pushbench import _pushbench
from pushbench._common import (
    action_space,
    check_obs_type,
    check_square,
    check_unsupported,
    goal_seed_from,
    observation_space,
    perturb_text,
)

_I64_MAX = (1 << 63) - 1


class PushBenchEnv(gym.Env):
    """One Push-T or Push-Alphabet environment, gym_pusht's ``PushTEnv`` API.

    The raw environment never truncates: the registered ids add gymnasium's ``TimeLimit``
    (300 steps for Push-T, 720 for Push-Alphabet), as gym_pusht does.

    Reset draws come from gymnasium's ``self.np_random`` in gym_pusht's order (agent
    integers in [50, 450), block integers in [100, 400), angle uniform in [-pi, pi)), so
    ``reset(seed=s)`` and seedless resets that continue the generator give gym_pusht's
    states exactly. ``options={"reset_to_state": [ax, ay, bx, by, theta]}`` is gym_pusht's
    legacy state setter (position, then angle about the centre of gravity).

    Args:
        task: ``"push-t"`` or ``"alphabet"``.
        letter: the capital of an alphabet task (``"A"`` … ``"Z"``).
        obs_type: ``state``, ``environment_state_agent_pos``, ``pixels`` or
            ``pixels_agent_pos`` (gym_pusht's).
        render_mode: ``"rgb_array"`` (gym_pusht's default) or ``None``.
        random_goal: draw the goal pose from the episode's seed instead of gym_pusht's
            fixed ``(256, 256, pi/4)``.
        block_cog, damping: gym_pusht's knobs; only their default ``None`` is accepted.
        observation_width, observation_height: pixel observation size (square), 96.
        visualization_width, visualization_height: ``render()`` size (square), 680.
        world: ``"nominal"`` (gym_pusht's world, the default) or ``"perturbed"``: every
            episode runs in a world drawn from its seed (block mass properties, pusher
            friction, sliding, PD gains, action latency, state noise; docs/perturbed.md),
            exactly as ``pushbench eval --world perturbed`` runs it.
        perturb: axes fixed to a value, ``{"pusher_friction": 0.3}`` or
            ``"pusher_friction=0.3"`` (``--perturb``): in a perturbed world the rest stay
            drawn, in the nominal world only these change.

    In a perturbed world the ``state`` observation is what a controller sees (with the
    episode's noise; its actions reach the world ``latency_steps`` late), while ``info``
    stays the world's truth and carries the episode's ``perturbation`` (a dict of the
    axes). The episode's seed is ``reset``'s ``seed`` or, seedless, the next value of
    ``np_random`` (the randomized goal's rule). Pixel and keypoint observations are the
    world's own.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        task: str = "push-t",
        letter: Optional[str] = None,
        obs_type: str = "state",
        render_mode: Optional[str] = "rgb_array",
        random_goal: bool = False,
        block_cog: Any = None,
        damping: Any = None,
        observation_width: int = 96,
        observation_height: int = 96,
        visualization_width: int = 680,
        visualization_height: int = 680,
        world: str = "nominal",
        perturb: Any = None,
    ) -> None:
        super().__init__()
        check_obs_type(obs_type)
        check_unsupported(block_cog, damping)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, "
                f"got {render_mode!r}"
            )
        self.obs_type = obs_type
        self.render_mode = render_mode
        self.observation_width = observation_width
        self.observation_height = observation_height
        self.visualization_width = visualization_width
        self.visualization_height = visualization_height
        self._obs_size = check_square("observation", observation_width, observation_height)
        self._vis_size = check_square("visualization", visualization_width, visualization_height)

        self._sim = _pushbench.Sim(
            task, letter, bool(random_goal), None, world, perturb_text(perturb)
        )
        self.world = world
        self.task = self._sim.task
        self.letter = self._sim.letter
        self.random_goal = bool(random_goal)
        self.observation_space = observation_space(
            obs_type, self._sim.n_keypoints, self._obs_size
        )
        self.action_space = action_space()
        self.success_threshold = self._sim.success_coverage
        self.control_hz = self.metadata["render_fps"]
        self.dt = 0.01
        self.k_p, self.k_v = 100, 20
        self._last_action: Any = None

    # ----------------------------------------------------------------- gymnasium API

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Any, Dict[str, Any]]:
        """gym_pusht's reset: a fresh world, then the drawn (or given) state."""
        super().reset(seed=seed)
        if options is not None and options.get("reset_to_state") is not None:
            state = np.asarray(options.get("reset_to_state"), dtype=np.float64).reshape(-1)
            if state.shape != (5,):
                raise ValueError(
                    "reset_to_state must be [agent_x, agent_y, block_x, block_y, block_angle], "
                    f"got {state.size} values"
                )
        else:
            rng = self.np_random
            state = np.array(
                [
                    rng.integers(50, 450),
                    rng.integers(50, 450),
                    rng.integers(100, 400),
                    rng.integers(100, 400),
                    rng.uniform(-np.pi, np.pi),
                ]
            )
        episode_seed = None
        if self.random_goal or not self._sim.nominal:
            # The episode seed, or (seedless) the next value of the env's stream: the
            # simulator's own rule, so the vector env draws the same goals and worlds.
            episode_seed = (
                goal_seed_from(seed)
                if seed is not None
                else int(self.np_random.integers(0, _I64_MAX))
            )
        goal_seed = episode_seed if self.random_goal else None
        world_seed = None if self._sim.nominal else episode_seed
        seen = self._sim.reset_to_state(state.tolist(), goal_seed, world_seed)
        obs = seen if self.obs_type == "state" else self._get_obs()
        return obs, self._sim.info()

    def step(self, action: Any) -> Tuple[Any, Any, bool, bool, Dict[str, Any]]:
        """One control step (10 physics substeps of the PD-driven pusher) toward ``action``.

        Raises ``ValueError`` for an action that is not two finite numbers.
        """
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.size != 2:
            raise ValueError(f"action must be two numbers [x, y], got {a.size} values")
        obs, reward, terminated, truncated, info = self._sim.step(float(a[0]), float(a[1]))
        self._last_action = action
        if self.obs_type != "state":
            obs = self._get_obs()
        return obs, np.float64(reward), terminated, truncated, info

    def render(self) -> Optional[np.ndarray]:
        """gym_pusht's ``render()``: a ``visualization_width`` square RGB frame with the last
        action's marker (kept across resets, as gym_pusht does)."""
        if self.render_mode is None:
            gym.logger.warn(
                "You are calling render method without specifying any render mode. "
                "You can specify the render_mode at initialization, "
                f'e.g. gym.make("{self.spec.id if self.spec else "pushbench/PushT-v0"}", '
                'render_mode="rgb_array")'
            )
            return None
        return self._sim.render(self._vis_size, self._marker())

    def close(self) -> None:
        """Nothing to release (the world is freed with the object)."""

    # ----------------------------------------------------------------- extras

    def get_obs(self) -> Any:
        """The current observation (gym_pusht's ``get_obs``); in a perturbed world the
        world's true state (``reset`` and ``step`` return what a controller sees)."""
        return self._get_obs()

    @property
    def goal_pose(self) -> np.ndarray:
        """The goal pose ``[x, y, theta]`` of the current episode."""
        return self._sim.goal

    @property
    def coverage(self) -> float:
        """Coverage of the goal by the block now, in [0, 1]."""
        return self._sim.coverage

    @property
    def pushes(self) -> int:
        """Pushes counted by the simulator since the last reset."""
        return self._sim.pushes

    def task_spec(self, visibility: str = "full") -> Dict[str, Any]:
        """The task specification of the current episode (its goal), redacted to
        ``visibility`` (``full``, ``shape`` or ``blind``): what a controller is told."""
        return json.loads(self._sim.task_spec(visibility))

    # ----------------------------------------------------------------- internals

    def _marker(self) -> Optional[Tuple[float, float]]:
        if self._last_action is None:
            return None
        a = np.asarray(self._last_action, dtype=np.float64).reshape(-1)
        return (float(a[0]), float(a[1]))

    def _get_obs(self) -> Any:
        if self.obs_type == "state":
            return self._sim.obs()
        if self.obs_type == "environment_state_agent_pos":
            return {
                "environment_state": self._sim.keypoints(),
                "agent_pos": self._sim.agent_pos(),
            }
        pixels = self._sim.render(self._obs_size, None)
        if self.obs_type == "pixels":
            return pixels
        return {"pixels": pixels, "agent_pos": self._sim.agent_pos()}


class PushTEnv(PushBenchEnv):
    """Push-T: gym_pusht's ``PushTEnv``, with the same constructor arguments."""

    def __init__(
        self,
        obs_type: str = "state",
        render_mode: Optional[str] = "rgb_array",
        block_cog: Any = None,
        damping: Any = None,
        observation_width: int = 96,
        observation_height: int = 96,
        visualization_width: int = 680,
        visualization_height: int = 680,
        random_goal: bool = False,
        world: str = "nominal",
        perturb: Any = None,
    ) -> None:
        super().__init__(
            task="push-t",
            world=world,
            perturb=perturb,
            obs_type=obs_type,
            render_mode=render_mode,
            random_goal=random_goal,
            block_cog=block_cog,
            damping=damping,
            observation_width=observation_width,
            observation_height=observation_height,
            visualization_width=visualization_width,
            visualization_height=visualization_height,
        )


class PushAlphabetEnv(PushBenchEnv):
    """Push-Alphabet: push the capital ``letter`` (DejaVu Sans, 140 px tall) onto its goal;
    success at coverage >= 0.90."""

    def __init__(
        self,
        letter: str = "A",
        random_goal: bool = False,
        obs_type: str = "state",
        render_mode: Optional[str] = "rgb_array",
        observation_width: int = 96,
        observation_height: int = 96,
        visualization_width: int = 680,
        visualization_height: int = 680,
        world: str = "nominal",
        perturb: Any = None,
    ) -> None:
        super().__init__(
            task="alphabet",
            world=world,
            perturb=perturb,
            letter=letter,
            obs_type=obs_type,
            render_mode=render_mode,
            random_goal=random_goal,
            observation_width=observation_width,
            observation_height=observation_height,
            visualization_width=visualization_width,
            visualization_height=visualization_height,
        )
