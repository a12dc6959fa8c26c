//! `Gains`, `check_conditions` and `design_gains`.

use std::fmt::Write as _;

use nalgebra::{DVector, Dyn};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyList;
use satrise_core::{
    Bounds, Check, Condition, ConditionReport as CoreReport, DesignSpec, Gains as CoreGains,
};

use crate::convert;
use crate::errors;

/// Validated controller gains (eqs. 7-9, 14-15). Immutable.
///
/// Parameters
/// ----------
/// alpha1, alpha2 : float
///     The error gains of (6)-(7), > 0.
/// alpha3 : float or sequence of float
///     One number, or one per joint (`A3 = diag(alpha3_i)` in (8)), > 0.
/// gamma1 : float or sequence of float
///     The torque bound `|u_i| <= gamma1_i` (N m): one per joint, or one number for `dof`
///     joints.
/// gamma2, beta : float
///     The gains of (14)-(15), > 0.
/// dof : int, optional
///     The number of joints when `gamma1` is a number.
///
/// Raises
/// ------
/// GainError
///     A NaN, infinite, zero or negative gain.
/// ShapeError
///     A bad `gamma1` or `alpha3` shape.
#[pyclass(module = "satrise._satrise", name = "Gains", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct Gains {
    /// The validated gains.
    pub inner: CoreGains<f64, Dyn>,
}

fn list_text(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// Most joints a `dof=` argument may ask for (robots have tens; this keeps a mistyped
/// `dof=10**12` from allocating terabytes, which aborts the interpreter).
pub const MAX_DOF: usize = 100_000;

/// The `dof=` argument: an int in `1..=MAX_DOF`, or `ShapeError` naming it.
fn dof_arg(py: Python<'_>, dof: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(d) = dof.filter(|d| !d.is_none()) else {
        return Ok(None);
    };
    match d
        .extract::<i64>()
        .ok()
        .and_then(|n| usize::try_from(n).ok())
    {
        Some(n) if (1..=MAX_DOF).contains(&n) => Ok(Some(n)),
        _ => Err(errors::shape(
            py,
            format!(
                "dof must be an int from 1 to {MAX_DOF}, got {}",
                d.repr().map_or_else(|_| "?".into(), |r| r.to_string())
            ),
        )),
    }
}

/// `gamma1` as a vector: a sequence of bounds, or one number with `dof`.
fn gamma1_vector(
    py: Python<'_>,
    gamma1: &Bound<'_, PyAny>,
    dof: Option<usize>,
) -> PyResult<DVector<f64>> {
    if let Ok(x) = gamma1.extract::<f64>() {
        return match dof {
            Some(n) if n >= 1 => Ok(DVector::from_element(n, x)),
            Some(_) => Err(errors::shape(py, "dof must be >= 1, got 0")),
            None => Err(errors::shape(
                py,
                "gamma1 is one number: pass dof=n for n joints, or one bound per joint",
            )),
        };
    }
    let v = convert::any_vector(py, gamma1, "gamma1", false)?;
    match dof {
        Some(n) if n != v.len() => Err(errors::shape(
            py,
            format!("gamma1 must have shape ({n},), got ({},)", v.len()),
        )),
        _ => Ok(v),
    }
}

