#!/usr/bin/env python3
"""Vendor the robots of example-robot-data 5.0.0 and write Pinocchio 4.0.0 fixtures for them.

For every robot of `example_robot_data.ROBOTS` whose URDF is a tree of revolute, continuous,
prismatic and fixed joints, this script
- copies the URDF (only the URDF: meshes are not needed for dynamics) and the robot's licence
  into `solo12-model/tests/fixtures/robots/<name>/`;
- loads it with Pinocchio with the root joint example-robot-data's loader uses (a free-flyer, or
  a fixed base for arms, hands, pendulums and Tiago) and writes `pinocchio.json` beside it:
  nq, nv, total mass, joint names, the warnings the Rust loader must report, and a few random
  states each with the mass matrix (CRBA), RNEA, ABA (only where no moving body is massless)
  and the centroidal momentum matrix A_g;
- writes `solo12-model/tests/fixtures/robots/README.md`: every robot of example-robot-data,
  whether it is vendored, why not, its base and its licence.

A `<mimic>` element couples a joint to another; Pinocchio's `buildModelFromUrdf` ignores it by
default (the joint is an independent joint), the Rust loader refuses it. A robot with mimic
joints is vendored with its `<mimic>` elements removed, so that both load the same independent
joints; the README says which.

Conventions of the fixture: `q` is in the Rust crate's convention (a continuous joint has one
coordinate, its angle; Pinocchio uses (cos, sin)); `v`, `a`, `tau` are Pinocchio's. Matrices are
flattened row-major; `mass_matrix_upper` holds the upper triangle of M row by row (diagonal
included). Floats are written with Python's `repr`, which round-trips.

Usage (from the repository root):
    tools/pinocchio/.venv/bin/python tools/pinocchio/make_robot_fixtures.py
"""

import json
import os
import re
import shutil
import xml.etree.ElementTree as ET

import example_robot_data as erd
import numpy as np
import pinocchio as pin
from example_robot_data.robots_loader import getModelPath

SEED = 20261220
N_STATES = 3

HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
OUT = os.path.join(REPO_ROOT, "solo12-model", "tests", "fixtures", "robots")

SUPPORTED = {"revolute", "continuous", "prismatic", "fixed"}

# Robots under CC BY-NC-ND (no derivatives, non-commercial): only Tiago is vendored, verbatim,
# because it is one of the robots the loader's inertia rule is checked on; the others are
# not redistributed here.
NO_DERIVATIVES = {"alex_nub_hands", "alex_psyonic_hands", "alex_sake_hands", "tiago_dual",
                  "tiago_no_hand", "tiago_pro"}

# The inertia rule of solo12-model's loader (src/body_inertia.rs).
ROUNDING_RELATIVE, ROUNDING_ABSOLUTE = 1e-9, 1e-12
TOLERANCE_RELATIVE, TOLERANCE_ABSOLUTE = 1e-3, 1e-9


def physicality(tensor):
    """'physical', 'within' (tolerance) or 'not' for a symmetric 3x3 rotational inertia."""
    l1, l2, l3 = np.sort(np.linalg.eigvalsh(tensor))
    violation = max(-l1, l3 - l1 - l2, 0.0)
    if violation <= ROUNDING_RELATIVE * abs(l3) + ROUNDING_ABSOLUTE:
        return "physical"
    if violation <= TOLERANCE_RELATIVE * abs(l3) + TOLERANCE_ABSOLUTE:
        return "within"
    return "not"


def flat(m):
    return [float(x) for x in np.asarray(m).ravel()]


def urdf_path(loader):
    rel = os.path.join(loader.path, loader.urdf_subpath, loader.urdf_filename)
    return os.path.join(getModelPath(rel), rel)


def licence_of(description_dir):
    """The licence line of the description's README (or a note) and the files to copy."""
    readme = os.path.join(description_dir, "README.md")
    line = ""
    if os.path.exists(readme):
        m = re.search(r"^[ \t]*licen[cs]e:[ \t]*(.*)$", open(readme).read(), re.I | re.M)
        line = m.group(1).strip() if m else ""
    files = [f for f in ("LICENSE", "README.md") if os.path.exists(os.path.join(description_dir, f))]
    if line in ("", "NA") and "LICENSE" not in files:
        line = "none stated: example-robot-data's BSD-3-Clause"
    return line, files


def pinocchio_q(model, q_ours):
    """Pinocchio's configuration from the crate's (a continuous joint's angle → cos, sin)."""
    q = []
    k = 0
    for jm in list(model.joints)[1:]:
        if jm.nq == 2 and jm.nv == 1:
            q += [np.cos(q_ours[k]), np.sin(q_ours[k])]
            k += 1
        else:
            q += list(q_ours[k:k + jm.nq])
            k += jm.nq
    return np.array(q)


