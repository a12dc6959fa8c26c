//! The planar two-link direct-drive arm used throughout the RISE literature.

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

use super::friction::{DEFAULT_FRICTION_SHARPNESS, smooth_friction};
use crate::plant::Plant;
use crate::trajectory::TrajectorySample;

/// Planar two-link direct-drive arm (2 DoF, horizontal plane, no gravity).
///
/// With `c2 = cos q2`, `s2 = sin q2`:
///
/// ```text
/// M(q)     = [[p1 + 2 p3 c2, p2 + p3 c2],
///             [p2 + p3 c2,   p2        ]]
/// Vm(q,q') = [[-p3 s2 q2', -p3 s2 (q1' + q2')],
///             [ p3 s2 q1',  0               ]]
/// G(q)     = 0
/// F(q')    = fd q' + fs Tanh(k q')              (element-wise)
/// ```
///
/// so that `M q'' + Vm q' + F = tau` is the paper's plant (1) with `G = 0` (the disturbance
/// `d(t)` is added by the simulator). `Mdot - 2 Vm` is skew-symmetric.
///
/// All fields are public; [`Default`] gives the parameters of the RISE literature's
/// experimental test-bed. Angles in rad, velocities in rad/s, torques in N m.
///
/// # Example
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use satrise_sim::plant::Plant;
/// use satrise_sim::plants::TwoLinkArm;
///
/// let arm = TwoLinkArm { fd: [0.0; 2], fs: [0.0; 2], ..TwoLinkArm::default() };
/// let mut ws = arm.workspace();
/// let q = DVector::from_vec(vec![0.0, 0.0]);
/// let mut m = DMatrix::zeros(2, 2);
/// arm.mass_matrix(&mut ws, &q, &mut m);
/// assert!((m[(0, 0)] - (3.473 + 2.0 * 0.242)).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkArm {
    /// Inertia parameter `p1` in kg m^2 (default 3.473).
    pub p1: f64,
    /// Inertia parameter `p2` in kg m^2 (default 0.196).
    pub p2: f64,
    /// Inertia coupling parameter `p3` in kg m^2 (default 0.242).
    pub p3: f64,
    /// Viscous friction coefficients `fd` per joint in N m s/rad (default `[5.3, 1.1]`).
    pub fd: [f64; 2],
    /// Coulomb friction levels `fs` per joint in N m (default `[8.45, 2.35]`).
    pub fs: [f64; 2],
    /// Sharpness `k` of the smooth Coulomb term `fs tanh(k q')` in s/rad
    /// (default [`DEFAULT_FRICTION_SHARPNESS`], 10 s/rad).
    pub friction_sharpness: f64,
}

impl Default for TwoLinkArm {
    fn default() -> Self {
        Self {
            p1: 3.473,
            p2: 0.196,
            p3: 0.242,
            fd: [5.3, 1.1],
            fs: [8.45, 2.35],
            friction_sharpness: DEFAULT_FRICTION_SHARPNESS,
        }
    }
}

/// Reads the two components of a length-2 vector.
#[inline]
fn pair(v: &DVector<f64>) -> (f64, f64) {
    pair_s(v.as_slice())
}

/// The two entries of `v` (NaN for a slice shorter than 2: dof = 2 is checked once by the
/// caller, per the plant.rs contract, so that never happens in a run).
#[inline]
fn pair_s(v: &[f64]) -> (f64, f64) {
    match v {
        [a, b, ..] => (*a, *b),
        _ => (f64::NAN, f64::NAN),
    }
}

/// Writes `x` into the two entries of `out` (nothing for a slice of another length).
#[inline]
fn put2(out: &mut [f64], x: Vector2<f64>) {
    if let [a, b] = out {
        *a = x.x;
        *b = x.y;
    }
}

/// Writes the 2 x 2 `m` into `out`, column-major (nothing for a slice of another length).
#[inline]
fn put22(out: &mut [f64], m: &Matrix2<f64>) {
    if out.len() == 4 {
        out.copy_from_slice(m.as_slice());
    }
}

impl TwoLinkArm {
    /// The default arm without friction (`fd = fs = 0`), for energy-conservation checks.
    pub fn frictionless() -> Self {
        Self {
            fd: [0.0; 2],
            fs: [0.0; 2],
            ..Self::default()
        }
    }

    /// `M(q)` as a fixed-size matrix; only `q2` (rad) matters.
    #[inline]
    pub fn mass_matrix2(&self, q2: f64) -> Matrix2<f64> {
        self.mass_matrix_of_cos(satrise_core::math::cos(q2))
    }

    #[inline]
    fn mass_matrix_of_cos(&self, c2: f64) -> Matrix2<f64> {
        let m12 = self.p2 + self.p3 * c2;
        Matrix2::new(self.p1 + 2.0 * self.p3 * c2, m12, m12, self.p2)
    }

    /// `Mdot(q, q') = [[-2 p3 s2 q2', -p3 s2 q2'], [-p3 s2 q2', 0]]` as a fixed-size matrix.
    #[inline]
    pub fn mass_matrix_dot2(&self, q2: f64, q2dot: f64) -> Matrix2<f64> {
        let a = -self.p3 * satrise_core::math::sin(q2) * q2dot;
        Matrix2::new(2.0 * a, a, a, 0.0)
    }

