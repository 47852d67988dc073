"""LeRobot policies on pushbench, prepared and run exactly as ``lerobot-eval`` runs them.

:func:`load` takes a pretrained-policy folder (what ``lerobot-train`` writes to
``outputs/.../checkpoints/NNNNNN/pretrained_model``: ``config.json``, ``model.safetensors``,
``policy_preprocessor.json``, ``policy_postprocessor.json`` and their state files) or a hub
id, and goes through lerobot's own steps in lerobot-eval's order: ``PreTrainedConfig`` from
the folder (``device`` overridden like ``--policy.device``), ``set_seed``, ``make_policy``
against lerobot's Push-T environment config, ``eval()``, the saved pre/post-processor
pipelines (normalisation, device) and the environment processors.

Each step of a batch is lerobot's rollout step: ``preprocess_observation`` (images to float
channel-first in [0, 1], ``agent_pos`` to ``observation.state``), the task text, the
environment and policy preprocessors, ``select_action`` under ``torch.inference_mode`` (which
keeps the action chunk queue of diffusion policy, ACT and VQ-BeT), the postprocessors
(unnormalisation), to numpy; the whole run under ``torch.no_grad()`` (and autocast when the
config asks for AMP), as lerobot-eval does.

The observation the policy gets follows its input features: ``observation.image`` (96 × 96
RGB, gym_pusht's pixels) and ``observation.state`` (the pusher position, px) as LeRobot's
Push-T policies take; ``observation.environment_state`` either gym_pusht's keypoints (16
values, ``environment_state_agent_pos``) or the 5-value state ``[ax, ay, bx, by, θ]`` that
``pushbench demos --env-state`` records.

lerobot (and torch) are imported only here, and only when a policy is loaded: the rest of the
package does not need them. Every failure to load becomes a :class:`PolicyLoadError` that
says what was wrong, not a traceback from deep inside torch.
"""

from __future__ import annotations

import json
import os
import re
from contextlib import ExitStack, nullcontext
from pathlib import Path
from typing import Any, Dict, Optional, Union

import numpy as np

from pushbench.evaluation import BatchPolicy, EvaluationError

#: The files of a pretrained-policy folder that lerobot ≥ 0.4 needs to evaluate it.
REQUIRED_FILES = ("config.json", "model.safetensors", "policy_preprocessor.json",
                  "policy_postprocessor.json")
_HUB_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*/[A-Za-z0-9][A-Za-z0-9._-]*$")


class PolicyLoadError(EvaluationError):
    """A LeRobot policy could not be loaded (missing lerobot, folder, file, or a broken or
    incompatible checkpoint). The message says which and what to do."""


def _first_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return f"{type(e).__name__}: {text[0] if text else ''}".rstrip(": ")


def _import_lerobot():
    try:
        import lerobot  # noqa: F401
        import torch  # noqa: F401
    except ImportError as e:
        raise PolicyLoadError(
            f"LeRobot policies need the lerobot package (and torch) in this Python ({_first_line(e)}); "
            "install them with `pip install -r crates/pushbench-py/requirements-lerobot.txt` "
            "(docs/lerobot.md), or point pushbench at a Python that has them "
            "(PUSHBENCH_PYTHON=/path/to/python)"
        ) from None


def set_seed(seed: int) -> None:
    """lerobot's ``set_seed`` (python, numpy, torch and CUDA generators)."""
    _import_lerobot()
    from lerobot.utils.random_utils import set_seed as lerobot_set_seed

    lerobot_set_seed(seed)


def check_folder(path: Union[str, os.PathLike]) -> Optional[Path]:
    """The local folder of ``path`` after checking it holds a pretrained policy, or ``None``
    when ``path`` is not a local path but looks like a hub id (``owner/name``)."""
    p = Path(path)
    if p.is_dir():
        missing = [f for f in REQUIRED_FILES if not (p / f).is_file()]
        if missing:
            hint = ""
            if (p / "pretrained_model").is_dir():
                hint = f" (did you mean {p / 'pretrained_model'}?)"
            elif (p / "checkpoints").is_dir():
                hint = " (a training output folder: the policy is in checkpoints/NNNNNN/pretrained_model)"
            if "policy_preprocessor.json" in missing and "config.json" not in missing:
                hint += (" (checkpoints from lerobot < 0.4 keep normalisation inside the model: "
                         "convert them with lerobot's migrate_policy_normalization script)")
            raise PolicyLoadError(
                f"{p} is not a LeRobot pretrained-policy folder: missing {', '.join(missing)}{hint}"
            )
        try:
            cfg = json.loads((p / "config.json").read_text())
        except (OSError, ValueError) as e:
            raise PolicyLoadError(f"{p / 'config.json'} is not valid JSON ({_first_line(e)})") from None
        if not isinstance(cfg, dict) or "type" not in cfg:
            raise PolicyLoadError(f"{p / 'config.json'} has no policy \"type\" (diffusion, act, vqbet, ...)")
        return p
    if p.exists():
        raise PolicyLoadError(f"{p} is a file, not a pretrained-policy folder")
    if _HUB_ID.match(str(path)) and not str(path).startswith("."):
        return None
    raise PolicyLoadError(f"no such policy folder: {p}")