#[pymethods]
impl Gains {
    /// Gains with one torque bound per joint (`gamma1` a sequence), or one bound for `dof`
    /// joints (`gamma1` a number). `alpha3` is one number or one per joint (`A3 =
    /// diag(alpha3_i)` in (8)), and so is `gamma2` (`G2 = diag(gamma2_i)` in (9)). Raises
    /// `GainError` for a NaN, infinite, zero or negative gain, `ShapeError` for a bad
    /// `gamma1`, `alpha3` or `gamma2` shape.
    #[new]
    #[pyo3(signature = (alpha1, alpha2, alpha3, gamma1, gamma2, beta, *, dof=None))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        alpha1: &Bound<'_, PyAny>,
        alpha2: &Bound<'_, PyAny>,
        alpha3: &Bound<'_, PyAny>,
        gamma1: &Bound<'_, PyAny>,
        gamma2: &Bound<'_, PyAny>,
        beta: &Bound<'_, PyAny>,
        dof: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (alpha1, alpha2) = (
            convert::real(alpha1, "alpha1")?,
            convert::real(alpha2, "alpha2")?,
        );
        // One number, or a sequence: one per joint (checked after gamma1 sets the joints).
        let alpha3_one = if alpha3.extract::<f64>().is_ok() {
            Some(convert::real(alpha3, "alpha3")?)
        } else {
            None
        };
        let gamma2_one = if gamma2.extract::<f64>().is_ok() {
            Some(convert::real(gamma2, "gamma2")?)
        } else {
            None
        };
        let beta = convert::real(beta, "beta")?;
        let dof = dof_arg(py, dof)?;
        let g1 = gamma1_vector(py, gamma1, dof)?;
        let alpha3 = match alpha3_one {
            Some(x) => DVector::from_element(g1.len(), x),
            None => convert::vector(py, alpha3, "alpha3", g1.len(), false)?,
        };
        let gamma2 = match gamma2_one {
            Some(x) => DVector::from_element(g1.len(), x),
            None => convert::vector(py, gamma2, "gamma2", g1.len(), false)?,
        };
        let first = alpha3.iter().copied().fold(f64::INFINITY, f64::min);
        let first_g2 = gamma2.iter().copied().fold(f64::INFINITY, f64::min);
        CoreGains::new(alpha1, alpha2, first, g1, first_g2, beta)
            .and_then(|g| g.with_alpha3(alpha3))
            .and_then(|g| g.with_gamma2(gamma2))
            .map(|inner| Self { inner })
            .map_err(|e| errors::gain(py, e))
    }

    /// alpha1 (1/s), eq. (7).
    #[getter]
    fn alpha1(&self) -> f64 {
        self.inner.alpha1()
    }
    /// alpha2 (1/s), eq. (8).
    #[getter]
    fn alpha2(&self) -> f64 {
        self.inner.alpha2()
    }
    /// alpha3 (1/s), eq. (8): a float when every joint has the same, else one per joint (a
    /// NumPy array).
    #[getter]
    #[allow(clippy::float_cmp)] // exactly equal: one value broadcast
    fn alpha3<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let g = &self.inner;
        if g.alpha3_min() == g.alpha3_max() {
            Ok(g.alpha3_min().into_pyobject(py)?.into_any())
        } else {
            Ok(convert::to_array1(py, g.alpha3()).into_any())
        }
    }
    /// The per-joint torque bounds gamma1 (N m), eq. (14).
    #[getter]
    fn gamma1<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::to_array1(py, self.inner.gamma1())
    }
    /// gamma2 (1/s), eq. (9): a float when every joint has the same, else one per joint (a
    /// NumPy array).
    #[getter]
    #[allow(clippy::float_cmp)] // exactly equal: one value broadcast
    fn gamma2<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let g = &self.inner;
        if g.gamma2_min() == g.gamma2_max() {
            Ok(g.gamma2_min().into_pyobject(py)?.into_any())
        } else {
            Ok(convert::to_array1(py, g.gamma2()).into_any())
        }
    }
    /// beta, eq. (15).
    #[getter]
    fn beta(&self) -> f64 {
        self.inner.beta()
    }
    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    /// Whether every joint has the same gamma1 (the case the paper's proof covers).
    #[getter]
    fn is_uniform(&self) -> bool {
        self.inner.is_uniform()
    }

    pub(crate) fn __repr__(&self) -> String {
        let g = &self.inner;
        format!(
            "Gains(alpha1={:?}, alpha2={:?}, alpha3={:?}, gamma1={}, gamma2={:?}, beta={:?})",
            g.alpha1(),
            g.alpha2(),
            Alpha3Text(g),
            list_text(g.gamma1().as_slice()),
            Gamma2Text(g),
            g.beta()
        )
    }
}

/// alpha3 for `repr`: `{:?}` of the one number, or the list of the per-joint values.
struct Alpha3Text<'a>(&'a CoreGains<f64, Dyn>);

