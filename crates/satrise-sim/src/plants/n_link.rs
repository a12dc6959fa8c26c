//! An n-link planar serial arm in a vertical plane, with gravity, n chosen at run time.

use nalgebra::{DMatrix, DVector, DVectorView};

use super::friction::{DEFAULT_FRICTION_SHARPNESS, smooth_friction};
use crate::linalg::cholesky_solve_in_place_slice;
use crate::plant::Plant;

/// One link of an [`NLinkArm`], with the friction of the joint that drives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Length `l` in m (joint to next joint), finite and positive.
    pub length: f64,
    /// Mass `m` in kg, finite and positive.
    pub mass: f64,
    /// Distance `lc` in m from the link's own joint to its centre of mass, finite, `>= 0`.
    pub com_distance: f64,
    /// Inertia `I` about the centre of mass (axis normal to the plane) in kg m^2, `>= 0`.
    pub inertia: f64,
    /// Viscous friction `fd` of the driving joint in N m s/rad, `>= 0`.
    pub viscous: f64,
    /// Coulomb friction level `fs` of the driving joint in N m, `>= 0`.
    pub coulomb: f64,
}

impl Link {
    /// A frictionless uniform rod: `lc = length / 2`, `I = mass length^2 / 12`.
    pub fn uniform_rod(length: f64, mass: f64) -> Self {
        Self {
            length,
            mass,
            com_distance: 0.5 * length,
            inertia: mass * length * length / 12.0,
            viscous: 0.0,
            coulomb: 0.0,
        }
    }

    /// A frictionless point mass at the link's tip on a massless rod: `lc = length`, `I = 0`.
    pub fn point_mass(length: f64, mass: f64) -> Self {
        Self {
            length,
            mass,
            com_distance: length,
            inertia: 0.0,
            viscous: 0.0,
            coulomb: 0.0,
        }
    }

    /// This link with joint friction `viscous` (N m s/rad) and `coulomb` (N m).
    #[must_use]
    pub fn with_friction(self, viscous: f64, coulomb: f64) -> Self {
        Self {
            viscous,
            coulomb,
            ..self
        }
    }
}

/// Why an [`NLinkArm`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NLinkError {
    /// The link list was empty.
    #[error("an n-link arm needs at least one link, got none")]
    NoLinks,
    /// A link parameter was out of range.
    #[error("link {index}: {field} must be {requirement}, got {value}")]
    InvalidLink {
        /// 0-based link index.
        index: usize,
        /// The offending [`Link`] field (or derived quantity).
        field: &'static str,
        /// What was expected.
        requirement: &'static str,
        /// What came.
        value: f64,
    },
    /// An arm-wide parameter (gravity, friction sharpness) was out of range.
    #[error("{field} must be {requirement}, got {value}")]
    InvalidParameter {
        /// The offending parameter.
        field: &'static str,
        /// What was expected.
        requirement: &'static str,
        /// What came.
        value: f64,
    },
}

