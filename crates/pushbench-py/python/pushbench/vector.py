"""The vector environment: N pushbench environments stepped on Rust threads."""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from pushbench import _pushbench
from pushbench._common import (
    action_space,
    check_obs_type,
    check_square,
    observation_space,
    perturb_text,
)

_U64 = 1 << 64
_DEFAULT_STEPS = {"push-t": 300, "alphabet": 720}


def _seed_list(seed: Union[None, int, Sequence[Optional[int]]], n: int) -> List[Optional[int]]:
    """gymnasium's seed rule: ``None`` for all, ``s`` -> ``[s, s+1, ...]``, or a list."""
    if seed is None:
        seeds: List[Optional[int]] = [None] * n
    elif isinstance(seed, (int, np.integer)):
        seeds = [int(seed) + i for i in range(n)]
    else:
        seeds = [None if s is None else int(s) for s in seed]
        if len(seeds) != n:
            raise ValueError(
                "If seeds are passed as a list the length must match "
                f"num_envs={n} but got length={len(seeds)}."
            )
    for s in seeds:
        if s is not None and not 0 <= s < _U64:
            raise ValueError(f"seeds must be integers in [0, 2**64), got {s}")
    return seeds


class PushBenchVectorEnv(VectorEnv):
    """``num_envs`` environments of one task, stepped in parallel on Rust threads with the
    GIL released: gymnasium's ``VectorEnv`` API.

    It behaves like ``gymnasium.vector.SyncVectorEnv`` over the single environments (the same
    observations, rewards, flags and infos for the same seeds and actions), but all the work
    happens in Rust: each output is one numpy array written in place by the worker threads.

    Args:
        num_envs: number of environments.
        task, letter, random_goal, obs_type, render_mode, observation_*, visualization_*:
            as for :class:`pushbench.PushBenchEnv`.
        max_episode_steps: truncation limit (``gym.make_vec`` passes the registered 300 or
            720; ``None`` means the task's own limit).
        num_threads: worker threads (default: the machine's cores, at most ``num_envs``).
        copy: return fresh arrays on every call (default, like gymnasium); with ``False`` the
            same arrays are reused and overwritten by the next call (no allocation at all).
        autoreset_mode: ``NEXT_STEP`` (gymnasium's default: an environment that ended is
            reset by the next ``step``, whose action for it is ignored), ``SAME_STEP``
            (``final_obs``/``final_info`` in the info) or ``DISABLED``.
        world, perturb: as for :class:`pushbench.PushBenchEnv` (each environment's episode
            draws its world from its own seed; ``info["perturbation"]`` holds one array per
            axis).
    """

    def __init__(
        self,
        num_envs: int,
        task: str = "push-t",
        letter: Optional[str] = None,
        obs_type: str = "state",
        render_mode: Optional[str] = "rgb_array",
        random_goal: bool = False,
        max_episode_steps: Optional[int] = None,
        observation_width: int = 96,
        observation_height: int = 96,
        visualization_width: int = 680,
        visualization_height: int = 680,
        num_threads: Optional[int] = None,
        copy: bool = True,
        autoreset_mode: Union[str, AutoresetMode] = AutoresetMode.NEXT_STEP,
        world: str = "nominal",
        perturb: Any = None,
    ) -> None:
        check_obs_type(obs_type)
        if render_mode is not None and render_mode != "rgb_array":
            raise ValueError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")
        self.autoreset_mode = (
            autoreset_mode
            if isinstance(autoreset_mode, AutoresetMode)
            else AutoresetMode(autoreset_mode)
        )
        self.metadata = {
            "render_modes": ["rgb_array"],
            "render_fps": 10,
            "autoreset_mode": self.autoreset_mode,
        }
        self._obs_size = check_square("observation", observation_width, observation_height)
        self._vis_size = check_square("visualization", visualization_width, visualization_height)
        if max_episode_steps is None:
            max_episode_steps = _DEFAULT_STEPS.get(task)
        self._sim = _pushbench.VecSim(
            int(num_envs),
            task,
            letter,
            bool(random_goal),
            None if max_episode_steps is None else int(max_episode_steps),
            obs_type,
            self._obs_size,
            num_threads,
            self.autoreset_mode == AutoresetMode.NEXT_STEP,
            world,
            perturb_text(perturb),
        )
        self.world = world
        self.num_envs = int(num_envs)
        self.obs_type = obs_type
        self.render_mode = render_mode
        self.task = task
        self.letter = letter
        self.random_goal = bool(random_goal)
        self.max_episode_steps = max_episode_steps
        self.copy = bool(copy)
        self.single_observation_space = observation_space(
            obs_type, self._sim.n_keypoints, self._obs_size
        )
        self.single_action_space = action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    @property
    def num_threads(self) -> int:
        """Worker threads stepping the environments."""
        return self._sim.num_threads

    # ----------------------------------------------------------------- gymnasium API

    def reset(
        self,
        *,
        seed: Union[None, int, Sequence[Optional[int]]] = None,
        options: Optional[Dict[str, Any]] = None,
    ) -> Tuple[Any, Dict[str, Any]]:
        """Resets the environments: env ``i`` with seed ``seed + i`` (an int), ``seed[i]`` (a
        list) or its continued generator (``None``). ``options`` takes gymnasium's
        ``reset_mask`` (bool array) and gym_pusht's ``reset_to_state`` (one state for all, or
        one row per environment)."""
        n = self.num_envs
        seeds = _seed_list(seed, n)
        if isinstance(seed, (int, np.integer)):
            super().reset(seed=int(seed))
        options = dict(options) if options else {}
        mask = options.pop("reset_mask", None)
        if mask is not None:
            if not isinstance(mask, np.ndarray):
                raise TypeError(
                    f"`options['reset_mask']` must be a numpy array, got {type(mask)}"
                )
            if mask.shape != (n,):
                raise ValueError(
                    f"`options['reset_mask']` must have shape `({n},)`, got {mask.shape}"
                )
            if mask.dtype != np.bool_:
                raise TypeError(
                    f"`options['reset_mask']` must have `dtype=np.bool_`, got {mask.dtype}"
                )
            if not np.any(mask):
                raise ValueError(
                    "`options['reset_mask']` must contain a boolean array with at least one "
                    f"True value, got reset_mask={mask}"
                )
        states = options.get("reset_to_state")
        if states is not None:
            states = np.asarray(states, dtype=np.float64)
            if states.shape == (5,):
                states = np.broadcast_to(states, (n, 5))
            states = np.ascontiguousarray(states)
        obs, info = self._sim.reset(
            seeds, None if mask is None else mask.tolist(), states, self.copy
        )
        done = np.ones(n, dtype=np.bool_) if mask is None else mask.copy()
        return self._obs(obs), self._with_masks(info, done)

    def step(
        self, actions: Any
    ) -> Tuple[Any, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        """Steps every environment (see the class docs for autoreset). ``actions`` has shape
        ``(num_envs, 2)``; a non-finite action raises ``ValueError`` and nothing moves."""
        a = np.ascontiguousarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 2):
            a = a.reshape(self.num_envs, 2)
        obs, rewards, terminations, truncations, info = self._sim.step(a, self.copy)
        infos = self._with_masks(info, np.ones(self.num_envs, dtype=np.bool_))
        if self.autoreset_mode == AutoresetMode.SAME_STEP:
            ended = np.logical_or(terminations, truncations)
            if ended.any():
                obs, infos = self._same_step_reset(obs, info, infos, ended)
                return obs, rewards, terminations, truncations, infos
        return self._obs(obs), rewards, terminations, truncations, infos

    def render(self) -> Optional[Tuple[np.ndarray, ...]]:
        """One ``visualization_width`` square frame per environment, with the marker of its
        last action (gym_pusht's ``render()``)."""
        if self.render_mode is None:
            return None
        return tuple(self._sim.render(self._vis_size, True))

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""

    # ----------------------------------------------------------------- extras

    def task_spec(self, index: int = 0, visibility: str = "full") -> Dict[str, Any]:
        """The task specification of environment ``index``'s current episode."""
        import json

        return json.loads(self._sim.task_spec(int(index), visibility))

    # ----------------------------------------------------------------- internals

    def _obs(self, d: Dict[str, np.ndarray]) -> Any:
        t = self.obs_type
        if t == "state":
            return d["state"]
        if t == "environment_state_agent_pos":
            return {"environment_state": d["environment_state"], "agent_pos": d["agent_pos"]}
        if t == "pixels":
            return d["pixels"]
        return {"pixels": d["pixels"], "agent_pos": d["agent_pos"]}

    @staticmethod
    def _with_masks(info: Dict[str, np.ndarray], mask: np.ndarray) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for k, v in info.items():
            out[k] = v
            out["_" + k] = mask.copy()
        return out

    def _same_step_reset(
        self,
        obs: Dict[str, np.ndarray],
        info: Dict[str, np.ndarray],
        infos: Dict[str, Any],
        ended: np.ndarray,
    ) -> Tuple[Any, Dict[str, Any]]:
        single = self._obs({k: v.copy() for k, v in obs.items()})
        final_obs = np.full(self.num_envs, fill_value=None, dtype=object)
        for i in np.flatnonzero(ended):
            if isinstance(single, dict):
                final_obs[i] = {k: v[i] for k, v in single.items()}
            else:
                final_obs[i] = single[i]
        final_info = self._with_masks({k: v.copy() for k, v in info.items()}, ended)
        new_obs, new_info = self._sim.reset(
            [None] * self.num_envs, ended.tolist(), None, self.copy
        )
        out = self._with_masks(new_info, np.ones(self.num_envs, dtype=np.bool_))
        out["final_obs"] = final_obs
        out["_final_obs"] = ended.copy()
        out["final_info"] = final_info
        out["_final_info"] = ended.copy()
        return self._obs(new_obs), out


class PushTVectorEnv(PushBenchVectorEnv):
    """``gym.make_vec("pushbench/PushT-v0", num_envs=N)``: N Push-T environments."""

    def __init__(self, num_envs: int, obs_type: str = "state", **kwargs: Any) -> None:
        kwargs.pop("task", None)
        super().__init__(num_envs, task="push-t", obs_type=obs_type, **kwargs)


class PushAlphabetVectorEnv(PushBenchVectorEnv):
    """``gym.make_vec("pushbench/PushAlphabet-v0", num_envs=N, letter=...)``."""

    def __init__(
        self, num_envs: int, letter: str = "A", obs_type: str = "state", **kwargs: Any
    ) -> None:
        kwargs.pop("task", None)
        super().__init__(num_envs, task="alphabet", letter=letter, obs_type=obs_type, **kwargs)