impl core::fmt::Debug for Alpha3Text<'_> {
    #[allow(clippy::float_cmp)] // exactly equal: one value broadcast
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let g = self.0;
        if g.alpha3_min() == g.alpha3_max() {
            write!(f, "{:?}", g.alpha3_min())
        } else {
            f.write_str(&list_text(g.alpha3().as_slice()))
        }
    }
}

/// gamma2 for `repr`, as [`Alpha3Text`].
struct Gamma2Text<'a>(&'a CoreGains<f64, Dyn>);

impl core::fmt::Debug for Gamma2Text<'_> {
    #[allow(clippy::float_cmp)] // exactly equal: one value broadcast
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let g = self.0;
        if g.gamma2_min() == g.gamma2_max() {
            write!(f, "{:?}", g.gamma2_min())
        } else {
            f.write_str(&list_text(g.gamma2().as_slice()))
        }
    }
}

/// One inequality `lhs > rhs`: a sufficient condition of (25)-(26), or one of the two
/// Routh-Hurwitz inequalities of the linearisation.
#[pyclass(module = "satrise._satrise", name = "ConditionCheck", frozen)]
#[derive(Debug, Clone)]
pub struct ConditionCheck {
    inner: Check<f64>,
}

fn condition_name(c: Condition) -> &'static str {
    match c {
        Condition::Alpha1 => "alpha1",
        Condition::Alpha2 => "alpha2",
        Condition::Alpha3 => "alpha3",
        Condition::Gamma2 => "gamma2",
        Condition::HurwitzGamma1 => "hurwitz_gamma1",
        Condition::HurwitzRouth => "hurwitz_routh",
        _ => "beta",
    }
}

#[pymethods]
impl ConditionCheck {
    /// The condition's name: "alpha1", "alpha2", "alpha3", "gamma2", "beta", or
    /// "hurwitz_gamma1", "hurwitz_routh" for the Routh-Hurwitz inequalities.
    #[getter]
    fn name(&self) -> &'static str {
        condition_name(self.inner.condition)
    }
    /// The inequality as text, with the paper's equation number.
    #[getter]
    fn text(&self) -> &'static str {
        self.inner.condition.text()
    }
    /// Left-hand side.
    #[getter]
    fn lhs(&self) -> f64 {
        self.inner.lhs
    }
    /// Right-hand side.
    #[getter]
    fn rhs(&self) -> f64 {
        self.inner.rhs
    }
    /// `lhs - rhs` (negative when violated).
    #[getter]
    fn margin(&self) -> f64 {
        self.inner.margin()
    }
    /// Whether `lhs > rhs`.
    #[getter]
    fn holds(&self) -> bool {
        self.inner.holds()
    }
    fn __repr__(&self) -> String {
        format!(
            "ConditionCheck({}: {:.6} > {:.6} {})",
            self.inner.condition.text(),
            self.inner.lhs,
            self.inner.rhs,
            if self.inner.holds() {
                "holds"
            } else {
                "VIOLATED"
            }
        )
    }
}

/// The outcome of `check_conditions`: the five inequalities of (25)-(26), lambda (24), and
/// the Routh-Hurwitz test of the linearisation at the origin for the worst joint.
#[pyclass(module = "satrise._satrise", name = "ConditionReport", frozen)]
#[derive(Debug, Clone)]
pub struct ConditionReport {
    /// The Rust report.
    pub inner: CoreReport<f64>,
}

