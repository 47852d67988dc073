"""Type stubs of the native module ``pushbench._pushbench`` (written by hand)."""

from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
RENDER_AVAILABLE: bool
"""Whether frames can be drawn (True: the renderer is built in)."""
ACTION_LIMIT_PX: float
"""Largest accepted |action coordinate|, px."""

F64 = npt.NDArray[np.float64]
U8 = npt.NDArray[np.uint8]

class Sim:
    """One Push-T / Push-Alphabet world (no time limit unless ``max_steps``)."""

    def __init__(
        self,
        task: str = "push-t",
        letter: Optional[str] = None,
        random_goal: bool = False,
        max_steps: Optional[int] = None,
        world: str = "nominal",
        perturb: str = "",
    ) -> None: ...
    def reset(self, seed: Optional[int] = None) -> F64:
        """gym_pusht's reset with the simulator's own numpy-exact generator."""
    def reset_to_state(
        self,
        state: Sequence[float],
        goal_seed: Optional[int] = None,
        world_seed: Optional[int] = None,
    ) -> F64:
        """A fresh world set to ``[ax, ay, bx, by, theta]`` (gym_pusht's legacy order);
        returns the state a controller sees (a perturbed world's, drawn from ``world_seed``)."""
    def perturbation(self) -> Optional[Dict[str, float]]:
        """The current episode's drawn perturbation (``None``: gym_pusht's world)."""
    @property
    def nominal(self) -> bool:
        """Whether every episode runs in gym_pusht's world exactly."""
    def step(self, x: float, y: float) -> Tuple[F64, float, bool, bool, Dict[str, object]]:
        """One control step: ``(state, reward, terminated, truncated, info)``."""
    def obs(self) -> F64: ...
    def agent_pos(self) -> F64: ...
    def keypoints(self) -> F64:
        """gym_pusht's ``environment_state`` (flattened piece vertices, world px)."""
    def info(self) -> Dict[str, object]: ...
    def render(self, size: int, marker: Optional[Tuple[float, float]] = None) -> U8:
        """A ``(size, size, 3)`` frame (gym_pusht's look), marker at ``marker``."""
    def task_spec(self, visibility: str = "full") -> str:
        """The current episode's task specification, JSON."""
    @property
    def task(self) -> str: ...
    @property
    def letter(self) -> Optional[str]: ...
    @property
    def random_goal(self) -> bool: ...
    @property
    def max_steps(self) -> Optional[int]: ...
    @property
    def default_max_steps(self) -> int: ...
    @property
    def success_coverage(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def coverage(self) -> float: ...
    @property
    def goal(self) -> F64: ...
    @property
    def n_keypoints(self) -> int: ...
    @property
    def pushes(self) -> int: ...

class ArmSim:
    """One arms world: a Franka Panda or a UR5e pushing the task's block (MuJoCo)."""

    def __init__(
        self,
        robot: str = "franka",
        task: str = "push-t",
        letter: Optional[str] = None,
        random_goal: bool = False,
        max_steps: Optional[int] = None,
    ) -> None: ...
    def reset(self, seed: Optional[int] = None) -> F64:
        """The planar task's reset draw for ``seed``."""
    def reset_to_state(self, state: Sequence[float], seed: Optional[int] = None) -> F64: ...
    def step(self, x: float, y: float) -> Tuple[F64, float, bool, bool, Dict[str, object]]:
        """One control step: ``(state, reward, terminated, truncated, info)``."""
    def obs(self) -> F64: ...
    def info(self) -> Dict[str, object]: ...
    def render(self, size: int, overview: bool = False) -> U8:
        """A ``(size, size, 3)`` frame of the calibrated (or the overview) camera."""
    def task_spec(self, visibility: str = "full") -> str: ...
    @property
    def robot(self) -> str: ...
    @property
    def task(self) -> str: ...
    @property
    def letter(self) -> Optional[str]: ...
    @property
    def success_coverage(self) -> float: ...
    @property
    def default_max_steps(self) -> int: ...
    @property
    def coverage(self) -> float: ...
    @property
    def pushes(self) -> int: ...
    @property
    def goal(self) -> F64: ...

class VecSim:
    """N worlds stepped on Rust threads; outputs are dicts of numpy arrays."""

    def __init__(
        self,
        num_envs: int,
        task: str = "push-t",
        letter: Optional[str] = None,
        random_goal: bool = False,
        max_steps: Optional[int] = None,
        obs_type: str = "state",
        obs_size: int = 96,
        num_threads: Optional[int] = None,
        autoreset: bool = True,
        world: str = "nominal",
        perturb: str = "",
    ) -> None: ...
    def reset(
        self,
        seeds: Sequence[Optional[int]],
        mask: Optional[Sequence[bool]] = None,
        states: Optional[F64] = None,
        copy: bool = True,
    ) -> Tuple[Dict[str, np.ndarray], Dict[str, np.ndarray]]: ...
    def step(
        self, actions: F64, copy: bool = True
    ) -> Tuple[
        Dict[str, np.ndarray],
        F64,
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        Dict[str, np.ndarray],
    ]: ...
    def render(self, size: int = 680, marker: bool = True) -> List[U8]: ...
    def task_spec(self, index: int, visibility: str = "full") -> str: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def num_threads(self) -> int: ...
    @property
    def n_keypoints(self) -> int: ...
    @property
    def needs_reset(self) -> List[bool]: ...

class NativeController:
    """A ``pushbench_control::Controller``."""

    def __init__(self, name: str, spec_json: Optional[str] = None, obs: str = "state") -> None: ...
    def reset(self, spec_json: Optional[str] = None) -> None: ...
    def act_state(self, state: Sequence[float]) -> Tuple[float, float]: ...
    def act_pixels(self, pixels: U8) -> Tuple[float, float]: ...
    def spec_json(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def obs_kind(self) -> str: ...

def controller_names() -> List[str]: ...
def task_spec(
    task: str = "push-t",
    letter: Optional[str] = None,
    visibility: str = "full",
    goal: Optional[Sequence[float]] = None,
    max_steps: Optional[int] = None,
) -> str: ...
