#!/usr/bin/env python3
"""Time Pinocchio's algorithms on Solo12 through the Python binding.

Each algorithm is timed with timeit: several rounds cycling through a few seeded
random states, with enough calls per round to last about ROUND_SECONDS; the best
round's per-call time is reported. The binding's call overhead is estimated with
pin.isNormalized(model, q): a bound call that takes the model and a numpy
configuration vector (the same argument conversions as the algorithms) and does
O(1) work (the norm of the base quaternion). "minus call overhead" subtracts that
estimate once per bound call (six times for "FK + four foot Jacobians").

Output: a Markdown table on stdout and tools/pinocchio/pinocchio_timings.json.

Usage (from the repo root):
    tools/pinocchio/.venv/bin/python tools/pinocchio/bench_pinocchio.py
"""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import datetime  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import timeit  # noqa: E402

import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402

SEED = 12345
ROUNDS = 30
ROUND_SECONDS = 0.03
N_STATES = 5

HERE = os.path.dirname(os.path.abspath(__file__))
URDF_PATH = os.path.normpath(
    os.path.join(HERE, "..", "..", "solo12-model", "robots", "solo12", "solo12.urdf")
)
OUT_PATH = os.path.join(HERE, "pinocchio_timings.json")
FEET = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]
JOINT_RANGE = [0.9, 1.45, 2.8] * 4


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def random_state(rng, nv):
    pos = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 0.5)])
    quat = rng.standard_normal(4)
    quat /= np.linalg.norm(quat)
    joints = np.array([rng.uniform(-r, r) for r in JOINT_RANGE])
    q = np.concatenate([pos, quat, joints])
    return q, rng.standard_normal(nv), rng.standard_normal(nv), rng.standard_normal(nv)


def time_per_call(make_fn, states):
    """Best-of-rounds per-call time in seconds; round k uses state k."""
    fn = make_fn(*states[0])
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    t0 = timeit.Timer(fn).timeit(number)
    number = max(1, int(number * ROUND_SECONDS / max(t0, 1e-9)))
    best = float("inf")
    for k in range(ROUNDS):
        fn = make_fn(*states[k % len(states)])
        best = min(best, timeit.Timer(fn).timeit(number) / number)
    return best, number


def load_average():
    try:
        return list(os.getloadavg())
    except (AttributeError, OSError):
        return None


def main():
    load_before = load_average()
    model = pin.buildModelFromUrdf(URDF_PATH, pin.JointModelFreeFlyer())
    data = model.createData()
    feet = [model.getFrameId(n) for n in FEET]
    LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    rng = np.random.default_rng(SEED)
    states = [random_state(rng, model.nv) for _ in range(N_STATES)]

    def fk_and_foot_jacobians(q):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for fid in feet:
            pin.getFrameJacobian(model, data, fid, LWA)

    # (name, number of bound calls, factory(q, v, a, tau) -> zero-arg callable)
    m, d = model, data
    cases = [
        ("rnea", 1, lambda q, v, a, t: lambda: pin.rnea(m, d, q, v, a)),
        ("crba", 1, lambda q, v, a, t: lambda: pin.crba(m, d, q)),
        ("aba", 1, lambda q, v, a, t: lambda: pin.aba(m, d, q, v, t)),
        ("ccrba (centroidal map + momentum)", 1, lambda q, v, a, t: lambda: pin.ccrba(m, d, q, v)),
        ("computeCentroidalMapTimeVariation", 1,
         lambda q, v, a, t: lambda: pin.computeCentroidalMapTimeVariation(m, d, q, v)),
        ("forwardKinematics(q)", 1, lambda q, v, a, t: lambda: pin.forwardKinematics(m, d, q)),
        ("FK + four foot Jacobians (LOCAL_WORLD_ALIGNED)", 2 + len(feet),
         lambda q, v, a, t: lambda: fk_and_foot_jacobians(q)),
        ("centerOfMass(q)", 1, lambda q, v, a, t: lambda: pin.centerOfMass(m, d, q)),
        ("jacobianCenterOfMass(q)", 1, lambda q, v, a, t: lambda: pin.jacobianCenterOfMass(m, d, q)),
    ]
    overhead_cases = [
        ("isNormalized(model, q)", lambda q, v, a, t: lambda: pin.isNormalized(m, q)),
        ("neutral(model)", lambda q, v, a, t: lambda: pin.neutral(m)),
    ]

    overheads = {}
    for name, make in overhead_cases:
        overheads[name], _ = time_per_call(make, states)
    overhead = overheads["isNormalized(model, q)"]

    results = []
    for name, ncalls, make in cases:
        best, number = time_per_call(make, states)
        results.append(
            {
                "algorithm": name,
                "bound_calls": ncalls,
                "calls_per_round": number,
                "raw_us": best * 1e6,
                "minus_call_overhead_us": (best - ncalls * overhead) * 1e6,
            }
        )

    load_after = load_average()
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    cpu = cpu_model()
    print(f"Pinocchio {pin.__version__} (Python binding), Python {platform.python_version()}, "
          f"numpy {np.__version__}")
    print(f"CPU: {cpu}; {now}; OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}, "
          f"best of {ROUNDS} rounds over {N_STATES} random states")
    if load_before is not None:
        print(f"1-min load average before/after: {load_before[0]:.2f} / {load_after[0]:.2f}")
    print("Call overhead estimate: " + ", ".join(
        f"{k} {v * 1e6:.3f} us" for k, v in overheads.items()) +
        " (isNormalized subtracted once per bound call)")
    print()
    print("| algorithm | Pinocchio raw µs | minus call overhead µs |")
    print("| --- | ---: | ---: |")
    for r in results:
        print(f"| {r['algorithm']} | {r['raw_us']:.3f} | {r['minus_call_overhead_us']:.3f} |")

    doc = {
        "generator": "tools/pinocchio/bench_pinocchio.py",
        "pinocchio_version": pin.__version__,
        "python_version": platform.python_version(),
        "numpy_version": np.__version__,
        "cpu_model": cpu,
        "date": now,
        "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
        "load_average_1min_before_after": [
            None if load_before is None else load_before[0],
            None if load_after is None else load_after[0],
        ],
        "seed": SEED,
        "rounds": ROUNDS,
        "method": "timeit, best round's per-call time; round k at random state k mod n_states",
        "n_states": N_STATES,
        "call_overhead_us": {k: v * 1e6 for k, v in overheads.items()},
        "call_overhead_used": "isNormalized(model, q), subtracted once per bound call",
        "results": results,
    }
    with open(OUT_PATH, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print()
    print(f"wrote {os.path.relpath(OUT_PATH, os.path.join(HERE, '..', '..'))}")


if __name__ == "__main__":
    main()
