"""gymnasium registration of the pushbench environments."""

from __future__ import annotations

import gymnasium as gym

PUSHT_ID = "pushbench/PushT-v0"
ALPHABET_ID = "pushbench/PushAlphabet-v0"


#: The arms environments' ids: (task, robot) → id.
ARM_IDS = {
    ("push-t", "franka"): "pushbench/PushT-Franka-v0",
    ("push-t", "ur5e"): "pushbench/PushT-UR5e-v0",
    ("alphabet", "franka"): "pushbench/PushAlphabet-Franka-v0",
    ("alphabet", "ur5e"): "pushbench/PushAlphabet-UR5e-v0",
}


def register_envs() -> None:
    """Registers ``pushbench/PushT-v0``, ``pushbench/PushAlphabet-v0`` and the arms
    environments (:data:`ARM_IDS`) (idempotent)."""
    for (task, robot), env_id in ARM_IDS.items():
        if env_id not in gym.registry:
            kwargs = {"robot": robot, "task": task, "obs_type": "state"}
            if task == "alphabet":
                kwargs["letter"] = "A"
            gym.register(
                id=env_id,
                entry_point="pushbench.arms:PushArmEnv",
                max_episode_steps=300 if task == "push-t" else 720,
                kwargs=kwargs,
            )
    if PUSHT_ID not in gym.registry:
        gym.register(
            id=PUSHT_ID,
            entry_point="pushbench.envs:PushTEnv",
            vector_entry_point="pushbench.vector:PushTVectorEnv",
            max_episode_steps=300,
            kwargs={"obs_type": "state"},
        )
    if ALPHABET_ID not in gym.registry:
        gym.register(
            id=ALPHABET_ID,
            entry_point="pushbench.envs:PushAlphabetEnv",
            vector_entry_point="pushbench.vector:PushAlphabetVectorEnv",
            max_episode_steps=720,
            kwargs={"obs_type": "state", "letter": "A", "random_goal": False},
        )
