//! The planar two-link direct-drive arm used throughout the RISE literature.

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

use super::friction::{DEFAULT_FRICTION_SHARPNESS, smooth_friction};
use crate::plant::Plant;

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
#[allow(clippy::indexing_slicing)] // dof = 2 is checked once by the caller (plant.rs contract)
fn pair(v: &DVector<f64>) -> (f64, f64) {
    (v[0], v[1])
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
        let c2 = q2.cos();
        let m12 = self.p2 + self.p3 * c2;
        Matrix2::new(self.p1 + 2.0 * self.p3 * c2, m12, m12, self.p2)
    }

    /// `Mdot(q, q') = [[-2 p3 s2 q2', -p3 s2 q2'], [-p3 s2 q2', 0]]` as a fixed-size matrix.
    #[inline]
    pub fn mass_matrix_dot2(&self, q2: f64, q2dot: f64) -> Matrix2<f64> {
        let a = -self.p3 * q2.sin() * q2dot;
        Matrix2::new(2.0 * a, a, a, 0.0)
    }

    /// `Vm(q, q')` as a fixed-size matrix, `q'` in rad/s.
    #[inline]
    pub fn coriolis_matrix2(&self, q2: f64, q1dot: f64, q2dot: f64) -> Matrix2<f64> {
        let ps = self.p3 * q2.sin();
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
    fn bias2(&self, q: &DVector<f64>, qdot: &DVector<f64>) -> Vector2<f64> {
        let (_, q2) = pair(q);
        let (q1d, q2d) = pair(qdot);
        let v = self.coriolis_matrix2(q2, q1d, q2d) * Vector2::new(q1d, q2d);
        let k = self.friction_sharpness;
        Vector2::new(
            v.x + smooth_friction(self.fd[0], self.fs[0], k, q1d),
            v.y + smooth_friction(self.fd[1], self.fs[1], k, q2d),
        )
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
        let k = self.friction_sharpness;
        for ((o, &qd), (&fd, &fs)) in out
            .iter_mut()
            .zip(qdot.iter())
            .zip(self.fd.iter().zip(self.fs.iter()))
        {
            *o = smooth_friction(fd, fs, k, qd);
        }
    }

    fn inverse_dynamics(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        let (_, q2) = pair(q);
        let (a1, a2) = pair(qddot);
        let tau = self.mass_matrix2(q2) * Vector2::new(a1, a2) + self.bias2(q, qdot);
        out.copy_from(&tau);
    }

    fn forward_dynamics(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        let (_, q2) = pair(q);
        let m = self.mass_matrix2(q2);
        let (t1, t2) = pair(tau);
        let b = Vector2::new(t1, t2) - self.bias2(q, qdot);
        // Closed-form 2 x 2 SPD solve; `!(x > 0)` also rejects NaN.
        let det = m.m11 * m.m22 - m.m12 * m.m21;
        if !(m.m11 > 0.0 && det > 0.0 && det.is_finite()) {
            return false;
        }
        let x = Vector2::new(
            (m.m22 * b.x - m.m12 * b.y) / det,
            (m.m11 * b.y - m.m21 * b.x) / det,
        );
        out.copy_from(&x);
        x.x.is_finite() && x.y.is_finite()
    }

    fn energy(&self, (): &mut (), q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        let (_, q2) = pair(q);
        let (q1d, q2d) = pair(qdot);
        let v = Vector2::new(q1d, q2d);
        0.5 * v.dot(&(self.mass_matrix2(q2) * v))
    }
}
