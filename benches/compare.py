#!/usr/bin/env python3
"""satrise against its peers, measured in one run on one machine; prints a Markdown table.

    python benches/compare.py [--out FILE] [--criterion DIR] [--quick] [--only 1,2,5]

Rows (ratio column = peer time / satrise time, so > 1 means satrise is faster):

1. the controller update (n = 2, n = 7, f64): `satrise.Controller.update` and the
   allocation-free `update_into(out, ...)` called from Python, and the Rust-only criterion
   median when `cargo bench --bench controller` has been run, against a plain NumPy
   implementation of the same law and (when numba is installed) a Numba `@njit` function
   writing into `out` (both verified to 1e-12 first);
2. the default two-link scenario (20 s at 1 kHz, monitor off): `satrise.simulate` against the
   same loop in NumPy (the NumPy controller and a NumPy RK4 of the arm);
3. dynamics of the synthetic 7-DoF arm and of the Panda (fingers locked) against Pinocchio,
   from Python, and core against core: Pinocchio C++ (`bash benches/pinocchio_timing.sh`)
   beside satrise's criterion medians (`cargo bench --bench dynamics`);
4. the 7-DoF closed loop (10 s at 1 kHz) against MuJoCo driven from Python, with each
   integrator's accuracy on a 2 s free swing (energy drift, error against a fine-step run);
5. the default scenario compiled in Python (benches/peers.py): a Numba `@njit` loop against
   `satrise.simulate` (monitor off and on), and 1,000 runs over a grid of (beta, gamma2)
   with Numba `prange` and JAX `jit(vmap(scan))` (float64, CPU) against `satrise.sweep`, each
   checked first against satrise (logged u, and the sweep's metrics run by run).

Installs nothing: a missing peer (pinocchio, example-robot-data, mujoco, numba, jax) skips its
rows and says so. `--only` runs some sections (sections 3 and 4 build a cargo example). Criterion results are looked up under --criterion, $CARGO_TARGET_DIR/criterion and
target/criterion. Each timing is the median of several timeit repeats.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.metadata
import json
import math
import os
import pathlib
import platform
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import timeit
from typing import Any

REPO = pathlib.Path(__file__).resolve().parent.parent
SCENARIOS = REPO / "crates" / "satrise-sim" / "scenarios"

EXTRAS = {  # module: pip package
    "numpy": "numpy",
    "satrise": "satrise",
    "pinocchio": "pin",
    "example_robot_data": "example-robot-data",
    "mujoco": "mujoco",
    "numba": "numba",
    "jax": "jax",
}


def check_modules() -> dict[str, bool]:
    have = {}
    for mod in EXTRAS:
        try:
            if mod == "example_robot_data":  # 6.x ships only data under cmeel.prefix
                importlib.metadata.version("example-robot-data")
            else:
                importlib.import_module(mod)
            have[mod] = True
        except ImportError:  # PackageNotFoundError is an ImportError
            have[mod] = False
    missing = [m for m, ok in have.items() if not ok]
    if missing:
        pkgs = " ".join(EXTRAS[m] for m in missing)
        print(f"missing: {', '.join(missing)} (pip install {pkgs}); their rows are skipped",
              file=sys.stderr)
    if not (have["numpy"] and have["satrise"]):
        print("numpy and satrise are required", file=sys.stderr)
        sys.exit(2)
    return have


HAVE = check_modules()

import numpy as np  # noqa: E402
import satrise  # noqa: E402

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = None


# ---------------------------------------------------------------------------------------------
# helpers


def fmt_time(s: float) -> str:
    if s >= 1.0:
        return f"{s:.3f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.2f} ms"
    if s >= 1e-6:
        return f"{s * 1e6:.2f} us"
    return f"{s * 1e9:.0f} ns"


def per_call(fn, repeat: int = 7, target: float = 0.05) -> float:
    """Median time of one call of fn over `repeat` timeit repeats of about `target` seconds."""
    timer = timeit.Timer(fn)
    number = 1
    while True:
        t = timer.timeit(number)
        if t >= target / 4 or number >= 1 << 22:
            break
        number *= 4
    number = max(1, int(number * target / max(t, 1e-9)))
    return statistics.median(timer.repeat(repeat, number)) / number


def wall(fn, repeat: int) -> tuple[float, Any]:
    """Median wall time of fn() over `repeat` runs, and the last result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def ratio(peer: float | None, ours: float | None) -> str:
    if peer is None or ours is None:
        return ""
    return f"{peer / ours:.2f}"


ROWS: list[tuple[str, str, str, str]] = []
NOTES: list[str] = []


def row(what: str, ours: str, peer: str, r: str = "") -> None:
    ROWS.append((what, ours, peer, r))
    print(f"  {what}: {ours} | {peer} | {r}", file=sys.stderr, flush=True)


def load_toml(path: pathlib.Path) -> dict:
    with open(path, "rb") as f:
        return tomllib.load(f)


# criterion ------------------------------------------------------------------------------------


def criterion_index(extra: str | None) -> dict[str, float]:
    """full_id -> median (ns) over the first criterion directory that holds each benchmark."""
    roots = []
    if extra:
        roots.append(pathlib.Path(extra))
    if os.environ.get("CARGO_TARGET_DIR"):
        roots.append(pathlib.Path(os.environ["CARGO_TARGET_DIR"]) / "criterion")
    roots.append(REPO / "target" / "criterion")
    index: dict[str, float] = {}
    for root in roots:
        for meta in sorted(root.glob("**/new/benchmark.json")):
            try:
                full_id = json.loads(meta.read_text())["full_id"]
                est = json.loads((meta.parent / "estimates.json").read_text())
            except (OSError, KeyError, ValueError):
                continue
            index.setdefault(full_id, est["median"]["point_estimate"])
    return index


# ---------------------------------------------------------------------------------------------
# the law in NumPy, as a researcher would write it


