//! A Lyapunov certificate the software computes: for one joint's linearisation
//! `z' = A z`, `z = (e1, e2, s, r)` ([`satrise_core::hurwitz`]), a quadratic `X > 0` with
//!
//! - `X[e1, r] = X[s, r] = 0` and `X[e2, r] >= 0`, the structure that keeps the cancellation of
//!   `Nd - beta gamma1 sgn(e2)` by `P` (29): that term enters only `r'` (`m r' = ... + Nd -
//!   beta gamma1 sgn(e2)`), so `d/dt z'Xz` carries `2 (X[e2,r] e2 + X[r,r] r)(Nd - beta gamma1
//!   sgn(e2)) / m`; the `r` part is cancelled by `P_kappa = kappa P`, `kappa = 2 X[r,r] / m`,
//!   and the `e2` part is `<= 2 X[e2,r] |e2| (|Nd| - beta gamma1) / m <= 0` under (26);
//! - `A'X + XA <= -2 sigma X` with the decay rate `sigma` as large as a small semidefinite
//!   programme finds it (bisection on `sigma`, each step an SDP feasibility problem solved by
//!   Clarabel's PSD cones).
//!
//! Then `V_c = z'Xz + P_kappa` decreases like `exp(-2 sigma t)` near the origin of the scalar
//! constant-inertia loop; no such `X` means no RISE-type quadratic certificate (reported as
//! [`CertificateError::Infeasible`]). The returned `sigma` is not the bisection's: it is
//! recomputed from the returned `X` by [`decay_rate`], so it holds for that `X` to rounding.
//! Like the Routh-Hurwitz test, for general plants the per-joint certificate is an indication.
//!
//! Behind the `sdp` feature (Clarabel with system OpenBLAS: Debian's `libopenblas-dev` and
//! `libgfortran-12-dev`).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, PSDTriangleConeT, SolverStatus,
    SupportedConeT,
};
use nalgebra::{Dyn, Matrix4, SymmetricEigen};
use satrise_core::{Gains, hurwitz_check, linearisation};

/// Why no certificate was returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertificateError {
    /// A gain is not finite and positive.
    #[error("gain {0} must be finite and > 0")]
    BadGain(&'static str),
    /// The linearisation is not Hurwitz, so no quadratic certificate exists.
    #[error("the linearisation is not Hurwitz (largest real part of its eigenvalues {0:.4e})")]
    NotHurwitz(f64),
    /// No `X` with the RISE structure gives any positive decay rate.
    #[error(
        "no RISE-type certificate: no X > 0 with X[e1,r] = X[s,r] = 0, X[e2,r] >= 0 and A'X + XA < 0"
    )]
    Infeasible,
    /// The solver failed (status given).
    #[error("the SDP solver failed: {0}")]
    Solver(String),
}

/// One joint's certificate.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// `X` in `z = (e1, e2, s, r)`, scaled so that its smallest eigenvalue is 1.
    pub x: Matrix4<f64>,
    /// The decay rate `sigma` (1/s) that `X` certifies: `A'X + XA <= -2 sigma X`.
    pub sigma: f64,
    /// `-max Re(eig A)`: the supremum of `sigma` over all `X > 0`, without the structure.
    pub sigma_unstructured: f64,
}

impl Certificate {
    /// The weight `kappa = 2 X[r,r] / m` of `P` in `V_c = z'Xz + kappa P` for a joint of
    /// inertia `inertia`.
    pub fn kappa(&self, inertia: f64) -> f64 {
        2.0 * self.x.m44 / inertia
    }
}

