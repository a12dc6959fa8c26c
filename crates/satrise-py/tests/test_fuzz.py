"""Fuzzing the Python API with Hypothesis: the controller, the plants, the gains and the
scenario dicts get generated values (NaN, infinities, 1e308, subnormals, wrong types,
wrong shapes). Every call either returns or raises one of satrise's typed errors, a
ValueError or a TypeError; anything else (OverflowError, PanicException, a crash) fails.
Every torque the controller returns satisfies |u_i| <= gamma1_i.

The examples are derandomized (the same on every run) and their number is bounded, so the
whole file runs in a few seconds (SATRISE_FUZZ_EXAMPLES=n for a longer random campaign).
"""

from __future__ import annotations

import os
from typing import Any, Callable

import numpy as np

import hypothesis
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import satrise

EXPECTED = (satrise.SatriseError, ValueError, TypeError)

# SATRISE_FUZZ_EXAMPLES=20000 runs a longer, random (not derandomized) campaign locally.
_DEEP = os.environ.get("SATRISE_FUZZ_EXAMPLES")
FUZZ = settings(
    max_examples=int(_DEEP) if _DEEP else 400,
    deadline=None,
    derandomize=not _DEEP,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)

# Floats a user (or a bug upstream) can produce: ordinary ones, extremes, NaN and infinities.
EXTREME = st.sampled_from([0.0, -0.0, 1.0, -1.0, 1e-300, 5e-324, 1e10, -1e10, 1e154, 1e200, -1e200, 1e308, -1e308, float("nan"), float("inf"), float("-inf")])
ANY_FLOAT = st.one_of(st.floats(allow_nan=True, allow_infinity=True), EXTREME)
MODERATE = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)
POSITIVE = st.one_of(st.floats(min_value=1e-3, max_value=1e3), EXTREME)
GAIN = st.one_of(st.floats(0.01, 100.0), st.floats(0.01, 100.0), st.floats(0.01, 100.0), EXTREME)
JUNK = st.one_of(st.none(), st.text(max_size=3), st.booleans(), st.integers(-(2**70), 2**70), st.just([]), st.just({}), st.just(object()))


def vector(n: int, elements: st.SearchStrategy[float] = ANY_FLOAT) -> st.SearchStrategy[Any]:
    """Mostly vectors of length n, sometimes another length, a scalar or junk."""
    return st.one_of(
        st.lists(elements, min_size=n, max_size=n),
        st.lists(elements, min_size=n, max_size=n).map(np.array),
        st.lists(elements, max_size=4),
        elements,
        JUNK,
    )


def matrix(n: int, elements: st.SearchStrategy[float] = ANY_FLOAT) -> st.SearchStrategy[Any]:
    return st.one_of(
        st.lists(st.lists(elements, min_size=n, max_size=n), min_size=n, max_size=n),
        st.lists(elements, min_size=n * n, max_size=n * n).map(lambda v: np.array(v).reshape(n, n)),
        vector(n, elements),
    )


def call(f: Callable[[], Any]) -> tuple[Any, BaseException | None]:
    """f() or the expected error it raised; any other exception propagates (the test fails)."""
    try:
        out = f()
    except EXPECTED as e:
        assert type(e).__name__ != "PanicException", e
        hypothesis.event(type(e).__name__)
        return None, e
    hypothesis.event("returned")
    return out, None


def spd(n: int, scale: float, off: float) -> np.ndarray:
    """A symmetric, diagonally dominant (so positive definite) inertia matrix."""
    return np.eye(n) * scale + off * (np.ones((n, n)) - np.eye(n)) / n


@FUZZ
@given(
    n=st.integers(1, 4),
    gains=st.one_of(st.tuples(*[st.floats(0.01, 1e4)] * 6), st.tuples(*[GAIN] * 6)),
    law=st.sampled_from(["derived", "as_printed"]),
    data=st.data(),
)
def test_controller_output_is_bounded_or_a_typed_error(n: int, gains: tuple[float, ...], law: str, data: Any) -> None:
    a1, a2, a3, g1, g2, beta = gains
    g, err = call(lambda: satrise.Gains(a1, a2, a3, g1, g2, beta, dof=n))
    if err is not None:
        return
    c = satrise.Controller(g, law)
    gamma1 = np.asarray(g.gamma1)
    for _ in range(data.draw(st.integers(1, 5))):
        good = data.draw(st.booleans())
        el = MODERATE if good else ANY_FLOAT
        q = data.draw(st.lists(el, min_size=n, max_size=n) if good else vector(n))
        qdot = data.draw(st.lists(el, min_size=n, max_size=n) if good else vector(n))
        qd = data.draw(st.lists(el, min_size=n, max_size=n) if good else vector(n))
        qd_dot = data.draw(st.lists(el, min_size=n, max_size=n) if good else vector(n))
        m = spd(n, data.draw(st.floats(0.1, 10.0)), data.draw(st.floats(0.0, 0.05))) if good else data.draw(matrix(n))
        mdot = np.zeros((n, n)) if good else data.draw(matrix(n))
        dt = data.draw(st.one_of(st.floats(1e-5, 1e-1), ANY_FLOAT, JUNK) if not good else st.floats(1e-5, 1e-1))
        check_m = data.draw(st.booleans())
        u, err = call(lambda: c.update(q, qdot, qd, qd_dot, m, mdot, dt, check_m=check_m))
        if err is None:
            u = np.asarray(u)
            assert u.shape == (n,)
            assert np.all(np.isfinite(u)), u
            assert np.all(np.abs(u) <= gamma1), (u, gamma1)
        torque = np.asarray(c.torque)
        assert np.all(np.abs(torque) <= gamma1), (torque, gamma1)
        if c.mode == "faulted" and data.draw(st.booleans()):
            c.reset()