class NumpySatRise:
    """Saturated RISE, derived law, forward Euler on (w, s) = (Tanh v, Tanh ef), clamped.

    With per-joint bounds G1 = diag(gamma1) the derived law is
    h = G1^-1 [M G1 x - Mdot G1 e2] + beta sgn(e2), x = a2 tanh(e2) + a3 e2 + a1 sech2(e1) e2
    + g2 e2 (the plain formula when all gamma1_i are equal).
    """

    def __init__(self, a1, a2, a3, gamma1, g2, beta, n):
        self.a1, self.a2, self.a3, self.g2, self.beta = a1, a2, a3, g2, beta
        self.g1 = np.broadcast_to(np.asarray(gamma1, dtype=float), (n,)).copy()
        self.w = np.zeros(n)
        self.s = np.zeros(n)

    def update(self, q, qdot, qd, qd_dot, M, Mdot, dt):
        g1 = self.g1
        e1 = qd - q
        t1 = np.tanh(e1)
        e2 = (qd_dot - qdot) + self.a1 * t1 + self.s
        t2 = np.tanh(e2)
        x = self.a2 * t2 + (self.a3 + self.g2) * e2 + self.a1 * (1.0 - t1 * t1) * e2
        h = (M @ (g1 * x) - Mdot @ (g1 * e2)) / g1 + self.beta * np.sign(e2)
        s_dot = -g1 * e2 + t1 - self.g2 * self.s
        self.w = np.clip(self.w + dt * h, -1.0, 1.0)
        self.s = np.clip(self.s + dt * s_dot, -1.0, 1.0)
        return g1 * self.w


def gains_of(ctrl: dict):
    return (ctrl["alpha1"], ctrl["alpha2"], ctrl["alpha3"], ctrl["gamma1"], ctrl["gamma2"],
            ctrl["beta"])


class Trajectory:
    """qd_i = offset + A sin(w t + phi) (1 - exp(-c t^3)) and its derivative."""

    def __init__(self, joints):
        for j in joints:
            if j.get("kind", "sine") != "sine":
                raise ValueError(f"trajectory kind {j['kind']} not implemented here")
        self.off = np.array([j.get("offset", 0.0) for j in joints])
        self.a = np.array([j["amplitude"] for j in joints])
        self.w = np.array([j["omega"] for j in joints])
        self.ph = np.array([j.get("phase", 0.0) for j in joints])
        self.has_c = np.array([j.get("start_rate") is not None for j in joints])
        self.c = np.array([j.get("start_rate") or 0.0 for j in joints])

    def __call__(self, t):
        arg = self.w * t + self.ph
        sn, cs = np.sin(arg), np.cos(arg)
        if t > 0:
            e = np.exp(-self.c * t**3)
            f, f1 = 1.0 - e, 3.0 * self.c * t * t * e
        else:
            f, f1 = np.zeros_like(self.c), np.zeros_like(self.c)
        f = np.where(self.has_c, f, 1.0)
        f1 = np.where(self.has_c, f1, 0.0)
        return self.off + self.a * sn * f, self.a * self.w * cs * f + self.a * sn * f1


class Disturbance:
    """d_i(t) = sum of A sin(w t + phi) and constants."""

    def __init__(self, joints):
        self.terms = []
        for i, terms in enumerate(joints):
            for term in terms:
                kind = term["kind"]
                if kind not in ("sine", "constant"):
                    raise ValueError(f"disturbance kind {kind} not implemented here")
                self.terms.append((i, kind, term["amplitude"], term.get("omega", 0.0),
                                   term.get("phase", 0.0)))
        self.n = len(joints)

    def __call__(self, t):
        d = np.zeros(self.n)
        for i, kind, a, w, ph in self.terms:
            d[i] += a * np.sin(w * t + ph) if kind == "sine" else a
        return d


# ---------------------------------------------------------------------------------------------
# 1. the controller update


def random_inputs(rng, n):
    a = rng.normal(size=(n, n))
    M = a @ a.T + n * np.eye(n)
    b = rng.normal(size=(n, n))
    Mdot = 0.5 * (b + b.T)
    vec = lambda s=1.0: s * rng.normal(size=n)  # noqa: E731
    return vec(0.5), vec(), vec(0.5), vec(), M, Mdot


_NUMBA_UPDATE = None


def numba_update():
    """The law of NumpySatRise as one Numba `@njit` function updating (w, s) and writing the
    torque into `out` in place (checked against satrise before it is timed)."""
    global _NUMBA_UPDATE
    if _NUMBA_UPDATE is not None:
        return _NUMBA_UPDATE
    from numba import njit

    @njit(fastmath=False, error_model="numpy", cache=False)
    def update(w, s, g1, a1, a2, a3, g2, beta, q, qdot, qd, qd_dot, M, Mdot, dt, out):
        n = q.shape[0]
        x = np.empty(n)
        e2 = np.empty(n)
        t1 = np.empty(n)
        for i in range(n):
            e1 = qd[i] - q[i]
            t1[i] = np.tanh(e1)
            e2[i] = (qd_dot[i] - qdot[i]) + a1 * t1[i] + s[i]
            t2 = np.tanh(e2[i])
            x[i] = g1[i] * (a2 * t2 + (a3 + g2) * e2[i] + a1 * (1.0 - t1[i] * t1[i]) * e2[i])
        for i in range(n):
            acc = 0.0
            for j in range(n):
                acc += M[i, j] * x[j] - Mdot[i, j] * (g1[j] * e2[j])
            h = acc / g1[i] + beta * np.sign(e2[i])
            s_dot = -g1[i] * e2[i] + t1[i] - g2 * s[i]
            w[i] = min(1.0, max(-1.0, w[i] + dt * h))
            s[i] = min(1.0, max(-1.0, s[i] + dt * s_dot))
            out[i] = g1[i] * w[i]

    _NUMBA_UPDATE = update
    return update