    /// `Vm(q, q')` as a fixed-size matrix, `q'` in rad/s.
    #[inline]
    pub fn coriolis_matrix2(&self, q2: f64, q1dot: f64, q2dot: f64) -> Matrix2<f64> {
        self.coriolis_matrix_of_sin(satrise_core::math::sin(q2), q1dot, q2dot)
    }

    #[inline]
    fn coriolis_matrix_of_sin(&self, s2: f64, q1dot: f64, q2dot: f64) -> Matrix2<f64> {
        let ps = self.p3 * s2;
        Matrix2::new(-ps * q2dot, -ps * (q1dot + q2dot), ps * q1dot, 0.0)
    }

    /// The centripetal-Coriolis matrix `Vm(q, q')` (2 x 2) into `out`, with
    /// `Mdot - 2 Vm` skew-symmetric.
    pub fn coriolis_matrix(&self, q: &DVector<f64>, qdot: &DVector<f64>, out: &mut DMatrix<f64>) {
        let (_, q2) = pair(q);
        let (q1d, q2d) = pair(qdot);
        out.copy_from(&self.coriolis_matrix2(q2, q1d, q2d));
    }

    /// The bias torque `Vm(q, q') q' + F(q')` as a fixed-size vector.
    fn bias2(&self, q: &[f64], qdot: &[f64]) -> Vector2<f64> {
        let (_, q2) = pair_s(q);
        self.bias_of_sin(satrise_core::math::sin(q2), pair_s(qdot))
    }

    /// `Vm(q, q') q' + F(q')` from `sin q2`.
    #[inline]
    fn bias_of_sin(&self, s2: f64, (q1d, q2d): (f64, f64)) -> Vector2<f64> {
        let v = self.coriolis_matrix_of_sin(s2, q1d, q2d) * Vector2::new(q1d, q2d);
        let k = self.friction_sharpness;
        Vector2::new(
            v.x + smooth_friction(self.fd[0], self.fs[0], k, q1d),
            v.y + smooth_friction(self.fd[1], self.fs[1], k, q2d),
        )
    }
}

/// The plant terms on slices (length 2; matrices column-major, length 4): the code the
/// [`Plant`] implementation and the simulator's fixed-size path share.
impl TwoLinkArm {
    /// Friction `F(q')` into `out`.
    pub fn friction_into(&self, qdot: &[f64], out: &mut [f64]) {
        let k = self.friction_sharpness;
        for ((o, &qd), (&fd, &fs)) in out
            .iter_mut()
            .zip(qdot.iter())
            .zip(self.fd.iter().zip(self.fs.iter()))
        {
            *o = smooth_friction(fd, fs, k, qd);
        }
    }

    /// `M(q)` into `out`.
    pub fn mass_matrix_into(&self, q: &[f64], out: &mut [f64]) {
        put22(out, &self.mass_matrix2(pair_s(q).1));
    }

    /// `Mdot(q, q')` into `out`.
    pub fn mass_matrix_dot_into(&self, q: &[f64], qdot: &[f64], out: &mut [f64]) {
        put22(out, &self.mass_matrix_dot2(pair_s(q).1, pair_s(qdot).1));
    }

    /// Inverse dynamics `M q'' + Vm q' + F` into `out`.
    pub fn inverse_dynamics_into(&self, q: &[f64], qdot: &[f64], qddot: &[f64], out: &mut [f64]) {
        let (_, q2) = pair_s(q);
        let (a1, a2) = pair_s(qddot);
        put2(
            out,
            self.mass_matrix2(q2) * Vector2::new(a1, a2) + self.bias2(q, qdot),
        );
    }

    /// Forward dynamics into `out`; `false` when `M(q)` is not positive definite or the
    /// result is not finite.
    pub fn forward_dynamics_into(
        &self,
        q: &[f64],
        qdot: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> bool {
        let (_, q2) = pair_s(q);
        // One sin_cos of q2 for M and the Coriolis terms (the same values as sin and cos).
        let (s2, c2) = satrise_core::math::sin_cos(q2);
        let m = self.mass_matrix_of_cos(c2);
        let (t1, t2) = pair_s(tau);
        let b = Vector2::new(t1, t2) - self.bias_of_sin(s2, pair_s(qdot));
        // Closed-form 2 x 2 SPD solve; `!(x > 0)` also rejects NaN.
        let det = m.m11 * m.m22 - m.m12 * m.m21;
        if !(m.m11 > 0.0 && det > 0.0 && det.is_finite()) {
            return false;
        }
        let x = Vector2::new(
            (m.m22 * b.x - m.m12 * b.y) / det,
            (m.m11 * b.y - m.m21 * b.x) / det,
        );
        put2(out, x);
        x.x.is_finite() && x.y.is_finite()
    }
}

impl Plant for TwoLinkArm {
    /// The two-link arm needs no scratch space: everything is fixed-size.
    type Workspace = ();

    fn dof(&self) -> usize {
        2
    }

    fn workspace(&self) -> Self::Workspace {}