/// The largest `sigma` with `A'X + XA <= -2 sigma X` for a given `X > 0` (half the smallest
/// eigenvalue of `-X^-1/2 (A'X + XA) X^-1/2`); `NaN` when `X` is not positive definite.
///
/// # Example
/// ```
/// use nalgebra::Matrix4;
/// use satrise_sim::certificate::decay_rate;
/// let a = Matrix4::from_diagonal_element(-3.0);
/// assert!((decay_rate(&a, &Matrix4::identity()) - 3.0).abs() < 1e-12);
/// ```
pub fn decay_rate(a: &Matrix4<f64>, x: &Matrix4<f64>) -> f64 {
    let Some(chol) = x.cholesky() else {
        return f64::NAN;
    };
    let l = chol.l();
    let Some(l_inv) = l.try_inverse() else {
        return f64::NAN;
    };
    let lyap = a.transpose() * x + x * a;
    let m = l_inv * lyap * l_inv.transpose();
    let m = (m + m.transpose()) * 0.5;
    -0.5 * SymmetricEigen::new(m).eigenvalues.max()
}

/// Whether `x` has the RISE structure: symmetric, `X[e1,r] = X[s,r] = 0` and `X[e2,r] >= 0`.
pub fn has_rise_structure(x: &Matrix4<f64>) -> bool {
    let scale = x.amax().max(f64::MIN_POSITIVE);
    let tol = 1e-12 * scale;
    (x - x.transpose()).amax() <= tol && x.m14.abs() <= tol && x.m34.abs() <= tol && x.m24 >= -tol
}

/// The free entries of `X` as `(row, col)`, `row <= col`: all but `(e1, r)` and `(s, r)`.
const FREE: [(usize, usize); 8] = [
    (0, 0),
    (0, 1),
    (1, 1),
    (0, 2),
    (1, 2),
    (2, 2),
    (1, 3),
    (3, 3),
];

/// The position of `(i, j)`, `i <= j`, in Clarabel's packed upper triangle (columns in turn).
fn tri(i: usize, j: usize) -> usize {
    j * (j + 1) / 2 + i
}

/// The coefficient of entry `(i, j)` in Clarabel's scaled packing: `sqrt(2)` off the diagonal.
fn tri_scale(i: usize, j: usize) -> f64 {
    if i == j {
        1.0
    } else {
        core::f64::consts::SQRT_2
    }
}

/// `E_k`: the symmetric unit matrix of free entry `k`.
fn unit(k: usize) -> Matrix4<f64> {
    let mut e = Matrix4::zeros();
    if let Some(&(i, j)) = FREE.get(k) {
        if let Some(v) = e.get_mut((i, j)) {
            *v = 1.0;
        }
        if let Some(v) = e.get_mut((j, i)) {
            *v = 1.0;
        }
    }
    e
}

/// A diagonal `T > 0` that balances `A` (row and column norms of `T^-1 A T` alike), as powers
/// of two so that scaling is exact.
fn balance(a: &Matrix4<f64>) -> [f64; 4] {
    let mut t = [1.0; 4];
    for _ in 0..20 {
        for i in 0..4 {
            let (mut row, mut col) = (0.0, 0.0);
            for j in (0..4).filter(|&j| j != i) {
                let tj = t.get(j).copied().unwrap_or(1.0);
                let ti = t.get(i).copied().unwrap_or(1.0);
                // (T^-1 A T)_ij = A_ij t_j / t_i
                row += (a.get((i, j)).copied().unwrap_or(0.0) * tj / ti).abs();
                col += (a.get((j, i)).copied().unwrap_or(0.0) * ti / tj).abs();
            }
            if row > 0.0 && col > 0.0 {
                let f = (row / col).sqrt().log2().round().exp2();
                if let Some(ti) = t.get_mut(i) {
                    *ti *= f;
                }
            }
        }
    }
    t
}

