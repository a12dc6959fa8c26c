"""Type stubs of the native module satrise._satrise (checked by mypy.stubtest in the tests)."""

import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Optional, Union, final

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike
_Scenario = Union[Mapping[str, Any], str, os.PathLike[str], None]

__all__ = [
    "SatriseError",
    "GainError",
    "ShapeError",
    "InputError",
    "ScenarioError",
    "UrdfError",
    "SimulationError",
    "FaultedError",
    "CertificateError",
    "__version__",
    "Gains",
    "ConditionCheck",
    "ConditionReport",
    "Design",
    "check_conditions",
    "design_gains",
    "lyapunov_origin_rate",
    "Controller",
    "Plant",
    "TwoLinkArm",
    "Pendulum",
    "NLinkArm",
    "UrdfRobot",
    "SimResult",
    "simulate",
    "simulate_model",
    "sweep",
    "cli_main",
    "tune",
    "Comparison",
    "compare",
    "robustness",
    "robustness_report",
    "certificate",
    "has_sdp",
    "certify",
]
__version__: str

class SatriseError(Exception): ...
class GainError(SatriseError, ValueError): ...
class ShapeError(SatriseError, ValueError): ...
class InputError(SatriseError, ValueError): ...
class ScenarioError(SatriseError, ValueError): ...
class UrdfError(SatriseError): ...

class SimulationError(SatriseError):
    t: Optional[float]
    signal: Optional[str]

class FaultedError(SatriseError): ...
class CertificateError(SatriseError): ...