PLANT_ARGS = st.one_of(ANY_FLOAT, JUNK, st.tuples(ANY_FLOAT, ANY_FLOAT), st.lists(ANY_FLOAT, max_size=3))


@FUZZ
@given(kind=st.sampled_from(["two_link", "pendulum", "n_link"]), data=st.data())
def test_plants_return_finite_values_or_typed_errors(kind: str, data: Any) -> None:
    if kind == "two_link":
        kw = data.draw(st.dictionaries(st.sampled_from(["p1", "p2", "p3", "fd", "fs", "friction_sharpness"]), PLANT_ARGS, max_size=3))
        plant, err = call(lambda: satrise.TwoLinkArm(**kw))
    elif kind == "pendulum":
        length, mass = data.draw(PLANT_ARGS), data.draw(PLANT_ARGS)
        kw = data.draw(st.dictionaries(st.sampled_from(["viscous", "coulomb", "gravity"]), PLANT_ARGS, max_size=2))
        plant, err = call(lambda: satrise.Pendulum(length, mass, **kw))
    else:
        links = data.draw(st.lists(st.one_of(st.tuples(POSITIVE, POSITIVE), st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT), JUNK), min_size=0, max_size=4))
        plant, err = call(lambda: satrise.NLinkArm(links, gravity=data.draw(st.one_of(st.just(9.81), ANY_FLOAT))))
    if err is not None:
        return
    n = plant.dof
    for _ in range(4):
        good = data.draw(st.booleans())
        el = st.floats(-1e3, 1e3) if good else ANY_FLOAT
        a, b, c = (data.draw(st.lists(el, min_size=n, max_size=n) if good else vector(n)) for _ in range(3))
        method = data.draw(st.sampled_from(["mass_matrix", "mass_matrix_dot", "coriolis_matrix", "coriolis_product", "gravity", "friction", "inverse_dynamics", "forward_dynamics", "energy"]))
        args = {"mass_matrix": (a,), "gravity": (a,), "friction": (b,), "inverse_dynamics": (a, b, c), "forward_dynamics": (a, b, c)}.get(method, (a, b))
        out, err = call(lambda: getattr(plant, method)(*args))
        if err is None:
            assert np.all(np.isfinite(np.asarray(out))), (method, args, out)


@FUZZ
@given(
    gamma1=st.one_of(POSITIVE, st.lists(POSITIVE, min_size=1, max_size=3), JUNK),
    m_lower=st.one_of(POSITIVE, JUNK),
    zeta_nd1=st.one_of(POSITIVE, JUNK),
    zeta_nd2=st.one_of(POSITIVE, JUNK),
    extra=st.dictionaries(st.sampled_from(["zeta", "margin", "gamma_a_fraction", "alpha1", "alpha2", "alpha3", "gamma2", "beta"]), st.one_of(POSITIVE, JUNK), max_size=3),
    inertia=st.one_of(POSITIVE, JUNK),
    dof=st.one_of(st.none(), st.integers(-5, 10), st.integers(-(2**70), 2**70), JUNK),
)
def test_gain_design_returns_or_raises_typed_errors(gamma1: Any, m_lower: Any, zeta_nd1: Any, zeta_nd2: Any, extra: dict[str, Any], inertia: Any, dof: Any) -> None:
    d, err = call(lambda: satrise.design_gains(gamma1, m_lower=m_lower, zeta_nd1=zeta_nd1, zeta_nd2=zeta_nd2, **extra))
    if err is None:
        g = d.gains
        assert d.report.all_hold
        assert np.all(np.isfinite(np.asarray(g.gamma1)))
        rate, err = call(lambda: satrise.lyapunov_origin_rate(g, inertia))
        if err is None:
            assert np.isfinite(rate)
        zeta = extra.get("zeta", d.zeta)
        call(lambda: satrise.check_conditions(g, m_lower=m_lower, zeta_nd1=zeta_nd1, zeta_nd2=zeta_nd2, zeta=zeta))
    call(lambda: satrise.Gains(1.0, 1.0, 1.0, gamma1, 1.0, 1.0, dof=dof))