/// Whether some `X >= I` with the structure has `A'X + XA <= -2 sigma X`; the `X` found
/// (minimal trace).
fn feasible(a: &Matrix4<f64>, sigma: f64) -> Result<Option<Matrix4<f64>>, CertificateError> {
    let shifted = a + Matrix4::identity() * sigma;
    let n = FREE.len();
    let (mut rows, mut cols, mut vals) = (vec![], vec![], vec![]);
    let mut b = vec![0.0; 21];
    // Rows 0..10: svec(X - I) in the PSD cone: s = b - A x with A x = -svec(X), b = -svec(I).
    // Rows 10..20: svec(-(A_s'X + X A_s)) in the PSD cone: A x = svec(A_s'X + X A_s), b = 0.
    // Row 20: X[e2, r] >= 0.
    for (k, &(i, j)) in FREE.iter().enumerate() {
        rows.push(tri(i, j));
        cols.push(k);
        vals.push(-tri_scale(i, j));
        let e = unit(k);
        let l = shifted.transpose() * e + e * shifted;
        for jj in 0..4 {
            for ii in 0..=jj {
                let v = l.get((ii, jj)).copied().unwrap_or(0.0);
                if v != 0.0 {
                    rows.push(10 + tri(ii, jj));
                    cols.push(k);
                    vals.push(v * tri_scale(ii, jj));
                }
            }
        }
    }
    rows.push(20);
    cols.push(6);
    vals.push(-1.0);
    for d in 0..4 {
        if let Some(v) = b.get_mut(tri(d, d)) {
            *v = -1.0;
        }
    }
    let a_mat = CscMatrix::new_from_triplets(21, n, rows, cols, vals);
    let p = CscMatrix::<f64>::zeros((n, n));
    // Minimise trace(X): keeps the solution bounded.
    let q: Vec<f64> = FREE
        .iter()
        .map(|&(i, j)| if i == j { 1.0 } else { 0.0 })
        .collect();
    let cones: [SupportedConeT<f64>; 3] = [
        PSDTriangleConeT(4),
        PSDTriangleConeT(4),
        NonnegativeConeT(1),
    ];
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a_mat, &b, &cones, settings)
        .map_err(|e| CertificateError::Solver(format!("{e:?}")))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let mut x = Matrix4::zeros();
            for (k, v) in solver.solution.x.iter().enumerate() {
                x += unit(k) * *v;
            }
            Ok(Some(x))
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(None),
        other => Err(CertificateError::Solver(format!("{other:?}"))),
    }
}

/// `max Re(eig A)` of the linearisation `a` of the given gains when the Routh-Hurwitz test
/// passes, else `NaN`. The closed-form test first; the eigenvalues by a Schur decomposition
/// with a bounded number of sweeps (nalgebra's `complex_eigenvalues` iterates without a limit
/// and never returned for gains of 1e308, seen in the mutated-scenario tests).
fn hurwitz_abscissa(
    a: &Matrix4<f64>,
    alpha1: f64,
    alpha2: f64,
    alpha3: f64,
    gamma1: f64,
    gamma2: f64,
) -> f64 {
    if !hurwitz_check(0, alpha1, alpha2, alpha3, gamma1, gamma2).holds() {
        return f64::NAN;
    }
    schur_abscissa(a)
}

/// `max Re(eig a)` by a Schur decomposition of at most 10,000 sweeps, `NaN` if it fails.
fn schur_abscissa(a: &Matrix4<f64>) -> f64 {
    nalgebra::linalg::Schur::try_new(*a, f64::EPSILON, 10_000).map_or(f64::NAN, |schur| {
        schur
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    })
}