#[pymethods]
impl ConditionReport {
    /// The five checks, in the paper's order.
    #[getter]
    fn checks(&self) -> Vec<ConditionCheck> {
        self.inner
            .checks
            .iter()
            .map(|c| ConditionCheck { inner: *c })
            .collect()
    }
    /// lambda of (24): positive when (25) holds.
    #[getter]
    fn lambda_(&self) -> f64 {
        self.inner.lambda
    }
    /// gamma_a of (23).
    #[getter]
    fn gamma_a(&self) -> f64 {
        self.inner.gamma_a
    }
    /// gamma_b of (23).
    #[getter]
    fn gamma_b(&self) -> f64 {
        self.inner.gamma_b
    }
    /// Smallest gamma1.
    #[getter]
    fn gamma1_min(&self) -> f64 {
        self.inner.gamma1_min
    }
    /// Largest gamma1.
    #[getter]
    fn gamma1_max(&self) -> f64 {
        self.inner.gamma1_max
    }
    /// Whether gamma1 is one number (the paper's proof covers only that case).
    #[getter]
    fn uniform_gamma1(&self) -> bool {
        self.inner.uniform_gamma1
    }
    /// Whether (25) and (26) all hold and lambda > 0 (the paper's conditions only).
    #[getter]
    fn all_hold(&self) -> bool {
        self.inner.all_hold()
    }
    /// The two Routh-Hurwitz inequalities of the worst joint's linearisation
    /// ("hurwitz_gamma1": gamma1 > alpha1, "hurwitz_routh"), not implied by (25)-(26).
    #[getter]
    fn hurwitz(&self) -> Vec<ConditionCheck> {
        self.inner
            .hurwitz
            .checks
            .iter()
            .map(|c| ConditionCheck { inner: *c })
            .collect()
    }
    /// The joint (index in gamma1) whose Routh-Hurwitz test `hurwitz` reports: the one with
    /// the smallest relative margin.
    #[getter]
    fn hurwitz_joint(&self) -> usize {
        self.inner.hurwitz.joint
    }
    /// The worst joint's characteristic polynomial `p^4 + b1 p^3 + b2 p^2 + b3 p + b4` as
    /// `(b1, b2, b3, b4)`.
    #[getter]
    fn hurwitz_coefficients(&self) -> (f64, f64, f64, f64) {
        let [b1, b2, b3, b4] = self.inner.hurwitz.coefficients;
        (b1, b2, b3, b4)
    }
    /// Whether every joint's linearisation is Hurwitz.
    #[getter]
    fn is_hurwitz(&self) -> bool {
        self.inner.is_hurwitz()
    }
    /// Whether (25)-(26) hold and every joint's linearisation is Hurwitz.
    #[getter]
    fn all_hold_and_hurwitz(&self) -> bool {
        self.inner.all_hold_and_hurwitz()
    }
    /// The check named `name` ("alpha1", "alpha2", "alpha3", "gamma2", "beta",
    /// "hurwitz_gamma1", "hurwitz_routh").
    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<ConditionCheck> {
        self.inner
            .checks
            .iter()
            .chain(&self.inner.hurwitz.checks)
            .find(|c| condition_name(c.condition) == name)
            .map(|c| ConditionCheck { inner: *c })
            .ok_or_else(|| {
                errors::input(
                    py,
                    format!(
                        "no condition named {name:?}; expected one of alpha1, alpha2, alpha3, gamma2, beta, hurwitz_gamma1, hurwitz_routh"
                    ),
                )
            })
    }
    pub(crate) fn __repr__(&self) -> String {
        let r = &self.inner;
        let mut s = format!(
            "ConditionReport(all_hold={}, is_hurwitz={}, lambda={:.6}, gamma_a={:.6}, gamma_b={:.6}",
            if r.all_hold() { "True" } else { "False" },
            if r.is_hurwitz() { "True" } else { "False" },
            r.lambda,
            r.gamma_a,
            r.gamma_b
        );
        for c in r.checks.iter().chain(&r.hurwitz.checks) {
            let _ = write!(
                s,
                "\n  {:<46} {:>12.6} > {:<12.6} {}",
                c.condition.text(),
                c.lhs,
                c.rhs,
                if c.holds() { "ok" } else { "VIOLATED" }
            );
        }
        s.push(')');
        s
    }
}

fn bounds(
    py: Python<'_>,
    m_lower: &Bound<'_, PyAny>,
    zeta_nd1: &Bound<'_, PyAny>,
    zeta_nd2: &Bound<'_, PyAny>,
) -> PyResult<Bounds<f64>> {
    let b = Bounds {
        m_lower: convert::real(m_lower, "m_lower")?,
        zeta_nd1: convert::real(zeta_nd1, "zeta_nd1")?,
        zeta_nd2: convert::real(zeta_nd2, "zeta_nd2")?,
    };
    b.validate().map_err(|e| errors::gain(py, e))?;
    Ok(b)
}

