"""simulate(plant=..., reference=..., gains=...): a model of one's own, written in Python, in
the simulator's loop; the same SimResult; typed errors; callback exceptions with their
traceback; Ctrl-C."""

from __future__ import annotations

import math
import threading
import traceback
import _thread

import numpy as np
import pytest

import satrise

GAINS = satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0)
A = np.array([0.7, 1.2])
C = 0.3  # start rate of the default scenario's trajectory


def sine_reference(t: float) -> np.ndarray:
    """The default scenario's qd = A sin(t) (1 - exp(-c t^3)) and its derivative."""
    s = 1.0 - math.exp(-C * t**3)
    ds = 3.0 * C * t**2 * math.exp(-C * t**3)
    return np.array([A * math.sin(t) * s, A * (math.cos(t) * s + math.sin(t) * ds)])


class Arm:
    """A user's model: the two-link arm's terms through satrise.TwoLinkArm, as Python methods."""

    def __init__(self) -> None:
        self.arm = satrise.TwoLinkArm()
        self.calls = 0

    def mass_matrix(self, q):
        self.calls += 1
        return self.arm.mass_matrix(q)

    def mass_matrix_dot(self, q, qdot):
        return self.arm.mass_matrix_dot(q, qdot)

    def forward_dynamics(self, q, qdot, tau):
        return self.arm.forward_dynamics(q, qdot, tau)


NO_DISTURBANCE = {"disturbance.joints": [[], []]}


def test_python_plant_matches_the_native_run_of_the_same_scenario():
    native = satrise.simulate(gains=GAINS, **NO_DISTURBANCE, **{"simulation.duration": 2.0})
    arm = Arm()
    own = satrise.simulate(
        plant=arm, reference=sine_reference, gains=GAINS,
        **{"simulation.duration": 2.0, "simulation.q0": [0.5, -0.5]},
    )
    assert isinstance(own, satrise.SimResult)
    assert own.u.shape == native.u.shape == (2001, 2)
    assert own.monitor is None
    assert arm.calls >= 2000  # one M(q) per sample at least
    np.testing.assert_allclose(own.q, native.q, atol=1e-9)
    np.testing.assert_allclose(own.u, native.u, atol=1e-6)
    assert own.metrics["bound_violations"] == 0
    assert abs(own.metrics["rms_e1"] - native.metrics["rms_e1"]) < 1e-9


def test_dict_tuple_and_native_plant_objects_are_plants():
    kw = {"simulation.duration": 0.2}
    arm = satrise.TwoLinkArm()
    by_object = satrise.simulate(plant=arm, reference=sine_reference, gains=GAINS, **kw)
    as_dict = {
        "mass_matrix": arm.mass_matrix,
        "mass_matrix_dot": arm.mass_matrix_dot,
        "forward_dynamics": arm.forward_dynamics,
    }
    by_dict = satrise.simulate(plant=as_dict, reference=sine_reference, gains=GAINS, **kw)
    by_tuple = satrise.simulate(
        plant=tuple(as_dict.values()), reference=sine_reference, gains=GAINS, **kw
    )
    np.testing.assert_array_equal(by_object.u, by_dict.u)
    np.testing.assert_array_equal(by_object.u, by_tuple.u)


def test_reference_as_arrays_follows_the_callable():
    t = np.linspace(0.0, 1.0, 10001)
    rows = np.array([sine_reference(x) for x in t])  # (k, 2, n)
    kw = {"simulation.duration": 1.0}
    arm = satrise.TwoLinkArm()
    by_callable = satrise.simulate(plant=arm, reference=sine_reference, gains=GAINS, **kw)
    with_velocity = satrise.simulate(
        plant=arm, reference=(t, rows[:, 0], rows[:, 1]), gains=GAINS, **kw
    )
    differenced = satrise.simulate(plant=arm, reference=(t, rows[:, 0]), gains=GAINS, **kw)
    np.testing.assert_allclose(with_velocity.qd, by_callable.qd, atol=1e-7)
    np.testing.assert_allclose(with_velocity.q, by_callable.q, atol=1e-6)
    np.testing.assert_allclose(differenced.qd_dot, by_callable.qd_dot, atol=1e-4)


def test_exception_in_a_callback_propagates_with_its_traceback():
    class Broken(Arm):
        def forward_dynamics(self, q, qdot, tau):
            if self.calls > 100:
                raise RuntimeError("my model broke")
            return super().forward_dynamics(q, qdot, tau)

    with pytest.raises(RuntimeError, match="my model broke") as info:
        satrise.simulate(plant=Broken(), reference=sine_reference, gains=GAINS)
    frames = [f.name for f in traceback.extract_tb(info.value.__traceback__)]
    assert "forward_dynamics" in frames, frames

    def bad_reference(t):
        raise KeyError("no reference here")

    with pytest.raises(KeyError, match="no reference here"):
        satrise.simulate(plant=Arm(), reference=bad_reference, gains=GAINS)