/// An n-link planar arm in a vertical plane with gravity, n chosen at run time.
///
/// # Conventions
///
/// Joint `i` (0-based) rotates link `i` relative to link `i - 1` (link 0 relative to the
/// base); `q_i` is the relative angle in rad. The absolute angle of link `i` is
/// `theta_i = q_0 + ... + q_i`, measured counter-clockwise from the downward vertical, so
/// `q = 0` hangs straight down (the stable equilibrium) and gravity `g` points along `-y`.
/// A link has length `l`, mass `m`, centre of mass at distance `lc` from its own joint along
/// the link, and inertia `I` about its centre of mass.
///
/// # Model (closed form, O(n^2))
///
/// In absolute angles the kinetic energy is `T = 1/2 theta'^T H(theta) theta'` with
///
/// ```text
/// H_ab = C_ab cos(theta_a - theta_b),
/// C_aa = m_a lc_a^2 + I_a + (sum_{i>a} m_i) l_a^2,
/// C_ab = l_a (m_b lc_b + (sum_{i>b} m_i) l_b)            for a < b  (C symmetric),
/// ```
///
/// and the potential is `U = g sum_a w_a (1 - cos theta_a)` with
/// `w_a = m_a lc_a + (sum_{i>a} m_i) l_a`. Since `theta = S q` with `S` the lower-triangular
/// matrix of ones, the joint-space terms of the paper's plant (1) are
///
/// ```text
/// M     = S^T H S                    (M_kl = sum_{a>=k, b>=l} H_ab)
/// Mdot  = S^T Hdot S,                Hdot_ab = -C_ab sin(theta_a - theta_b) (theta'_a - theta'_b)
/// Vm    = S^T V S,                   V_ab    =  C_ab sin(theta_a - theta_b) theta'_b
/// Vm q' = S^T c,                     c_a     = sum_b C_ab sin(theta_a - theta_b) theta'_b^2
/// G     = S^T gt,                    gt_a    = g w_a sin(theta_a)
/// F_i   = fd_i q'_i + fs_i tanh(k q'_i)
/// ```
///
/// `Hdot - 2 V` is skew-symmetric, hence so is `Mdot - 2 Vm` (the property the paper's
/// analysis uses). All of it is analytic; products with `S` are suffix sums. For `n = 2`
/// without gravity this reproduces [`TwoLinkArm`](super::TwoLinkArm) with
/// `p1 = C_00 + C_11`, `p2 = C_11`, `p3 = C_01`.
///
/// Immutable once built: the constant coefficients `C` and `w` are precomputed by
/// [`NLinkArm::new`]. Per-step methods write into an [`NLinkWorkspace`] and allocate nothing.
///
/// # Example
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use satrise_sim::plant::Plant;
/// use satrise_sim::plants::{Link, NLinkArm};
///
/// let arm = NLinkArm::new(vec![Link::uniform_rod(1.0, 2.0); 3], 9.81)?;
/// let mut ws = arm.workspace();
/// let q = DVector::from_vec(vec![0.3, -0.2, 0.5]);
/// let mut m = DMatrix::zeros(3, 3);
/// arm.mass_matrix(&mut ws, &q, &mut m);
/// assert!(m.clone().cholesky().is_some());
/// # Ok::<(), satrise_sim::plants::NLinkError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NLinkArm {
    links: Vec<Link>,
    gravity: f64,
    friction_sharpness: f64,
    /// `C` (n x n, symmetric), with the links' own `I` on the diagonal.
    coeff: DMatrix<f64>,
    /// `w_a` (n), the first moments of mass about each joint along its link.
    weights: DVector<f64>,
}

/// Scratch buffers for [`NLinkArm`]; build with [`Plant::workspace`].
#[derive(Debug, Clone)]
pub struct NLinkWorkspace {
    kin: Kinematics,
    tmp: DVector<f64>,
    m: DMatrix<f64>,
}

/// Absolute link angles' cosines and sines, and absolute link rates.
#[derive(Debug, Clone)]
struct Kinematics {
    cos: DVector<f64>,
    sin: DVector<f64>,
    thetadot: DVector<f64>,
}

impl Kinematics {
    /// Fills `cos`, `sin` from the absolute angles `theta = S q`.
    fn update_angles(&mut self, q: &[f64]) {
        let mut theta = 0.0;
        for ((c, s), &qi) in self.cos.iter_mut().zip(self.sin.iter_mut()).zip(q.iter()) {
            theta += qi;
            (*s, *c) = satrise_core::math::sin_cos(theta);
        }
    }

    /// Fills `thetadot` with the absolute link rates `theta' = S q'`.
    fn update_rates(&mut self, qdot: &[f64]) {
        let mut acc = 0.0;
        for (w, &qd) in self.thetadot.iter_mut().zip(qdot.iter()) {
            acc += qd;
            *w = acc;
        }
    }
}