/// Evaluates the paper's sufficient conditions (23)-(26) for given gains and bounds.
///
/// Parameters
/// ----------
/// gains : Gains
/// m_lower : float
///     Lower bound of the eigenvalues of M(q), eq. (2).
/// zeta_nd1, zeta_nd2 : float
///     Bounds on the norms of Nd and Nd', eq. (22).
/// zeta : float
///     The free constant of (24).
/// gamma_a_fraction : float, default 0.5
///     The split of (23).
///
/// Returns
/// -------
/// ConditionReport
///     Each check with its two sides, lambda, gamma_a, gamma_b and the Hurwitz test.
///
/// Raises
/// ------
/// GainError
///     A NaN, infinite or out-of-range value.
///
/// Examples
/// --------
/// >>> g = satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0)
/// >>> r = satrise.check_conditions(g, m_lower=0.1, zeta_nd1=5.0, zeta_nd2=10.0, zeta=0.3)
/// >>> len(r.checks)
/// 5
#[pyfunction]
#[allow(clippy::missing_errors_doc)]
// numpydoc: the Raises section
// Numbers arrive untyped so that a wrong type names its argument; the text signature
// keeps the defaults Python shows.
#[pyo3(
    signature = (gains, *, m_lower, zeta_nd1, zeta_nd2, zeta, gamma_a_fraction=None),
    text_signature = "(gains, *, m_lower, zeta_nd1, zeta_nd2, zeta, gamma_a_fraction=0.5)"
)]
pub fn check_conditions(
    py: Python<'_>,
    gains: &Gains,
    m_lower: &Bound<'_, PyAny>,
    zeta_nd1: &Bound<'_, PyAny>,
    zeta_nd2: &Bound<'_, PyAny>,
    zeta: &Bound<'_, PyAny>,
    gamma_a_fraction: Option<&Bound<'_, PyAny>>,
) -> PyResult<ConditionReport> {
    let b = bounds(py, m_lower, zeta_nd1, zeta_nd2)?;
    let zeta = convert::real(zeta, "zeta")?;
    let gamma_a_fraction = convert::opt_real(gamma_a_fraction, "gamma_a_fraction")?.unwrap_or(0.5);
    satrise_core::check_conditions(&gains.inner, &b, zeta, gamma_a_fraction)
        .map(|inner| ConditionReport { inner })
        .map_err(|e| errors::gain(py, e))
}

/// The largest `V_L' / V_L` (1/s) over directions at the origin, on one joint of constant
/// inertia without Coriolis, gravity or friction (the worst joint's `gamma1`).
///
/// Positive: the paper's `V_L` (31) increases at states arbitrarily close to the origin
/// whatever `beta`, trajectory or disturbance, so (25)-(26) do not make it decrease.
///
/// Parameters
/// ----------
/// gains : Gains
/// inertia : float
///     The joint's inertia (kg m^2), finite and > 0.
///
/// Returns
/// -------
/// float
///     The rate, 1/s.
///
/// Raises
/// ------
/// InputError
///     `inertia` not finite and > 0, or a rate that overflows.
///
/// Examples
/// --------
/// >>> g = satrise.Gains(6.0, 1.0, 40.0, 30.0, 40.0, 26.0, dof=1)
/// >>> rate = satrise.lyapunov_origin_rate(g, 0.2)
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
pub fn lyapunov_origin_rate(
    py: Python<'_>,
    gains: &Gains,
    inertia: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let inertia = convert::real(inertia, "inertia")?;
    if !(inertia.is_finite() && inertia > 0.0) {
        return Err(errors::input(
            py,
            format!("inertia must be finite and > 0, got {inertia}"),
        ));
    }
    let rate = satrise_sim::lyapunov::origin_rate_of(&gains.inner, inertia);
    if rate.is_finite() {
        Ok(rate)
    } else {
        Err(errors::input(
            py,
            format!(
                "the rate overflowed to {rate} although every input was finite (inertia = {inertia:e} out of range)"
            ),
        ))
    }
}