@pytest.mark.parametrize(
    ("method", "value", "expected"),
    [
        ("mass_matrix", np.eye(3), r"plant.mass_matrix\(q\) must have shape \(2, 2\), got \(3, 3\)"),
        ("mass_matrix_dot", np.zeros(2), r"mass_matrix_dot\(q, qdot\) must have shape \(2, 2\), got \(2,\)"),
        ("forward_dynamics", np.zeros((2, 1)), r"forward_dynamics\(q, qdot, tau\) must have shape \(2,\)"),
    ],
)
def test_wrong_shapes_from_callbacks_are_shape_errors(method, value, expected):
    arm = Arm()
    plant = {
        "mass_matrix": arm.mass_matrix,
        "mass_matrix_dot": arm.mass_matrix_dot,
        "forward_dynamics": arm.forward_dynamics,
    }
    plant[method] = lambda *args: value
    with pytest.raises(satrise.ShapeError, match=expected):
        satrise.simulate(plant=plant, reference=sine_reference, gains=GAINS)


def test_wrong_reference_shape_and_bad_arguments_are_typed_errors():
    arm = Arm()
    with pytest.raises(satrise.ShapeError, match=r"reference\(t\) must return shape \(m, 2\)"):
        satrise.simulate(plant=arm, reference=lambda t: np.zeros(2), gains=GAINS)
    with pytest.raises(satrise.InputError, match="plant has no forward_dynamics"):
        satrise.simulate(
            plant={"mass_matrix": arm.mass_matrix, "mass_matrix_dot": arm.mass_matrix_dot},
            reference=sine_reference,
            gains=GAINS,
        )
    with pytest.raises(satrise.InputError, match="plant.mass_matrix must be a callable"):
        satrise.simulate(plant=(1, arm.mass_matrix_dot, arm.forward_dynamics),
                         reference=sine_reference, gains=GAINS)
    with pytest.raises(satrise.InputError, match="needs gains="):
        satrise.simulate(plant=arm, reference=sine_reference)
    with pytest.raises(satrise.InputError, match="needs reference="):
        satrise.simulate(plant=arm, gains=GAINS)
    with pytest.raises(satrise.InputError, match="reference= needs plant="):
        satrise.simulate(reference=sine_reference)
    with pytest.raises(satrise.InputError, match="'controller.beta' does not apply with plant="):
        satrise.simulate(plant=arm, reference=sine_reference, gains=GAINS, controller__beta=2.0)
    with pytest.raises(satrise.ShapeError, match=r"simulation.q0 must have shape \(2,\)"):
        satrise.simulate(plant=arm, reference=sine_reference, gains=GAINS,
                         **{"simulation.q0": [0.0]})
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(satrise.InputError, match=r"it must cover the run, \[0, 20"):
        satrise.simulate(plant=arm, reference=(t, np.zeros((11, 2))), gains=GAINS)
    with pytest.raises(satrise.ShapeError, match=r"reference qd must have shape \(11, 2\)"):
        satrise.simulate(plant=arm, reference=(t, np.zeros((11, 3))), gains=GAINS,
                         **{"simulation.duration": 1.0})
    with pytest.raises(satrise.InputError, match="strictly increasing"):
        satrise.simulate(plant=arm, reference=(t[::-1], np.zeros((11, 2))), gains=GAINS,
                         **{"simulation.duration": 1.0})
    with pytest.raises(satrise.InputError, match="reference must be a callable"):
        satrise.simulate(plant=arm, reference=np.zeros((2, 2)), gains=GAINS)


def test_a_non_positive_definite_model_is_a_simulation_error():
    arm = Arm()
    plant = (lambda q: -np.eye(2), arm.mass_matrix_dot, arm.forward_dynamics)
    with pytest.raises(satrise.SimulationError):
        satrise.simulate(plant=plant, reference=sine_reference, gains=GAINS)


def test_ctrl_c_stops_a_python_plant_run():
    started = threading.Event()

    class Slow(Arm):
        def mass_matrix(self, q):
            started.set()
            return super().mass_matrix(q)

    def interrupt() -> None:
        started.wait()
        _thread.interrupt_main()

    threading.Thread(target=interrupt, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        # 2,000 s: minutes of callbacks, unless Ctrl-C stops it.
        satrise.simulate(plant=Slow(), reference=sine_reference, gains=GAINS,
                         **{"simulation.duration": 2000.0, "simulation.decimation": 1000})


def test_a_plant_table_is_still_a_scenario_override():
    """``plant={...}`` without the model's methods is the scenario's [plant] table."""
    r = satrise.simulate(**{"plant": {"kind": "pendulum", "length": 0.5, "mass": 1.0},
                            "controller.gamma1": [5.0], "trajectory.joints": [{"kind": "sine", "amplitude": 0.3, "omega": 1.0}],
                            "disturbance.joints": [[]], "simulation.q0": [0.0], "simulation.qdot0": [0.0],
                            "simulation.duration": 0.2})
    assert r.dof == 1 and r.monitor is not None
