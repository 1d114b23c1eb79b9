#!/usr/bin/env python3
"""Write a JSON fixture of Pinocchio's outputs for a generic test robot.

The robot (solo12-model/tests/fixtures/generic_robot.urdf) exercises what Solo12 does not:
unaligned revolute axes, rotated joint and inertial origins, a prismatic joint and fixed links
with rotated origins. It is loaded twice, with a fixed base and with a free-flyer root.

Output: solo12-model/tests/fixtures/pinocchio_generic.json (relative to the repo root).

Usage (from the repo root):
    tools/pinocchio/.venv/bin/python tools/pinocchio/make_generic_fixture.py
"""

import json
import os

import numpy as np
import pinocchio as pin

SEED = 20261213
N_STATES = 12

HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
FIXTURES = os.path.join(REPO_ROOT, "solo12-model", "tests", "fixtures")
URDF_PATH = os.path.join(FIXTURES, "generic_robot.urdf")
OUT_PATH = os.path.join(FIXTURES, "pinocchio_generic.json")
FRAMES = ["tip", "slider", "forearm", "root"]


def rows(m):
    return [list(map(float, r)) for r in np.asarray(m)]


def vec(x):
    return list(map(float, np.asarray(x).ravel()))


def sample(model, rng, floating):
    data = model.createData()
    q = pin.randomConfiguration(model)
    if floating:
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
    v = rng.normal(size=model.nv)
    a = rng.normal(size=model.nv)
    tau = rng.normal(size=model.nv)

    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    frames = {}
    for name in FRAMES:
        fid = model.getFrameId(name)
        frames[name] = {
            "translation": vec(data.oMf[fid].translation),
            "rotation": rows(data.oMf[fid].rotation),
            "jacobian_local_world_aligned": rows(
                pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            ),
            "jacobian_local": rows(pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL)),
        }
    com = pin.centerOfMass(model, model.createData(), q)
    jcom = pin.jacobianCenterOfMass(model, model.createData(), q)
    m = pin.crba(model, model.createData(), q)
    m = np.triu(m) + np.triu(m, 1).T
    rnea = pin.rnea(model, model.createData(), q, v, a)
    aba = pin.aba(model, model.createData(), q, v, tau)
    assert np.allclose(pin.rnea(model, model.createData(), q, v, aba), tau, atol=1e-9)
    dc = model.createData()
    pin.ccrba(model, dc, q, v)
    return {
        "q": vec(q),
        "v": vec(v),
        "a": vec(a),
        "tau": vec(tau),
        "frames": frames,
        "com": vec(com),
        "com_jacobian": rows(jcom),
        "mass_matrix": rows(m),
        "rnea": vec(rnea),
        "aba": vec(aba),
        "centroidal_map": rows(dc.Ag),
        "centroidal_momentum": vec(dc.hg.vector),
    }


def robot(floating, rng):
    if floating:
        model = pin.buildModelFromUrdf(URDF_PATH, pin.JointModelFreeFlyer())
    else:
        model = pin.buildModelFromUrdf(URDF_PATH)
    return {
        "nq": model.nq,
        "nv": model.nv,
        "joint_names": list(model.names)[1:],
        "samples": [sample(model, rng, floating) for _ in range(N_STATES)],
    }


def main():
    np.random.seed(SEED)  # pin.randomConfiguration draws from numpy's global generator
    pin.seed(SEED)
    rng = np.random.default_rng(SEED)
    out = {
        "generator": "tools/pinocchio/make_generic_fixture.py",
        "pinocchio_version": pin.__version__,
        "seed": SEED,
        "frames": FRAMES,
        "fixed": robot(False, rng),
        "floating": robot(True, rng),
    }
    with open(OUT_PATH, "w") as f:
        json.dump(out, f)
    print(f"wrote {os.path.relpath(OUT_PATH, REPO_ROOT)}: joints {out['fixed']['joint_names']}")


if __name__ == "__main__":
    main()