def check_numba_update(a1, a2, a3, g2, beta, rng) -> float:
    """max |u_numba - u_satrise| over 20 consecutive random updates at n = 2 and 7."""
    nb = numba_update()
    worst = 0.0
    for n in (2, 7):
        gamma1 = [30.0, 8.0] if n == 2 else [90.0, 80.0, 70.0, 60.0, 50.0, 40.0, 30.0]
        ours = satrise.Controller(satrise.Gains(a1, a2, a3, gamma1, g2, beta))
        w, s, g1, out = np.zeros(n), np.zeros(n), np.array(gamma1), np.zeros(n)
        for _ in range(20):
            args = random_inputs(rng, n)
            nb(w, s, g1, a1, a2, a3, g2, beta, *args, 1e-3, out)
            worst = max(worst, float(np.max(np.abs(out - ours.update(*args, 1e-3)))))
    return worst


def bench_controller(crit, quick):
    base = load_toml(SCENARIOS / "default.toml")["controller"]
    a1, a2, a3, _, g2, beta = gains_of(base)
    rng = np.random.default_rng(1)
    worst = 0.0
    for n in (2, 7):
        gamma1 = base["gamma1"] if n == 2 else [90.0, 80.0, 70.0, 60.0, 50.0, 40.0, 30.0]
        for trial in range(3):
            ours = satrise.Controller(satrise.Gains(a1, a2, a3, gamma1, g2, beta))
            peer = NumpySatRise(a1, a2, a3, gamma1, g2, beta, n)
            for _ in range(20):  # a few consecutive updates, so the states (w, s) are compared too
                args = random_inputs(rng, n)
                u1 = ours.update(*args, 1e-3)
                u2 = peer.update(*args, 1e-3)
                worst = max(worst, float(np.max(np.abs(u1 - u2))))
    if worst > 1e-12:
        raise SystemExit(f"NumPy controller disagrees with satrise: max |du| = {worst:.3e}")
    NOTES.append(f"NumPy controller = satrise to {worst:.1e} N m (max |u| difference, 120 random "
                 "updates, n = 2 and 7)")
    row("controller check: max abs(u_numpy - u_satrise), 120 random updates", "",
        f"{worst:.1e} N m (tolerance 1e-12)")
    if HAVE["numba"]:
        worst_nb = check_numba_update(a1, a2, a3, g2, beta, rng)
        if worst_nb > 1e-12:
            raise SystemExit(f"Numba controller disagrees with satrise: max |du| = {worst_nb:.3e}")
        row("controller check: max abs(u_numba - u_satrise), 40 random updates", "",
            f"{worst_nb:.1e} N m (tolerance 1e-12)")
    for n in (2, 7):
        gamma1 = base["gamma1"] if n == 2 else [90.0, 80.0, 70.0, 60.0, 50.0, 40.0, 30.0]
        args = random_inputs(np.random.default_rng(n), n)
        ours = satrise.Controller(satrise.Gains(a1, a2, a3, gamma1, g2, beta))
        peer = NumpySatRise(a1, a2, a3, gamma1, g2, beta, n)
        rep = 3 if quick else 7
        t_np = per_call(lambda: peer.update(*args, 1e-3), rep)
        t_py = per_call(lambda: ours.update(*args, 1e-3), rep)
        t_py_u = per_call(lambda: ours.update(*args, 1e-3, check_m=False), rep)
        row(f"controller update n = {n}, f64, from Python (SPD check on)",
            fmt_time(t_py), f"NumPy {fmt_time(t_np)}", ratio(t_np, t_py))
        row(f"controller update n = {n}, f64, from Python (`check_m=False`)",
            fmt_time(t_py_u), f"NumPy {fmt_time(t_np)}", ratio(t_np, t_py_u))
        out = np.zeros(n)
        t_into = per_call(lambda: ours.update_into(out, *args, 1e-3), rep)
        row(f"controller `update_into(out, ...)` n = {n}, f64, from Python (SPD check on)",
            fmt_time(t_into), f"NumPy {fmt_time(t_np)}", ratio(t_np, t_into))
        if HAVE["numba"]:
            nb_update = numba_update()
            w, s = np.zeros(n), np.zeros(n)
            g1 = np.broadcast_to(np.asarray(gamma1, dtype=float), (n,)).copy()
            call = lambda: nb_update(w, s, g1, a1, a2, a3, g2, beta, *args, 1e-3, out)  # noqa: E731
            call()
            t_nb = per_call(call, rep)
            row(f"controller update n = {n}, f64: a Numba `@njit` function writing into `out` "
                "(no SPD check) against `update_into`", fmt_time(t_into), f"Numba {fmt_time(t_nb)}",
                ratio(t_nb, t_into))
        else:
            row(f"controller update n = {n}, Numba", "", "skipped: numba missing (pip install numba)")
        key = f"controller_update/f64/n={n}/checked/derived"
        if key in crit:
            t_rs = crit[key] * 1e-9
            row(f"controller update n = {n}, f64, Rust core (criterion `{key}`)",
                fmt_time(t_rs), f"NumPy {fmt_time(t_np)}", ratio(t_np, t_rs))
        else:
            row(f"controller update n = {n}, Rust core", f"not measured: no criterion result "
                f"`{key}` (run `cargo bench --bench controller`)", f"NumPy {fmt_time(t_np)}")


# ---------------------------------------------------------------------------------------------
# 2. the two-link closed loop

P1, P2, P3 = 3.473, 0.196, 0.242  # satrise.TwoLinkArm() defaults (checked below)
FD2, FS2, K2 = np.array([5.3, 1.1]), np.array([8.45, 2.35]), 10.0


def two_link_m(q):
    c2 = np.cos(q[1])
    return np.array([[P1 + 2 * P3 * c2, P2 + P3 * c2], [P2 + P3 * c2, P2]])


