//! A 1-DoF pendulum with gravity and smooth friction.

use nalgebra::{DMatrix, DVector};

use super::friction::{DEFAULT_FRICTION_SHARPNESS, smooth_friction};
use crate::plant::Plant;

/// A rigid pendulum about a fixed horizontal pivot.
///
/// With `q` the angle from the hanging-down position (rad, counter-clockwise positive):
///
/// ```text
/// J q'' + m g lc sin(q) + fd q' + fs tanh(k q') = tau
/// ```
///
/// i.e. the paper's plant (1) with `M = J` (constant, so `Mdot = 0`), `Vm = 0`,
/// `G = m g lc sin q` and `F = fd q' + fs tanh(k q')`.
///
/// All fields are public; [`Default`] is a uniform 1 kg, 1 m rod
/// ([`Pendulum::uniform_rod`]) with light friction.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_sim::plant::Plant;
/// use satrise_sim::plants::Pendulum;
///
/// let p = Pendulum::point_mass(0.5, 2.0); // 0.5 m, 2 kg
/// let mut g = DVector::zeros(1);
/// p.gravity(&mut (), &DVector::from_vec(vec![std::f64::consts::FRAC_PI_2]), &mut g);
/// assert!((g[0] - 2.0 * 9.81 * 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// Mass `m` in kg.
    pub mass: f64,
    /// Distance `lc` from the pivot to the centre of mass in m.
    pub com_distance: f64,
    /// Moment of inertia `J` about the pivot in kg m^2 (must be positive).
    pub inertia: f64,
    /// Gravitational acceleration `g` in m/s^2 (default 9.81).
    pub gravity: f64,
    /// Viscous friction `fd` in N m s/rad.
    pub viscous: f64,
    /// Coulomb friction level `fs` in N m.
    pub coulomb: f64,
    /// Sharpness `k` of the smooth Coulomb term `fs tanh(k q')` in s/rad.
    pub friction_sharpness: f64,
}

impl Default for Pendulum {
    fn default() -> Self {
        Self {
            viscous: 0.1,
            coulomb: 0.2,
            ..Self::uniform_rod(1.0, 1.0)
        }
    }
}

/// Reads the single component of a length-1 vector.
#[inline]
#[allow(clippy::indexing_slicing)] // dof = 1 is checked once by the caller (plant.rs contract)
fn scalar(v: &DVector<f64>) -> f64 {
    v[0]
}

/// The first entry of a slice (NaN for an empty one, which the simulator never passes).
#[inline]
fn first(v: &[f64]) -> f64 {
    v.first().copied().unwrap_or(f64::NAN)
}

impl Pendulum {
    /// A frictionless uniform rod of `length` (m) and `mass` (kg) pivoted at one end:
    /// `lc = length / 2`, `J = mass length^2 / 3`, `g = 9.81` (argument order as
    /// [`Link::uniform_rod`](super::Link::uniform_rod)).
    pub fn uniform_rod(length: f64, mass: f64) -> Self {
        Self {
            mass,
            com_distance: 0.5 * length,
            inertia: mass * length * length / 3.0,
            gravity: 9.81,
            viscous: 0.0,
            coulomb: 0.0,
            friction_sharpness: DEFAULT_FRICTION_SHARPNESS,
        }
    }

    /// A frictionless point `mass` (kg) on a massless rod of `length` (m):
    /// `lc = length`, `J = mass length^2`, `g = 9.81`.
    pub fn point_mass(length: f64, mass: f64) -> Self {
        Self {
            com_distance: length,
            inertia: mass * length * length,
            ..Self::uniform_rod(length, mass)
        }
    }

    /// Gravity torque `m g lc sin(q)` in N m.
    #[inline]
    fn gravity_torque(&self, q: f64) -> f64 {
        self.mass * self.gravity * self.com_distance * satrise_core::math::sin(q)
    }

    /// Friction torque `fd q' + fs tanh(k q')` in N m.
    #[inline]
    fn friction_torque(&self, qdot: f64) -> f64 {
        smooth_friction(self.viscous, self.coulomb, self.friction_sharpness, qdot)
    }

    // The plant's terms on slices (length 1), for the `Plant` impl below and the fixed-size
    // simulation path (`crate::dim_plant`), which passes its `Const<1>` vectors' slices.

    /// `M = J` into `out`.
    pub(crate) fn mass_matrix_into(&self, out: &mut [f64]) {
        out.fill(self.inertia);
    }

    /// `G(q)` into `out`.
    pub(crate) fn gravity_into(&self, q: &[f64], out: &mut [f64]) {
        out.fill(self.gravity_torque(first(q)));
    }

    /// `F(q')` into `out`.
    pub(crate) fn friction_into(&self, qdot: &[f64], out: &mut [f64]) {
        out.fill(self.friction_torque(first(qdot)));
    }

    /// `J q'' + G(q) + F(q')` into `out`.
    pub(crate) fn inverse_dynamics_into(&self, [q, qdot, qddot]: [&[f64]; 3], out: &mut [f64]) {
        out.fill(
            self.inertia * first(qddot)
                + self.gravity_torque(first(q))
                + self.friction_torque(first(qdot)),
        );
    }

    /// `q''` under `tau` into `out`; `false` when `J` is not positive and finite or `q''`
    /// not finite.
    pub(crate) fn forward_dynamics_into(
        &self,
        [q, qdot, tau]: [&[f64]; 3],
        out: &mut [f64],
    ) -> bool {
        // `!(J > 0)` also rejects NaN.
        if !(self.inertia > 0.0 && self.inertia.is_finite()) {
            return false;
        }
        let a = (first(tau) - self.gravity_torque(first(q)) - self.friction_torque(first(qdot)))
            / self.inertia;
        out.fill(a);
        a.is_finite()
    }
}

impl Plant for Pendulum {
    /// The pendulum needs no scratch space.
    type Workspace = ();

    fn dof(&self) -> usize {
        1
    }

    fn workspace(&self) -> Self::Workspace {}

    fn mass_matrix(&self, (): &mut (), _q: &DVector<f64>, out: &mut DMatrix<f64>) {
        self.mass_matrix_into(out.as_mut_slice());
    }

    fn mass_matrix_dot(
        &self,
        (): &mut (),
        _q: &DVector<f64>,
        _qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        out.fill(0.0);
    }

    fn coriolis_product(
        &self,
        (): &mut (),
        _q: &DVector<f64>,
        _qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        out.fill(0.0);
    }

    fn gravity(&self, (): &mut (), q: &DVector<f64>, out: &mut DVector<f64>) {
        self.gravity_into(q.as_slice(), out.as_mut_slice());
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
            [q.as_slice(), qdot.as_slice(), qddot.as_slice()],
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
            [q.as_slice(), qdot.as_slice(), tau.as_slice()],
            out.as_mut_slice(),
        )
    }

    /// `1/2 J q'^2 + m g lc (1 - cos q)`: zero at rest hanging down.
    fn energy(&self, (): &mut (), q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        let w = scalar(qdot);
        0.5 * self.inertia * w * w
            + self.mass
                * self.gravity
                * self.com_distance
                * (1.0 - satrise_core::math::cos(scalar(q)))
    }
}