def _input_features(cfg) -> Dict[str, Any]:
    return dict(getattr(cfg, "input_features", None) or {})


class LeRobotPolicy:
    """A loaded LeRobot policy with its processors, stepping a batch as lerobot-eval does.

    Build it with :func:`load` (from a folder or hub id) or :meth:`from_policy`; hand
    :meth:`batch_policy` to :func:`pushbench.evaluate`.
    """

    def __init__(self, policy, preprocessor, postprocessor, env_preprocessor=None,
                 env_postprocessor=None, obs: Optional[str] = None, name: Optional[str] = None):
        import torch
        from lerobot.processor import PolicyProcessorPipeline

        self.policy = policy
        self.preprocessor = preprocessor
        self.postprocessor = postprocessor
        self.env_preprocessor = env_preprocessor or PolicyProcessorPipeline(steps=[])
        self.env_postprocessor = env_postprocessor or PolicyProcessorPipeline(steps=[])
        self.config = policy.config
        self.name = name or f"lerobot:{self.config.type}"
        self.task_text = ""
        self._torch = torch
        self.obs_type, self._env_state = _observation_plan(self.config, obs)
        self._context: Optional[ExitStack] = None

    @classmethod
    def from_policy(cls, policy, preprocessor=None, postprocessor=None,
                    obs: Optional[str] = None) -> "LeRobotPolicy":
        """Wraps a ``PreTrainedPolicy`` object. Without processors, they are loaded from the
        folder the policy was loaded from (``config.pretrained_path``)."""
        _import_lerobot()
        if preprocessor is None or postprocessor is None:
            path = getattr(policy.config, "pretrained_path", None)
            if not path:
                raise PolicyLoadError(
                    "this policy was not loaded from a folder: pass its preprocessor and "
                    "postprocessor (lerobot's make_pre_post_processors) to LeRobotPolicy.from_policy"
                )
            preprocessor, postprocessor = _processors(policy.config, path)
        env_pre, env_post = _env_processors(policy.config)
        policy.eval()
        return cls(policy, preprocessor, postprocessor, env_pre, env_post, obs=obs)

    # ------------------------------------------------------------------ the batch contract

    def reset(self) -> None:
        """lerobot's ``policy.reset()`` before a batch (empties the action queues)."""
        self.policy.reset()

    def set_task(self, text: str) -> None:
        """The ``task`` text every observation carries (what a ``pushbench demos`` dataset
        recorded for the task; Push-T and alphabet policies without language ignore it)."""
        self.task_text = text

    def act(self, obs: Any, info: Dict[str, Any]) -> np.ndarray:
        """One rollout step of lerobot-eval for a batch: observation → ``(N, 2)`` actions."""
        from lerobot.envs.utils import preprocess_observation
        from lerobot.utils.constants import ACTION

        torch = self._torch
        if self._context is None:
            self._enter()
        observation = preprocess_observation(self._gym_observation(obs, info))
        n = next(iter(observation.values())).shape[0]
        observation["task"] = [self.task_text] * n
        observation = self.env_preprocessor(observation)
        observation = self.preprocessor(observation)
        with torch.inference_mode():
            action = self.policy.select_action(observation)
        action = self.postprocessor(action)
        action = self.env_postprocessor({ACTION: action})[ACTION]
        return action.to("cpu").numpy()

    def batch_policy(self) -> BatchPolicy:
        """This policy as :func:`pushbench.evaluate` drives it."""
        return BatchPolicy(act=self.act, obs_type=self.obs_type, reset=self.reset,
                           name=self.name, on_task=self.set_task)

    # ------------------------------------------------------------------ internals

    def _enter(self) -> None:
        """lerobot-eval's ``torch.no_grad()`` (+ autocast with AMP) around the whole run."""
        torch = self._torch
        stack = ExitStack()
        stack.enter_context(torch.no_grad())
        if getattr(self.config, "use_amp", False):
            stack.enter_context(torch.autocast(device_type=torch.device(self.config.device).type))
        else:
            stack.enter_context(nullcontext())
        self._context = stack

    def close(self) -> None:
        """Leaves the no-grad context."""
        if self._context is not None:
            self._context.close()
            self._context = None

    def _gym_observation(self, obs: Any, info: Dict[str, Any]) -> Dict[str, np.ndarray]:
        """The gym_pusht-style dict lerobot's ``preprocess_observation`` reads."""
        if self.obs_type == "pixels_agent_pos":
            out = {"pixels": obs["pixels"], "agent_pos": obs["agent_pos"]}
        elif self.obs_type == "environment_state_agent_pos":
            out = {"environment_state": obs["environment_state"], "agent_pos": obs["agent_pos"]}
        else:  # "state": the 5-value state
            out = {"agent_pos": np.ascontiguousarray(obs[:, :2])}
        if self._env_state == "state5":
            if self.obs_type == "state":
                out["environment_state"] = obs
            else:
                pose = info["block_pose"]
                out["environment_state"] = np.concatenate(
                    [info["pos_agent"], pose[:, :2], np.mod(pose[:, 2:3], 2 * np.pi)], axis=1
                )
        return out


