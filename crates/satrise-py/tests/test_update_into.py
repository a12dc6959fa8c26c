"""Controller.update_into: the torque written into a caller's float64 array, equal to update
bit for bit; a bad `out` is a typed error naming it, raised before the state changes."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import satrise


def make(n: int = 2) -> satrise.Controller:
    gamma1 = [30.0, 8.0] if n == 2 else list(np.linspace(40.0, 5.0, n))  # n = 8: the runtime-sized path
    return satrise.Controller(satrise.Gains(4.0, 1.0, 20.0, gamma1, 20.0, 2.0))


def inputs(n: int, k: int) -> tuple[Any, ...]:
    rng = np.random.default_rng(k)
    a = rng.normal(size=(n, n))
    m = a @ a.T + n * np.eye(n)
    md = rng.normal(size=(n, n))
    return rng.normal(size=n), rng.normal(size=n), rng.normal(size=n), rng.normal(size=n), m, md + md.T


@pytest.mark.parametrize("n", [1, 2, 7, 8])
@pytest.mark.parametrize("check_m", [True, False])
def test_update_into_equals_update_bit_for_bit(n: int, check_m: bool) -> None:
    a, b = make(n), make(n)
    out = np.full(n, np.nan)
    for k in range(200):
        args = inputs(n, k)
        want = a.update(*args, 1e-3, check_m=check_m)
        assert b.update_into(out, *args, 1e-3, check_m=check_m) is None
        np.testing.assert_array_equal(out, want)
        np.testing.assert_array_equal(b.w, a.w)
        np.testing.assert_array_equal(b.s, a.s)
    assert b.mode == "running"


def test_inputs_of_other_kinds_are_converted_as_update_does() -> None:
    a, b = make(), make()
    q, qd, qdd, qdot, m, md = inputs(2, 0)
    out = np.zeros(2)
    # lists, float32, a Fortran-ordered M, a strided q: converted, same result.
    b.update_into(out, q.astype(np.float32).tolist(), qd, qdd, qdot, np.asfortranarray(m), md.astype(np.float32), 1e-3)
    want = a.update(q.astype(np.float32).tolist(), qd, qdd, qdot, m, md.astype(np.float32), 1e-3)
    np.testing.assert_array_equal(out, want)
    strided = np.repeat(q, 2)[::2]
    b.update_into(out, strided, qd, qdd, qdot, m.T.copy().T, md, 1e-3)
    np.testing.assert_array_equal(out, a.update(q, qd, qdd, qdot, m, md, 1e-3))
    # `out` may be one of the inputs: it is read before it is written.
    q2 = q.copy()
    b.update_into(q2, q2, qd, qdd, qdot, m, md, 1e-3)
    np.testing.assert_array_equal(q2, a.update(q, qd, qdd, qdot, m, md, 1e-3))


def _bad_out_cases() -> list[tuple[Any, type[BaseException], str]]:
    ro = np.zeros(2)
    ro.flags.writeable = False
    return [
        ([0.0, 0.0], TypeError, "out must be a numpy.ndarray"),
        (np.zeros(2, dtype=np.float32), satrise.InputError, "out must have dtype float64, got float32"),
        (np.zeros(3), satrise.ShapeError, r"out must have shape \(2,\), got \(3,\)"),
        (np.zeros((2, 1)), satrise.ShapeError, r"out must have shape \(2,\), got \(2, 1\)"),
        (np.zeros(4)[::2], satrise.InputError, "out must be contiguous"),
        (ro, satrise.InputError, "out cannot be written"),
    ]


@pytest.mark.parametrize("case", range(6))
def test_a_bad_out_is_a_typed_error_and_changes_nothing(case: int) -> None:
    out, kind, message = _bad_out_cases()[case]
    c = make()
    before = np.array(out, dtype=float, copy=True)
    with pytest.raises(kind, match=message):
        c.update_into(out, *inputs(2, 0), 1e-3)
    assert c.mode == "idle"
    np.testing.assert_array_equal(c.w, np.zeros(2))
    np.testing.assert_array_equal(np.asarray(out, dtype=float), before)
    if kind is not TypeError:
        assert isinstance(kind(), ValueError)


def test_bad_inputs_raise_as_update_does_and_leave_out_unchanged() -> None:
    c = make()
    out = np.full(2, 7.0)
    q, qd, qdd, qdot, m, md = inputs(2, 0)
    with pytest.raises(satrise.ShapeError, match=r"qdot must have shape \(2,\)"):
        c.update_into(out, q, np.zeros(3), qdd, qdot, m, md, 1e-3)
    assert c.mode == "idle"
    with pytest.raises(TypeError, match="dt must be a real number"):
        c.update_into(out, q, qd, qdd, qdot, m, md, "1e-3")  # type: ignore[arg-type]
    with pytest.raises(satrise.InputError):
        c.update_into(out, np.array([np.nan, 0.0]), qd, qdd, qdot, m, md, 1e-3)
    assert c.mode == "faulted"
    np.testing.assert_array_equal(out, [7.0, 7.0])
    with pytest.raises(satrise.FaultedError):
        c.update_into(out, q, qd, qdd, qdot, m, md, 1e-3)
    c.reset()
    c.update_into(out, q, qd, qdd, qdot, m, md, 1e-3)
    assert c.mode == "running" and np.all(np.abs(out) <= c.gains.gamma1)


def test_fixed_size_and_runtime_sized_controllers_agree() -> None:
    """n <= 7 runs on fixed-size storage, n = 8 on runtime-sized: a joint-diagonal 8-DoF
    problem whose first 7 joints are the 7-DoF one gives the same torques on them."""
    a7, a8 = make(7), satrise.Controller(satrise.Gains(4.0, 1.0, 20.0, [*np.linspace(40.0, 5.0, 7), 3.0], 20.0, 2.0))
    out7, out8 = np.zeros(7), np.zeros(8)
    for k in range(50):
        q, qd, qdd, qdot, m, md = inputs(7, k)
        m8, md8 = np.eye(8), np.zeros((8, 8))
        m8[:7, :7], md8[:7, :7] = m, md
        pad = lambda v: np.append(v, 0.0)  # noqa: E731
        a7.update_into(out7, q, qd, qdd, qdot, m, md, 1e-3)
        a8.update_into(out8, pad(q), pad(qd), pad(qdd), pad(qdot), m8, md8, 1e-3)
        np.testing.assert_allclose(out8[:7], out7, rtol=1e-12, atol=1e-12)