def two_link_mdot(q, qdot):
    a = -P3 * np.sin(q[1]) * qdot[1]
    return np.array([[2 * a, a], [a, 0.0]])


def two_link_vm(q, qdot):
    ps = P3 * np.sin(q[1])
    return np.array([[-ps * qdot[1], -ps * (qdot[0] + qdot[1])], [ps * qdot[0], 0.0]])


def numpy_two_link_run(sc):
    """The default scenario, sampled control (zero-order hold), one RK4 step per period."""
    sim = sc["simulation"]
    dt, T = sim["period"], sim["duration"]
    steps = int(round(T / dt))
    ctrl = NumpySatRise(*gains_of(sc["controller"]), 2)
    traj = Trajectory(sc["trajectory"]["joints"])
    dist = Disturbance(sc["disturbance"]["joints"])

    def f(t, x, tau):
        q, qdot = x[:2], x[2:]
        rhs = tau - dist(t) - two_link_vm(q, qdot) @ qdot - FD2 * qdot - FS2 * np.tanh(K2 * qdot)
        return np.concatenate([qdot, np.linalg.solve(two_link_m(q), rhs)])

    x = np.concatenate([np.array(sim["q0"], float), np.array(sim["qdot0"], float)])
    Q = np.empty((steps + 1, 2))
    for k in range(steps + 1):
        t = k * dt
        q, qdot = x[:2], x[2:]
        Q[k] = q
        if k == steps:
            break
        qd, qd_dot = traj(t)
        u = ctrl.update(q, qdot, qd, qd_dot, two_link_m(q), two_link_mdot(q, qdot), dt)
        k1 = f(t, x, u)
        k2 = f(t + dt / 2, x + dt / 2 * k1, u)
        k3 = f(t + dt / 2, x + dt / 2 * k2, u)
        k4 = f(t + dt, x + dt * k3, u)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return Q


def bench_two_link(quick):
    sc = load_toml(SCENARIOS / "default.toml")
    arm = satrise.TwoLinkArm()
    qs = np.array([0.3, 1.1])
    assert np.allclose(arm.mass_matrix(qs), two_link_m(qs), rtol=0, atol=1e-14)
    assert np.allclose(arm.friction(np.array([0.2, -0.1])),
                       FD2 * [0.2, -0.1] + FS2 * np.tanh(K2 * np.array([0.2, -0.1])), atol=1e-14)
    path = str(SCENARIOS / "default.toml")
    t_rs, res = wall(lambda: satrise.simulate(path, **{"simulation.monitor": False}),
                     3 if quick else 7)
    t_np, Q = wall(lambda: numpy_two_link_run(sc), 1 if quick else 3)
    T = sc["simulation"]["duration"]
    dq = float(np.max(np.abs(np.asarray(res.q) - Q)))
    row("two-link default scenario, 20 s at 1 kHz, monitor off (wall time)",
        f"`simulate` {fmt_time(t_rs)} ({T / t_rs:,.0f}x real time)",
        f"NumPy loop + NumPy RK4 {fmt_time(t_np)} ({T / t_np:,.0f}x real time)",
        ratio(t_np, t_rs))
    row("two-link: max abs(q_numpy - q_satrise) over the 20 s", "", f"{dq:.1e} rad")


# ---------------------------------------------------------------------------------------------
# 3. dynamics against Pinocchio


def synthetic_urdf() -> str:
    """The URDF of the synthetic 7-DoF arm, from the cargo example."""
    env = dict(os.environ)
    out = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "--example", "print_synthetic_arm", "--", "7"],
        cwd=REPO, env=env, capture_output=True, text=True, check=True, timeout=900)
    return out.stdout


def panda_path() -> pathlib.Path:
    import sysconfig

    return (pathlib.Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
            / "example-robot-data" / "robots" / "panda_description" / "urdf" / "panda.urdf")


def bench_dynamics_python(name, urdf_path, locked, quick):
    import pinocchio as pin

    full = pin.buildModelFromUrdf(str(urdf_path))
    if locked:
        ids = [full.getJointId(j) for j in locked]
        model = pin.buildReducedModel(full, ids, pin.neutral(full))
    else:
        model = full
    data = model.createData()
    ours = satrise.UrdfRobot.from_file(urdf_path, locked={j: 0.0 for j in locked} or None)
    names = [model.names[i] for i in range(1, model.njoints)]
    assert names == ours.joint_names, (names, ours.joint_names)
    n = ours.dof
    q = np.array([0.3 + 0.1 * i for i in range(n)])
    v = np.array([0.5 - 0.07 * i for i in range(n)])
    a = np.array([-0.2 + 0.05 * i for i in range(n)])
    z = np.zeros(n)
    # same model? (Pinocchio's crba fills the upper triangle)
    Mp = pin.crba(model, data, q).copy()
    Mp = np.triu(Mp) + np.triu(Mp, 1).T
    err = max(np.max(np.abs(Mp - ours.mass_matrix(q))),
              np.max(np.abs(pin.rnea(model, data, q, v, a) - ours.rnea(q, v, a))),
              np.max(np.abs(pin.nonLinearEffects(model, data, q, v) - ours.rnea(q, v, z))))
    rep = 3 if quick else 7
    pairs = [
        ("M(q)", lambda: ours.mass_matrix(q), lambda: pin.crba(model, data, q),
         "`mass_matrix`", "`pin.crba`"),
        ("C q' + G", lambda: ours.rnea(q, v, z), lambda: pin.nonLinearEffects(model, data, q, v),
         "`rnea(q, q', 0)`", "`pin.nonLinearEffects`"),
        ("rnea", lambda: ours.rnea(q, v, a), lambda: pin.rnea(model, data, q, v, a),
         "`rnea`", "`pin.rnea`"),
    ]
    for what, f_ours, f_pin, l_ours, l_pin in pairs:
        t_o, t_p = per_call(f_ours, rep), per_call(f_pin, rep)
        row(f"{name}, {what}, from Python", f"{l_ours} {fmt_time(t_o)}",
            f"{l_pin} {fmt_time(t_p)}", ratio(t_p, t_o))
    row(f"{name}: max abs difference satrise - Pinocchio (M, C q' + G, rnea)", "",
        f"{err:.1e}")


