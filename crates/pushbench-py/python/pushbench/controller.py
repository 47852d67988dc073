"""Procedural controllers, for pushbench's environments and gym_pusht's alike."""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from pushbench import _pushbench

SpecLike = Union[None, str, Dict[str, Any], Any]


def task_spec(
    task: str = "push-t",
    letter: Optional[str] = None,
    visibility: str = "full",
    goal: Optional[Sequence[float]] = None,
    max_steps: Optional[int] = None,
) -> Dict[str, Any]:
    """The task specification a controller is given (the JSON form of docs/contracts.md) as a
    dict: the benchmark task (fixed goal unless ``goal`` is given), redacted to
    ``visibility`` (``full``, ``shape`` or ``blind``)."""
    g = None if goal is None else [float(v) for v in goal]
    return json.loads(_pushbench.task_spec(task, letter, visibility, g, max_steps))


def controller_names() -> List[str]:
    """The names :class:`Controller` accepts."""
    return list(_pushbench.controller_names())


def _spec_json(spec: SpecLike) -> Optional[str]:
    if spec is None:
        return None
    if isinstance(spec, str):
        return spec
    if isinstance(spec, dict):
        return json.dumps(spec)
    # A pushbench environment (possibly wrapped): its current episode's spec.
    unwrapped = getattr(spec, "unwrapped", spec)
    if hasattr(unwrapped, "task_spec"):
        return json.dumps(unwrapped.task_spec())
    raise TypeError(
        "spec must be a dict, a JSON string, a pushbench environment or None, "
        f"got {type(spec).__name__}"
    )


class Controller:
    """A pushbench controller: ``reset(spec)`` once per episode, then ``act(obs)`` per step.

    Args:
        name: the controller's name (see :func:`controller_names`).
        spec: the task specification: a dict (see :func:`task_spec`), its JSON string, a
            pushbench environment (its current episode), or ``None`` for the Push-T
            benchmark spec with full visibility.
        obs: ``"state"`` (gym_pusht's 5-value state) or ``"vision"`` (RGB frames only).

    ``act`` takes gym_pusht's observations as they come: a 5-value state array, an
    ``(H, W, 3)`` uint8 frame, or a ``pixels_agent_pos`` dict (only its frame is used). It
    returns the pusher target ``[x, y]`` (float64, px), ready for ``env.step``. Bad input
    raises ``ValueError``.
    """

    def __init__(self, name: str, spec: SpecLike = None, *, obs: str = "state") -> None:
        self._native = _pushbench.NativeController(name, _spec_json(spec), obs)

    @property
    def name(self) -> str:
        """The controller's name."""
        return self._native.name

    @property
    def obs_kind(self) -> str:
        """``state`` or ``vision``."""
        return self._native.obs_kind

    @property
    def spec(self) -> Dict[str, Any]:
        """The task specification of the current episode."""
        return json.loads(self._native.spec_json())

    def reset(self, spec: SpecLike = None) -> None:
        """Starts an episode; without ``spec``, with the previous episode's specification."""
        self._native.reset(_spec_json(spec))

    def act(self, obs: Any) -> np.ndarray:
        """The pusher target ``[x, y]`` for this observation."""
        if isinstance(obs, dict):
            if "pixels" in obs:
                obs = obs["pixels"]
            else:
                raise ValueError(
                    "dict observations must hold 'pixels' (pixels_agent_pos); use "
                    "obs_type='state' for state controllers"
                )
        a = np.asarray(obs)
        if a.dtype == np.uint8 and a.ndim == 3:
            x, y = self._native.act_pixels(np.ascontiguousarray(a))
        else:
            flat = np.asarray(a, dtype=np.float64).reshape(-1)
            if flat.size != 5:
                raise ValueError(
                    "a state observation is [agent_x, agent_y, block_x, block_y, "
                    f"block_angle], got {flat.size} values"
                )
            x, y = self._native.act_state(flat.tolist())
        return np.array([x, y], dtype=np.float64)

    def __repr__(self) -> str:
        return f"Controller({self.name!r}, obs={self.obs_kind!r})"
