#!/usr/bin/env python3
"""Reference dynamics from Pinocchio for the Rust URDF dynamics tests.

Usage:
    pinocchio_reference.py --robots-dir
        print the example-robot-data robots directory
    pinocchio_reference.py URDF SEED [LOCKED,JOINTS,...] [SAMPLES]
        print JSON {"joint_names": [...], "samples": [{q, qdot, qddot, M, C, Cv, G, rnea}, ...]}

q is given per joint as the angle theta (rad) or displacement (m), one entry per velocity,
in Pinocchio's joint order (names in "joint_names"). Continuous joints, which Pinocchio
represents by (cos theta, sin theta), are converted. Locked joints are locked at Pinocchio's
neutral configuration (0, or theta = 0 for continuous joints).

Requires: pip install example-robot-data pin
"""

import json
import os
import sys


def fail(message):
    sys.stderr.write(message + "\n")
    sys.exit(2)


def robots_dir():
    import sysconfig

    path = os.path.join(
        sysconfig.get_paths()["purelib"], "cmeel.prefix", "share", "example-robot-data", "robots"
    )
    if not os.path.isdir(path):
        fail(f"example-robot-data robots not found at {path}: run `pip install example-robot-data pin`")
    return path


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "--robots-dir":
        print(robots_dir())
        return
    if len(sys.argv) < 3:
        fail(__doc__)
    try:
        import numpy as np
        import pinocchio as pin
    except ImportError as err:
        fail(f"cannot import pinocchio/numpy ({err}): run `pip install example-robot-data pin`")
    urdf, seed = sys.argv[1], int(sys.argv[2])
    locked = [n for n in sys.argv[3].split(",") if n] if len(sys.argv) > 3 else []
    samples = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    if not os.path.isfile(urdf):
        fail(f"URDF not found: {urdf}")
    full = pin.buildModelFromUrdf(urdf)
    ids = []
    for name in locked:
        if not full.existJointName(name):
            fail(f"locked joint {name} not in {urdf}")
        ids.append(full.getJointId(name))
    model = pin.buildReducedModel(full, ids, pin.neutral(full)) if ids else full
    data = model.createData()
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(samples):
        theta = rng.uniform(-1.5, 1.5, model.nv)
        v = rng.uniform(-2.0, 2.0, model.nv)
        a = rng.uniform(-3.0, 3.0, model.nv)
        q = np.zeros(model.nq)
        for joint in model.joints[1:]:
            iq, iv = joint.idx_q, joint.idx_v
            if joint.nq == 1 and joint.nv == 1:
                q[iq] = theta[iv]
            elif joint.nq == 2 and joint.nv == 1:
                q[iq], q[iq + 1] = np.cos(theta[iv]), np.sin(theta[iv])
            else:
                fail(f"unsupported joint {joint.shortname()} (nq={joint.nq}, nv={joint.nv})")
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        c = pin.computeCoriolisMatrix(model, data, q, v).copy()
        cv = c @ v
        g = pin.computeGeneralizedGravity(model, data, q)
        tau = pin.rnea(model, data, q, v, a)
        out.append(
            {
                "q": theta.tolist(),
                "qdot": v.tolist(),
                "qddot": a.tolist(),
                "M": m.tolist(),
                "C": c.tolist(),
                "Cv": cv.tolist(),
                "G": g.tolist(),
                "rnea": tau.tolist(),
            }
        )
    print(json.dumps({"joint_names": list(model.names)[1:], "samples": out}))


if __name__ == "__main__":
    main()