/// The certificate of one joint with gains `alpha1, alpha2, alpha3, gamma1, gamma2`
/// (see the [module docs](self)), the decay rate maximised to a relative `1e-4`.
///
/// # Errors
/// [`CertificateError::BadGain`] for a non-finite or non-positive gain,
/// [`CertificateError::NotHurwitz`] when the linearisation is not Hurwitz,
/// [`CertificateError::Infeasible`] when no `X` with the structure exists,
/// [`CertificateError::Solver`] when Clarabel fails.
///
/// # Example
/// ```
/// use satrise_sim::certificate::{certify, decay_rate};
/// use satrise_core::linearisation;
/// let c = certify(2.0, 1.0, 12.0, 20.0, 12.0).unwrap();
/// assert!(c.sigma > 0.0);
/// let a = linearisation(2.0, 1.0, 12.0, 20.0, 12.0);
/// assert!((decay_rate(&a, &c.x) - c.sigma).abs() < 1e-9);
/// assert!(certify(3.0, 0.1, 1.0, 1.0, 1.0).is_err());
/// ```
pub fn certify(
    alpha1: f64,
    alpha2: f64,
    alpha3: f64,
    gamma1: f64,
    gamma2: f64,
) -> Result<Certificate, CertificateError> {
    for (v, name) in [
        (alpha1, "alpha1"),
        (alpha2, "alpha2"),
        (alpha3, "alpha3"),
        (gamma1, "gamma1"),
        (gamma2, "gamma2"),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CertificateError::BadGain(name));
        }
    }
    let a = linearisation(alpha1, alpha2, alpha3, gamma1, gamma2);
    let abscissa = hurwitz_abscissa(&a, alpha1, alpha2, alpha3, gamma1, gamma2);
    if abscissa.is_nan() || abscissa >= 0.0 {
        // The eigenvalues for the message (the Routh-Hurwitz test decided).
        return Err(CertificateError::NotHurwitz(schur_abscissa(&a)));
    }
    // Solve for X^ = T X T in the balanced coordinates z = T z^ (the structure is kept by a
    // diagonal T > 0), then map back.
    let t = balance(&a);
    let tm = Matrix4::from_diagonal(&nalgebra::Vector4::from(t));
    let tm_inv = Matrix4::from_diagonal(&nalgebra::Vector4::from(t.map(|v| 1.0 / v)));
    let ab = tm_inv * a * tm;
    let upper = -abscissa;
    // sigma = 0 must be feasible (strictly: a small fraction of the supremum).
    let start = 1e-6 * upper;
    let mut best = feasible(&ab, start)?.ok_or(CertificateError::Infeasible)?;
    let (mut lo, mut hi) = (start, upper);
    while hi - lo > 1e-4 * hi {
        let mid = 0.5 * (lo + hi);
        match feasible(&ab, mid) {
            Ok(Some(x)) => {
                best = x;
                lo = mid;
            }
            Ok(None) | Err(_) => hi = mid,
        }
    }
    let xb = best;
    // Back to z: z'Xz = z^'X^z^ with z^ = T^-1 z, so X = T^-1 X^ T^-1; exact structure.
    let mut x = tm_inv * xb * tm_inv;
    x = (x + x.transpose()) * 0.5;
    x.m14 = 0.0;
    x.m41 = 0.0;
    x.m34 = 0.0;
    x.m43 = 0.0;
    x.m24 = x.m24.max(0.0);
    x.m42 = x.m24;
    let smallest = SymmetricEigen::new(x).eigenvalues.min();
    if smallest.is_nan() || smallest <= 0.0 {
        return Err(CertificateError::Infeasible);
    }
    x /= smallest;
    let sigma = decay_rate(&a, &x);
    if sigma.is_nan() || sigma <= 0.0 {
        return Err(CertificateError::Infeasible);
    }
    Ok(Certificate {
        x,
        sigma,
        sigma_unstructured: upper,
    })
}

/// [`certify`] for each joint of `gains` (that joint's `gamma1`, `alpha3` and `gamma2`).
pub fn certify_gains(gains: &Gains<f64, Dyn>) -> Vec<Result<Certificate, CertificateError>> {
    gains
        .gamma1()
        .iter()
        .zip(gains.alpha3().iter())
        .zip(gains.gamma2().iter())
        .map(|((&g1, &a3), &g2)| certify(gains.alpha1(), gains.alpha2(), a3, g1, g2))
        .collect()
}

/// A design whose certified decay rate is the largest found, with each joint's certificate.
#[derive(Debug, Clone)]
pub struct CertifiedDesign {
    /// The gains, zeta and report (25)-(26) and Routh-Hurwitz all hold.
    pub design: satrise_core::Design<f64, Dyn>,
    /// One certificate per joint.
    pub certificates: Vec<Certificate>,
    /// The smallest of the joints' decay rates (1/s).
    pub sigma: f64,
}

