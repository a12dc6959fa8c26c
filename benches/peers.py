"""Compiled Python peers of `satrise.simulate` and `satrise.sweep` on the default scenario.

Used by `benches/compare.py` (section 5); needs numpy and satrise, and optionally numba and jax
(a missing one skips its rows with a message).

* `numba_run`: the default two-link scenario (sampled control at 1 kHz, zero-order hold, one
  RK4 plant step per period, the "derived" law, friction and disturbance) as one `@njit`
  scalar loop, as a competent user would write it for speed: no arrays in the loop,
  `fastmath=False` (so that it computes what satrise computes, operation for operation).
* `numba_sweep`: the same loop over a grid of gains, `@njit(parallel=True)` with `prange`.
* `jax_sweep`: the same step under `jax.lax.scan`, `jax.vmap` over the grid, `jax.jit`, float64,
  CPU.

Every formula follows satrise's Rust in the order it evaluates (crates/satrise-sim/src/
plants/two_link.rs, plants/friction.rs, trajectory.rs, disturbance.rs, integrator.rs,
simulate.rs; crates/satrise-core/src/law.rs, controller.rs), including the fused multiply-add
of the sines' arguments (`omega.mul_add(t, phase)`), so that the logged torques agree to
rounding. The sweeps return satrise.sweep's `max_u_0`, `max_u_1` and `rms_e1` per run, which
are compared run by run.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

# the arm's parameters when the scenario gives none (satrise.TwoLinkArm(), checked in
# compare.py's section 2): p1, p2, p3, fd, fs, friction sharpness
TWO_LINK_DEFAULTS = {"p1": 3.473, "p2": 0.196, "p3": 0.242, "fd": [5.3, 1.1],
                     "fs": [8.45, 2.35], "friction_sharpness": 10.0}

# packed parameter vector (float64), the same layout for Numba and JAX
#   0..7   plant: p1 p2 p3 fd0 fd1 fs0 fs1 k
#   8..14  gains: alpha1 alpha2 alpha3 gamma1_0 gamma1_1 gamma2 beta
#   15..20 simulation: dt steps q0_0 q0_1 qdot0_0 qdot0_1
#   21     window start of the metrics (the last third of the run)
#   22..33 trajectory, per joint: offset amplitude omega phase has_start start_rate
#   34..   disturbance terms, 5 each: joint kind(0 constant, 1 sine) amplitude omega phase
I_BETA, I_GAMMA2 = 14, 13
N_FIXED = 34


def pack(sc: dict) -> np.ndarray:
    """The packed parameters of a two-link scenario dict (checks what the peers support)."""
    plant = dict(sc["plant"])
    if plant.pop("kind") != "two_link" or plant.pop("urdf", False):
        raise ValueError("the peers implement the analytic two-link plant only")
    pl = {**TWO_LINK_DEFAULTS, **plant}
    ctrl = sc["controller"]
    if ctrl.get("law", "derived") != "derived":
        raise ValueError("the peers implement the derived law only")
    g1 = ctrl["gamma1"]
    g1 = [float(g1)] * 2 if not isinstance(g1, list) else [float(x) for x in g1]
    sim = sc["simulation"]
    if (sim.get("mode", "sampled") != "sampled" or sim.get("substeps", 1) != 1
            or sim.get("delay", False) or sim.get("actuator_limit") is not None
            or sim.get("engine", "rk4") != "rk4" or "measurement" in sc or "model" in sc):
        raise ValueError("the peers implement sampled mode, 1 substep, no delay, no actuator "
                         "clamp, no sensor, model = plant only")
    dt, T = float(sim["period"]), float(sim["duration"])
    steps = max(1, round(T / dt))
    q0 = sim.get("q0", [0.0, 0.0])
    v0 = sim.get("qdot0", [0.0, 0.0])
    p = [pl["p1"], pl["p2"], pl["p3"], *pl["fd"], *pl["fs"], pl["friction_sharpness"],
         ctrl["alpha1"], ctrl["alpha2"], ctrl["alpha3"], *g1, ctrl["gamma2"], ctrl["beta"],
         dt, steps, *q0, *v0, T * 2.0 / 3.0]
    for j in sc["trajectory"]["joints"]:
        if j.get("kind", "sine") != "sine":
            raise ValueError(f"trajectory kind {j['kind']} not implemented in the peers")
        c = j.get("start_rate")
        p += [j.get("offset", 0.0), j["amplitude"], j["omega"], j.get("phase", 0.0),
              0.0 if c is None else 1.0, 0.0 if c is None else c]
    for i, terms in enumerate(sc["disturbance"]["joints"]):
        for term in terms:
            kind = {"constant": 0.0, "sine": 1.0}.get(term["kind"])
            if kind is None:
                raise ValueError(f"disturbance kind {term['kind']} not implemented in the peers")
            p += [i, kind, term["amplitude"], term.get("omega", 0.0), term.get("phase", 0.0)]
    out = np.array(p, dtype=np.float64)
    assert out.size >= N_FIXED and (out.size - N_FIXED) % 5 == 0
    return out


def grid_params(base: np.ndarray, betas, gamma2s) -> np.ndarray:
    """One packed row per (beta, gamma2), gamma2 fastest (satrise.sweep's grid order)."""
    rows = np.repeat(base[None, :], len(betas) * len(gamma2s), axis=0)
    rows[:, I_BETA] = np.repeat(np.asarray(betas, float), len(gamma2s))
    rows[:, I_GAMMA2] = np.tile(np.asarray(gamma2s, float), len(betas))
    return rows


# ---------------------------------------------------------------------------------------------
# Numba


def build_numba() -> dict[str, Any]:
    """The jitted functions (each compiles at its first call)."""
    from numba import njit, prange, types
    from numba.extending import intrinsic

    @intrinsic
    def fma(typingctx, a, b, c):  # noqa: ARG001
        """llvm.fma.f64: Rust's f64::mul_add (Python's math.fma is 3.13+)."""
        sig = types.float64(types.float64, types.float64, types.float64)

        def codegen(context, builder, signature, args):  # noqa: ARG001
            return builder.fma(*args)

        return sig, codegen

    jit = njit(fastmath=False, error_model="numpy", nogil=True)

    @jit
    def clamp1(x):
        return 1.0 if x > 1.0 else (-1.0 if x < -1.0 else x)

    @jit
    def sgn(x):
        return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)

    @jit
    def reference(p, j, t):
        """qd_j(t) and qd_j'(t) of the smooth-start sine (SmoothSine::derivatives)."""
        b = 22 + 6 * j
        off, a, w, ph, has_c, c = p[b], p[b + 1], p[b + 2], p[b + 3], p[b + 4], p[b + 5]
        arg = fma(w, t, ph)
        s, co = math.sin(arg), math.cos(arg)
        y0 = a * s
        y1 = a * w * co
        if has_c == 0.0:
            f0, f1 = 1.0, 0.0
        elif t <= 0.0:
            f0, f1 = 0.0, 0.0
        else:
            u1 = -3.0 * c * t * t
            e = math.exp(-c * t * t * t)
            f0, f1 = 1.0 - e, -u1 * e
        return off + y0 * f0, y1 * f0 + y0 * f1

    @jit
    def disturbance(p, t):
        d0, d1 = 0.0, 0.0
        for b in range(N_FIXED, p.size, 5):
            a = p[b + 2]
            v = a * math.sin(fma(p[b + 3], t, p[b + 4])) if p[b + 1] == 1.0 else a
            if p[b] == 0.0:
                d0 += v
            else:
                d1 += v
        return d0, d1

    @jit
    def accel(p, t, q2, v1, v2, tau1, tau2):
        """q'' from M q'' + Vm q' + fd q' + fs tanh(k q') = tau - d(t) (closed-form solve)."""
        p1, p2, p3, k = p[0], p[1], p[2], p[7]
        d0, d1 = disturbance(p, t)
        n1, n2 = tau1 - d0, tau2 - d1
        c2 = math.cos(q2)
        m11 = p1 + 2.0 * p3 * c2
        m12 = p2 + p3 * c2
        ps = p3 * math.sin(q2)
        vx = -ps * v2 * v1 + -ps * (v1 + v2) * v2
        vy = ps * v1 * v1
        b1 = n1 - (vx + (p[3] * v1 + p[5] * math.tanh(k * v1)))
        b2 = n2 - (vy + (p[4] * v2 + p[6] * math.tanh(k * v2)))
        det = m11 * p2 - m12 * m12
        return (p2 * b1 - m12 * b2) / det, (m11 * b2 - m12 * b1) / det

    @jit
    def run_core(p, u_log):
        """One run; returns (max|u_0|, max|u_1|, rms_e1); u_log (steps+1, 2) if non-empty."""
        p1, p2, p3 = p[0], p[1], p[2]
        al1, al2, al3, g11, g12, g2, beta = p[8], p[9], p[10], p[11], p[12], p[13], p[14]
        dt, steps = p[15], int(p[16])
        q1, q2, v1, v2 = p[17], p[18], p[19], p[20]
        t_win = p[21]
        log = u_log.shape[0] > 0
        w1 = w2 = s1 = s2 = 0.0
        mu1 = mu2 = 0.0
        sum_sq = 0.0
        n_win = 0
        h = dt
        half = 0.5 * h
        for kk in range(steps + 1):
            t = kk * dt
            qd1, qdd1 = reference(p, 0, t)
            qd2, qdd2 = reference(p, 1, t)
            # the controller's model at the (exact) measurement
            c2 = math.cos(q2)
            m11 = p1 + 2.0 * p3 * c2
            m12 = p2 + p3 * c2
            md = -p3 * math.sin(q2) * v2
            md11 = 2.0 * md
            # law.rs, derived: errors, x, h, s'
            e11, e12 = qd1 - q1, qd2 - q2
            t11, t12 = math.tanh(e11), math.tanh(e12)
            e21 = (qdd1 - v1) + al1 * t11 + s1
            e22 = (qdd2 - v2) + al1 * t12 + s2
            t21, t22 = math.tanh(e21), math.tanh(e22)
            x1 = g11 * (al2 * t21 + (al3 + g2) * e21 + al1 * (1.0 - t11 * t11) * e21)
            x2 = g12 * (al2 * t22 + (al3 + g2) * e22 + al1 * (1.0 - t12 * t12) * e22)
            z1, z2 = g11 * e21, g12 * e22
            h1 = ((m11 * x1 + m12 * x2) / g11 + -(md11 * z1 + md * z2) / g11
                  + beta * sgn(e21))
            h2 = ((m12 * x1 + p2 * x2) / g12 + -(md * z1 + 0.0 * z2) / g12
                  + beta * sgn(e22))
            sd1 = -(g11 * e21) + t11 - g2 * s1
            sd2 = -(g12 * e22) + t12 - g2 * s2
            # controller.rs: forward Euler on (w, s), clamp, u = gamma1 w
            w1, w2 = clamp1(w1 + dt * h1), clamp1(w2 + dt * h2)
            s1, s2 = clamp1(s1 + dt * sd1), clamp1(s2 + dt * sd2)
            u1, u2 = g11 * w1, g12 * w2
            # metrics.rs
            mu1, mu2 = max(mu1, abs(u1)), max(mu2, abs(u2))
            if t >= t_win:
                n_win += 1
                sum_sq += e11 * e11 + e12 * e12
            if log:
                u_log[kk, 0] = u1
                u_log[kk, 1] = u2
            if kk == steps:
                break
            # integrator.rs: one RK4 step of [q; q'] with u held
            a11, a12 = accel(p, t, q2, v1, v2, u1, u2)
            xq2 = q2 + half * v2  # M(q) needs q2 only
            xv1, xv2 = v1 + half * a11, v2 + half * a12
            a21, a22 = accel(p, t + half, xq2, xv1, xv2, u1, u2)
            yq2 = q2 + half * xv2
            yv1, yv2 = v1 + half * a21, v2 + half * a22
            a31, a32 = accel(p, t + half, yq2, yv1, yv2, u1, u2)
            zq2 = q2 + h * yv2
            zv1, zv2 = v1 + h * a31, v2 + h * a32
            a41, a42 = accel(p, t + h, zq2, zv1, zv2, u1, u2)
            h6 = h / 6.0
            q1 += h6 * (v1 + 2.0 * xv1 + 2.0 * yv1 + zv1)
            q2 += h6 * (v2 + 2.0 * xv2 + 2.0 * yv2 + zv2)
            v1 += h6 * (a11 + 2.0 * a21 + 2.0 * a31 + a41)
            v2 += h6 * (a12 + 2.0 * a22 + 2.0 * a32 + a42)
        return mu1, mu2, math.sqrt(sum_sq / max(n_win, 1))

    @jit
    def run_logged(p):
        u = np.empty((int(p[16]) + 1, 2))
        run_core(p, u)
        return u

    @njit(fastmath=False, error_model="numpy", parallel=True)
    def sweep(rows):
        out = np.empty((rows.shape[0], 3))
        no_log = np.empty((0, 2))
        for i in prange(rows.shape[0]):
            a, b, c = run_core(rows[i], no_log)
            out[i, 0], out[i, 1], out[i, 2] = a, b, c
        return out

    return {"run_core": run_core, "run_logged": run_logged, "sweep": sweep}