def bench_dynamics_core(crit):
    env = dict(os.environ, SATRISE_PYTHON=sys.executable)
    try:
        out = subprocess.run(["bash", "benches/pinocchio_timing.sh"], cwd=REPO, env=env,
                             capture_output=True, text=True, timeout=1200)
    except (OSError, subprocess.TimeoutExpired) as e:
        row("7-DoF, core dynamics (C++ / Rust)", "", f"not measured: {e}")
        return
    pin_ns = {}
    for line in out.stdout.splitlines():
        m = re.fullmatch(r"(\S+) ([0-9.eE+-]+) ns", line.strip())
        if m:
            pin_ns[m.group(1)] = float(m.group(2))
    if out.returncode != 0 or not pin_ns:
        tail = (out.stderr.strip().splitlines() or ["no output"])[-1]
        row("7-DoF, core dynamics (C++ / Rust)", "",
            f"not measured: pinocchio_timing.sh failed ({tail})")
        return
    for what, ours_key, pin_key in [
        ("M(q)", "dynamics/7dof/crba", "crba"),
        ("M + C q' + G", "dynamics/7dof/M_Cqdot_G", "crba+nle"),
        ("rnea", "dynamics/7dof/rnea", "rnea"),
    ]:
        p = pin_ns.get(pin_key)
        p_s = p * 1e-9 if p is not None else None
        peer = f"C++ `{pin_key}` {fmt_time(p_s)}" if p_s else "C++: not in output"
        if ours_key in crit:
            o = crit[ours_key] * 1e-9
            row(f"synthetic 7-DoF, {what}, core (Rust criterion / Pinocchio C++)",
                f"criterion `{ours_key.split('/')[-1]}` {fmt_time(o)}", peer, ratio(p_s, o))
        else:
            row(f"synthetic 7-DoF, {what}, core", "not measured: no criterion result "
                f"`{ours_key}` (run `cargo bench --bench dynamics`)", peer)
    if "nonLinearEffects" in pin_ns:
        row("synthetic 7-DoF, C q' + G alone, core", "(in M + C q' + G)",
            f"C++ `nonLinearEffects` {fmt_time(pin_ns['nonLinearEffects'] * 1e-9)}")


# ---------------------------------------------------------------------------------------------
# 4. the 7-DoF closed loop against MuJoCo

MUJOCO_TAGS = ('<mujoco><compiler discardvisual="true" balanceinertia="false" '
               'fusestatic="false"/></mujoco>')


def strip_dynamics(urdf: str) -> str:
    return re.sub(r"\s*<dynamics[^>]*/>", "", urdf)


def mujoco_model(urdf: str, dt: float, integrator: str, damping: float):
    import mujoco

    xml = re.sub(r"(<robot[^>]*>)", r"\1\n  " + MUJOCO_TAGS, strip_dynamics(urdf), count=1)
    m = mujoco.MjModel.from_xml_string(xml)
    m.opt.timestep = dt
    m.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator}")
    m.jnt_limited[:] = 0  # satrise's plant has no joint-limit forces either
    m.dof_damping[:] = damping  # viscous friction, per joint (MuJoCo: in the integrator)
    m.dof_frictionloss[:] = 0.0
    return m


def mujoco_free_swing(m, q0, T):
    import mujoco

    d = mujoco.MjData(m)
    d.qpos[:] = q0
    dt = m.opt.timestep
    steps = int(round(T / dt))
    every = max(1, int(round(1e-3 / dt)))
    Q, V = [d.qpos.copy()], [d.qvel.copy()]
    for k in range(1, steps + 1):
        mujoco.mj_step(m, d)
        if k % every == 0:
            Q.append(d.qpos.copy())
            V.append(d.qvel.copy())
    return np.array(Q), np.array(V)


def mujoco_closed_loop(m, sc, fs, k_sharp):
    """The saturated RISE controller (satrise.Controller, from Python) around mj_step."""
    import mujoco

    sim = sc["simulation"]
    dt, T = sim["period"], sim["duration"]
    steps = int(round(T / dt))
    n = m.nv
    ctrl = satrise.Controller(satrise.Gains(*gains_of(sc["controller"])))
    traj = Trajectory(sc["trajectory"]["joints"])
    dist = Disturbance(sc["disturbance"]["joints"])
    d = mujoco.MjData(m)
    d.qpos[:] = sim["q0"]
    d.qvel[:] = sim.get("qdot0", np.zeros(n))
    euler = m.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    M = np.zeros((n, n))
    M_prev = None
    Q = np.empty((steps + 1, n))
    for k in range(steps + 1):
        t = k * dt
        if euler:
            mujoco.mj_step1(m, d)  # position/velocity stages at the current state: M(q)
        else:
            mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fullM(m, d, M)
        Mdot = (M - M_prev) / dt if M_prev is not None else np.zeros((n, n))
        M_prev = M.copy()
        q, qdot = d.qpos.copy(), d.qvel.copy()
        Q[k] = q
        if k == steps:
            break
        qd, qd_dot = traj(t)
        u = ctrl.update(q, qdot, qd, qd_dot, M, Mdot, dt)
        d.qfrc_applied[:] = u - dist(t) - fs * np.tanh(k_sharp * qdot)
        if euler:
            mujoco.mj_step2(m, d)
        else:
            mujoco.mj_step(m, d)
    return Q


