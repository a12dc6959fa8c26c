#!/usr/bin/env python3
"""Pinocchio's dynamics of a URDF robot with payloads appended, for the payload test.

Usage: pinocchio_payload_reference.py < {"urdf", "locked": [...], "seed", "samples",
    "payloads": [{"link", "mass", "com": [3], "inertia": [ixx, ixy, ixz, iyy, iyz, izz]}]}
prints JSON {"joint_names", "samples": [{q, qdot, qddot, M, nle, G, rnea}]}.

Each payload is appended with `model.appendBodyToJoint(frame.parentJoint, Y, frame.placement)`
on the link's body frame (Y the payload's inertia in the link frame). Exit code 3 when
Pinocchio or example-robot-data is not installed (the test then skips).
"""

import json
import sys


def main():
    try:
        import numpy as np
        import pinocchio as pin
    except ImportError as err:
        sys.stderr.write(f"cannot import pinocchio/numpy ({err})\n")
        sys.exit(3)
    if len(sys.argv) >= 2 and sys.argv[1] == "--robots-dir":
        import os
        import sysconfig

        path = os.path.join(
            sysconfig.get_paths()["purelib"], "cmeel.prefix", "share", "example-robot-data", "robots"
        )
        if not os.path.isdir(path):
            sys.stderr.write(f"example-robot-data not found at {path}\n")
            sys.exit(3)
        print(path)
        return
    job = json.load(sys.stdin)
    full = pin.buildModelFromUrdf(job["urdf"])
    ids = [full.getJointId(n) for n in job.get("locked", [])]
    model = pin.buildReducedModel(full, ids, pin.neutral(full)) if ids else full
    for p in job["payloads"]:
        fid = model.getFrameId(p["link"], pin.BODY)
        frame = model.frames[fid]
        xx, xy, xz, yy, yz, zz = p["inertia"]
        rot = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        y = pin.Inertia(p["mass"], np.array(p["com"]), rot)
        model.appendBodyToJoint(frame.parentJoint, y, frame.placement)
    data = model.createData()
    rng = np.random.default_rng(job.get("seed", 0))
    out = []
    for _ in range(job.get("samples", 5)):
        q = rng.uniform(-1.5, 1.5, model.nv)
        v = rng.uniform(-2.0, 2.0, model.nv)
        a = rng.uniform(-3.0, 3.0, model.nv)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        out.append(
            {
                "q": q.tolist(),
                "qdot": v.tolist(),
                "qddot": a.tolist(),
                "M": m.tolist(),
                "nle": pin.nonLinearEffects(model, data, q, v).tolist(),
                "G": pin.computeGeneralizedGravity(model, data, q).tolist(),
                "rnea": pin.rnea(model, data, q, v, a).tolist(),
            }
        )
    print(json.dumps({"joint_names": list(model.names)[1:], "samples": out}))


if __name__ == "__main__":
    main()