# ---------------------------------------------------------------------------------------------
# JAX


def build_jax(n_terms: int, steps: int) -> dict[str, Any]:
    """jit(vmap(scan)) over packed parameter rows (shapes fixed by n_terms, steps)."""
    import jax

    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp
    from jax import lax

    def fma(a, b, c):
        """a b + c rounded once (Rust's mul_add), emulated: XLA has no FMA op. Dekker's
        product and Knuth's sum, exact except in double-rounding ties."""
        prod = a * b
        split = 134217729.0  # 2^27 + 1
        ah = a * split
        ah = ah - (ah - a)
        al = a - ah
        bh = b * split
        bh = bh - (bh - b)
        bl = b - bh
        perr = ((ah * bh - prod) + ah * bl + al * bh) + al * bl
        s = prod + c
        bb = s - prod
        serr = (prod - (s - bb)) + (c - bb)
        return s + (serr + perr)

    def reference(p, j, t):
        b = 22 + 6 * j
        off, a, w, ph, has_c, c = (p[b + i] for i in range(6))
        arg = fma(w, t, ph)
        s, co = jnp.sin(arg), jnp.cos(arg)
        y0 = a * s
        y1 = a * w * co
        tp = jnp.where(t > 0.0, t, 1.0)
        u1 = -3.0 * c * tp * tp
        e = jnp.exp(-c * tp * tp * tp)
        f0 = jnp.where(has_c == 0.0, 1.0, jnp.where(t <= 0.0, 0.0, 1.0 - e))
        f1 = jnp.where(has_c == 0.0, 0.0, jnp.where(t <= 0.0, 0.0, -u1 * e))
        return off + y0 * f0, y1 * f0 + y0 * f1

    def disturbance(p, t):
        d = [0.0, 0.0]
        for i in range(n_terms):
            b = N_FIXED + 5 * i
            a = p[b + 2]
            v = jnp.where(p[b + 1] == 1.0, a * jnp.sin(fma(p[b + 3], t, p[b + 4])), a)
            d[0] = d[0] + jnp.where(p[b] == 0.0, v, 0.0)
            d[1] = d[1] + jnp.where(p[b] == 0.0, 0.0, v)
        return d[0], d[1]

    def accel(p, t, q2, v1, v2, tau1, tau2):
        p1, p2, p3, k = p[0], p[1], p[2], p[7]
        d0, d1 = disturbance(p, t)
        n1, n2 = tau1 - d0, tau2 - d1
        c2 = jnp.cos(q2)
        m11 = p1 + 2.0 * p3 * c2
        m12 = p2 + p3 * c2
        ps = p3 * jnp.sin(q2)
        vx = -ps * v2 * v1 + -ps * (v1 + v2) * v2
        vy = ps * v1 * v1
        b1 = n1 - (vx + (p[3] * v1 + p[5] * jnp.tanh(k * v1)))
        b2 = n2 - (vy + (p[4] * v2 + p[6] * jnp.tanh(k * v2)))
        det = m11 * p2 - m12 * m12
        return (p2 * b1 - m12 * b2) / det, (m11 * b2 - m12 * b1) / det

    def run(p, with_log):
        p1, p2, p3 = p[0], p[1], p[2]
        al1, al2, al3, g11, g12, g2, beta = (p[8 + i] for i in range(7))
        dt = p[15]
        h = dt
        half = 0.5 * h

        def step(carry, kk):
            q1, q2, v1, v2, w1, w2, s1, s2, mu1, mu2, sum_sq, n_win = carry
            t = kk * dt
            qd1, qdd1 = reference(p, 0, t)
            qd2, qdd2 = reference(p, 1, t)
            c2 = jnp.cos(q2)
            m11 = p1 + 2.0 * p3 * c2
            m12 = p2 + p3 * c2
            md = -p3 * jnp.sin(q2) * v2
            md11 = 2.0 * md
            e11, e12 = qd1 - q1, qd2 - q2
            t11, t12 = jnp.tanh(e11), jnp.tanh(e12)
            e21 = (qdd1 - v1) + al1 * t11 + s1
            e22 = (qdd2 - v2) + al1 * t12 + s2
            t21, t22 = jnp.tanh(e21), jnp.tanh(e22)
            x1 = g11 * (al2 * t21 + (al3 + g2) * e21 + al1 * (1.0 - t11 * t11) * e21)
            x2 = g12 * (al2 * t22 + (al3 + g2) * e22 + al1 * (1.0 - t12 * t12) * e22)
            z1, z2 = g11 * e21, g12 * e22
            h1 = (m11 * x1 + m12 * x2) / g11 + -(md11 * z1 + md * z2) / g11 + beta * jnp.sign(e21)
            h2 = (m12 * x1 + p2 * x2) / g12 + -(md * z1 + 0.0 * z2) / g12 + beta * jnp.sign(e22)
            sd1 = -(g11 * e21) + t11 - g2 * s1
            sd2 = -(g12 * e22) + t12 - g2 * s2
            w1, w2 = jnp.clip(w1 + dt * h1, -1.0, 1.0), jnp.clip(w2 + dt * h2, -1.0, 1.0)
            s1, s2 = jnp.clip(s1 + dt * sd1, -1.0, 1.0), jnp.clip(s2 + dt * sd2, -1.0, 1.0)
            u1, u2 = g11 * w1, g12 * w2
            mu1, mu2 = jnp.maximum(mu1, jnp.abs(u1)), jnp.maximum(mu2, jnp.abs(u2))
            win = t >= p[21]
            sum_sq = sum_sq + jnp.where(win, e11 * e11 + e12 * e12, 0.0)
            n_win = n_win + jnp.where(win, 1.0, 0.0)
            a11, a12 = accel(p, t, q2, v1, v2, u1, u2)
            xq2 = q2 + half * v2
            xv1, xv2 = v1 + half * a11, v2 + half * a12
            a21, a22 = accel(p, t + half, xq2, xv1, xv2, u1, u2)
            yq2 = q2 + half * xv2
            yv1, yv2 = v1 + half * a21, v2 + half * a22
            a31, a32 = accel(p, t + half, yq2, yv1, yv2, u1, u2)
            zq2 = q2 + h * yv2
            zv1, zv2 = v1 + h * a31, v2 + h * a32
            a41, a42 = accel(p, t + h, zq2, zv1, zv2, u1, u2)
            h6 = h / 6.0
            q1 = q1 + h6 * (v1 + 2.0 * xv1 + 2.0 * yv1 + zv1)
            q2 = q2 + h6 * (v2 + 2.0 * xv2 + 2.0 * yv2 + zv2)
            v1 = v1 + h6 * (a11 + 2.0 * a21 + 2.0 * a31 + a41)
            v2 = v2 + h6 * (a12 + 2.0 * a22 + 2.0 * a32 + a42)
            carry = (q1, q2, v1, v2, w1, w2, s1, s2, mu1, mu2, sum_sq, n_win)
            return carry, (jnp.stack([u1, u2]) if with_log else None)

        z = jnp.zeros((), p.dtype)
        carry0 = (p[17], p[18], p[19], p[20], z, z, z, z, z, z, z, z)
        # the last sample's RK4 step (satrise breaks before it) is computed and discarded
        carry, us = lax.scan(step, carry0, jnp.arange(steps + 1, dtype=p.dtype))
        mu1, mu2, sum_sq, n_win = carry[8:]
        return jnp.stack([mu1, mu2, jnp.sqrt(sum_sq / jnp.maximum(n_win, 1.0))]), us

    run_logged = jax.jit(lambda p: run(p, True)[1])
    sweep = jax.jit(jax.vmap(lambda p: run(p, False)[0]))
    return {"run_logged": run_logged, "sweep": sweep, "jax": jax}


def n_terms_of(p: np.ndarray) -> int:
    return (p.size - N_FIXED) // 5
