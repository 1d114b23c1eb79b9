#!/usr/bin/env python3
"""Write a JSON fixture of Pinocchio's outputs for the Solo12 quadruped.

The model is built from the vendored URDF (solo12-model/robots/solo12/solo12.urdf)
with a free-flyer root joint. For a seeded set of states (q, v, a, tau) it records
kinematics, Jacobians, centre of mass, mass matrix, inverse/forward dynamics,
centroidal quantities, energies and configuration-space operations.

Output: solo12-model/tests/fixtures/pinocchio_solo12.json (relative to the repo root).

Usage (from the repo root):
    tools/pinocchio/.venv/bin/python tools/pinocchio/make_fixture.py
"""

import json
import math
import os
import sys

import numpy as np
import pinocchio as pin

SEED = 20240612
N_RANDOM = 24
INTEGRATE_DT = 0.1

HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
URDF_PATH = os.path.join(REPO_ROOT, "solo12-model", "robots", "solo12", "solo12.urdf")
OUT_PATH = os.path.join(
    REPO_ROOT, "solo12-model", "tests", "fixtures", "pinocchio_solo12.json"
)
GENERATOR = "tools/pinocchio/make_fixture.py"

LEGS = ["FL", "FR", "HL", "HR"]
JOINTS_PER_LEG = ["HAA", "HFE", "KFE"]
EXPECTED_JOINTS = ["root_joint"] + [f"{l}_{j}" for l in LEGS for j in JOINTS_PER_LEG]
FEET = [f"{l}_FOOT" for l in LEGS]

# Ranges of the real robot (the URDF's limits are a loose +-10 rad).
JOINT_RANGE = {"HAA": 0.9, "HFE": 1.45, "KFE": 2.8}

# SRDF "standing" pose: base (x, y, z, qx, qy, qz, qw) then FL, FR, HL, HR.
STANDING_Q = np.array(
    [0.0, 0.0, 0.235, 0.0, 0.0, 0.0, 1.0]
    + [0.1, 0.8, -1.6]
    + [-0.1, 0.8, -1.6]
    + [0.1, -0.8, 1.6]
    + [-0.1, -0.8, 1.6]
)

TOL_SYM = 1e-12
TOL_M_RNEA = 1e-10
TOL_ABA = 1e-9


def build_model():
    return pin.buildModelFromUrdf(URDF_PATH, pin.JointModelFreeFlyer())


def check_against_example_robot_data(model):
    """Compare with example-robot-data's solo12; frames' count may differ (warning)."""
    import example_robot_data as erd

    ref = erd.load("solo12").model
    assert ref.nq == model.nq, (ref.nq, model.nq)
    assert ref.nv == model.nv, (ref.nv, model.nv)
    assert list(ref.names) == list(model.names), (list(ref.names), list(model.names))
    m_ref = pin.computeTotalMass(ref)
    m = pin.computeTotalMass(model)
    assert abs(m_ref - m) <= 1e-12, (m_ref, m)
    if ref.nframes != model.nframes:
        print(
            f"WARNING: frame count differs: example-robot-data {ref.nframes}, "
            f"vendored {model.nframes}",
            file=sys.stderr,
        )


def check_joint_order(model):
    names = list(model.names)[1:]  # drop "universe"
    assert names == EXPECTED_JOINTS, names
    for k, name in enumerate(EXPECTED_JOINTS[1:]):
        jid = model.getJointId(name)
        assert model.joints[jid].nq == 1 and model.joints[jid].nv == 1
        assert model.joints[jid].idx_q == 7 + k, (name, model.joints[jid].idx_q)
        assert model.joints[jid].idx_v == 6 + k, (name, model.joints[jid].idx_v)
    return names


def random_unit_quaternion(rng):
    """Uniform on S^3 (normalized 4-D Gaussian), returned as (x, y, z, w)."""
    while True:
        g = rng.standard_normal(4)
        n = np.linalg.norm(g)
        if n > 1e-6:
            return g / n


def random_q(rng):
    pos = np.array(
        [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(0.0, 0.5)]
    )
    quat = random_unit_quaternion(rng)
    joints = []
    for _leg in LEGS:
        for j in JOINTS_PER_LEG:
            r = JOINT_RANGE[j]
            joints.append(rng.uniform(-r, r))
    return np.concatenate([pos, quat, np.array(joints)])


def mat(m):
    return np.asarray(m, dtype=float).tolist()


def vec(v):
    return np.asarray(v, dtype=float).reshape(-1).tolist()


