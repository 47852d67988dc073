"""Pieces shared by the single and the vector environment."""

from __future__ import annotations

from typing import Any, Mapping, Optional

import numpy as np
from gymnasium import spaces

OBS_TYPES = ("state", "environment_state_agent_pos", "pixels", "pixels_agent_pos")
PIXEL_OBS_TYPES = ("pixels", "pixels_agent_pos")


def check_obs_type(obs_type: str) -> None:
    """Raises gym_pusht's ``ValueError`` for an unknown observation type."""
    if obs_type not in OBS_TYPES:
        raise ValueError(
            f"Unknown obs_type {obs_type}. Must be one of [pixels, state, "
            "environment_state_agent_pos, pixels_agent_pos]"
        )


def check_square(kind: str, width: int, height: int) -> int:
    """The renderer draws square frames: returns the side, or raises ``ValueError``."""
    if int(width) != int(height) or int(width) < 1:
        raise ValueError(
            f"{kind} frames must be square with a positive side (got {width}x{height})"
        )
    return int(width)


def check_unsupported(block_cog: object, damping: object) -> None:
    """gym_pusht's ``block_cog`` and ``damping`` knobs change the benchmark: refuse them."""
    if block_cog is not None:
        raise ValueError("pushbench does not support block_cog (gym_pusht's default is kept)")
    if damping is not None:
        raise ValueError("pushbench does not support damping (gym_pusht's default 0 is kept)")


def observation_space(obs_type: str, n_keypoints: int, size: int) -> spaces.Space:
    """gym_pusht's observation space for ``obs_type`` (``environment_state`` holds
    ``2 * n_keypoints`` values: 16 for the T)."""
    check_obs_type(obs_type)
    agent_pos = spaces.Box(low=np.array([0, 0]), high=np.array([512, 512]), dtype=np.float64)
    pixels = spaces.Box(low=0, high=255, shape=(size, size, 3), dtype=np.uint8)
    if obs_type == "state":
        return spaces.Box(
            low=np.array([0, 0, 0, 0, 0]),
            high=np.array([512, 512, 512, 512, 2 * np.pi]),
            dtype=np.float64,
        )
    if obs_type == "environment_state_agent_pos":
        return spaces.Dict(
            {
                "environment_state": spaces.Box(
                    low=np.zeros(2 * n_keypoints),
                    high=np.full((2 * n_keypoints,), 512),
                    dtype=np.float64,
                ),
                "agent_pos": agent_pos,
            }
        )
    if obs_type == "pixels":
        return pixels
    return spaces.Dict({"pixels": pixels, "agent_pos": agent_pos})


def action_space() -> spaces.Box:
    """gym_pusht's action space: a pusher target in [0, 512]², float32."""
    return spaces.Box(low=0, high=512, shape=(2,), dtype=np.float32)


def goal_seed_from(seed: Optional[int]) -> int:
    """The randomized goal's seed for an explicit episode seed (numpy seeds may exceed 64
    bits; the simulator takes the low 64)."""
    return int(seed) % (1 << 64)


def perturb_text(perturb: Any) -> str:
    """``perturb`` (``None``, a ``{name: value}`` mapping or ``"NAME=VALUE,..."`` text) as
    the ``--perturb`` text the simulator parses (and checks: a bad name or value raises
    ``ValueError`` there)."""
    if perturb is None:
        return ""
    if isinstance(perturb, str):
        return perturb
    if isinstance(perturb, Mapping):
        # repr() of a float round-trips exactly, so the simulator gets the very value.
        return ",".join(f"{name}={float(value)!r}" for name, value in perturb.items())
    raise TypeError(
        f"perturb must be a dict of axis values or 'NAME=VALUE,...' text, got {type(perturb).__name__}"
    )