def random_state(model, rng):
    """A random configuration in the crate's convention (base position and orientation, joints
    within their limits where finite, else in [-pi, pi] (or ±0.5 m for a prismatic joint))."""
    q = []
    for jm in list(model.joints)[1:]:
        if jm.shortname() == "JointModelFreeFlyer":
            quat = rng.normal(size=4)
            q += list(rng.uniform(-1.0, 1.0, 2)) + [rng.uniform(0.0, 0.5)]
            q += list(quat / np.linalg.norm(quat))
            continue
        if jm.nq == 2:
            q.append(rng.uniform(-np.pi, np.pi))
            continue
        lo = model.lowerPositionLimit[jm.idx_q]
        hi = model.upperPositionLimit[jm.idx_q]
        prismatic = jm.shortname().startswith("JointModelP")
        span = 0.5 if prismatic else np.pi
        lo = lo if np.isfinite(lo) and lo > -1e10 else -span
        hi = hi if np.isfinite(hi) and hi < 1e10 else span
        q.append(rng.uniform(lo, hi) if hi > lo else lo)
    return np.array(q)


def expected_warnings(model, urdf_text):
    """The warnings of the Rust loader, from the URDF's links and Pinocchio's merged bodies."""
    links = []
    for link in ET.fromstring(urdf_text).findall("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass = float(inertial.find("mass").get("value"))
        it = inertial.find("inertia")
        g = {k: float(it.get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        tensor = np.array([[g["ixx"], g["ixy"], g["ixz"]],
                           [g["ixy"], g["iyy"], g["iyz"]],
                           [g["ixz"], g["iyz"], g["izz"]]])
        if mass < 0 or physicality(tensor) == "not":
            links.append(link.get("name"))
    within, massless = [], []
    for j in range(1, model.njoints):
        inertia = model.inertias[j]
        kind = physicality(inertia.inertia)
        assert inertia.mass >= 0 and kind != "not", (model.names[j], inertia)
        if kind == "within":
            within.append(model.names[j])
        if inertia.mass == 0.0:
            massless.append(model.names[j])
    return {"link_inertia_not_physical": sorted(links),
            "body_inertia_within_tolerance": within,
            "massless_body": massless}


def sample(model, rng, with_aba):
    q_ours = random_state(model, rng)
    q = pinocchio_q(model, q_ours)
    v, a, tau = (rng.normal(size=model.nv) for _ in range(3))
    m = pin.crba(model, model.createData(), q)
    m = np.triu(m) + np.triu(m, 1).T
    rnea = pin.rnea(model, model.createData(), q, v, a)
    assert np.allclose(m @ a + pin.nonLinearEffects(model, model.createData(), q, v), rnea,
                       rtol=1e-9, atol=1e-9 * max(1.0, np.abs(rnea).max()))
    data = model.createData()
    pin.ccrba(model, data, q, v)
    out = {
        "q": flat(q_ours), "v": flat(v), "a": flat(a), "tau": flat(tau),
        "mass_matrix_upper": flat(m[np.triu_indices(model.nv)]),
        "rnea": flat(rnea),
        "centroidal_map": flat(data.Ag),
    }
    if with_aba:
        ddq = pin.aba(model, model.createData(), q, v, tau)
        assert np.all(np.isfinite(ddq))
        back = pin.rnea(model, model.createData(), q, v, ddq)
        assert np.allclose(back, tau, atol=1e-7 * max(1.0, np.abs(tau).max())), np.abs(back - tau).max()
        out["aba"] = flat(ddq)
    return out


def survey():
    """One row per robot of example-robot-data: (name, loader, urdf path or None, reason)."""
    rows = []
    for name, loader in sorted(erd.ROBOTS.items()):
        if not loader.urdf_filename:
            rows.append((name, loader, None, "no URDF (the model is an SDF/MJCF description)"))
            continue
        path = urdf_path(loader)
        root = ET.parse(path).getroot()
        kinds = {j.get("type") for j in root.findall("joint")}
        if not kinds <= SUPPORTED:
            rows.append((name, loader, path, f"joint types {sorted(kinds - SUPPORTED)}"))
        elif name in NO_DERIVATIVES:
            rows.append((name, loader, path, "licence CC BY-NC-ND: not redistributed here"))
        else:
            rows.append((name, loader, path, None))
    return rows


def groups(rows):
    """Robots that share a URDF and a base get one fixture, named after the robot whose name the
    URDF's file name starts with (else the first): {(path, free_flyer): [names]}."""
    out = {}
    for name, loader, path, reason in rows:
        if reason is None:
            out.setdefault((path, loader.free_flyer), []).append(name)
    named = {}
    for key, names in out.items():
        stem = os.path.basename(key[0])
        preferred = [n for n in names if stem.startswith(n)]
        named[key] = (preferred or names)[0]
    return named


def vendor(name, loader, path):
    text = open(path).read()
    # Every <mimic> element goes, also those commented out; the count is of the joints.
    mimics = sum(1 for j in ET.fromstring(text).findall("joint") if j.find("mimic") is not None)
    vendored = re.sub(r"\s*<mimic\b[^>]*?(/>|>.*?</mimic>)", "", text, flags=re.S)
    assert not re.search(r"<mimic\b", vendored), name
    out_dir = os.path.join(OUT, name)
    os.makedirs(out_dir, exist_ok=True)
    urdf_name = os.path.basename(path)
    open(os.path.join(out_dir, urdf_name), "w").write(vendored)
    description_dir = os.path.join(os.path.dirname(path), "..")
    licence, files = licence_of(description_dir)
    for f in files:
        shutil.copy(os.path.join(description_dir, f),
                    os.path.join(out_dir, "LICENSE" if f == "LICENSE" else "README.upstream.md"))
    if "LICENSE" not in files:
        shutil.copy(erd_license(), os.path.join(out_dir, "LICENSE.example-robot-data"))
    return vendored, urdf_name, licence, mimics


def erd_license():
    import importlib.metadata as md
    dist = md.distribution("example-robot-data")
    return [str(dist.locate_file(f)) for f in dist.files if str(f).endswith("licenses/LICENSE")][0]


def write_fixture(name, loader, vendored, urdf_name, mimics, rng):
    tmp = os.path.join(OUT, name, urdf_name)
    model = (pin.buildModelFromUrdf(tmp, pin.JointModelFreeFlyer()) if loader.free_flyer
             else pin.buildModelFromUrdf(tmp))
    warnings = expected_warnings(model, vendored)
    with_aba = not warnings["massless_body"]
    continuous = sum(1 for jm in list(model.joints)[1:] if jm.nq == 2 and jm.nv == 1)
    fixture = {
        "generator": "tools/pinocchio/make_robot_fixtures.py",
        "pinocchio_version": pin.__version__,
        "example_robot_data_version": "5.0.0",
        "seed": SEED,
        "robot": name,
        "urdf": urdf_name,
        "base": "floating" if loader.free_flyer else "fixed",
        "mimic_elements_removed": mimics,
        "nq": model.nq - continuous,
        "pinocchio_nq": model.nq,
        "nv": model.nv,
        "total_mass": float(sum(i.mass for i in list(model.inertias)[1:])),
        "joint_names": list(model.names)[1:],
        "expected_warnings": warnings,
        "samples": [sample(model, rng, with_aba) for _ in range(N_STATES)],
    }
    with open(os.path.join(OUT, name, "pinocchio.json"), "w") as f:
        json.dump(fixture, f, separators=(",", ":"))
    return model, warnings, with_aba


def main():
    rng = np.random.default_rng(SEED)
    if os.path.isdir(OUT):
        shutil.rmtree(OUT)
    os.makedirs(OUT)
    rows = survey()
    named = groups(rows)
    status = {}
    for (path, _), fname in sorted(named.items(), key=lambda kv: kv[1]):
        loader = erd.ROBOTS[fname]
        vendored, urdf_name, licence, mimics = vendor(fname, loader, path)
        model, warnings, with_aba = write_fixture(fname, loader, vendored, urdf_name, mimics, rng)
        continuous = sum(1 for jm in list(model.joints)[1:] if jm.nq == 2 and jm.nv == 1)
        notes = [f"nq {model.nq - continuous}, nv {model.nv}"]
        if continuous:
            notes.append(f"{continuous} continuous joints (Pinocchio's nq {model.nq})")
        if mimics:
            notes.append(f"{mimics} `<mimic>` removed")
        if not with_aba:
            notes.append("no ABA (massless bodies)")
        count = sum(len(w) for w in warnings.values())
        if count:
            notes.append(f"warnings: {count}")
        notes.append(f"licence: {licence}")
        status[fname] = "vendored: " + "; ".join(notes)
        print(f"{fname:28s} nv={model.nv:3d} warnings={warnings}")
    table = []
    for name, loader, path, reason in rows:
        base = "free-flyer" if loader.free_flyer else "fixed"
        shown = os.path.relpath(path, os.path.join(os.path.dirname(path), "..", "..")) if path else "-"
        if reason is not None:
            state = f"skipped: {reason}"
        elif named[(path, loader.free_flyer)] != name:
            state = f"same URDF and base as `{named[(path, loader.free_flyer)]}`"
        else:
            state = status[name]
        table.append(f"| {name} | `{shown}` | {base} | {state} |")
    write_readme(table)


def write_readme(table):
    text = """# Robots of example-robot-data 5.0.0, checked against Pinocchio 4.0.0

Written by `tools/pinocchio/make_robot_fixtures.py`; read by the test
`solo12-model/tests/integration/example_robots.rs`. Each directory holds one robot's URDF as
example-robot-data 5.0.0 ships it (meshes are not included: dynamics does not need them), its
licence (`LICENSE` where the description ships one, `README.upstream.md` with the upstream and
the licence statement where it has one, and `LICENSE.example-robot-data`, the BSD-3-Clause
licence of example-robot-data, where the description states none) and `pinocchio.json`,
Pinocchio's results at random states.

The URDFs are verbatim except that `<mimic>` elements are removed where a robot has them
(Pinocchio's default loading treats a mimic joint as an independent joint; the crate's loader
refuses a `<mimic>`). Tiago is distributed under CC BY-NC-ND 3.0: its URDF is verbatim, with
attribution (`README.upstream.md`), for non-commercial use only.

| robot | URDF | base | status |
| --- | --- | --- | --- |
"""
    with open(os.path.join(OUT, "README.md"), "w") as f:
        f.write(text + "\n".join(table) + "\n")


if __name__ == "__main__":
    main()
