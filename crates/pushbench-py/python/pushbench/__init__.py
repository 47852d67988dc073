"""pushbench: Push-T and Push-Alphabet simulated in Rust, for gymnasium.

Importing the package registers the gymnasium environments:

- ``pushbench/PushT-v0``: a drop-in for ``gym_pusht/PushT-v0`` (gym-pusht 0.1.8): same
  spaces, observation types, info keys (plus ``pushes`` and ``escaped``), seeding and
  ``reset_to_state``, and the same observations bit for bit for the same seed and actions.
- ``pushbench/PushAlphabet-v0``: Push-Alphabet with ``letter="A"`` … ``"Z"`` and
  ``random_goal``, 720 steps.

- ``pushbench/PushT-Franka-v0``, ``pushbench/PushT-UR5e-v0``,
  ``pushbench/PushAlphabet-Franka-v0``, ``pushbench/PushAlphabet-UR5e-v0``: the same tasks
  pushed by a simulated Franka Panda or UR5e in 3-D (MuJoCo), same spaces
  (:class:`PushArmEnv`).

``gym.make_vec(id, num_envs=N)`` builds :class:`PushBenchVectorEnv`, which steps all N
environments on Rust threads. :class:`Controller` runs pushbench's procedural controllers on
any observation in gym_pusht's format. :func:`evaluate` runs a batched policy (a LeRobot
pretrained policy, or any callable) the way ``lerobot-eval`` does and reports the paper's
metrics next to LeRobot's.
"""

from __future__ import annotations

from pushbench._pushbench import ACTION_LIMIT_PX, RENDER_AVAILABLE, __version__
from pushbench.arms import PushArmEnv
from pushbench.controller import Controller, controller_names, task_spec
from pushbench.envs import PushAlphabetEnv, PushBenchEnv, PushTEnv
from pushbench.evaluation import BatchPolicy, EvaluationError, evaluate
from pushbench.registration import register_envs
from pushbench.vector import PushAlphabetVectorEnv, PushBenchVectorEnv, PushTVectorEnv

register_envs()

__all__ = [
    "ACTION_LIMIT_PX",
    "BatchPolicy",
    "EvaluationError",
    "RENDER_AVAILABLE",
    "Controller",
    "PushAlphabetEnv",
    "PushAlphabetVectorEnv",
    "PushArmEnv",
    "PushBenchEnv",
    "PushBenchVectorEnv",
    "PushTEnv",
    "PushTVectorEnv",
    "__version__",
    "controller_names",
    "evaluate",
    "register_envs",
    "task_spec",
]
