#!/usr/bin/env python3
"""Records MuJoCo Menagerie's forward kinematics of the Franka Panda and the UR5e as a fixture
for crates/pushbench-arms/tests/menagerie.rs.

Usage (in a venv with the PyPI `mujoco` bindings, the version in Cargo.lock's mujoco-rs):
    python tools/record_menagerie_fk.py MENAGERIE_DIR > fixtures/arms/menagerie_fk.json

MENAGERIE_DIR is a checkout of MuJoCo Menagerie (franka_emika_panda/panda.xml and
universal_robots_ur5e/ur5e.xml). Mesh geoms and mesh assets are removed before compiling:
they carry no kinematics (both models state their inertias explicitly), and a checkout
without its large mesh files then still loads. The flange is the Panda's `link8` body and
the UR5e's `attachment_site`, in the model's world frame (the robot's base frame).
"""
import json
import os
import sys

import mujoco
import numpy as np

ROBOTS = {
    "franka": ("franka_emika_panda/panda.xml", "body", "link8",
               ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7"]),
    "ur5e": ("universal_robots_ur5e/ur5e.xml", "site", "attachment_site",
             ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
              "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]),
}
SAMPLES = 200


def load_without_meshes(path):
    spec = mujoco.MjSpec.from_file(path)
    for geom in list(spec.geoms):
        if geom.type == mujoco.mjtGeom.mjGEOM_MESH:
            spec.delete(geom)
    for mesh in list(spec.meshes):
        spec.delete(mesh)
    return spec.compile()


def main():
    root = sys.argv[1]
    out = {"mujoco": mujoco.__version__, "samples_per_robot": SAMPLES, "robots": {}}
    rng = np.random.default_rng(20261217)
    for robot, (rel, kind, name, joints) in ROBOTS.items():
        model = load_without_meshes(os.path.join(root, rel))
        data = mujoco.MjData(model)
        jids = [model.joint(j).id for j in joints]
        adr = [model.jnt_qposadr[j] for j in jids]
        ranges = [model.jnt_range[j] for j in jids]
        rows = []
        for _ in range(SAMPLES):
            q = [float(rng.uniform(lo, hi)) for lo, hi in ranges]
            data.qpos[:] = 0.0
            data.qpos[adr] = q
            mujoco.mj_kinematics(model, data)
            if kind == "body":
                pos, mat = data.body(name).xpos, data.body(name).xmat
            else:
                pos, mat = data.site(name).xpos, data.site(name).xmat
            rows.append({"q": q, "position": [float(v) for v in pos],
                         "rotation": np.asarray(mat).reshape(3, 3).tolist()})
        out["robots"][robot] = {"file": rel, "flange": f"{kind} {name}", "samples": rows}
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