def bench_mujoco(urdf: str, tmp: pathlib.Path, quick):
    sc = load_toml(SCENARIOS / "synthetic_arm_7dof.toml")
    sim = sc["simulation"]
    T, dt = sim["duration"], sim["period"]
    n = sc["plant"]["dof"]
    # the URDF's friction, damping 0.5 and friction 0.2 on every joint, is satrise's
    # fd q' + fs tanh(k q') with k = 100 s/rad (the URDF robots' default sharpness)
    damping = float(re.findall(r'damping="([0-9.]+)"', urdf)[0])
    fs = float(re.findall(r'friction="([0-9.]+)"', urdf)[0])
    k_sharp = 100.0
    robot = satrise.UrdfRobot.from_string(urdf)
    v = np.linspace(-0.1, 0.1, n)
    assert np.allclose(robot.friction(v), damping * v + fs * np.tanh(k_sharp * v), atol=1e-12)

    # accuracy: free swing, u = 0, no friction, 2 s from q0, energy by satrise's energy()
    free_urdf = strip_dynamics(urdf)
    free_path = tmp / "arm7_frictionless.urdf"
    free_path.write_text(free_urdf)
    free = satrise.UrdfRobot.from_string(free_urdf)
    q0 = np.array(sim["q0"], float)
    T_swing = 2.0

    def swing_scenario(step):
        s = json.loads(json.dumps(sc))
        s["plant"] = {"kind": "urdf", "path": str(free_path)}
        s["disturbance"] = {"joints": [[] for _ in range(n)]}
        s["simulation"].update(duration=T_swing, period=step, monitor=False,
                               actuator_limit=[1e-300] * n,  # u = 0 to the plant
                               decimation=max(1, int(round(1e-3 / step))))
        return s

    ref = satrise.simulate(swing_scenario(1e-5))
    q_ref = np.asarray(ref.q)

    def accuracy(Q, V):
        E = np.array([free.energy(a, b) for a, b in zip(Q, V)])
        return float(np.max(np.abs(E - E[0]))), float(np.max(np.abs(Q - q_ref)))

    ours = satrise.simulate(swing_scenario(1e-3))
    acc_rs = accuracy(np.asarray(ours.q), np.asarray(ours.qdot))
    e_ref = accuracy(q_ref, np.asarray(ref.qdot))[0]

    base = json.loads(json.dumps(sc))
    base["simulation"]["monitor"] = False
    t_rs, res = wall(lambda: satrise.simulate(base), 3 if quick else 5)
    q_rs = np.asarray(res.q)
    qd_rs = np.asarray(res.qd)
    late = int(round(1.0 / dt))  # from t = 1 s, after the saturated transient
    rms = lambda Q: float(np.sqrt(np.mean((qd_rs - Q)[late:] ** 2)))  # noqa: E731
    row("7-DoF, free swing 2 s (u = 0, no friction) at 1 ms: energy drift, max abs(q - q_ref)",
        f"RK4: {acc_rs[0]:.1e} J, {acc_rs[1]:.1e} rad", "(MuJoCo rows below)")
    row("7-DoF closed loop, 10 s at 1 kHz, monitor off (wall time)",
        f"`simulate` (RK4) {fmt_time(t_rs)} ({T / t_rs:,.0f}x real time), RMS e1 "
        f"(t >= 1 s) {rms(q_rs):.1e} rad", "(MuJoCo rows below)")
    ke = max(0.5 * b @ free.mass_matrix(a) @ b for a, b in zip(q_ref, np.asarray(ref.qdot)))
    NOTES.append(f"free swing: reference = satrise RK4 at 0.01 ms (its own energy drift "
                 f"{e_ref:.1e} J); the swing reaches a kinetic energy of {ke:.1f} J; energies "
                 "from satrise's `energy()` on each engine's states")

    if not HAVE["mujoco"]:
        row("7-DoF closed loop against MuJoCo", "", "skipped: mujoco missing "
            "(pip install mujoco)")
        return
    import mujoco

    try:
        fine = mujoco_model(free_urdf, 1e-5, "RK4", 0.0)
    except Exception as e:  # noqa: BLE001
        row("7-DoF closed loop against MuJoCo", "", f"not measured: MuJoCo cannot load the "
            f"URDF ({e})")
        return
    qf, _ = mujoco_free_swing(fine, q0, T_swing)
    row("7-DoF model agreement: max abs(q) MuJoCo RK4 0.01 ms - satrise RK4 0.01 ms, free swing",
        "", f"{np.max(np.abs(qf - q_ref)):.1e} rad")
    for integ, label in [("EULER", "semi-implicit Euler (default)"), ("RK4", "RK4")]:
        mf = mujoco_model(free_urdf, dt, integ, 0.0)
        Qm, Vm = mujoco_free_swing(mf, q0, T_swing)
        e_m, dq_m = accuracy(Qm, Vm)
        row(f"7-DoF, free swing 2 s at 1 ms, MuJoCo {label}: energy drift, max abs(q - q_ref)",
            f"RK4: {acc_rs[0]:.1e} J, {acc_rs[1]:.1e} rad", f"{e_m:.1e} J, {dq_m:.1e} rad")
        if integ == "EULER":  # first order: how far must the step shrink?
            drifts = []
            for step in (1e-4, 1e-5):
                Qs, Vs = mujoco_free_swing(mujoco_model(free_urdf, step, integ, 0.0), q0, T_swing)
                drifts.append(f"{accuracy(Qs, Vs)[0]:.1e} J at {step * 1e3:g} ms")
            row("7-DoF, free swing 2 s, MuJoCo semi-implicit Euler at smaller steps: energy drift",
                "", ", ".join(drifts))
        mc = mujoco_model(urdf, dt, integ, damping)
        t_m, Qc = wall(lambda: mujoco_closed_loop(mc, sc, fs, k_sharp), 1 if quick else 3)
        row(f"7-DoF closed loop 10 s at 1 kHz: MuJoCo {label} + `Controller.update` in Python",
            f"`simulate` {fmt_time(t_rs)} ({T / t_rs:,.0f}x real time)",
            f"{fmt_time(t_m)} ({T / t_m:,.0f}x real time), RMS e1 (t >= 1 s) {rms(Qc):.1e} rad; max "
            f"abs(q - q_satrise) {np.max(np.abs(Qc - q_rs)):.1e} rad, "
            f"{np.max(np.abs(Qc - q_rs)[late:]):.1e} rad after 1 s", ratio(t_m, t_rs))