fn check(index: usize, field: &'static str, value: f64, positive: bool) -> Result<(), NLinkError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(NLinkError::InvalidLink {
            index,
            field,
            requirement: if positive {
                "finite and positive"
            } else {
                "finite and non-negative"
            },
            value,
        })
    }
}

/// `v <- S^T v`: suffix sums, `v_k <- sum_{a >= k} v_a`.
fn suffix_sum(v: &mut [f64]) {
    let mut acc = 0.0;
    for x in v.iter_mut().rev() {
        acc += *x;
        *x = acc;
    }
}

/// `A <- S^T A S` for the column-major `n x n` slice `a`: `A_kl <- sum_{a >= k, b >= l} A_ab`
/// (suffix sums down each column, then across columns).
fn congruence(a: &mut [f64], n: usize) {
    if n == 0 {
        return;
    }
    for col in a.chunks_exact_mut(n) {
        let mut acc = 0.0;
        for x in col.iter_mut().rev() {
            acc += *x;
            *x = acc;
        }
    }
    for l in (1..n).rev() {
        let (left, right) = a.split_at_mut(l * n);
        for (x, &y) in left.iter_mut().skip((l - 1) * n).zip(right.iter().take(n)) {
            *x += y;
        }
    }
}

impl NLinkArm {
    /// Builds the arm from its links (base to tip) and the gravitational acceleration
    /// `gravity` in m/s^2 (9.81 on Earth, 0 for a horizontal plane), with the default friction
    /// sharpness [`DEFAULT_FRICTION_SHARPNESS`].
    ///
    /// # Errors
    /// [`NLinkError::NoLinks`] for an empty list; [`NLinkError::InvalidLink`] when a length or
    /// mass is not finite and positive, a centre-of-mass distance, inertia or friction
    /// coefficient is negative or not finite, or a link has no inertia about its joint
    /// (`m lc^2 + I = 0`, which would make `M` singular); [`NLinkError::InvalidParameter`]
    /// when `gravity` is not finite.
    pub fn new(links: Vec<Link>, gravity: f64) -> Result<Self, NLinkError> {
        if links.is_empty() {
            return Err(NLinkError::NoLinks);
        }
        for (i, l) in links.iter().enumerate() {
            check(i, "length", l.length, true)?;
            check(i, "mass", l.mass, true)?;
            check(i, "com_distance", l.com_distance, false)?;
            check(i, "inertia", l.inertia, false)?;
            check(i, "viscous", l.viscous, false)?;
            check(i, "coulomb", l.coulomb, false)?;
            check(
                i,
                "inertia about the joint (mass com_distance^2 + inertia)",
                l.mass * l.com_distance * l.com_distance + l.inertia,
                true,
            )?;
        }
        if !gravity.is_finite() {
            return Err(NLinkError::InvalidParameter {
                field: "gravity",
                requirement: "finite",
                value: gravity,
            });
        }
        let n = links.len();
        // Mass outboard of link a: sum_{i > a} m_i.
        let mut outboard = vec![0.0; n];
        let mut acc = 0.0;
        for (o, l) in outboard.iter_mut().zip(links.iter()).rev() {
            *o = acc;
            acc += l.mass;
        }
        let first_moment: Vec<f64> = links
            .iter()
            .zip(outboard.iter())
            .map(|(l, &mo)| l.mass * l.com_distance + mo * l.length)
            .collect();
        let coeff = DMatrix::from_fn(n, n, |a, b| {
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            match (
                links.get(lo),
                links.get(hi),
                outboard.get(lo),
                first_moment.get(hi),
            ) {
                (Some(la), Some(_), Some(&mo), Some(_)) if lo == hi => {
                    la.mass * la.com_distance * la.com_distance
                        + la.inertia
                        + mo * la.length * la.length
                }
                (Some(la), Some(_), Some(_), Some(&wb)) => la.length * wb,
                _ => 0.0,
            }
        });
        Ok(Self {
            links,
            gravity,
            friction_sharpness: DEFAULT_FRICTION_SHARPNESS,
            coeff,
            weights: DVector::from_vec(first_moment),
        })
    }