TERM = st.fixed_dictionaries(
    {"kind": st.sampled_from(["sine", "constant", "gaussian", "bump", "nonsense"])},
    optional={"amplitude": ANY_FLOAT, "omega": ANY_FLOAT, "phase": ANY_FLOAT, "center": ANY_FLOAT, "width": ANY_FLOAT, "half_width": ANY_FLOAT},
)
JOINT = st.one_of(
    st.fixed_dictionaries({"kind": st.just("sine"), "amplitude": MODERATE, "omega": MODERATE}, optional={"start_rate": ANY_FLOAT, "phase": ANY_FLOAT, "offset": ANY_FLOAT}),
    st.fixed_dictionaries({"kind": st.just("point_to_point"), "start": MODERATE, "end": MODERATE, "duration": ANY_FLOAT}, optional={"t0": ANY_FLOAT}),
    st.fixed_dictionaries({"kind": st.just("constant"), "value": ANY_FLOAT}),
)
GARBAGE = st.one_of(ANY_FLOAT, JUNK, st.lists(ANY_FLOAT, max_size=3), st.text(max_size=5))
PAIR = st.lists(ANY_FLOAT, min_size=2, max_size=2)
# Per key: plausible values (often valid, with extremes inside) and, a quarter of the time,
# anything at all.
SCENARIO_VALUES: dict[str, st.SearchStrategy[Any]] = {
    "plant.p1": GAIN,
    "plant.fd": st.lists(GAIN, min_size=1, max_size=3),
    "plant.fs": st.lists(GAIN, min_size=2, max_size=2),
    "plant.friction_sharpness": GAIN,
    "plant.urdf": st.booleans(),
    "controller.law": st.sampled_from(["derived", "as_printed", "printed"]),
    "controller.alpha1": GAIN,
    "controller.alpha2": GAIN,
    "controller.alpha3": GAIN,
    "controller.gamma1": st.one_of(GAIN, st.lists(GAIN, min_size=2, max_size=2)),
    "controller.gamma2": GAIN,
    "controller.beta": GAIN,
    "trajectory.joints": st.lists(JOINT, min_size=2, max_size=2),
    "disturbance.joints": st.lists(st.lists(TERM, max_size=2), min_size=2, max_size=2),
    "simulation.mode": st.sampled_from(["sampled", "continuous", "hybrid"]),
    "simulation.period": st.one_of(st.floats(1e-4, 1e-2), EXTREME),
    "simulation.substeps": st.integers(-2, 8),
    "simulation.q0": PAIR,
    "simulation.qdot0": PAIR,
    "metrics.window_start": st.one_of(st.floats(0.0, 0.02), EXTREME),
    "metrics.saturation_threshold": st.one_of(st.floats(0.0, 1.0), EXTREME),
}


def scenario_value(key: str) -> st.SearchStrategy[Any]:
    plausible = SCENARIO_VALUES[key]
    return st.one_of(plausible, plausible, plausible, GARBAGE)


@FUZZ
@given(keys=st.lists(st.sampled_from(sorted(SCENARIO_VALUES)), min_size=1, max_size=4, unique=True), data=st.data())
def test_scenario_dicts_run_or_raise_typed_errors(keys: list[str], data: Any) -> None:
    overrides: dict[str, Any] = {k: data.draw(scenario_value(k), label=k) for k in keys}
    # A short run: the point is the checks, not the dynamics.
    overrides["simulation.duration"] = 0.02
    if data.draw(st.integers(0, 9), label="compare") == 0:
        # Now and then the whole comparison (the baselines clamp to their limits).
        c, err = call(lambda: satrise.compare(**overrides))
        if err is None:
            for name in c.names:
                res = c[name]
                assert np.all(np.abs(np.asarray(res.u)) <= np.asarray(res.limit)), name
        return
    r, err = call(lambda: satrise.simulate(**overrides))
    if err is None:
        u = np.asarray(r.u)
        limit = np.asarray(r.limit)
        assert np.all(np.isfinite(u))
        assert np.all(np.abs(u) <= limit), (np.abs(u).max(axis=0), limit)
        m = r.metrics
        for key in ("rms_e1", "max_e1", "max_e1_overall", "control_energy"):
            assert np.isfinite(m[key]), (key, m[key])
