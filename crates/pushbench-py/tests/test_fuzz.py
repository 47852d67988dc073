"""Fuzzing the Python constructors with malformed specs and arguments (issue 15).

Thousands of seeded mutations of valid task specs (NaN, inf, 0, negative and huge numbers,
wrong types, missing fields, degenerate polygons, truncated JSON, random bytes) go through
``pushbench.Controller(name, spec)``, ``Controller.reset(spec)`` and ``act``, and malformed
arguments through the environment constructors. Nothing may abort the interpreter
(Chipmunk's debug build used to, exit 134, e.g. ``Controller("mpc", spec)`` with ``dt = 0``)
or panic: every case is a Python exception or a valid result.
"""

from __future__ import annotations

import copy
import json
import math
import random

import numpy as np
import pytest

import pushbench

# What a Rust error may arrive as (a panic would be pyo3's PanicException, a BaseException).
ERRORS = (ValueError, RuntimeError, TypeError, OverflowError)

HOSTILE = [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, -1e308, 1e308, 5e-324, 1e-320,
           2**64, -(2**63) - 1, 10**30, "7", True, None, [], {}, [1, 2]]

STATE = np.array([100.0, 120.0, 250.0, 300.0, 0.5])


def mutations(seed: int, n: int):
    """`n` mutated specs (dicts or JSON text), seeded."""
    rng = random.Random(seed)
    bases = [pushbench.task_spec(), pushbench.task_spec("alphabet", "B"),
             pushbench.task_spec("alphabet", "Q", visibility="shape")]
    for _ in range(n):
        spec = copy.deepcopy(rng.choice(bases))
        for _ in range(rng.randint(1, 3)):
            paths = []

            def walk(v, p):
                paths.append(p)
                if isinstance(v, dict):
                    for k, c in v.items():
                        walk(c, p + [k])
                elif isinstance(v, list):
                    for i, c in enumerate(v):
                        walk(c, p + [i])

            walk(spec, [])
            path = rng.choice(paths[1:])
            parent = spec
            for k in path[:-1]:
                parent = parent[k]
            kind = rng.randrange(8)
            if kind <= 3:
                parent[path[-1]] = rng.choice(HOSTILE)
            elif kind == 4:
                parent[path[-1]] = "a string"
            elif kind == 5 and isinstance(spec.get("shape"), dict) and spec["shape"].get("pieces"):
                pieces = spec["shape"]["pieces"]
                pieces[rng.randrange(len(pieces))] = rng.choice([
                    [[1, 1], [1, 1], [1, 1]], [[0, 0], [10, 0], [20, 0]], [[0, 0], [10, 0]],
                    [[0, 0], [10, 10], [10, 0], [0, 10]], []])
            elif kind == 6 and isinstance(parent, dict):
                del parent[path[-1]]
            else:
                spec["unknown_field"] = 1
        form = rng.randrange(10)
        if form == 0:
            text = json.dumps(spec)
            yield text[: rng.randrange(len(text))]
        elif form == 1:
            yield bytes(rng.randrange(256) for _ in range(rng.randrange(80))).decode("latin-1")
        else:
            yield spec


def drive(ctl):
    """One action, which must be finite if there is one."""
    try:
        a = ctl.act(STATE)
    except ERRORS:
        return False
    assert np.all(np.isfinite(a))
    return True


@pytest.mark.parametrize("name, seed, n", [("hold", 1, 2000), ("mpc", 2, 400), ("dubins", 3, 400), ("contact", 4, 400)])
def test_malformed_specs_never_kill_the_interpreter(name, seed, n):
    accepted = refused = 0
    good = pushbench.task_spec()
    reused = pushbench.Controller(name, good)
    for spec in mutations(seed, n):
        try:
            ctl = pushbench.Controller(name, spec)
        except ERRORS:
            refused += 1
        else:
            accepted += 1
            drive(ctl)
        # The same spec through reset of a live controller: a refusal leaves no episode.
        try:
            reused.reset(spec)
        except ERRORS:
            with pytest.raises(RuntimeError, match="no episode"):
                reused.act(STATE)
            reused.reset(good)
        else:
            drive(reused)
    assert accepted > 0 and refused > n // 4, (accepted, refused)


def test_mpc_with_zero_dt_is_an_error_not_an_abort():
    # Issue 15: this killed the interpreter (exit 134).
    spec = pushbench.task_spec()
    spec["dt"] = 0.0
    with pytest.raises(ValueError, match="invalid task spec: dt"):
        pushbench.Controller("mpc", spec)
    spec = pushbench.task_spec()
    spec["pd_gains"] = [1e308, 1e308]
    with pytest.raises(ValueError, match="invalid task spec: pd_gains"):
        pushbench.Controller("mpc", spec)


def test_a_failed_reset_clears_the_episode():
    for name in ["mpc", "contact", "dubins", "hold", "random"]:
        ctl = pushbench.Controller(name)
        drive(ctl)
        bad = pushbench.task_spec()
        bad["mass"] = -1.0
        with pytest.raises(ValueError, match="invalid task spec: mass"):
            ctl.reset(bad)
        with pytest.raises(RuntimeError, match="no episode"):
            ctl.act(STATE)
        ctl.reset()  # the previous, valid spec
        assert drive(ctl)


def test_task_spec_validates_its_arguments():
    for goal in ([math.nan, 0, 0], [0, math.inf, 0], [1e300, 0, 0]):
        with pytest.raises(ValueError, match="invalid task spec: goal"):
            pushbench.task_spec(goal=goal)
    with pytest.raises(ValueError, match="max_steps"):
        pushbench.task_spec(max_steps=0)


def test_malformed_env_arguments_are_errors():
    rng = random.Random(5)
    values = HOSTILE + ["push-t", "alphabet", "A", "b", "", "state", "pixels", "rgb_array", 96, 0, -5, 97]
    names = ["task", "letter", "obs_type", "render_mode", "random_goal", "observation_width",
             "observation_height", "visualization_width", "visualization_height"]
    made = failed = 0
    for _ in range(1000):
        kwargs = {k: rng.choice(values) for k in rng.sample(names, rng.randint(1, 4))}
        try:
            env = pushbench.envs.PushBenchEnv(**kwargs)
        except ERRORS:
            failed += 1
            continue
        made += 1
        obs, info = env.reset(seed=rng.randrange(1000))
        env.step(env.action_space.sample())
    assert made > 0 and failed > 0, (made, failed)
