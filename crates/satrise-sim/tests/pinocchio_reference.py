#!/usr/bin/env python3
"""Reference dynamics from Pinocchio for the Rust URDF dynamics tests.

Usage:
    pinocchio_reference.py --robots-dir
        print the example-robot-data robots directory
    pinocchio_reference.py URDF SEED [LOCKED,JOINTS,...] [SAMPLES]
        print JSON {"joint_names": [...], "samples": [{q, qdot, qddot, M, C, Cv, G, rnea}, ...]}
    pinocchio_reference.py --batch < [{"urdf", "seed", "locked": [...], "samples"}, ...]
        print a JSON list, one entry per robot: {"joint_names", "samples"} as above, each
        sample also with "nle" (C q' + G), "Mdot" (from the RNEA derivatives, independent of
        C), "tau" and "aba" (pin.aba for that tau); or {"error": message} if Pinocchio
        cannot load the robot.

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


def load(pin, urdf, locked):
    full = pin.buildModelFromUrdf(urdf)
    ids = []
    for name in locked:
        if not full.existJointName(name):
            fail(f"locked joint {name} not in {urdf}")
        ids.append(full.getJointId(name))
    return pin.buildReducedModel(full, ids, pin.neutral(full)) if ids else full


def sample(np, pin, model, rng, extended):
    data = model.createData()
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
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    tau = pin.rnea(model, data, q, v, a).copy()
    out = {
        "q": theta.tolist(),
        "qdot": v.tolist(),
        "qddot": a.tolist(),
        "M": m.tolist(),
        "C": c.tolist(),
        "Cv": cv.tolist(),
        "G": g.tolist(),
        "rnea": tau.tolist(),
    }
    if extended:
        out["nle"] = pin.nonLinearEffects(model, data, q, v).tolist()
        # Mdot a = d/dt (M(q) a) = (d tau / d q)(q, 0, a) v with gravity off.
        still = pin.Model(model)
        still.gravity = pin.Motion.Zero()
        sdata = still.createData()
        mdot = np.zeros((model.nv, model.nv))
        zero = np.zeros(model.nv)
        for k in range(model.nv):
            e = np.zeros(model.nv)
            e[k] = 1.0
            dq, _, _ = pin.computeRNEADerivatives(still, sdata, q, zero, e)
            mdot[:, k] = dq @ v
        out["Mdot"] = mdot.tolist()
        applied = rng.uniform(-5.0, 5.0, model.nv)
        out["tau"] = applied.tolist()
        out["aba"] = pin.aba(model, data, q, v, applied).tolist()
    return out


def batch(np, pin):
    out = []
    for job in json.load(sys.stdin):
        try:
            model = load(pin, job["urdf"], job.get("locked", []))
        except Exception as err:  # Pinocchio's own refusal is data here, not a failure.
            out.append({"error": str(err)})
            continue
        rng = np.random.default_rng(job.get("seed", 0))
        out.append(
            {
                "joint_names": list(model.names)[1:],
                "samples": [sample(np, pin, model, rng, True) for _ in range(job.get("samples", 2))],
            }
        )
    print(json.dumps(out))


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "--robots-dir":
        print(robots_dir())
        return
    if len(sys.argv) >= 2 and sys.argv[1] == "--batch":
        try:
            import numpy as np
            import pinocchio as pin
        except ImportError as err:
            fail(f"cannot import pinocchio/numpy ({err}): run `pip install example-robot-data pin`")
        batch(np, pin)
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
    model = load(pin, urdf, locked)
    rng = np.random.default_rng(seed)
    out = [sample(np, pin, model, rng, False) for _ in range(samples)]
    print(json.dumps({"joint_names": list(model.names)[1:], "samples": out}))


if __name__ == "__main__":
    main()