# ---------------------------------------------------------------------------------------------
# 5. the default scenario compiled in Python: Numba and JAX (benches/peers.py)


def bench_peers(quick):
    import peers

    load0 = os.getloadavg()[0]
    sc = load_toml(SCENARIOS / "default.toml")
    p = peers.pack(sc)
    T = sc["simulation"]["duration"]
    off, on = {"simulation.monitor": False}, {"simulation.monitor": True}
    u_rs = np.asarray(satrise.simulate(None, **off).u)
    rep = 3 if quick else 7
    t_off, _ = wall(lambda: satrise.simulate(None, **off), rep)
    t_on, _ = wall(lambda: satrise.simulate(None, **on), rep)
    # the grid: gamma2 fastest, as satrise.sweep orders it
    if quick:
        betas, gamma2s = np.arange(10.0, 50.0, 4.0), np.arange(20.0, 70.0, 5.0)
    else:
        betas, gamma2s = np.arange(10.0, 50.0, 1.0), np.arange(20.0, 70.0, 2.0)
    n_runs = len(betas) * len(gamma2s)
    rows = peers.grid_params(p, betas, gamma2s)
    grid = {"controller.beta": betas, "controller.gamma2": gamma2s}
    what_grid = (f"{n_runs:,} runs of the default scenario (beta {betas[0]:g}..{betas[-1]:g} x "
                 f"gamma2 {gamma2s[0]:g}..{gamma2s[-1]:g}, {len(betas)} x {len(gamma2s)})")
    rep_sw = 1 if quick else 3
    t_sw_off, table = wall(lambda: satrise.sweep(
        base=None, grid={**grid, "simulation.monitor": [False]}), rep_sw)
    t_sw_on, _ = wall(lambda: satrise.sweep(
        base=None, grid={**grid, "simulation.monitor": [True]}), rep_sw)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux
    failed = [e for e in table["error"] if e is not None]
    if failed:
        raise SystemExit(f"satrise.sweep: {len(failed)} runs failed, e.g. {failed[0]}")
    metrics_rs = np.column_stack([table["max_u_0"], table["max_u_1"], table["rms_e1"]])
    assert np.array_equal(table["controller.beta"], rows[:, peers.I_BETA])
    assert np.array_equal(table["controller.gamma2"], rows[:, peers.I_GAMMA2])

    NOTES.append(f"section 5: load average {load0:.2f} at its start, peak resident memory "
                 f"{rss:,.0f} MiB after the `satrise.sweep` calls (before Numba and JAX load)")

    def check(name, u_peer, metrics_peer):
        du = float(np.max(np.abs(np.asarray(u_peer) - u_rs)))
        dm = np.max(np.abs(np.asarray(metrics_peer) - metrics_rs), axis=0)
        row(f"{name} check: max abs(u - u_satrise), default run ({len(u_rs):,} samples); max "
            f"abs difference of max_u_0, max_u_1, rms_e1 to `satrise.sweep`'s ({n_runs:,} runs)",
            "",
            f"{du:.1e} N m (target 1e-9); {dm[0]:.1e} N m, {dm[1]:.1e} N m, {dm[2]:.1e} rad")
        if not du < 1e-9:
            raise SystemExit(f"{name} disagrees with satrise: max |du| = {du:.3e} N m")

    def loop_rows(name, t_loop, compile_s):
        for label, t_rs in (("off", t_off), ("on", t_on)):
            row(f"default scenario, 20 s at 1 kHz (wall time): `simulate` monitor {label} / "
                f"{name} loop", f"`simulate` {fmt_time(t_rs)} ({T / t_rs:,.0f}x real time)",
                f"{name} {fmt_time(t_loop)} ({T / t_loop:,.0f}x real time; compile "
                f"{compile_s:.1f} s excluded)", ratio(t_loop, t_rs))

    def sweep_rows(name, t_sweep, compile_s):
        for label, t_rs in (("off", t_sw_off), ("on", t_sw_on)):
            row(f"{what_grid} on {os.cpu_count()} logical CPUs (wall time): `satrise.sweep` "
                f"monitor {label} / {name}", f"`sweep` {fmt_time(t_rs)}",
                f"{name} {fmt_time(t_sweep)} (compile {compile_s:.1f} s excluded)",
                ratio(t_sweep, t_rs))

    if not HAVE["numba"]:
        row("Numba @njit loop and prange sweep", "", "skipped: numba missing (pip install numba)")
    else:
        import numba

        nb = peers.build_numba()
        t0 = time.perf_counter()
        u_nb = nb["run_logged"](p)  # compiles run_logged and run_core
        c_loop = time.perf_counter() - t0
        t0 = time.perf_counter()
        nb["sweep"](rows[:2])  # compiles the prange sweep (any number of rows)
        c_sweep = time.perf_counter() - t0
        m_nb = nb["sweep"](rows)
        check("Numba", u_nb, m_nb)
        t_nb, _ = wall(lambda: nb["run_logged"](p), rep)
        t_nbs, _ = wall(lambda: nb["sweep"](rows), rep_sw)
        loop_rows("Numba `@njit`", t_nb, c_loop)
        sweep_rows(f"Numba `prange` ({numba.get_num_threads()} threads)", t_nbs, c_sweep)

    if not HAVE["jax"]:
        row("JAX jit(vmap(scan)) sweep", "", "skipped: jax missing (pip install jax)")
    else:
        jx = peers.build_jax(peers.n_terms_of(p), int(p[16]))
        jnp = jx["jax"].numpy
        u_jx = np.asarray(jx["run_logged"](jnp.asarray(p)))
        rows_j = jnp.asarray(rows)
        t0 = time.perf_counter()
        compiled = jx["sweep"].lower(rows_j).compile()  # for this batch shape
        c_sweep = time.perf_counter() - t0
        m_jx = np.asarray(compiled(rows_j))
        check("JAX", u_jx, m_jx)
        t_jx, _ = wall(lambda: compiled(rows_j).block_until_ready(), rep_sw)
        dev = jx["jax"].devices()[0]
        sweep_rows(f"JAX `jit(vmap(scan))` float64, {dev.platform.upper()}", t_jx, c_sweep)
    NOTES.append(
        "Numba / JAX peers (benches/peers.py): the default scenario written out in scalar "
        "code, operation for operation as satrise evaluates it (fused multiply-add of the "
        "sines' arguments as Rust's `mul_add`: llvm.fma in Numba, Dekker/Knuth emulation in "
        "JAX), `fastmath=False`; the Numba loop logs u (as `simulate` logs its signals) and "
        "computes max |u| and rms e1 like satrise's metrics; the sweeps return only those "
        "metrics, checked run by run against `satrise.sweep(base=None, grid={...})`. "
        "Compilation excluded from the times (warm-up call first), stated beside each.")