@final
class Gains:
    def __new__(
        cls,
        alpha1: float,
        alpha2: float,
        alpha3: Union[float, _ArrayLike],
        gamma1: Union[float, _ArrayLike],
        gamma2: Union[float, _ArrayLike],
        beta: float,
        *,
        dof: Optional[int] = None,
    ) -> "Gains": ...
    @property
    def alpha1(self) -> float: ...
    @property
    def alpha2(self) -> float: ...
    @property
    def alpha3(self) -> Union[float, _Array]: ...
    @property
    def gamma1(self) -> _Array: ...
    @property
    def gamma2(self) -> Union[float, _Array]: ...
    @property
    def beta(self) -> float: ...
    @property
    def dof(self) -> int: ...
    @property
    def is_uniform(self) -> bool: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class ConditionCheck:
    @property
    def name(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def lhs(self) -> float: ...
    @property
    def rhs(self) -> float: ...
    @property
    def margin(self) -> float: ...
    @property
    def holds(self) -> bool: ...

@final
class ConditionReport:
    @property
    def checks(self) -> list[ConditionCheck]: ...
    @property
    def lambda_(self) -> float: ...
    @property
    def gamma_a(self) -> float: ...
    @property
    def gamma_b(self) -> float: ...
    @property
    def gamma1_min(self) -> float: ...
    @property
    def gamma1_max(self) -> float: ...
    @property
    def uniform_gamma1(self) -> bool: ...
    @property
    def all_hold(self) -> bool: ...
    @property
    def hurwitz(self) -> list[ConditionCheck]: ...
    @property
    def hurwitz_joint(self) -> int: ...
    @property
    def hurwitz_coefficients(self) -> tuple[float, float, float, float]: ...
    @property
    def is_hurwitz(self) -> bool: ...
    @property
    def all_hold_and_hurwitz(self) -> bool: ...
    def __getitem__(self, name: str, /) -> ConditionCheck: ...

@final
class Design:
    @property
    def gains(self) -> Gains: ...
    @property
    def zeta(self) -> float: ...
    @property
    def report(self) -> ConditionReport: ...

def check_conditions(
    gains: Gains,
    *,
    m_lower: float,
    zeta_nd1: float,
    zeta_nd2: float,
    zeta: float,
    gamma_a_fraction: float = 0.5,
) -> ConditionReport: ...
def lyapunov_origin_rate(gains: Gains, inertia: float) -> float: ...
def design_gains(
    gamma1: Union[float, _ArrayLike],
    *,
    m_lower: float,
    zeta_nd1: float,
    zeta_nd2: float,
    zeta: Optional[float] = None,
    margin: float = 1.5,
    gamma_a_fraction: float = 0.5,
    alpha1: Optional[float] = None,
    alpha2: Optional[float] = None,
    alpha3: Optional[float] = None,
    gamma2: Optional[float] = None,
    beta: Optional[float] = None,
    max_decay: bool = False,
    certified: bool = False,
) -> Design: ...
def certificate(
    gains: Gains,
    *,
    inertia: Optional[Union[float, _ArrayLike]] = None,
) -> list[dict[str, Any]]: ...
def has_sdp() -> bool: ...
def certify(scenario: _Scenario = None, **overrides: Any) -> dict[str, Any]: ...
@final
class Controller:
    def __new__(cls, gains: Gains, law: str = "derived") -> "Controller": ...
    def update(
        self,
        q: _ArrayLike,
        qdot: _ArrayLike,
        qd: _ArrayLike,
        qd_dot: _ArrayLike,
        M: _ArrayLike,
        Mdot: _ArrayLike,
        dt: float,
        *,
        check_m: bool = True,
    ) -> _Array: ...
    def update_into(
        self,
        out: _Array,
        q: _ArrayLike,
        qdot: _ArrayLike,
        qd: _ArrayLike,
        qd_dot: _ArrayLike,
        M: _ArrayLike,
        Mdot: _ArrayLike,
        dt: float,
        *,
        check_m: bool = True,
    ) -> None: ...
    def reset(self) -> None: ...
    @property
    def mode(self) -> str: ...
    @property
    def fault(self) -> Optional[str]: ...
    @property
    def torque(self) -> _Array: ...
    @property
    def signals(self) -> dict[str, _Array]: ...
    @property
    def w(self) -> _Array: ...
    @property
    def s(self) -> _Array: ...
    @property
    def v(self) -> _Array: ...
    @property
    def ef(self) -> _Array: ...
    @property
    def gains(self) -> Gains: ...
    @property
    def law(self) -> str: ...
    @property
    def dof(self) -> int: ...

@disjoint_base
class Plant:
    @property
    def dof(self) -> int: ...
    def mass_matrix(self, q: _ArrayLike) -> _Array: ...
    def mass_matrix_dot(self, q: _ArrayLike, qdot: _ArrayLike) -> _Array: ...
    def coriolis_matrix(self, q: _ArrayLike, qdot: _ArrayLike) -> _Array: ...
    def coriolis_product(self, q: _ArrayLike, qdot: _ArrayLike) -> _Array: ...
    def gravity(self, q: _ArrayLike) -> _Array: ...
    def friction(self, qdot: _ArrayLike) -> _Array: ...
    def inverse_dynamics(self, q: _ArrayLike, qdot: _ArrayLike, qddot: _ArrayLike) -> _Array: ...
    def forward_dynamics(self, q: _ArrayLike, qdot: _ArrayLike, tau: _ArrayLike) -> _Array: ...
    def energy(self, q: _ArrayLike, qdot: _ArrayLike) -> float: ...

@final
class TwoLinkArm(Plant):
    def __new__(
        cls,
        *,
        p1: Optional[float] = None,
        p2: Optional[float] = None,
        p3: Optional[float] = None,
        fd: Optional[tuple[float, float]] = None,
        fs: Optional[tuple[float, float]] = None,
        friction_sharpness: Optional[float] = None,
    ) -> "TwoLinkArm": ...

@final
class Pendulum(Plant):
    def __new__(
        cls,
        length: float,
        mass: float,
        *,
        viscous: float = 0.0,
        coulomb: float = 0.0,
        gravity: float = 9.81,
    ) -> "Pendulum": ...

@final
class NLinkArm(Plant):
    def __new__(
        cls,
        links: Sequence[Union[Mapping[str, float], Sequence[float]]],
        *,
        gravity: float = 9.81,
    ) -> "NLinkArm": ...

@final
class UrdfRobot(Plant):
    @staticmethod
    def from_file(
        path: Union[str, os.PathLike[str]],
        *,
        actuated: Optional[Sequence[str]] = None,
        locked: Optional[Mapping[str, float]] = None,
        gravity: Optional[tuple[float, float, float]] = None,
        friction_sharpness: Optional[float] = None,
        joint_order: str = "urdf",
        accept_indefinite_inertia: bool = False,
    ) -> "UrdfRobot": ...
    @staticmethod
    def from_string(
        xml: str,
        *,
        actuated: Optional[Sequence[str]] = None,
        locked: Optional[Mapping[str, float]] = None,
        gravity: Optional[tuple[float, float, float]] = None,
        friction_sharpness: Optional[float] = None,
        joint_order: str = "urdf",
        accept_indefinite_inertia: bool = False,
    ) -> "UrdfRobot": ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def effort_limits(self) -> list[Optional[float]]: ...
    @property
    def velocity_limits(self) -> list[Optional[float]]: ...
    @property
    def lower_limits(self) -> _Array: ...
    @property
    def upper_limits(self) -> _Array: ...
    def rnea(self, q: _ArrayLike, qdot: _ArrayLike, qddot: _ArrayLike) -> _Array: ...

@final
class SimResult:
    @property
    def t(self) -> _Array: ...
    @property
    def dof(self) -> int: ...
    @property
    def q(self) -> _Array: ...
    @property
    def qdot(self) -> _Array: ...
    @property
    def qd(self) -> _Array: ...
    @property
    def qd_dot(self) -> _Array: ...
    @property
    def e1(self) -> _Array: ...
    @property
    def e2(self) -> _Array: ...
    @property
    def u(self) -> _Array: ...
    @property
    def u_commanded(self) -> _Array: ...
    @property
    def w(self) -> _Array: ...
    @property
    def s(self) -> _Array: ...
    @property
    def signals(self) -> dict[str, _Array]: ...
    @property
    def limit(self) -> _Array: ...
    @property
    def metrics(self) -> dict[str, Any]: ...
    @property
    def monitor(self) -> Optional[dict[str, Any]]: ...
    @property
    def duration(self) -> float: ...
    def to_csv(self) -> str: ...
    def summary(self, name: str = "python") -> str: ...
    def to_pandas(self) -> Any: ...
    def _repr_html_(self) -> Any: ...
    def _repr_markdown_(self) -> Any: ...
    def __len__(self) -> int: ...

@final
class Comparison:
    @property
    def names(self) -> list[str]: ...
    @property
    def rows(self) -> list[dict[str, Any]]: ...
    def __getitem__(self, name: str, /) -> SimResult: ...
    def __len__(self) -> int: ...
    def __contains__(self, name: str, /) -> bool: ...
    def table(self) -> str: ...
    def write_svg(self, path: Union[str, os.PathLike[str]]) -> None: ...
    def _repr_markdown_(self) -> str: ...
    @property
    def tuned(self) -> Optional[list[dict[str, Any]]]: ...
    @property
    def tuned_toml(self) -> Optional[str]: ...

# progress: None, True (a line on stderr), a callable progress(done, total), or a tqdm-like
# object with update(n) (its total is set when None).
_Progress = Union[bool, None, Callable[[int, int], Any], Any]

def compare(
    scenario: _Scenario = None,
    *,
    progress: _Progress = None,
    tune: Optional[int] = None,
    weight: float = 1e-6,
    seed: int = 1,
    **overrides: Any,
) -> Comparison: ...
def robustness(
    scenario: _Scenario = None,
    *,
    design: bool = False,
    progress: _Progress = None,
    cases: Optional[Sequence[int]] = None,
    **overrides: Any,
) -> dict[str, Any]: ...
def robustness_report(
    scenario: _Scenario, cases: Sequence[Mapping[str, Any]], **overrides: Any
) -> dict[str, Any]: ...
def simulate(
    scenario: _Scenario = None, *, progress: _Progress = None, **overrides: Any
) -> SimResult: ...
def sweep(
    scenarios: Optional[Sequence[_Scenario]] = None,
    *,
    base: _Scenario = None,
    grid: Optional[Mapping[str, Sequence[Any]]] = None,
    progress: _Progress = None,
    logs: bool = False,
) -> dict[str, npt.NDArray[Any]]: ...
def simulate_model(
    mass_matrix: Callable[..., Any],
    mass_matrix_dot: Callable[..., Any],
    forward_dynamics: Callable[..., Any],
    reference: Any,
    gains: Gains,
    *,
    duration: float = 20.0,
    period: float = 0.001,
    substeps: int = 1,
    q0: Optional[npt.ArrayLike] = None,
    qdot0: Optional[npt.ArrayLike] = None,
    law: str = "derived",
    decimation: int = 1,
    progress: _Progress = None,
) -> SimResult: ...
def cli_main(args: Sequence[str]) -> tuple[int, str, str]: ...
def tune(
    scenario: _Scenario = None,
    *,
    params: Mapping[str, tuple[float, float]],
    budget: int = 60,
    weight: float = 1e-6,
    seed: int = 1,
    progress: _Progress = None,
    **overrides: Any,
) -> dict[str, Any]: ...