    /// This arm with the smooth-Coulomb sharpness `k` (s/rad) of `fs tanh(k q')`.
    ///
    /// # Errors
    /// [`NLinkError::InvalidParameter`] when `k` is negative or not finite.
    pub fn with_friction_sharpness(mut self, k: f64) -> Result<Self, NLinkError> {
        if !(k.is_finite() && k >= 0.0) {
            return Err(NLinkError::InvalidParameter {
                field: "friction_sharpness",
                requirement: "finite and non-negative",
                value: k,
            });
        }
        self.friction_sharpness = k;
        Ok(self)
    }

    /// The links, base to tip.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Gravitational acceleration `g` in m/s^2.
    pub fn gravity_acceleration(&self) -> f64 {
        self.gravity
    }

    /// Smooth-Coulomb sharpness `k` in s/rad.
    pub fn friction_sharpness(&self) -> f64 {
        self.friction_sharpness
    }

    /// Absolute-angle coefficient matrix `C` (n x n, symmetric, `I_a` on the diagonal).
    pub fn coefficients(&self) -> &DMatrix<f64> {
        &self.coeff
    }

    /// Writes `X_ab = C_ab f(a, b)` for every `a, b` into `out`, where `f` receives
    /// `(cos_a, sin_a, cos_b, sin_b, thetadot_a, thetadot_b)`.
    fn fill_pairwise(
        &self,
        kin: &Kinematics,
        out: &mut [f64],
        f: impl Fn(f64, f64, f64, f64, f64, f64) -> f64,
    ) {
        for ((((col, cc), &cb), &sb), &wb) in out
            .chunks_exact_mut(self.links.len().max(1))
            .zip(self.coeff.column_iter())
            .zip(kin.cos.iter())
            .zip(kin.sin.iter())
            .zip(kin.thetadot.iter())
        {
            for ((((x, &c), &ca), &sa), &wa) in col
                .iter_mut()
                .zip(cc.iter())
                .zip(kin.cos.iter())
                .zip(kin.sin.iter())
                .zip(kin.thetadot.iter())
            {
                *x = c * f(ca, sa, cb, sb, wa, wb);
            }
        }
    }

    /// The centripetal-Coriolis matrix `Vm(q, q')` (n x n) into `out`, the Christoffel-
    /// consistent choice with `Mdot - 2 Vm` skew-symmetric (see [`NLinkArm`]).
    pub fn coriolis_matrix(
        &self,
        ws: &mut NLinkWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        ws.kin.update_angles(q.as_slice());
        ws.kin.update_rates(qdot.as_slice());
        // V_ab = C_ab sin(theta_a - theta_b) theta'_b.
        self.fill_pairwise(&ws.kin, out.as_mut_slice(), |ca, sa, cb, sb, _wa, wb| {
            (sa * cb - ca * sb) * wb
        });
        congruence(out.as_mut_slice(), self.links.len());
    }

    /// Potential energy `U(q) = g sum_a w_a (1 - cos theta_a)` in J (zero hanging down).
    pub fn potential_energy(&self, ws: &mut NLinkWorkspace, q: &DVector<f64>) -> f64 {
        ws.kin.update_angles(q.as_slice());
        self.gravity
            * self
                .weights
                .iter()
                .zip(ws.kin.cos.iter())
                .map(|(&w, &c)| w * (1.0 - c))
                .sum::<f64>()
    }