    fn mass_matrix(&self, (): &mut (), q: &DVector<f64>, out: &mut DMatrix<f64>) {
        let (_, q2) = pair(q);
        out.copy_from(&self.mass_matrix2(q2));
    }

    fn mass_matrix_dot(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        let (_, q2) = pair(q);
        let (_, q2d) = pair(qdot);
        out.copy_from(&self.mass_matrix_dot2(q2, q2d));
    }

    fn coriolis_product(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        let (_, q2) = pair(q);
        let (q1d, q2d) = pair(qdot);
        out.copy_from(&(self.coriolis_matrix2(q2, q1d, q2d) * Vector2::new(q1d, q2d)));
    }

    fn gravity(&self, (): &mut (), _q: &DVector<f64>, out: &mut DVector<f64>) {
        out.fill(0.0);
    }

    fn friction(&self, qdot: &DVector<f64>, out: &mut DVector<f64>) {
        self.friction_into(qdot.as_slice(), out.as_mut_slice());
    }

    fn inverse_dynamics(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        self.inverse_dynamics_into(
            q.as_slice(),
            qdot.as_slice(),
            qddot.as_slice(),
            out.as_mut_slice(),
        );
    }

    fn forward_dynamics(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        self.forward_dynamics_into(
            q.as_slice(),
            qdot.as_slice(),
            tau.as_slice(),
            out.as_mut_slice(),
        )
    }

    #[allow(clippy::similar_names)]
    fn desired_dynamics_rates(
        &self,
        (): &mut (),
        r: &TrajectorySample,
        sd_dot: &mut DVector<f64>,
        sd_ddot: &mut DVector<f64>,
    ) -> bool {
        let (_, q2) = pair(&r.q);
        let (v1, v2) = pair(&r.qd);
        let (a1, a2) = pair(&r.qdd);
        let (j1, j2) = pair(&r.q3);
        let (s1, s2) = pair(&r.q4);
        let (p1, p2) = (self.p1, self.p2);
        // g = p3 cos q2 and h = p3 sin q2 (M and Vm are linear in them), with their time
        // derivatives along q2(t).
        let (sn, cs) = satrise_core::math::sin_cos(q2);
        let (h, g) = (self.p3 * sn, self.p3 * cs);
        let (h1, g1) = (g * v2, -h * v2);
        let (h2, g2) = (-h * v2 * v2 + g * a2, -g * v2 * v2 - h * a2);
        // Sd1 = p1 a1 + p2 a2 + g A - h B + F1(v1), A = 2 a1 + a2, B = 2 v1 v2 + v2^2;
        // Sd2 = p2 (a1 + a2) + g a1 + h D + F2(v2), D = v1^2.
        let (a, a_1, a_2) = (2.0 * a1 + a2, 2.0 * j1 + j2, 2.0 * s1 + s2);
        let b = 2.0 * v1 * v2 + v2 * v2;
        let b_1 = 2.0 * (a1 * v2 + v1 * a2 + v2 * a2);
        let b_2 = 2.0 * (j1 * v2 + 2.0 * a1 * a2 + v1 * j2 + a2 * a2 + v2 * j2);
        let (d, d_1, d_2) = (v1 * v1, 2.0 * v1 * a1, 2.0 * (a1 * a1 + v1 * j1));
        let k = self.friction_sharpness;
        // F(v) = fd v + fs tanh(k v): F' = fd + fs k sech^2, F'' = -2 fs k^2 tanh sech^2.
        let friction_rates = |fd: f64, fs: f64, v: f64| {
            let th = satrise_core::math::tanh(k * v);
            let sech2 = 1.0 - th * th;
            (fd + fs * k * sech2, -2.0 * fs * k * k * th * sech2)
        };
        let (f1d, f1dd) = friction_rates(self.fd[0], self.fs[0], v1);
        let (f2d, f2dd) = friction_rates(self.fd[1], self.fs[1], v2);
        let d1 = p1 * j1 + p2 * j2 + g1 * a + g * a_1 - h1 * b - h * b_1 + f1d * a1;
        let dd1 = p1 * s1 + p2 * s2 + g2 * a + 2.0 * g1 * a_1 + g * a_2
            - h2 * b
            - 2.0 * h1 * b_1
            - h * b_2
            + f1dd * a1 * a1
            + f1d * j1;
        let d2 = p2 * (j1 + j2) + g1 * a1 + g * j1 + h1 * d + h * d_1 + f2d * a2;
        let dd2 = p2 * (s1 + s2)
            + g2 * a1
            + 2.0 * g1 * j1
            + g * s1
            + h2 * d
            + 2.0 * h1 * d_1
            + h * d_2
            + f2dd * a2 * a2
            + f2d * j2;
        sd_dot.copy_from_slice(&[d1, d2]);
        sd_ddot.copy_from_slice(&[dd1, dd2]);
        true
    }

    fn energy(&self, (): &mut (), q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        let (_, q2) = pair(q);
        let (q1d, q2d) = pair(qdot);
        let v = Vector2::new(q1d, q2d);
        0.5 * v.dot(&(self.mass_matrix2(q2) * v))
    }
}
