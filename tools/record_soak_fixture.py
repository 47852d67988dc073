#!/usr/bin/env python3
"""Long-horizon fixture: 20 soaks of 10,000 random in-range actions in gym_pusht 0.1.8.

    python tools/record_soak_fixture.py   # writes fixtures/soaks.json

The actions are numpy.random.default_rng(1000 + seed).uniform(0, 512, size=(10000, 2)),
which the Rust test regenerates with pushbench's numpy-exact generator, so only the final
block positions and escape steps are stored.

Escape (pushbench's definition, docs/environment.md): some vertex of the block's footprint
(its shapes' vertices placed by pymunk's own local_to_world) lies more than 2 px beyond a
wall's inner face (7 px and 504 px), i.e. outside [5, 506]^2. `escaped_at` is the first such
control step (0-based action index), None if never; `cog_escaped_at` is the older, weaker test
on the centre of gravity alone.
"""
import json, numpy as np
from gym_pusht.envs import PushTEnv

LO, HI = 7.0 - 2.0, 504.0 + 2.0


def outside(p):
    return not (LO <= p[0] <= HI and LO <= p[1] <= HI)


env = PushTEnv(obs_type="state")
out = []
for seed in range(20):
    env.reset(seed=seed)
    rng = np.random.default_rng(1000 + seed)
    acts = rng.uniform(0, 512, size=(10000, 2))
    esc = cog = None
    for i, a in enumerate(acts):
        env.step(a)
        if cog is None and outside(env.block.local_to_world(env.block.center_of_gravity)):
            cog = i
        if esc is None and any(
            outside(env.block.local_to_world(v)) for s in env.block.shapes for v in s.get_vertices()
        ):
            esc = i
    fin = list(env.block.position)
    out.append({"seed": seed, "escaped_at": esc, "cog_escaped_at": cog, "final": fin})
    print(seed, esc, cog, fin, flush=True)
note = ("gym_pusht 0.1.8: reset(seed=s), then 10000 actions numpy.random.default_rng(1000+s)"
        ".uniform(0, 512, size=(10000, 2)); final block position, the first step (0-based action"
        " index) with any footprint vertex outside [5, 506]^2 (more than 2 px beyond a wall's inner"
        " face: escaped_at) and with the centre of gravity outside it (cog_escaped_at); None = never."
        " Recorded by tools/record_soak_fixture.py.")
json.dump({"note": note, "soaks": out}, open("fixtures/soaks.json", "w"), indent=0)
