"""URDF dynamics called from Python: satrise's `UrdfRobot` against Pinocchio's bindings on
the 7-DoF Panda (example-robot-data), per function, after checking both give the same values.

    target/test-venv/bin/python benches/urdf_python.py [--quick]

Prints one row per function: our time per call, Pinocchio's, and the ratio
(Pinocchio time / ours: above 1 means we are faster). Ours return a new array per call;
Pinocchio's return an array over its `data`. (Variants writing into a caller's array were
tried and were slower: NumPy's borrow tracking, or a copy through `PyArray_CopyInto`, cost
more than the allocation they save.) Each time is the best of several repeats of a timed
loop, ours and Pinocchio's in alternation (the machine is shared: take the ratios of one
run, not absolute times).
Installs nothing: without pinocchio or example-robot-data it says so and exits 0.
"""

from __future__ import annotations

import pathlib
import sys
import sysconfig
import timeit

import numpy as np

import satrise


def panda_path() -> pathlib.Path:
    return (pathlib.Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
            / "example-robot-data" / "robots" / "panda_description" / "urdf" / "panda.urdf")


def per_call_pair(f, g, repeat: int) -> tuple[float, float]:
    """Best time per call of `f` and of `g`, timed in alternation (so that a change of the
    machine's load hits both)."""
    tf, tg = timeit.Timer(f), timeit.Timer(g)
    nf, _ = tf.autorange()
    ng, _ = tg.autorange()
    best_f = best_g = float("inf")
    for _ in range(repeat):
        best_f = min(best_f, tf.timeit(nf) / nf)
        best_g = min(best_g, tg.timeit(ng) / ng)
    return best_f, best_g


def main() -> int:
    quick = "--quick" in sys.argv
    try:
        import pinocchio as pin
    except ImportError:
        print("skipped: pinocchio missing (pip install pin)")
        return 0
    path = panda_path()
    if not path.exists():
        print(f"skipped: {path} missing (pip install example-robot-data)")
        return 0
    full = pin.buildModelFromUrdf(str(path))
    locked = ["panda_finger_joint1", "panda_finger_joint2"]
    model = pin.buildReducedModel(full, [full.getJointId(j) for j in locked], pin.neutral(full))
    data = model.createData()
    ours = satrise.UrdfRobot.from_file(path, locked={j: 0.0 for j in locked})
    assert [model.names[i] for i in range(1, model.njoints)] == ours.joint_names
    n = ours.dof
    q = np.array([0.3 + 0.1 * i for i in range(n)])
    v = np.array([0.5 - 0.07 * i for i in range(n)])
    a = np.array([-0.2 + 0.05 * i for i in range(n)])
    tau = np.array([1.0 - 0.2 * i for i in range(n)])
    friction = ours.friction(v)

    # Same values first (Pinocchio's crba fills the upper triangle only).
    mp = pin.crba(model, data, q).copy()
    mp = np.triu(mp) + np.triu(mp, 1).T
    checks = {
        "M": np.max(np.abs(mp - ours.mass_matrix(q))),
        "gravity": np.max(np.abs(pin.computeGeneralizedGravity(model, data, q) - ours.gravity(q))),
        "rnea": np.max(np.abs(pin.rnea(model, data, q, v, a) - ours.rnea(q, v, a))),
        "forward": np.max(np.abs(pin.aba(model, data, q, v, tau - friction)
                                 - ours.forward_dynamics(q, v, tau))),
    }
    for k, err in checks.items():
        assert err < 1e-9, (k, err)
    print("max abs difference satrise - Pinocchio: "
          + ", ".join(f"{k} {e:.1e}" for k, e in checks.items()))

    pairs = [
        ("mass_matrix", lambda: ours.mass_matrix(q), "pin.crba", lambda: pin.crba(model, data, q)),
        ("gravity", lambda: ours.gravity(q), "pin.computeGeneralizedGravity",
         lambda: pin.computeGeneralizedGravity(model, data, q)),
        ("rnea", lambda: ours.rnea(q, v, a), "pin.rnea", lambda: pin.rnea(model, data, q, v, a)),
        ("forward_dynamics", lambda: ours.forward_dynamics(q, v, tau), "pin.aba",
         lambda: pin.aba(model, data, q, v, tau)),
    ]
    rep = 5 if quick else 15
    print(f"{'satrise':<24} {'us':>7}   {'Pinocchio':<31} {'us':>7}   ratio (pin/ours)")
    for name, f_ours, pname, f_pin in pairs:
        t_o, t_p = per_call_pair(f_ours, f_pin, rep)
        print(f"{name:<24} {t_o * 1e6:7.3f}   {pname:<31} {t_p * 1e6:7.3f}   {t_p / t_o:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