/// The designer's mode that maximises the certified decay rate (the smallest over the joints)
/// under the torque limits `gamma1`: a search over `zeta`, `alpha1` and `alpha2` (those the
/// caller left free in `spec`), each candidate made to satisfy (23)-(26) and Routh-Hurwitz by
/// [`satrise_core::design_gains`] and certified by [`certify`].
///
/// A certificate needs `gamma1_i > alpha1 + alpha2 + alpha3_i` on every joint (the `(r, r)`
/// entry of `A'X + XA` is `2 X[e2,r] - 2 (gamma1 - alpha1 - alpha2 - alpha3) X[r,r]`), while
/// (25) asks `alpha3_i > 1/2 + gamma1_i^2 zeta^2 / 4`: with `alpha3` per joint (the default,
/// [`satrise_core::DesignSpec::per_joint_alpha3`]) each joint is constrained by its own
/// `gamma1_i`; with one shared `alpha3`, by `gamma1_max`, and with very unequal torque limits
/// no gains may then exist.
///
/// # Errors
/// The designer's [`satrise_core::GainError`] (as text) for bad inputs, or a message saying
/// that no candidate had a certificate on every joint.
pub fn design_max_decay(
    gamma1: &nalgebra::DVector<f64>,
    spec: &satrise_core::DesignSpec<f64>,
) -> Result<CertifiedDesign, String> {
    let g_max = gamma1.iter().copied().fold(0.0, f64::max);
    let g_min = gamma1.iter().copied().fold(g_max, f64::min);
    // Validate once with the defaults, so that bad inputs give the designer's error.
    satrise_core::design_gains(gamma1.clone(), spec).map_err(|e| e.to_string())?;
    let grid = |lo: f64, hi: f64, n: u32| -> Vec<f64> {
        (0..n)
            .map(|k| lo * (hi / lo).powf(f64::from(k) / f64::from(n - 1)))
            .collect()
    };
    let zetas: Vec<Option<f64>> = match spec.zeta {
        Some(z) => vec![Some(z)],
        None => grid(1e-3, 3.0, 14)
            .into_iter()
            .map(|t| Some((t * 2.0 / g_max).sqrt()))
            .collect(),
    };
    let alpha1s: Vec<Option<f64>> = match spec.alpha1 {
        Some(a) => vec![Some(a)],
        None => grid(0.55, (0.9 * g_min).max(0.56), 6)
            .into_iter()
            .map(Some)
            .collect(),
    };
    let alpha2s: Vec<Option<f64>> = match spec.alpha2 {
        Some(a) => vec![Some(a)],
        None => grid(1e-3, 1.0, 4).into_iter().map(Some).collect(),
    };
    let mut best: Option<CertifiedDesign> = None;
    for &zeta in &zetas {
        for &alpha1 in &alpha1s {
            for &alpha2 in &alpha2s {
                let candidate = satrise_core::DesignSpec {
                    zeta,
                    alpha1,
                    alpha2,
                    ..*spec
                };
                let Ok(design) = satrise_core::design_gains(gamma1.clone(), &candidate) else {
                    continue;
                };
                let g = &design.gains;
                // A certificate needs gamma1_i > alpha1 + alpha2 + alpha3_i (see above): skip
                // the SDPs of a candidate that fails it, and stop at the first joint without one.
                if g.gamma1()
                    .iter()
                    .zip(g.alpha3().iter())
                    .any(|(&g1, &a3)| g1 <= g.alpha1() + g.alpha2() + a3)
                {
                    continue;
                }
                // The certified sigma is at most the structure-free supremum -max Re(eig A):
                // skip the SDPs of a candidate that cannot beat the best so far.
                if let Some(b) = &best {
                    let bound = g
                        .gamma1()
                        .iter()
                        .zip(g.alpha3().iter())
                        .zip(g.gamma2().iter())
                        .map(|((&g1, &a3), &g2)| {
                            let a = linearisation(g.alpha1(), g.alpha2(), a3, g1, g2);
                            -hurwitz_abscissa(&a, g.alpha1(), g.alpha2(), a3, g1, g2)
                        })
                        .fold(f64::INFINITY, f64::min);
                    // NaN (not Hurwitz) is skipped too.
                    if bound.is_nan() || bound <= b.sigma {
                        continue;
                    }
                }
                let Ok(certificates) = g
                    .gamma1()
                    .iter()
                    .zip(g.alpha3().iter())
                    .zip(g.gamma2().iter())
                    .map(|((&g1, &a3), &g2)| certify(g.alpha1(), g.alpha2(), a3, g1, g2))
                    .collect::<Result<Vec<_>, _>>()
                else {
                    continue;
                };
                let sigma = certificates
                    .iter()
                    .map(|c| c.sigma)
                    .fold(f64::INFINITY, f64::min);
                if best.as_ref().is_none_or(|b| sigma > b.sigma) {
                    best = Some(CertifiedDesign {
                        design,
                        certificates,
                        sigma,
                    });
                }
            }
        }
    }
    best.ok_or_else(|| {
        format!(
            "no gains satisfying (25)-(26) and Routh-Hurwitz have a RISE-type certificate on \
             every joint for gamma1 in [{g_min}, {g_max}]: a certificate needs gamma1_i > \
             alpha1 + alpha2 + alpha3_i on every joint, and (25) asks alpha3_i > 1/2 + \
             gamma1_i^2 zeta^2 / 4 (gamma1_max with one shared alpha3)"
        )
    })
}