    /// Kinetic energy `T = 1/2 q'^T M q'` in J.
    pub fn kinetic_energy(
        &self,
        ws: &mut NLinkWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
    ) -> f64 {
        ws.kin.update_angles(q.as_slice());
        ws.kin.update_rates(qdot.as_slice());
        // 1/2 theta'^T H theta', H_ab = C_ab cos(theta_a - theta_b).
        let mut t = 0.0;
        for (((cc, &cb), &sb), &wb) in self
            .coeff
            .column_iter()
            .zip(ws.kin.cos.iter())
            .zip(ws.kin.sin.iter())
            .zip(ws.kin.thetadot.iter())
        {
            for (((&c, &ca), &sa), &wa) in cc
                .iter()
                .zip(ws.kin.cos.iter())
                .zip(ws.kin.sin.iter())
                .zip(ws.kin.thetadot.iter())
            {
                t += c * (ca * cb + sa * sb) * wa * wb;
            }
        }
        0.5 * t
    }

    /// `out = Vm(q, q') q' + G(q)` for gravitational acceleration `gravity`, from up-to-date kinematics `kin`.
    fn coriolis_gravity(&self, kin: &Kinematics, gravity: f64, out: &mut [f64]) {
        // c_a = sum_b C_ab sin(theta_a - theta_b) theta'_b^2, plus gt_a = g w_a sin theta_a.
        for ((((o, row), &ca), &sa), &w) in out
            .iter_mut()
            .zip(self.coeff.row_iter())
            .zip(kin.cos.iter())
            .zip(kin.sin.iter())
            .zip(self.weights.iter())
        {
            let mut acc = gravity * w * sa;
            for (((&c, &cb), &sb), &wb) in row
                .iter()
                .zip(kin.cos.iter())
                .zip(kin.sin.iter())
                .zip(kin.thetadot.iter())
            {
                acc += c * (sa * cb - ca * sb) * wb * wb;
            }
            *o = acc;
        }
        suffix_sum(out);
    }

    /// `out = M = S^T H S`, `H_ab = C_ab cos(theta_a - theta_b)`, from up-to-date angles.
    fn fill_mass_matrix(&self, kin: &Kinematics, out: &mut [f64]) {
        self.fill_pairwise(kin, out, |ca, sa, cb, sb, _, _| ca * cb + sa * sb);
        congruence(out, self.links.len());
    }

    /// `out += F(q')`.
    fn add_friction(&self, qdot: &[f64], out: &mut [f64]) {
        let k = self.friction_sharpness;
        for ((o, &qd), l) in out.iter_mut().zip(qdot.iter()).zip(self.links.iter()) {
            *o += smooth_friction(l.viscous, l.coulomb, k, qd);
        }
    }
}

// The plant's terms on slices of `dof()` entries (matrices column-major), for the `Plant` impl
// below and the fixed-size simulation path (`crate::dim_plant`), which passes its `Const<N>`
// vectors' slices: nothing is copied in or out. Lengths are the caller's contract.
impl NLinkArm {
    /// `M(q)` into `out` (n x n).
    pub(crate) fn mass_matrix_into(&self, ws: &mut NLinkWorkspace, q: &[f64], out: &mut [f64]) {
        ws.kin.update_angles(q);
        self.fill_mass_matrix(&ws.kin, out);
    }

    /// `Mdot(q, q')` into `out` (n x n).
    pub(crate) fn mass_matrix_dot_into(
        &self,
        ws: &mut NLinkWorkspace,
        q: &[f64],
        qdot: &[f64],
        out: &mut [f64],
    ) {
        ws.kin.update_angles(q);
        ws.kin.update_rates(qdot);
        // Hdot_ab = -C_ab sin(theta_a - theta_b) (theta'_a - theta'_b).
        self.fill_pairwise(&ws.kin, out, |ca, sa, cb, sb, wa, wb| {
            -(sa * cb - ca * sb) * (wa - wb)
        });
        congruence(out, self.links.len());
    }

    /// `G(q)` into `out`.
    pub(crate) fn gravity_into(&self, ws: &mut NLinkWorkspace, q: &[f64], out: &mut [f64]) {
        ws.kin.update_angles(q);
        for ((o, &w), &s) in out
            .iter_mut()
            .zip(self.weights.iter())
            .zip(ws.kin.sin.iter())
        {
            *o = self.gravity * w * s;
        }
        suffix_sum(out);
    }