def _observation_plan(cfg, obs: Optional[str]):
    """(environment ``obs_type``, environment-state kind) for a policy's input features;
    ``obs`` (``state``/``vision``) is checked against them."""
    feats = _input_features(cfg)
    images = [k for k in feats if k.startswith("observation.image")]
    if len(images) > 1 or (images and images[0] != "observation.image"):
        raise PolicyLoadError(
            f"the policy takes the cameras {images}; pushbench has one camera, observation.image"
        )
    known = {"observation.image", "observation.state", "observation.environment_state"}
    unknown = sorted(set(feats) - known)
    if unknown:
        raise PolicyLoadError(
            f"the policy takes inputs pushbench does not provide: {unknown} (it provides "
            "observation.image, observation.state, observation.environment_state)"
        )
    env_state = None
    if "observation.environment_state" in feats:
        shape = tuple(feats["observation.environment_state"].shape)
        if shape == (5,):
            env_state = "state5"
        elif shape == (16,) and not images:
            env_state = "keypoints"
        else:
            raise PolicyLoadError(
                f"observation.environment_state of shape {shape}: pushbench provides the "
                "5-value state [ax, ay, bx, by, θ] (pushbench demos --env-state) or, without "
                "images, gym_pusht's 16 keypoint coordinates"
            )
    if images:
        kind = "pixels_agent_pos"
    elif env_state == "keypoints":
        kind = "environment_state_agent_pos"
    else:
        kind = "state"
    if obs not in (None, "auto"):
        wanted = {"state": False, "vision": True, "pixels": True}.get(obs)
        if wanted is None:
            raise PolicyLoadError(f"obs {obs!r}: expected state or vision")
        if wanted != bool(images):
            raise PolicyLoadError(
                f"--obs {obs}: this policy takes {'camera images' if images else 'no images'} "
                f"({', '.join(sorted(feats))}); use --obs {'vision' if images else 'state'}"
            )
    return kind, env_state


def _processors(cfg, path):
    from lerobot.policies.factory import make_pre_post_processors

    overrides = {
        "device_processor": {"device": str(cfg.device)},
        "rename_observations_processor": {"rename_map": {}},
    }
    return make_pre_post_processors(policy_cfg=cfg, pretrained_path=str(path),
                                    preprocessor_overrides=overrides)


def _env_config():
    from lerobot.envs.configs import PushtEnv

    return PushtEnv()


def _env_processors(cfg):
    from lerobot.envs.factory import make_env_pre_post_processors

    return make_env_pre_post_processors(env_cfg=_env_config(), policy_cfg=cfg)


def load(path: Union[str, os.PathLike], device: Optional[str] = None,
         torch_seed: Optional[int] = None, obs: Optional[str] = None) -> LeRobotPolicy:
    """Loads a LeRobot policy as lerobot-eval does (``--policy.path=PATH``,
    ``--policy.device=DEVICE``, ``--seed=TORCH_SEED``).

    Raises:
        PolicyLoadError: lerobot missing, no such folder, a folder without the policy files,
            an unreadable config, weights that do not load, inputs pushbench cannot provide.
    """
    folder = check_folder(path)
    where = str(folder) if folder is not None else str(path)
    _import_lerobot()
    import torch
    from lerobot.configs.policies import PreTrainedConfig
    from lerobot.policies.factory import make_policy

    overrides = [f"--device={device}"] if device else []
    try:
        cfg = PreTrainedConfig.from_pretrained(where, cli_overrides=overrides)
    except Exception as e:  # lerobot, draccus, huggingface_hub: each has its own kinds
        if folder is None:
            raise PolicyLoadError(
                f"could not get {where} from the Hugging Face hub ({_first_line(e)}); download "
                "it where the hub is reachable (`hf download ID --local-dir DIR`) and pass the folder"
            ) from None
        raise PolicyLoadError(f"{where}/config.json is not a LeRobot policy config ({_first_line(e)})") from None
    cfg.pretrained_path = Path(where) if folder is not None else where
    _observation_plan(cfg, obs)  # refuse unsupported inputs before building the model

    torch.backends.cudnn.benchmark = True
    torch.backends.cuda.matmul.allow_tf32 = True
    if torch_seed is not None:
        set_seed(torch_seed)
    try:
        policy = make_policy(cfg=cfg, env_cfg=_env_config(), rename_map={})
    except Exception as e:
        raise PolicyLoadError(f"could not load the {cfg.type} weights of {where} ({_first_line(e)})") from None
    policy.eval()
    try:
        preprocessor, postprocessor = _processors(policy.config, cfg.pretrained_path)
        env_pre, env_post = _env_processors(cfg)
    except Exception as e:
        raise PolicyLoadError(f"could not load the processors of {where} ({_first_line(e)})") from None
    return LeRobotPolicy(policy, preprocessor, postprocessor, env_pre, env_post, obs=obs,
                         name=f"lerobot:{path}")