/// The designer's default mode with the certificate required: [`satrise_core::design_gains`]
/// (which already makes every joint's linearisation Hurwitz, or fails naming the joint), kept
/// when every joint has a certificate; otherwise the [`design_max_decay`] choice for the same
/// spec (the gains the caller fixed are kept), with [`DefaultCertifiedDesign::replaced`]
/// saying why the default choice was replaced.
#[derive(Debug, Clone)]
pub struct DefaultCertifiedDesign {
    /// The gains (Hurwitz, (25)-(26), a certificate on every joint) and their certificates.
    pub certified: CertifiedDesign,
    /// `None` when the default choice had a certificate on every joint; otherwise why it was
    /// replaced by the max-decay choice (the joint and the [`CertificateError`]).
    pub replaced: Option<String>,
}

/// [`satrise_core::design_gains`], then a certificate on every joint: the designer's default
/// mode when the `sdp` feature is on (`satrise gains`, Python's `design_gains`), so that it
/// never returns gains without a certificate (issue #14's acceptance, tested on every
/// shipped scenario).
///
/// # Errors
/// The designer's [`satrise_core::GainError`] (as text), or, when neither the default choice
/// nor the max-decay search has a certificate on every joint, a message naming the default
/// choice's joint without one, why, and the search's message.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_core::{Bounds, DesignSpec};
/// use satrise_sim::certificate::design_certified;
/// let spec = DesignSpec::new(Bounds { m_lower: 0.1, zeta_nd1: 5.0, zeta_nd2: 20.0 });
/// let d = design_certified(&DVector::from_vec(vec![30.0, 8.0]), &spec).unwrap();
/// assert_eq!(d.certified.certificates.len(), 2);
/// assert!(d.certified.sigma > 0.0);
/// ```
pub fn design_certified(
    gamma1: &nalgebra::DVector<f64>,
    spec: &satrise_core::DesignSpec<f64>,
) -> Result<DefaultCertifiedDesign, String> {
    let design = satrise_core::design_gains(gamma1.clone(), spec).map_err(|e| e.to_string())?;
    let missing = certify_gains(&design.gains)
        .into_iter()
        .enumerate()
        .try_fold(vec![], |mut acc, (i, c)| match c {
            Ok(c) => {
                acc.push(c);
                Ok(acc)
            }
            Err(e) => Err(format!("joint {i}: {e}")),
        });
    let why = match missing {
        Ok(certificates) => {
            let sigma = certificates
                .iter()
                .map(|c| c.sigma)
                .fold(f64::INFINITY, f64::min);
            return Ok(DefaultCertifiedDesign {
                certified: CertifiedDesign {
                    design,
                    certificates,
                    sigma,
                },
                replaced: None,
            });
        }
        Err(why) => why,
    };
    match design_max_decay(gamma1, spec) {
        Ok(certified) => Ok(DefaultCertifiedDesign {
            certified,
            replaced: Some(format!(
                "the default choice has no certificate on {why}; gains of the max-decay search \
                 instead"
            )),
        }),
        Err(e) => Err(format!(
            "the designer's gains have no certificate on {why}, and {e}"
        )),
    }
}