/// The result of `design_gains`: gains satisfying (25)-(26) whose linearisation is Hurwitz on
/// every joint, the zeta used and the report.
#[pyclass(module = "satrise._satrise", name = "Design", frozen)]
#[derive(Debug, Clone)]
pub struct Design {
    gains: Gains,
    zeta: f64,
    report: ConditionReport,
}

#[pymethods]
impl Design {
    /// The designed gains.
    #[getter]
    fn gains(&self) -> Gains {
        self.gains.clone()
    }
    /// The zeta of (24) used.
    #[getter]
    fn zeta(&self) -> f64 {
        self.zeta
    }
    /// The conditions evaluated for the gains and zeta (all hold).
    #[getter]
    fn report(&self) -> ConditionReport {
        self.report.clone()
    }
    fn __repr__(&self) -> String {
        format!(
            "Design(gains={}, zeta={:?},\n report={})",
            self.gains.__repr__(),
            self.zeta,
            self.report.__repr__()
        )
    }
}

/// Designs gains that satisfy (25)-(26) with a safety margin and make every joint's
/// linearisation Hurwitz; any gain given is kept and checked.
///
/// Parameters
/// ----------
/// gamma1 : float or sequence of float
///     The torque limits (N m), one per joint.
/// m_lower, zeta_nd1, zeta_nd2 : float
///     The bounds of (2) and (22), as in `check_conditions`.
/// zeta : float, optional
///     The constant of (24) (default: chosen by the designer).
/// margin : float, default 1.5
///     Safety factor (> 1) on the conditions.
/// gamma_a_fraction : float, default 0.5
///     The split of (23).
/// alpha1, alpha2, alpha3, gamma2, beta : float, optional
///     Gains to keep fixed (a free alpha3 is chosen per joint).
/// max_decay : bool, default False
///     Maximise the certified decay rate (the smallest over the joints) of the SDP
///     certificate (`satrise gains --max-decay`); needs the ``sdp`` feature.
/// certified : bool, default False
///     Require a certificate on every joint: the designer's gains when every joint has one,
///     else the max-decay choice (what ``satrise gains`` returns when built with ``sdp``);
///     needs the ``sdp`` feature. Without it the gains satisfy (25)-(26) and Routh-Hurwitz
///     and may lack a certificate (see `certificate`).
///
/// Returns
/// -------
/// Design
///     The gains, the zeta used and the report.
///
/// Raises
/// ------
/// GainError
///     Bad inputs, no gains satisfying the conditions with the fixed values, or none making
///     a joint's linearisation Hurwitz (the message names the joint and why).
/// ShapeError
///     A bad `gamma1` shape.
/// CertificateError
///     ``max_decay`` or ``certified`` and no candidate with a certificate on every joint, or
///     an extension built without the ``sdp`` feature.
///
/// Examples
/// --------
/// >>> d = satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=5.0, zeta_nd2=10.0)
/// >>> d.report.all_hold
/// True
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
#[pyo3(
    signature = (
        gamma1, *, m_lower, zeta_nd1, zeta_nd2, zeta=None, margin=None, gamma_a_fraction=None,
        alpha1=None, alpha2=None, alpha3=None, gamma2=None, beta=None, max_decay=false,
        certified=false
    ),
    text_signature = "(gamma1, *, m_lower, zeta_nd1, zeta_nd2, zeta=None, margin=1.5, \
                      gamma_a_fraction=0.5, alpha1=None, alpha2=None, alpha3=None, gamma2=None, \
                      beta=None, max_decay=False, certified=False)"
)]
#[allow(clippy::too_many_arguments)]
pub fn design_gains(
    py: Python<'_>,
    gamma1: &Bound<'_, PyAny>,
    m_lower: &Bound<'_, PyAny>,
    zeta_nd1: &Bound<'_, PyAny>,
    zeta_nd2: &Bound<'_, PyAny>,
    zeta: Option<&Bound<'_, PyAny>>,
    margin: Option<&Bound<'_, PyAny>>,
    gamma_a_fraction: Option<&Bound<'_, PyAny>>,
    alpha1: Option<&Bound<'_, PyAny>>,
    alpha2: Option<&Bound<'_, PyAny>>,
    alpha3: Option<&Bound<'_, PyAny>>,
    gamma2: Option<&Bound<'_, PyAny>>,
    beta: Option<&Bound<'_, PyAny>>,
    max_decay: bool,
    certified: bool,
) -> PyResult<Design> {
    let g1 = if gamma1.is_instance_of::<PyList>() || gamma1.hasattr("__len__")? {
        convert::any_vector(py, gamma1, "gamma1", false)?
    } else {
        DVector::from_element(1, convert::real(gamma1, "gamma1")?)
    };
    let spec = DesignSpec {
        bounds: bounds(py, m_lower, zeta_nd1, zeta_nd2)?,
        zeta: convert::opt_real(zeta, "zeta")?,
        margin: convert::opt_real(margin, "margin")?.unwrap_or(1.5),
        gamma_a_fraction: convert::opt_real(gamma_a_fraction, "gamma_a_fraction")?.unwrap_or(0.5),
        alpha1: convert::opt_real(alpha1, "alpha1")?,
        alpha2: convert::opt_real(alpha2, "alpha2")?,
        alpha3: convert::opt_real(alpha3, "alpha3")?,
        gamma2: convert::opt_real(gamma2, "gamma2")?,
        beta: convert::opt_real(beta, "beta")?,
        ripple: None,
        per_joint_alpha3: true,
    };
    let d = satrise_core::design_gains(g1.clone(), &spec).map_err(|e| errors::gain(py, e))?;
    let d = if max_decay {
        max_decay_design(py, &g1, &spec)?
    } else if certified {
        certified_design(py, &g1, &spec, d)?
    } else {
        d
    };
    Ok(Design {
        gains: Gains { inner: d.gains },
        zeta: d.zeta,
        report: ConditionReport { inner: d.report },
    })
}

