"""Batched evaluation of a learned policy: LeRobot's rollout, the paper's metrics.

:func:`evaluate` runs a policy that acts on a whole batch of observations at once (as learned
policies infer) over pushbench's vector environment, the way ``lerobot-eval`` runs one over
gym_pusht's ``SyncVectorEnv``:

- episodes go in batches of ``batch_size`` consecutive seeds (batch ``b`` of a run starting
  at seed ``s`` resets env ``i`` with seed ``s + b * batch_size + i``); the last batch is
  filled up with the following seeds, whose episodes are run and dropped, as lerobot does;
- every environment of a batch keeps stepping until all of them have ended (gymnasium's
  ``SAME_STEP`` autoreset starts the next episode of an environment that ended), because the
  policy infers for the whole batch;
- LeRobot's own numbers are computed the way ``lerobot-eval`` computes them (its reward mask
  reaches one step past an episode's end, into the autoreset episode), so ``pc_success``,
  ``avg_sum_reward`` and ``avg_max_reward`` are the ones it would print for the same episodes;
- the paper's metrics come from the simulator: an episode ends where gym_pusht's ends, at
  success or at the step limit, so steps, pushes and final coverage are those of
  ``lerobot-eval`` on gym_pusht (read at that end). A block that left the arena does not end
  the episode here (gym_pusht has no such rule, and the paper's LeRobot baseline was run
  without it); such a failure is reported as ``escaped`` instead of ``timeout``.

The alphabet runs one vector environment per letter, letters in the order given, like
lerobot's tasks of a suite. Everything is deterministic for a deterministic policy.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
from gymnasium.vector import AutoresetMode

from pushbench._common import OBS_TYPES
from pushbench._pushbench import ACTION_LIMIT_PX
from pushbench.vector import PushBenchVectorEnv

TASKS = ("push-t", "alphabet")
DEFAULT_MAX_STEPS = {"push-t": 300, "alphabet": 720}
#: lerobot-eval's default ``--eval.batch_size``.
DEFAULT_BATCH_SIZE = 50
#: What a LeRobot dataset written by ``pushbench demos`` calls each task (its ``task`` text).
PUSHT_TASK_TEXT = "Push the T-shaped block onto the T-shaped target."


def letter_task_text(letter: str) -> str:
    """The ``task`` text of a ``pushbench demos`` alphabet dataset for ``letter``."""
    return f"Push the {letter}-shaped block onto the {letter}-shaped target."


class EvaluationError(ValueError):
    """Bad arguments to :func:`evaluate`, or a policy that broke the batch contract."""


@dataclass
class BatchPolicy:
    """What :func:`evaluate` drives: a policy acting on a batch of observations.

    Attributes:
        act: ``act(obs, info) -> actions``: the batch observation of the vector environment
            (gymnasium's layout for ``obs_type``) and its info dict, to an ``(N, 2)`` array
            of pusher targets, px.
        obs_type: the environment observation it needs (``state``, ``pixels_agent_pos``,
            ``pixels``, ``environment_state_agent_pos``).
        reset: called before every batch of episodes (clears action queues and the like).
        name: what the summary calls it.
        on_task: told the task text (the ``task`` of a ``pushbench demos`` dataset) before
            the batches of each task variant (each letter), for language-conditioned policies.
    """

    act: Callable[[Any, Dict[str, Any]], Any]
    obs_type: str = "state"
    reset: Optional[Callable[[], None]] = None
    name: str = "python"
    on_task: Optional[Callable[[str], None]] = None


@dataclass
class Episode:
    """One evaluated episode: the paper's metrics from the simulator, LeRobot's from its mask.

    ``steps`` counts control steps to the episode's end; ``final_state`` is the state
    observation ``[ax, ay, bx, by, θ mod 2π]`` there (px, rad) and ``goal`` the goal pose
    ``[x px, y px, θ rad]``. ``failure`` is ``None`` on success, else ``timeout``, ``escaped``
    (the block left the arena; the episode still ran to the limit, as on gym_pusht)
    or ``invalid action: ...``. ``sum_reward``, ``max_reward`` and ``lerobot_success`` are
    lerobot-eval's per-episode values. ``states``/``actions`` (the state after the reset and
    after every step, and every action) are kept only for the episodes ``record`` asks for.
    """

    letter: Optional[str]
    seed: int
    success: bool
    steps: int
    pushes: int
    final_coverage: float
    reset_coverage: float
    failure: Optional[str]
    final_state: List[float]
    goal: List[float]
    sum_reward: float
    max_reward: float
    lerobot_success: bool
    wall_ms: float
    act_ms: List[float] = field(default_factory=list)
    states: Optional[List[List[float]]] = None
    actions: Optional[List[List[float]]] = None
    coverages: Optional[List[float]] = None


# ----------------------------------------------------------------------------- arguments


def parse_seeds(seeds: Union[str, int, Sequence[int], range]) -> List[int]:
    """Seeds as ``pushbench eval`` takes them: ``"A..B"`` (both ends included), one seed,
    or any sequence of non-negative integers."""
    if isinstance(seeds, str):
        text = seeds.strip()
        if ".." in text:
            a, b = text.split("..", 1)
            try:
                lo, hi = int(a), int(b)
            except ValueError:
                raise EvaluationError(f"seeds {seeds!r}: expected A..B with integers") from None
            if hi < lo:
                raise EvaluationError(f"seeds {seeds!r}: the range is empty (B < A)")
            out = list(range(lo, hi + 1))
        else:
            try:
                out = [int(text)]
            except ValueError:
                raise EvaluationError(f"seeds {seeds!r}: expected A..B or one seed") from None
    elif isinstance(seeds, (int, np.integer)):
        out = [int(seeds)]
    else:
        out = [int(s) for s in seeds]
    if not out:
        raise EvaluationError("no seeds to evaluate")
    if any(s < 0 or s >= 1 << 64 for s in out):
        raise EvaluationError("seeds must be integers in [0, 2**64)")
    return out


def parse_letters(letters: Union[None, str, Sequence[str]]) -> List[str]:
    """Alphabet letters: ``None`` for A–Z, ``"B,C,G"``, ``"BCG"`` or a list of capitals."""
    if letters is None:
        return [chr(c) for c in range(ord("A"), ord("Z") + 1)]
    items = letters.replace(",", "") if isinstance(letters, str) else "".join(letters)
    out = [c for c in items if not c.isspace()]
    bad = [c for c in out if not ("A" <= c <= "Z")]
    if bad or not out:
        raise EvaluationError(f"letters {letters!r}: Push-Alphabet has the capitals A to Z")
    return out


def batches(seeds: List[int], batch_size: int) -> List[Tuple[List[int], int]]:
    """lerobot-eval's batching: ``(seeds of the batch's environments, how many are kept)``.
    A short last batch is filled up with the seeds that follow its first one."""
    out = []
    for start in range(0, len(seeds), batch_size):
        kept = seeds[start : start + batch_size]
        padded = kept + [kept[0] + i for i in range(len(kept), batch_size)]
        out.append((padded, len(kept)))
    return out


# ----------------------------------------------------------------------------- one batch


def _state_of(info: Dict[str, Any], i: int) -> List[float]:
    """``[ax, ay, bx, by, θ mod 2π]`` from an info dict (gym_pusht's state observation)."""
    a = info["pos_agent"][i]
    b = info["block_pose"][i]
    return [float(a[0]), float(a[1]), float(b[0]), float(b[1]), float(b[2]) % (2 * np.pi)]


def _check_actions(actions: Any, n: int) -> np.ndarray:
    a = np.asarray(actions)
    if a.dtype == object or not np.issubdtype(a.dtype, np.number):
        raise EvaluationError(f"the policy returned {a.dtype} actions, expected numbers")
    if a.shape != (n, 2):
        raise EvaluationError(
            f"the policy returned actions of shape {a.shape}, expected ({n}, 2): one pusher "
            "target [x, y] px per environment of the batch"
        )
    return np.array(a, dtype=np.float64)


def _run_batch(
    policy: BatchPolicy,
    env: PushBenchVectorEnv,
    seeds: List[int],
    kept: int,
    max_steps: int,
    letter: Optional[str],
    record: str,
) -> List[Episode]:
    """One batched rollout (lerobot's ``rollout`` plus the simulator's episode ends)."""
    n = env.num_envs
    t_start = time.perf_counter()
    if policy.reset is not None:
        policy.reset()
    obs, info = env.reset(seed=list(seeds))
    reset_coverage = info["coverage"].copy()
    goal = info["goal_pose"].copy()

    gym_done = np.zeros(n, dtype=bool)  # lerobot's cumulative done (terminated | truncated)
    ended = np.zeros(n, dtype=bool)  # the benchmark episode has ended
    rewards: List[np.ndarray] = []
    successes: List[np.ndarray] = []
    dones: List[np.ndarray] = []
    act_ms: List[float] = []
    end: Dict[str, Any] = {
        "success": np.zeros(n, dtype=bool),
        "steps": np.zeros(n, dtype=np.int64),
        "pushes": np.zeros(n, dtype=np.int64),
        "coverage": reset_coverage.copy(),
        "failure": [None] * n,
        "state": [_state_of(info, i) for i in range(n)],
        "wall_ms": np.zeros(n),
    }
    states = [[_state_of(info, i)] for i in range(n)]
    actions_log: List[List[List[float]]] = [[] for _ in range(n)]
    coverages = [[float(reset_coverage[i])] for i in range(n)]

    def finish(i: int, steps: int, src: Dict[str, Any], success: bool, failure: Optional[str]):
        ended[i] = True
        end["success"][i] = success
        end["steps"][i] = steps
        end["pushes"][i] = int(src["pushes"][i])
        end["coverage"][i] = float(src["coverage"][i])
        end["failure"][i] = failure
        end["state"][i] = _state_of(src, i)
        end["wall_ms"][i] = (time.perf_counter() - t_start) * 1e3

    step = 0
    while not np.all(gym_done) and step < max_steps:
        t0 = time.perf_counter()
        actions = _check_actions(policy.act(obs, info), n)
        act_ms.append((time.perf_counter() - t0) * 1e3)
        bad = ~np.all(np.isfinite(actions), axis=1) | np.any(
            np.abs(actions) > ACTION_LIMIT_PX, axis=1
        )
        for i in np.flatnonzero(bad):
            if not ended[i]:
                finish(i, step, info, False, f"invalid action: {actions[i].tolist()}")
            actions[i] = info["pos_agent"][i]  # keep the batch going: hold the pusher
        obs, reward, terminated, truncated, info = env.step(actions)
        stopped = terminated | truncated
        final = info.get("final_info")
        # What each environment looked like when this step ended it (before the autoreset).
        at_end = {
            k: (np.where(stopped[:, None] if info[k].ndim == 2 else stopped, final[k], info[k])
                if final is not None else info[k])
            for k in ("pos_agent", "block_pose", "coverage", "pushes", "escaped", "is_success")
        }
        success_now = at_end["is_success"] & stopped
        for i in range(n):
            if ended[i]:
                continue
            actions_log[i].append([float(actions[i, 0]), float(actions[i, 1])])
            states[i].append(_state_of(at_end, i))
            coverages[i].append(float(at_end["coverage"][i]))
            if terminated[i]:
                finish(i, step + 1, at_end, True, None)
            elif truncated[i] or step + 1 == max_steps:
                # `escaped` stays set once the block has left the arena: it names the failure.
                why = "escaped" if at_end["escaped"][i] else "timeout"
                finish(i, step + 1, at_end, False, why)
        gym_done = stopped | gym_done
        if step + 1 == max_steps:
            gym_done = np.ones_like(gym_done)
        rewards.append(np.asarray(reward, dtype=np.float64))
        successes.append(success_now)
        dones.append(gym_done.copy())
        step += 1

    # lerobot-eval's per-episode numbers: its mask keeps steps up to one past the first done.
    reward_seq = np.stack(rewards, axis=1)
    success_seq = np.stack(successes, axis=1)
    done_seq = np.stack(dones, axis=1)
    done_index = np.argmax(done_seq, axis=1)
    mask = np.arange(reward_seq.shape[1])[None, :] <= (done_index + 1)[:, None]
    sum_reward = (reward_seq * mask).sum(axis=1)
    max_reward = (reward_seq * mask).max(axis=1)
    lerobot_success = (success_seq & mask).any(axis=1)

    out = []
    for i in range(kept):
        keep = record == "all" or (record == "failures" and not end["success"][i])
        out.append(
            Episode(
                letter=letter,
                seed=int(seeds[i]),
                success=bool(end["success"][i]),
                steps=int(end["steps"][i]),
                pushes=int(end["pushes"][i]),
                final_coverage=float(end["coverage"][i]),
                reset_coverage=float(reset_coverage[i]),
                failure=end["failure"][i],
                final_state=end["state"][i],
                goal=[float(g) for g in goal[i]],
                sum_reward=float(sum_reward[i]),
                max_reward=float(max_reward[i]),
                lerobot_success=bool(lerobot_success[i]),
                wall_ms=float(end["wall_ms"][i]),
                act_ms=act_ms[: int(end["steps"][i])],
                states=states[i] if keep else None,
                actions=actions_log[i] if keep else None,
                coverages=coverages[i] if keep else None,
            )
        )
    return out


# ----------------------------------------------------------------------------- metrics


def _mean(values: List[float]) -> Optional[float]:
    """The mean in the given order (as the Rust harness sums), ``None`` when empty."""
    if not values:
        return None
    total = 0.0
    for v in values:
        total += v
    return total / len(values)


def metrics(episodes: List[Episode]) -> Dict[str, Any]:
    """The paper's metrics (DESIGN.md, one definition everywhere): success rate; mean steps
    and pushes over successful episodes; mean steps and mean final coverage over all."""
    ok = [e for e in episodes if e.success]
    return {
        "episodes": len(episodes),
        "successes": len(ok),
        "success_rate": len(ok) / len(episodes) if episodes else None,
        "mean_steps": _mean([float(e.steps) for e in ok]),
        "mean_steps_all": _mean([float(e.steps) for e in episodes]),
        "mean_pushes": _mean([float(e.pushes) for e in ok]),
        "mean_coverage": _mean([e.final_coverage for e in episodes]),
    }


def _nanmean(values: List[float]) -> float:
    return float(np.nanmean(np.array(values, dtype=float))) if values else float("nan")


def eval_info(episodes: List[Episode], task: str, eval_s: float) -> Dict[str, Any]:
    """lerobot-eval's ``eval_info.json`` for these episodes: ``per_task`` (one entry per
    letter for the alphabet, ``pusht`` for Push-T), ``per_group``, ``overall`` with
    ``pc_success``, ``avg_sum_reward``, ``avg_max_reward``; plus ``per_episode`` (lerobot's
    per-episode records: ``episode_ix``, ``sum_reward``, ``max_reward``, ``success``, ``seed``)."""
    group = "pusht" if task == "push-t" else "alphabet"
    tasks: Dict[Optional[str], List[Episode]] = {}
    for e in episodes:
        tasks.setdefault(e.letter, []).append(e)

    def agg(es: List[Episode]) -> Dict[str, Any]:
        return {
            "avg_sum_reward": _nanmean([e.sum_reward for e in es]),
            "avg_max_reward": _nanmean([e.max_reward for e in es]),
            "pc_success": _nanmean([float(e.lerobot_success) for e in es]) * 100,
            "n_episodes": len(es),
            "video_paths": [],
        }

    per_task = []
    for task_id, (letter, es) in enumerate(tasks.items()):
        entry = {
            "task_group": group,
            "task_id": task_id,
            "metrics": {
                "sum_rewards": [e.sum_reward for e in es],
                "max_rewards": [e.max_reward for e in es],
                "successes": [e.lerobot_success for e in es],
                "video_paths": [],
            },
        }
        if letter is not None:
            entry["letter"] = letter
        per_task.append(entry)
    overall = agg(episodes)
    overall["eval_s"] = eval_s
    overall["eval_ep_s"] = eval_s / max(1, len(episodes))
    return {
        "per_task": per_task,
        "per_group": {group: agg(episodes)},
        "overall": overall,
        "per_episode": [
            {
                "episode_ix": i,
                "sum_reward": e.sum_reward,
                "max_reward": e.max_reward,
                "success": e.lerobot_success,
                "seed": e.seed,
                **({"letter": e.letter} if e.letter is not None else {}),
            }
            for i, e in enumerate(episodes)
        ],
    }


def _percentile(values: List[float], q: float) -> Optional[float]:
    """Nearest-rank quantile (the Rust harness's definition)."""
    if not values:
        return None
    v = sorted(values)
    rank = math.ceil(min(max(q, 0.0), 1.0) * len(v))
    return v[min(max(rank, 1), len(v)) - 1]


def _failure_counts(episodes: List[Episode]) -> Dict[str, int]:
    counts: Dict[str, int] = {}
    for e in episodes:
        if e.failure is not None:
            kind = e.failure.split(":")[0].strip()
            counts[kind] = counts.get(kind, 0) + 1
    return dict(sorted(counts.items()))


# ----------------------------------------------------------------------------- evaluate


def as_batch_policy(policy: Any, obs_type: Optional[str] = None, device: Optional[str] = None,
                    torch_seed: Optional[int] = None) -> BatchPolicy:
    """A :class:`BatchPolicy` from what :func:`evaluate` accepts: a ``BatchPolicy``; a
    LeRobot pretrained-policy folder or hub id (``str``/``PathLike``, loaded as lerobot-eval
    loads it, after seeding with ``torch_seed``); a LeRobot ``PreTrainedPolicy`` object; or a
    plain callable ``fn(obs, info) -> (N, 2) actions`` (with ``obs_type``, default
    ``state``; a ``reset()`` attribute is called before every batch)."""
    if isinstance(policy, BatchPolicy):
        return policy
    if isinstance(policy, (str, os.PathLike)):
        from pushbench import lerobot_policy

        return lerobot_policy.load(policy, device=device, torch_seed=torch_seed,
                                   obs=obs_type).batch_policy()
    if _is_lerobot_policy(policy):
        from pushbench import lerobot_policy

        return lerobot_policy.LeRobotPolicy.from_policy(policy, obs=obs_type).batch_policy()
    if callable(policy):
        t = obs_type or "state"
        if t not in OBS_TYPES:
            raise EvaluationError(f"obs_type {t!r}: expected one of {', '.join(OBS_TYPES)}")
        reset = getattr(policy, "reset", None)
        return BatchPolicy(act=policy, obs_type=t, reset=reset if callable(reset) else None,
                           name=getattr(policy, "__name__", type(policy).__name__))
    raise EvaluationError(
        f"cannot evaluate a {type(policy).__name__}: pass a LeRobot policy folder or hub id, a "
        "LeRobot PreTrainedPolicy, a pushbench.evaluation.BatchPolicy or a callable "
        "fn(obs, info) -> (N, 2) actions"
    )


def _is_lerobot_policy(obj: Any) -> bool:
    for cls in type(obj).__mro__:
        if cls.__name__ == "PreTrainedPolicy" and cls.__module__.startswith("lerobot."):
            return True
    return False


def evaluate(
    policy: Any,
    task: str = "push-t",
    seeds: Union[None, str, int, Sequence[int]] = None,
    letters: Union[None, str, Sequence[str]] = None,
    batch_size: Optional[int] = None,
    max_steps: Optional[int] = None,
    random_goal: bool = False,
    camera_size: int = 96,
    obs_type: Optional[str] = None,
    device: Optional[str] = None,
    torch_seed: Optional[int] = None,
    record: str = "none",
    out: Union[None, str, os.PathLike] = None,
    num_threads: Optional[int] = None,
    progress: Optional[Callable[[str], None]] = None,
) -> Dict[str, Any]:
    """Evaluates a batched policy on pushbench and returns the summary.

    Args:
        policy: a LeRobot pretrained-policy folder or hub id, a LeRobot ``PreTrainedPolicy``,
            a :class:`BatchPolicy`, or a callable ``fn(obs, info) -> (N, 2)`` (see
            :func:`as_batch_policy`).
        task: ``push-t`` or ``alphabet``.
        seeds: ``"A..B"``, one seed or a list [default: ``0..199`` for Push-T, ``0..24`` per
            letter]. lerobot-eval's ``--seed=S --eval.n_episodes=N`` is ``seeds="S..S+N-1"``.
        letters: alphabet letters [default: A–Z].
        batch_size: environments per batch (lerobot's ``--eval.batch_size``) [default:
            ``min(50, len(seeds))``]. Results of a stochastic policy depend on it, as in lerobot.
        max_steps: step limit per episode [default 300 Push-T, 720 alphabet]
            (lerobot's ``--env.episode_length``).
        random_goal: draw each episode's goal from its seed.
        camera_size: pixel observation side, px (96 is gym_pusht's).
        obs_type: for a LeRobot policy ``"state"``/``"vision"`` check what it takes
            (default: whatever its input features say); for a callable, the environment's
            ``obs_type``.
        device: torch device of a LeRobot policy loaded here [default: its config's].
        torch_seed: seeds python/numpy/torch (lerobot's ``set_seed``) before a policy is
            loaded here, or before the first batch otherwise; ``None`` means the first seed,
            as lerobot-eval does with ``--seed``; a negative value leaves the RNGs alone.
        record: ``none``, ``failures`` or ``all``: which episodes keep their trajectory
            (``states``, ``actions``, ``coverages``) in ``summary["episodes"]``.
        out: a folder to write ``summary.json`` and lerobot's ``eval_info.json`` into.
        num_threads: vector-environment worker threads.
        progress: called with one line per finished batch.

    Returns:
        The summary: the paper's metrics (``episodes``, ``success_rate``, ``mean_steps``,
        ``mean_steps_all``, ``mean_pushes``, ``mean_coverage``, ``by_letter``), ``successes``,
        ``failures``, ``config``, timings, ``lerobot`` (the ``eval_info`` object) and
        ``episode_results`` (one dict per episode, see :class:`Episode`).
    """
    if task not in TASKS:
        raise EvaluationError(f"task {task!r}: expected push-t or alphabet")
    if record not in ("none", "failures", "all"):
        raise EvaluationError(f"record {record!r}: expected none, failures or all")
    seed_list = parse_seeds(seeds if seeds is not None else ("0..199" if task == "push-t" else "0..24"))
    letter_list: List[Optional[str]] = [None] if task == "push-t" else list(parse_letters(letters))
    if task == "push-t" and letters is not None:
        raise EvaluationError("letters only apply to task='alphabet'")
    bs = int(batch_size) if batch_size is not None else min(DEFAULT_BATCH_SIZE, len(seed_list))
    if bs < 1:
        raise EvaluationError("batch_size must be at least 1")
    steps_limit = int(max_steps) if max_steps is not None else DEFAULT_MAX_STEPS[task]
    if steps_limit < 1:
        raise EvaluationError("max_steps must be at least 1")
    seed0 = seed_list[0] if torch_seed is None else int(torch_seed)

    if isinstance(policy, (str, os.PathLike)) or _is_lerobot_policy(policy):
        bp = as_batch_policy(policy, obs_type=obs_type, device=device,
                             torch_seed=seed0 if seed0 >= 0 else None)
        if _is_lerobot_policy(policy) and seed0 >= 0:
            from pushbench import lerobot_policy

            lerobot_policy.set_seed(seed0)
    else:
        bp = as_batch_policy(policy, obs_type=obs_type)
        if seed0 >= 0:
            _seed_python_rngs(seed0)

    t0 = time.perf_counter()
    episodes: List[Episode] = []
    for letter in letter_list:
        env = PushBenchVectorEnv(
            bs,
            task=task,
            letter=letter,
            obs_type=bp.obs_type,
            render_mode=None,
            random_goal=random_goal,
            max_episode_steps=steps_limit,
            observation_width=camera_size,
            observation_height=camera_size,
            num_threads=num_threads,
            autoreset_mode=AutoresetMode.SAME_STEP,
        )
        if bp.on_task is not None:
            bp.on_task(PUSHT_TASK_TEXT if letter is None else letter_task_text(letter))
        for padded, kept in batches(seed_list, bs):
            done = _run_batch(bp, env, padded, kept, steps_limit, letter, record)
            episodes.extend(done)
            if progress is not None:
                m = metrics(done)
                where = f"letter {letter} " if letter else ""
                progress(
                    f"{where}seeds {padded[0]}..{padded[kept - 1]}: "
                    f"{m['successes']}/{m['episodes']} successes"
                )
        env.close()
    wall_s = time.perf_counter() - t0
    summary = build_summary(episodes, task, seed_list, letter_list, bp.name, bp.obs_type,
                            camera_size, random_goal, steps_limit, bs, wall_s)
    if out is not None:
        write_outputs(out, summary)
    return summary


def _seed_python_rngs(seed: int) -> None:
    """lerobot's ``set_seed`` without torch: python's and numpy's global generators (and
    torch's when it is already imported)."""
    import random
    import sys

    random.seed(seed)
    np.random.seed(seed % (1 << 32))
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.manual_seed(seed)


def build_summary(episodes: List[Episode], task: str, seeds: List[int],
                  letters: List[Optional[str]], name: str, obs_type: str, camera_size: int,
                  random_goal: bool, max_steps: int, batch_size: int,
                  wall_s: float) -> Dict[str, Any]:
    """The summary object: ``pushbench eval``'s keys first, then ``lerobot`` (eval_info) and
    ``episode_results``."""
    m = metrics(episodes)
    by_letter = {}
    if task == "alphabet":
        for letter in sorted({e.letter for e in episodes}):
            by_letter[letter] = metrics([e for e in episodes if e.letter == letter])
    sim_steps = sum(e.steps for e in episodes)
    act = [a for e in episodes for a in e.act_ms]
    contiguous = seeds == list(range(seeds[0], seeds[0] + len(seeds)))
    return {
        "episodes": m["episodes"],
        "success_rate": m["success_rate"],
        "mean_steps": m["mean_steps"],
        "mean_steps_all": m["mean_steps_all"],
        "mean_pushes": m["mean_pushes"],
        "mean_coverage": m["mean_coverage"],
        "by_letter": by_letter,
        "successes": m["successes"],
        "failures": _failure_counts(episodes),
        "config": {
            "task": task,
            "letters": [l for l in letters if l is not None],
            "seeds": f"{seeds[0]}..{seeds[-1]}" if contiguous else ",".join(map(str, seeds)),
            "controller": name,
            "obs": "vision" if "pixels" in obs_type else "state",
            "visibility": "full",
            "camera_size_px": camera_size,
            "random_goal": random_goal,
            "max_steps": max_steps,
            "batch_size": batch_size,
        },
        "wall_s": wall_s,
        "sim_steps": sim_steps,
        "sim_steps_per_s": sim_steps / wall_s if wall_s > 0 else 0.0,
        "act_ms_p50": _percentile(act, 0.5),
        "act_ms_p99": _percentile(act, 0.99),
        "lerobot": eval_info(episodes, task, wall_s),
        "episode_results": [asdict(e) for e in episodes],
    }


def write_outputs(out: Union[str, os.PathLike], summary: Dict[str, Any]) -> None:
    """Writes ``summary.json`` (without the per-episode list) and ``eval_info.json`` into
    ``out`` (created if needed), each through a temporary file and a rename."""
    os.makedirs(out, exist_ok=True)
    short = {k: v for k, v in summary.items() if k not in ("lerobot", "episode_results")}
    _write_json(os.path.join(out, "summary.json"), short)
    _write_json(os.path.join(out, "eval_info.json"), summary["lerobot"])


def _write_json(path: str, obj: Any) -> None:
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)