    /// `F(q')` into `out`.
    pub(crate) fn friction_into(&self, qdot: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        self.add_friction(qdot, out);
    }

    /// `M q'' + Vm q' + G + F` into `out`.
    pub(crate) fn inverse_dynamics_into(
        &self,
        ws: &mut NLinkWorkspace,
        [q, qdot, qddot]: [&[f64]; 3],
        out: &mut [f64],
    ) {
        ws.kin.update_angles(q);
        self.fill_mass_matrix(&ws.kin, ws.m.as_mut_slice());
        ws.m.mul_to(&DVectorView::from_slice(qddot, qddot.len()), &mut ws.tmp);
        ws.kin.update_rates(qdot);
        self.coriolis_gravity(&ws.kin, self.gravity, out);
        self.add_friction(qdot, out);
        for (o, &t) in out.iter_mut().zip(ws.tmp.iter()) {
            *o += t;
        }
    }

    /// `q''` under `tau` into `out`; `false` when `M(q)` could not be factorised.
    pub(crate) fn forward_dynamics_into(
        &self,
        ws: &mut NLinkWorkspace,
        [q, qdot, tau]: [&[f64]; 3],
        out: &mut [f64],
    ) -> bool {
        ws.kin.update_angles(q);
        self.fill_mass_matrix(&ws.kin, ws.m.as_mut_slice());
        ws.kin.update_rates(qdot);
        self.coriolis_gravity(&ws.kin, self.gravity, out);
        self.add_friction(qdot, out);
        // out = tau - (Vm q' + G + F), then solve M q'' = out in place.
        for (o, &t) in out.iter_mut().zip(tau.iter()) {
            *o = -*o + t;
        }
        cholesky_solve_in_place_slice(&mut ws.m, out)
    }
}

impl Plant for NLinkArm {
    type Workspace = NLinkWorkspace;

    fn dof(&self) -> usize {
        self.links.len()
    }

    fn workspace(&self) -> Self::Workspace {
        let n = self.links.len();
        NLinkWorkspace {
            kin: Kinematics {
                cos: DVector::zeros(n),
                sin: DVector::zeros(n),
                thetadot: DVector::zeros(n),
            },
            tmp: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
        }
    }

    fn mass_matrix(&self, ws: &mut NLinkWorkspace, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        self.mass_matrix_into(ws, q.as_slice(), out.as_mut_slice());
    }

    fn mass_matrix_dot(
        &self,
        ws: &mut NLinkWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        self.mass_matrix_dot_into(ws, q.as_slice(), qdot.as_slice(), out.as_mut_slice());
    }

    fn coriolis_product(
        &self,
        ws: &mut NLinkWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        ws.kin.update_angles(q.as_slice());
        ws.kin.update_rates(qdot.as_slice());
        self.coriolis_gravity(&ws.kin, 0.0, out.as_mut_slice());
    }

    fn gravity(&self, ws: &mut NLinkWorkspace, q: &DVector<f64>, out: &mut DVector<f64>) {
        self.gravity_into(ws, q.as_slice(), out.as_mut_slice());
    }

    fn friction(&self, qdot: &DVector<f64>, out: &mut DVector<f64>) {
        self.friction_into(qdot.as_slice(), out.as_mut_slice());
    }

    fn inverse_dynamics(
        &self,
        ws: &mut NLinkWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        self.inverse_dynamics_into(
            ws,
            [q.as_slice(), qdot.as_slice(), qddot.as_slice()],
            out.as_mut_slice(),
        );
    }

    fn forward_dynamics(
        &self,
        ws: &mut NLinkWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        self.forward_dynamics_into(
            ws,
            [q.as_slice(), qdot.as_slice(), tau.as_slice()],
            out.as_mut_slice(),
        )
    }

    /// `T + U` with `U` zero hanging straight down.
    fn energy(&self, ws: &mut NLinkWorkspace, q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        self.kinetic_energy(ws, q, qdot) + self.potential_energy(ws, q)
    }
}