/// `design_gains(..., max_decay=True)`: `satrise_sim::certificate::design_max_decay`.
#[cfg(feature = "sdp")]
fn max_decay_design(
    py: Python<'_>,
    g1: &DVector<f64>,
    spec: &DesignSpec<f64>,
) -> PyResult<satrise_core::Design<f64, Dyn>> {
    satrise_sim::certificate::design_max_decay(g1, spec)
        .map(|c| c.design)
        .map_err(|e| errors::new_err(py, errors::Kind::Certificate, e))
}

/// `design_gains(..., certified=True)`: the designer's gains when every joint has a
/// certificate, else the max-decay choice (`satrise_sim::certificate::design_certified`, what
/// `satrise gains` returns when built with `sdp`).
#[cfg(feature = "sdp")]
fn certified_design(
    py: Python<'_>,
    g1: &DVector<f64>,
    spec: &DesignSpec<f64>,
    d: satrise_core::Design<f64, Dyn>,
) -> PyResult<satrise_core::Design<f64, Dyn>> {
    if satrise_sim::certificate::certify_gains(&d.gains)
        .iter()
        .all(Result::is_ok)
    {
        return Ok(d);
    }
    satrise_sim::certificate::design_certified(g1, spec)
        .map(|c| c.certified.design)
        .map_err(|e| errors::new_err(py, errors::Kind::Certificate, e))
}

/// Without the `sdp` feature there is no certificate to require.
#[cfg(not(feature = "sdp"))]
fn certified_design(
    py: Python<'_>,
    _: &DVector<f64>,
    _: &DesignSpec<f64>,
    _: satrise_core::Design<f64, Dyn>,
) -> PyResult<satrise_core::Design<f64, Dyn>> {
    Err(errors::new_err(
        py,
        errors::Kind::Certificate,
        crate::certificate::NO_SDP,
    ))
}

/// Without the `sdp` feature there is no certificate to maximise.
#[cfg(not(feature = "sdp"))]
fn max_decay_design(
    py: Python<'_>,
    _: &DVector<f64>,
    _: &DesignSpec<f64>,
) -> PyResult<satrise_core::Design<f64, Dyn>> {
    Err(errors::new_err(
        py,
        errors::Kind::Certificate,
        crate::certificate::NO_SDP,
    ))
}
