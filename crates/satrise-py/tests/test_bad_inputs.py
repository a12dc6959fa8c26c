"""Bad inputs: each raises the right exception with a message saying what was expected and
what came, and none crashes the interpreter or raises PanicException."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import satrise

G = satrise.Gains(4.0, 1.0, 20.0, [30.0, 8.0], 20.0, 2.0)
M = np.array([[3.9, 0.4], [0.4, 0.2]])
Z = np.zeros(2)
Z22 = np.zeros((2, 2))


def ctrl_update(**kw: Any) -> Any:
    args: dict[str, Any] = dict(q=Z, qdot=Z, qd=Z, qd_dot=Z, M=M, Mdot=Z22, dt=1e-3)
    args.update(kw)
    return satrise.Controller(G).update(**args)


URDF = "<robot name='r'><link name='a'/><link name='b'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link><joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/><limit effort='1' velocity='1' lower='-1' upper='1'/></joint></robot>"


def _self_referencing() -> dict[str, Any]:
    x: dict[str, Any] = {"a": {}}
    x["a"]["self"] = x["a"]
    return x


def _self_list() -> list[Any]:
    x: list[Any] = []
    x.append(x)
    return x


CASES: list[tuple[str, Callable[[], Any], type[BaseException], str]] = [
    # gains
    ("negative alpha1", lambda: satrise.Gains(-1.0, 1.0, 1.0, [1.0], 1.0, 1.0), satrise.GainError, "alpha1 must be > 0"),
    ("nan beta", lambda: satrise.Gains(1.0, 1.0, 1.0, [1.0], 1.0, float("nan")), satrise.GainError, "beta must be finite"),
    ("zero gamma1 entry", lambda: satrise.Gains(1.0, 1.0, 1.0, [1.0, 0.0], 1.0, 1.0), satrise.GainError, "gamma1 must be > 0"),
    ("empty gamma1", lambda: satrise.Gains(1.0, 1.0, 1.0, [], 1.0, 1.0), satrise.ShapeError, "gamma1 must have shape (n,) with n >= 1, got (0,)"),
    ("2-D gamma1", lambda: satrise.Gains(1.0, 1.0, 1.0, [[1.0]], 1.0, 1.0), satrise.ShapeError, "gamma1 must have shape (n,) with n >= 1, got (1, 1)"),
    ("scalar gamma1 without dof", lambda: satrise.Gains(1.0, 1.0, 1.0, 5.0, 1.0, 1.0), satrise.ShapeError, "gamma1 is one number: pass dof=n for n joints, or one bound per joint"),
    ("string gamma1", lambda: satrise.Gains(1.0, 1.0, 1.0, ["a"], 1.0, 1.0), satrise.InputError, "gamma1 must be an array of real numbers (float64), got dtype <U1"),
    ("gamma1 length vs dof", lambda: satrise.Gains(1.0, 1.0, 1.0, [1.0, 2.0], 1.0, 1.0, dof=3), satrise.ShapeError, "gamma1 must have shape (3,), got (2,)"),
    ("conditions zeta <= 0", lambda: satrise.check_conditions(G, m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, zeta=0.0), satrise.GainError, "zeta must be > 0"),
    ("conditions m_lower nan", lambda: satrise.check_conditions(G, m_lower=float("nan"), zeta_nd1=1.0, zeta_nd2=1.0, zeta=0.3), satrise.GainError, "m_lower must be finite"),
    ("conditions fraction 1", lambda: satrise.check_conditions(G, m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, zeta=0.3, gamma_a_fraction=1.0), satrise.GainError, "gamma_a_fraction must lie in (0, 1)"),
    ("design margin 1", lambda: satrise.design_gains([30.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, margin=1.0), satrise.GainError, "margin must be > 1"),
    ("design negative zeta_nd2", lambda: satrise.design_gains([30.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=-1.0), satrise.GainError, "zeta_Nd2 must be > 0"),
    # controller
    ("q too long", lambda: ctrl_update(q=np.zeros(3)), satrise.ShapeError, "q must have shape (2,), got (3,)"),
    ("qd_dot 2-D", lambda: ctrl_update(qd_dot=np.zeros((2, 1))), satrise.ShapeError, "qd_dot must have shape (2,), got (2, 1)"),
    ("M wrong shape", lambda: ctrl_update(M=np.eye(3)), satrise.ShapeError, "M must have shape (2, 2), got (3, 3)"),
    ("Mdot 1-D", lambda: ctrl_update(Mdot=np.zeros(4)), satrise.ShapeError, "Mdot must have shape (2, 2), got (4,)"),
    ("scalar q", lambda: ctrl_update(q=1.0), satrise.ShapeError, "q must have shape (2,), got ()"),
    ("complex q", lambda: ctrl_update(q=np.zeros(2, dtype=complex)), satrise.InputError, "q must be an array of real numbers (float64), got dtype complex128"),
    ("ragged qdot", lambda: ctrl_update(qdot=[[1.0], [1.0, 2.0]]), satrise.InputError, "qdot must be an array of real numbers, got list ("),
    ("nan q", lambda: ctrl_update(q=[np.nan, 0.0]), satrise.InputError, "q contains a non-finite value (NaN or infinity)"),
    ("inf M", lambda: ctrl_update(M=[[np.inf, 0.0], [0.0, 1.0]]), satrise.InputError, "M contains a non-finite value (NaN or infinity)"),
    ("M not symmetric", lambda: ctrl_update(M=[[1.0, 0.5], [0.0, 1.0]]), satrise.InputError, "M is not symmetric"),
    ("M not positive definite", lambda: ctrl_update(M=[[1.0, 0.0], [0.0, -1.0]]), satrise.InputError, "M is not positive definite"),
    ("dt zero", lambda: ctrl_update(dt=0.0), satrise.InputError, "dt must be finite and > 0"),
    ("dt nan", lambda: ctrl_update(dt=float("nan")), satrise.InputError, "dt contains a non-finite value (NaN or infinity)"),
    ("dt string", lambda: ctrl_update(dt="fast"), TypeError, "dt must be a real number, got str"),
    ("dt numeric string", lambda: ctrl_update(dt="0.001"), TypeError, "dt must be a real number, got str"),
    ("unknown law", lambda: satrise.Controller(G, law="printed"), satrise.InputError, 'law must be "derived" or "as_printed", got "printed"'),
    # plants
    ("two-link M not PD", lambda: satrise.TwoLinkArm(p1=0.1), satrise.InputError, "plant: two_link needs p1, p2, p3 > 0 with p1 p2 > (p2 + p3)^2 (M positive definite) and friction >= 0"),
    ("pendulum zero length", lambda: satrise.Pendulum(0.0, 1.0), satrise.InputError, "plant: pendulum needs length > 0 and mass > 0"),
    ("pendulum negative friction", lambda: satrise.Pendulum(1.0, 1.0, viscous=-1.0), satrise.InputError, "friction must be finite and >= 0, got viscous=-1, coulomb=0"),
    ("n-link empty", lambda: satrise.NLinkArm([]), satrise.InputError, "plant: an n-link arm needs at least one link, got none"),
    ("n-link bad link", lambda: satrise.NLinkArm([{"length": 1.0}]), satrise.InputError, "links[0] must be a dict with length and mass"),
    ("n-link unknown key", lambda: satrise.NLinkArm([{"length": 1.0, "mass": 1.0, "colour": 1.0}]), satrise.InputError, 'links[0]: unknown key "colour" (expected length, mass, viscous, coulomb)'),
    ("n-link negative mass", lambda: satrise.NLinkArm([(1.0, -1.0)]), satrise.InputError, "plant: link 0: mass must be"),
    ("plant q wrong shape", lambda: satrise.TwoLinkArm().mass_matrix([0.1, 0.2, 0.3]), satrise.ShapeError, "q must have shape (2,), got (3,)"),
    ("plant qdot nan", lambda: satrise.TwoLinkArm().mass_matrix_dot(Z, [np.nan, 0.0]), satrise.InputError, "qdot contains a non-finite value (NaN or infinity)"),
    ("pendulum tau shape", lambda: satrise.Pendulum(1.0, 1.0).forward_dynamics([0.0], [0.0], [1.0, 2.0]), satrise.ShapeError, "tau must have shape (1,), got (2,)"),
    ("urdf rnea shape", lambda: satrise.UrdfRobot.from_string(URDF).rnea([0.0], [0.0], [0.0, 0.0]), satrise.ShapeError, "qddot must have shape (1,), got (2,)"),
    ("urdf coriolis nan", lambda: satrise.UrdfRobot.from_string(URDF).coriolis_matrix([np.inf], [0.0]), satrise.InputError, "q contains a non-finite value (NaN or infinity)"),
    ("urdf missing file", lambda: satrise.UrdfRobot.from_file("/nonexistent/robot.urdf"), satrise.UrdfError, "URDF file not found: /nonexistent/robot.urdf"),
    ("urdf malformed", lambda: satrise.UrdfRobot.from_string("<robot"), satrise.UrdfError, "malformed URDF: "),
    ("urdf unknown actuated joint", lambda: satrise.UrdfRobot.from_string(URDF, actuated=["nope"]), satrise.UrdfError, "nope"),
    ("urdf gravity nan", lambda: satrise.UrdfRobot.from_string(URDF, gravity=(0.0, 0.0, float("nan"))), satrise.InputError, "gravity contains a non-finite value (NaN or infinity)"),
    # scenarios
    ("scenario wrong type", lambda: satrise.simulate(42), satrise.InputError, "scenario must be a dict, a path to a TOML file or None, got int"),
    ("scenario missing file", lambda: satrise.simulate("/nonexistent.toml"), satrise.ScenarioError, "cannot read scenario /nonexistent.toml: "),
    ("scenario unknown key", lambda: satrise.simulate(**{"simulation.foo": 1}), satrise.ScenarioError, "invalid scenario: unknown field `foo`, expected one of `duration`"),
    ("scenario wrong value type", lambda: satrise.simulate(**{"controller.beta": "big"}), satrise.ScenarioError, "invalid scenario: invalid type: string \"big\", expected f64"),
    ("scenario gamma1 length", lambda: satrise.simulate(**{"controller.gamma1": [1.0, 2.0, 3.0]}), satrise.ScenarioError, "invalid scenario: controller.gamma1: has 3 entries, the plant has 2 joints"),
    ("scenario bad gain", lambda: satrise.simulate(**{"controller.alpha2": 0.0}), satrise.ScenarioError, "invalid scenario: controller: alpha2 must be > 0"),
    ("scenario bad duration", lambda: satrise.simulate(**{"simulation.duration": -1.0}), satrise.ScenarioError, "invalid simulation setup: duration must be finite and > 0"),
    ("scenario object value", lambda: satrise.simulate(**{"controller.beta": object()}), satrise.ScenarioError, "controller.beta: a object cannot be stored in a scenario"),
    ("override through a number", lambda: satrise.simulate(**{"controller.beta.x": 1.0}), satrise.ScenarioError, "cannot override controller.beta.x: controller.beta is not a table"),
    ("scenario urdf missing", lambda: satrise.simulate({"plant": {"kind": "urdf", "path": "/nonexistent.urdf"}, "controller": {"alpha1": 1.0, "alpha2": 1.0, "alpha3": 1.0, "gamma1": 1.0, "gamma2": 1.0, "beta": 1.0}, "trajectory": {"joints": []}, "simulation": {"duration": 1.0, "period": 0.01}}), satrise.UrdfError, "invalid scenario: plant: URDF file not found: /nonexistent.urdf"),
    ("run too long", lambda: satrise.simulate(**{"simulation.duration": 1e12}), satrise.ScenarioError, "simulation.duration, simulation.period, simulation.substeps: the run needs 2.000e15 joint-steps, over the budget of 1.000e10 joint-steps"),
    ("period tiny", lambda: satrise.simulate(**{"simulation.period": 1e-300}), satrise.ScenarioError, "joint-steps, over the budget of 1.000e10 joint-steps"),
    ("friction sharpness negative", lambda: satrise.simulate(**{"plant.friction_sharpness": -1.0}), satrise.ScenarioError, "invalid scenario: plant.friction_sharpness: must be finite and >= 0"),
    ("pendulum viscous negative", lambda: satrise.simulate(**{"plant": {"kind": "pendulum", "length": 0.5, "mass": 1.0, "viscous": -50.0}}), satrise.ScenarioError, "invalid scenario: plant.viscous: must be finite and >= 0"),
    ("metrics window NaN", lambda: satrise.simulate(**{"metrics.window_start": float("nan")}), satrise.ScenarioError, "invalid scenario: metrics.window_start: must be finite"),
    ("metrics window after the run", lambda: satrise.simulate(**{"metrics.window_start": 1e9}), satrise.ScenarioError, "metrics.window_start: must be finite, >= 0 and before simulation.duration"),
    ("saturation threshold negative", lambda: satrise.simulate(**{"metrics.saturation_threshold": -1.0}), satrise.ScenarioError, "invalid scenario: metrics.saturation_threshold: must be in (0, 1]"),
    ("gaussian width zero", lambda: satrise.simulate(**{"disturbance.joints": [[{"kind": "gaussian", "amplitude": 1.0, "center": 1.0, "width": 0.0}], []]}), satrise.ScenarioError, "invalid scenario: disturbance.joints[0][0].width: must be finite and > 0"),
    ("continuous mode substeps", lambda: satrise.simulate(**{"simulation.mode": "continuous", "simulation.substeps": 4}), satrise.ScenarioError, "invalid scenario: simulation.substeps: is not used in continuous mode"),
    ("gains dof huge", lambda: satrise.Gains(6, 1, 40, 30.0, 40, 26, dof=10**12), satrise.ShapeError, "dof must be an int from 1 to 100000, got 1000000000000"),
    ("gains dof 2**63", lambda: satrise.Gains(6, 1, 40, 30.0, 40, 26, dof=2**63), satrise.ShapeError, "dof must be an int from 1 to 100000, got 9223372036854775808"),
    ("gains dof negative", lambda: satrise.Gains(6, 1, 40, 30.0, 40, 26, dof=-1), satrise.ShapeError, "dof must be an int from 1 to 100000, got -1"),
    ("scenario dict containing itself", lambda: satrise.simulate(_self_referencing()), satrise.ScenarioError, "nested deeper than 64 levels (a dict or list that contains itself?)"),
    ("scenario list containing itself", lambda: satrise.simulate(**{"simulation.q0": _self_list()}), satrise.ScenarioError, "nested deeper than 64 levels"),
    # wrong types name their argument (issue 13)
    ("gains alpha1 string", lambda: satrise.Gains("6", 1, 40, 30.0, 40, 26, dof=2), TypeError, "alpha1 must be a real number, got str"),
    ("gains beta None", lambda: satrise.Gains(6, 1, 40, 30.0, 40, None, dof=2), TypeError, "beta must be a real number, got NoneType"),
    ("design gamma1 None", lambda: satrise.design_gains(None, m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0), TypeError, "gamma1 must be a real number, got NoneType"),
    ("design m_lower string", lambda: satrise.design_gains([30.0], m_lower="0.1", zeta_nd1=1.0, zeta_nd2=1.0), TypeError, "m_lower must be a real number, got str"),
    ("design margin string", lambda: satrise.design_gains([30.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, margin="2"), TypeError, "margin must be a real number, got str"),
    ("conditions zeta list", lambda: satrise.check_conditions(G, m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, zeta=[0.3]), TypeError, "zeta must be a real number, got list"),
    ("origin rate inertia string", lambda: satrise.lyapunov_origin_rate(G, "1"), TypeError, "inertia must be a real number, got str"),
    ("two-link fd too short", lambda: satrise.TwoLinkArm(fd=(1.0,)), satrise.ShapeError, "fd must have shape (2,), got (1,)"),
    ("two-link fs string", lambda: satrise.TwoLinkArm(fs="ab"), satrise.InputError, "fs must be an array of real numbers (float64), got dtype <U2"),
    ("two-link p1 string", lambda: satrise.TwoLinkArm(p1="3"), TypeError, "p1 must be a real number, got str"),
    ("pendulum length string", lambda: satrise.Pendulum("1", 1.0), TypeError, "length must be a real number, got str"),
    ("n-link gravity string", lambda: satrise.NLinkArm([(1.0, 1.0)], gravity="g"), TypeError, "gravity must be a real number, got str"),
    ("urdf gravity too short", lambda: satrise.UrdfRobot.from_string(URDF, gravity=(0.0, 0.0)), satrise.ShapeError, "gravity must have shape (3,), got (2,)"),
    ("urdf friction sharpness negative", lambda: satrise.UrdfRobot.from_string(URDF, friction_sharpness=-1.0), satrise.InputError, "friction_sharpness must be finite and >= 0, got -1"),
    ("scenario plant.fd too short", lambda: satrise.simulate(**{"plant.fd": [1.0]}), satrise.ScenarioError, "plant.fd: has 1 entries, the two-link arm has 2 joints"),
    ("scenario plant.fs wrong type", lambda: satrise.simulate(**{"plant.fs": "x"}), satrise.ScenarioError, "plant.fs: invalid type"),
    ("scenario urdf friction sharpness negative", lambda: satrise.simulate(**{"plant.urdf": True, "plant.friction_sharpness": -1.0}), satrise.ScenarioError, "plant.friction_sharpness: must be finite and >= 0"),
    ("baseline limit negative", lambda: satrise.compare(**{"baselines": [{"kind": "rise", "ks": 100.0, "alpha1": 10.0, "alpha2": 10.0, "beta": 10.0, "limit": [-1.0, 8.0]}]}), satrise.ScenarioError, "invalid scenario: baselines[0]: limit must be > 0"),
    ("baseline limit length", lambda: satrise.compare(**{"baselines": [{"kind": "pd_feedforward", "kp": 1.0, "kd": 1.0, "limit": [1.0]}]}), satrise.ScenarioError, "invalid scenario: baselines[0].limit: has 1 entries"),
    ("second baseline key missing", lambda: satrise.compare(**{"baselines": [{"kind": "computed_torque", "kp": 1.0, "kd": 1.0, "limit": 1.0}, {"kind": "rise", "ks": 1.0, "alpha1": 1.0, "alpha2": 1.0}]}), satrise.ScenarioError, "invalid scenario: baselines[1].beta: is required for kind = rise"),
    # finite inputs whose outputs overflow (issue 13)
    ("origin rate overflow", lambda: satrise.lyapunov_origin_rate(G, 1e308), satrise.InputError, "overflowed to NaN although every input was finite (inertia = 1e308 out of range)"),
    ("n-link gravity overflow", lambda: satrise.NLinkArm([(1.0, 1.0)] * 3).gravity([-1e308, 5e-324, -1e308]), satrise.InputError, "gravity: G(q) overflowed although every input was finite"),
    ("two-link energy overflow", lambda: satrise.TwoLinkArm().energy([0.0, 0.0], [1e200, 0.0]), satrise.InputError, "energy: the energy overflowed although every input was finite"),
    ("two-link acceleration overflow", lambda: satrise.TwoLinkArm().forward_dynamics(Z, Z, [1e308, 1e308]), satrise.InputError, "forward_dynamics: qddot overflowed although every input was finite"),
    ("two-link Coriolis overflow", lambda: satrise.TwoLinkArm().forward_dynamics([0.0, 1.0], [1e200, 0.0], Z), satrise.InputError, "forward_dynamics: Vm(q, qdot) qdot + F(qdot) overflowed"),
    ("pendulum friction overflow", lambda: satrise.Pendulum(1.0, 1.0, viscous=10.0).friction([1e308]), satrise.InputError, "friction: F(qdot) overflowed"),
    ("two-link inverse dynamics overflow", lambda: satrise.TwoLinkArm().inverse_dynamics(Z, Z, [1e308, 1e308]), satrise.InputError, "inverse_dynamics: tau overflowed"),
    ("sweep scenarios not a list", lambda: satrise.sweep("x.toml"), satrise.InputError, "scenarios must be a list, got str"),
    ("sweep grid not a list", lambda: satrise.sweep(grid={"controller.beta": 1.0}), satrise.InputError, "must be a list of values, got float"),
]


@pytest.mark.parametrize("name, call, exc, message", CASES, ids=[c[0] for c in CASES])
def test_bad_input_raises_typed_error(name: str, call: Callable[[], Any], exc: type[BaseException], message: str) -> None:
    with pytest.raises(exc, match=re.escape(message)) as info:
        call()
    assert type(info.value).__name__ != "PanicException"
    if isinstance(info.value, satrise.SatriseError):
        assert type(info.value).__module__ == "satrise"


def test_at_least_25_cases() -> None:
    assert len(CASES) >= 25


def test_value_error_subclasses() -> None:
    for cls in (satrise.GainError, satrise.ShapeError, satrise.InputError, satrise.ScenarioError):
        assert issubclass(cls, satrise.SatriseError) and issubclass(cls, ValueError)
    for cls in (satrise.UrdfError, satrise.SimulationError, satrise.FaultedError):
        assert issubclass(cls, satrise.SatriseError) and not issubclass(cls, ValueError)


def test_random_garbage_never_panics(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    arm = satrise.TwoLinkArm()
    values: list[Any] = [None, 1, "x", [1, 2], np.zeros((2, 2)), np.full(2, np.nan), [[1, 2], [3]], {"a": 1}, np.zeros(0), b"xy"]
    for _ in range(200):
        args = [values[i] for i in rng.integers(0, len(values), size=2)]
        for f in (arm.mass_matrix_dot, arm.coriolis_matrix, arm.energy):
            try:
                f(*args)
            except (satrise.SatriseError, TypeError):
                pass


def test_diverged_runs_name_the_signal_that_overflowed() -> None:
    """Every non-finite acceleration was reported as "M(q) is not finite"."""
    cases = [
        ({"simulation.qdot0": [1e10, 0.0]}, "Vm(q, qdot) qdot + F(qdot)", "Vm(q, q') q' + F(q') is not finite"),
        ({"disturbance.joints": [[{"kind": "constant", "amplitude": 1e308}, {"kind": "constant", "amplitude": 1e308}], []]}, "d(t)", "d(t) is not finite"),
    ]
    for overrides, signal, message in cases:
        with pytest.raises(satrise.SimulationError, match=re.escape(message)) as info:
            satrise.simulate(**overrides, **{"simulation.duration": 1.0})
        assert info.value.signal == signal, overrides
        assert info.value.t is not None and 0.0 <= info.value.t <= 1.0


def test_overflowing_metrics_are_an_error() -> None:
    """q0 = [1e200, -1e200] ran and reported rms_e1 = inf as a number."""
    with pytest.raises(satrise.SimulationError, match=re.escape("the run's metric rms_e1 overflowed although every input was finite")) as info:
        satrise.simulate(**{"simulation.q0": [1e200, -1e200], "simulation.duration": 0.1})
    assert info.value.signal == "rms_e1"