# ---------------------------------------------------------------------------------------------


def cpu_name() -> str:
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="also write the table to this file")
    ap.add_argument("--criterion", help="criterion directory (default: $CARGO_TARGET_DIR/"
                    "criterion, then target/criterion)")
    ap.add_argument("--quick", action="store_true", help="fewer repeats and a 100-run sweep in "
                    "section 5 (for a smoke test)")
    ap.add_argument("--only", default="1,2,3,4,5", help="comma-separated sections to run "
                    "(default all; 3 and 4 build the cargo example print_synthetic_arm)")
    args = ap.parse_args()
    try:
        only = {int(x) for x in args.only.split(",") if x.strip()}
    except ValueError:
        ap.error(f"--only takes section numbers 1-5, got {args.only!r}")
    if not only or not only <= {1, 2, 3, 4, 5}:
        ap.error(f"--only takes section numbers 1-5, got {args.only!r}")
    crit = criterion_index(args.criterion)

    if 1 in only:
        print("1. controller update", file=sys.stderr)
        bench_controller(crit, args.quick)
    if 2 in only:
        print("2. two-link closed loop", file=sys.stderr)
        bench_two_link(args.quick)

    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = pathlib.Path(tmpdir)
        urdf = None
        if only & {3, 4}:
            try:
                urdf = synthetic_urdf()
            except (OSError, subprocess.SubprocessError) as e:
                row("synthetic 7-DoF arm (rows 3, 4)", "", f"not measured: cannot run the cargo "
                    f"example print_synthetic_arm ({e})")
        if urdf is not None:
            arm_path = tmp / "arm7.urdf"
            arm_path.write_text(urdf)
        if 3 in only:
            print("3. dynamics against Pinocchio", file=sys.stderr)
            if not HAVE["pinocchio"]:
                row("dynamics against Pinocchio", "",
                    "skipped: pinocchio missing (pip install pin)")
            else:
                if urdf is not None:
                    bench_dynamics_python("synthetic 7-DoF", arm_path, [], args.quick)
                if not HAVE["example_robot_data"]:
                    row("Panda dynamics", "", "skipped: example-robot-data missing "
                        "(pip install example-robot-data)")
                elif not panda_path().is_file():
                    row("Panda dynamics", "", f"skipped: {panda_path()} not found")
                else:
                    bench_dynamics_python("Panda (fingers locked)", panda_path(),
                                          ["panda_finger_joint1", "panda_finger_joint2"],
                                          args.quick)
                bench_dynamics_core(crit)
        if 4 in only:
            print("4. 7-DoF closed loop against MuJoCo", file=sys.stderr)
            if urdf is not None:
                bench_mujoco(urdf, tmp, args.quick)
    if 5 in only:
        print("5. the default scenario in Numba and JAX", file=sys.stderr)
        bench_peers(args.quick)

    versions = [f"Python {platform.python_version()}", f"numpy {np.__version__}",
                f"satrise {satrise.__version__}"]
    for mod in ("pinocchio", "mujoco", "numba", "jax"):
        if HAVE[mod]:
            versions.append(f"{mod} {importlib.import_module(mod).__version__}")
    lines = [
        f"Machine: {cpu_name()}, {os.cpu_count()} logical CPUs, load average "
        f"{os.getloadavg()[0]:.2f} at the end; {', '.join(versions)}.",
        "",
        "| measurement | satrise | peer | peer / satrise |",
        "|---|---|---|---|",
    ]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in ROWS]
    notes = [
        "peer / satrise = the peer's time over satrise's; above 1, satrise is faster.",
        *NOTES,
        "two-link loops: controller at each t_k = k dt with M, Mdot of the exact model, torque "
        "held over the period, one RK4 step per period with d(t) at the stages; same gains, "
        "trajectory, disturbance (read from default.toml).",
        "7-DoF: satrise `simulate` = RK4 on its own RNEA/CRBA dynamics, friction "
        "fd q' + fs tanh(100 q') and d(t) at every stage. MuJoCo = `mj_step` on the same URDF "
        "(`from_xml_string`, `<mujoco><compiler .../></mujoco>` added, `<dynamics>` removed, "
        "joint limits off), opt.integrator EULER (semi-implicit; joint damping fd implicit) or "
        "RK4, 1 ms; u - d(t_k) - fs tanh(100 q'_k) applied as `qfrc_applied`, held over the "
        "step; M from `mj_fullM`, Mdot by backward difference of M; the controller is "
        "`satrise.Controller.update` called from Python in both MuJoCo loops.",
    ]
    lines += [""] + [f"- {note}" for note in notes]
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if args.out:
        pathlib.Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