def compute_sample(model, foot_ids, label, q, v, a, tau):
    nv = model.nv
    out = {"label": label, "q": vec(q), "v": vec(v), "a": vec(a), "tau": vec(tau)}

    # Every algorithm group gets a fresh Data: Pinocchio 4.0.0's
    # computeCentroidalMapTimeVariation returns a wrong dAg (angular rows) when the
    # Data was last used by computeCentroidalMomentumTimeVariation at another state.

    # Kinematics and foot placements.
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    placements = {}
    for name, fid in zip(FEET, foot_ids):
        oMf = data.oMf[fid]
        placements[name] = {"translation": vec(oMf.translation), "rotation": mat(oMf.rotation)}
    out["foot_placements"] = placements

    # Foot Jacobians (linear rows 0..2, angular rows 3..5).
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    frames = {
        "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
        "local": pin.ReferenceFrame.LOCAL,
        "world": pin.ReferenceFrame.WORLD,
    }
    jacs = {}
    for name, fid in zip(FEET, foot_ids):
        per = {}
        for key, rf in frames.items():
            J = pin.getFrameJacobian(model, data, fid, rf)
            J2 = pin.computeFrameJacobian(model, pin.Data(model), q, fid, rf)
            assert np.allclose(J, J2, atol=1e-12, rtol=0), (name, key)
            per[key] = mat(J)
        jacs[name] = per
    out["foot_jacobians"] = jacs
    # Cross-check: LOCAL_WORLD_ALIGNED J @ v equals the frame's spatial velocity.
    pin.forwardKinematics(model, data, q, v)
    for name, fid in zip(FEET, foot_ids):
        vel = pin.getFrameVelocity(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        Jv = np.asarray(jacs[name]["local_world_aligned"]) @ v
        assert np.allclose(Jv, vel.vector, atol=1e-10, rtol=0), name

    # Centre of mass and its Jacobian.
    data = model.createData()
    com = pin.centerOfMass(model, data, q)
    Jcom = pin.jacobianCenterOfMass(model, data, q)
    out["com"] = vec(com)
    out["com_jacobian"] = mat(Jcom)

    # Mass matrix: symmetrize from the upper triangle, check against RNEA columns.
    data = model.createData()
    M_raw = np.array(pin.crba(model, data, q))
    M = np.triu(M_raw) + np.triu(M_raw, 1).T
    assert np.abs(M - M.T).max() <= TOL_SYM
    zero = np.zeros(nv)
    b0 = pin.rnea(model, data, q, zero, zero).copy()
    M_rnea = np.empty((nv, nv))
    for i in range(nv):
        e = np.zeros(nv)
        e[i] = 1.0
        M_rnea[:, i] = pin.rnea(model, data, q, zero, e) - b0
    assert np.abs(M - M_rnea).max() <= TOL_M_RNEA, np.abs(M - M_rnea).max()
    out["mass_matrix"] = mat(M)

    # Inverse dynamics, bias terms and gravity.
    out["rnea"] = vec(pin.rnea(model, data, q, v, a))
    nle = pin.nonLinearEffects(model, data, q, v).copy()
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    out["nonlinear_effects"] = vec(nle)
    out["gravity_torques"] = vec(g)
    assert np.allclose(M @ a + nle, out["rnea"], atol=1e-9, rtol=0)

    # Centroidal quantities (linear first, angular second; axes of the world frame,
    # moments about the CoM).
    data = model.createData()
    Ag = np.array(pin.ccrba(model, data, q, v))
    hg = data.hg.vector.copy()
    out["centroidal_map"] = mat(Ag)
    out["centroidal_momentum"] = vec(hg)
    assert np.allclose(Ag @ v, hg, atol=1e-12, rtol=0)
    assert np.allclose(hg[:3], pin.computeTotalMass(model) * (Jcom @ v), atol=1e-12, rtol=0)
    data = model.createData()
    pin.computeCentroidalMapTimeVariation(model, data, q, v)
    dAg = np.array(data.dAg)
    assert np.allclose(np.array(data.Ag), Ag, atol=1e-12, rtol=0)
    dAgv = dAg @ v
    out["centroidal_map_time_variation_times_v"] = vec(dAgv)
    data = model.createData()
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    dhg = data.dhg.vector.copy()
    out["centroidal_momentum_time_variation"] = vec(dhg)
    assert np.allclose(Ag @ a + dAgv, dhg, atol=1e-10, rtol=0), (label, Ag @ a + dAgv - dhg)

    # Forward dynamics.
    data = model.createData()
    ddq = pin.aba(model, data, q, v, tau).copy()
    assert np.abs(pin.rnea(model, data, q, v, ddq) - tau).max() <= TOL_ABA
    out["aba"] = vec(ddq)

    # Energies.
    data = model.createData()
    out["kinetic_energy"] = float(pin.computeKineticEnergy(model, data, q, v))
    out["potential_energy"] = float(pin.computePotentialEnergy(model, data, q))
    assert math.isclose(out["kinetic_energy"], 0.5 * v @ M @ v, rel_tol=1e-10, abs_tol=1e-12)

    # Configuration-space operations.
    dv = INTEGRATE_DT * v
    q_next = pin.integrate(model, q, dv)
    diff = pin.difference(model, q, q_next)
    assert np.allclose(diff, dv, atol=1e-9, rtol=0)
    out["integrate_v"] = vec(dv)
    out["integrate_result"] = vec(q_next)
    out["difference"] = vec(diff)
    return out


def fmt(obj, indent=0):
    """JSON with each flat numeric list on one line; floats at full precision."""
    pad = " " * indent
    if isinstance(obj, dict):
        items = [
            f'{pad} {json.dumps(k)}: {fmt(v, indent + 1).lstrip()}' for k, v in obj.items()
        ]
        return pad + "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, list) and obj and all(isinstance(x, (list, dict)) for x in obj):
        if all(isinstance(x, list) for x in obj) and all(
            all(not isinstance(y, (list, dict)) for y in x) for x in obj
        ):
            rows = [pad + " " + json.dumps(r, allow_nan=False) for r in obj]
            return pad + "[\n" + ",\n".join(rows) + "\n" + pad + "]"
        return pad + "[\n" + ",\n".join(fmt(x, indent + 1) for x in obj) + "\n" + pad + "]"
    return pad + json.dumps(obj, allow_nan=False)


def main():
    model = build_model()
    names = check_joint_order(model)
    check_against_example_robot_data(model)
    gravity = model.gravity.linear.copy()
    assert np.allclose(gravity, [0.0, 0.0, -9.81], atol=0, rtol=0)
    assert np.allclose(model.gravity.angular, 0.0)
    foot_ids = []
    for name in FEET:
        assert model.existFrame(name), name
        foot_ids.append(model.getFrameId(name))

    rng = np.random.default_rng(SEED)
    nv = model.nv
    states = [("standing_zero", STANDING_Q.copy(), np.zeros(nv), np.zeros(nv), np.zeros(nv))]
    states.append(
        (
            "standing_random",
            STANDING_Q.copy(),
            rng.standard_normal(nv),
            rng.standard_normal(nv),
            rng.standard_normal(nv),
        )
    )
    for k in range(N_RANDOM):
        q = random_q(rng)
        v = rng.standard_normal(nv)
        a = rng.standard_normal(nv)
        tau = rng.standard_normal(nv)
        states.append((f"random_{k}", q, v, a, tau))

    samples = [compute_sample(model, foot_ids, *s) for s in states]

    doc = {
        "generator": GENERATOR,
        "pinocchio_version": pin.__version__,
        "seed": SEED,
        "nq": model.nq,
        "nv": model.nv,
        "total_mass": float(pin.computeTotalMass(model)),
        "joint_names": names,
        "gravity": vec(gravity),
        "feet": FEET,
        "conventions": {
            "q": "base position (3), base quaternion (x, y, z, w), 12 joint angles",
            "v": "base linear velocity, base angular velocity (both in the base frame), 12 joint rates",
            "spatial_order": "linear first, angular second (Jacobian rows, centroidal quantities)",
            "matrices": "row-major nested lists",
            "mass_matrix": "full symmetric matrix built from crba's upper triangle",
            "centroidal": "world-aligned axes, moments about the centre of mass; hg = Ag v, dhg = Ag a + dAg v",
            "integrate": "integrate_result = integrate(q, integrate_v), integrate_v = 0.1 v; difference = difference(q, integrate_result)",
        },
        "samples": samples,
    }
    text = fmt(doc) + "\n"
    # Round-trip check of the written numbers.
    assert json.loads(text) == json.loads(json.dumps(doc))
    os.makedirs(os.path.dirname(OUT_PATH), exist_ok=True)
    with open(OUT_PATH, "w") as f:
        f.write(text)

    size = os.path.getsize(OUT_PATH)
    rel = os.path.relpath(OUT_PATH, REPO_ROOT)
    print(f"wrote {rel}: {len(samples)} samples, {size / 1e6:.2f} MB")
    print(f"pinocchio {pin.__version__}, seed {SEED}, nq {model.nq}, nv {model.nv}, "
          f"total mass {doc['total_mass']!r}")
    print("sample keys:", ", ".join(samples[0].keys()))
    s0 = samples[0]
    print("standing pose: com", [round(x, 6) for x in s0["com"]],
          "FL_FOOT z", round(s0["foot_placements"]["FL_FOOT"]["translation"][2], 6),
          "potential energy", round(s0["potential_energy"], 6))


if __name__ == "__main__":
    main()
