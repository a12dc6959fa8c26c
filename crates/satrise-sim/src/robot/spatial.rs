//! Small spatial (6D) algebra in the Featherstone / Pinocchio convention.
//!
//! Motion vectors `(linear, angular)` and force vectors `(linear force, torque)` are both
//! expressed at the origin of some frame (in this module's algorithms: the world frame). A
//! placement [`Se3`] `aMb` maps coordinates in frame `b` to frame `a`:
//! `p_a = rotation * p_b + translation`.

use core::ops::{Add, AddAssign, Mul, Sub};

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// The cross-product matrix `[v]x`, such that `[v]x w = v x w`.
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// A spatial motion vector (twist or spatial acceleration): linear part at the frame origin
/// (m/s or m/s^2) and angular part (rad/s or rad/s^2).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// Linear component, of the point at the frame origin.
    pub linear: Vector3<f64>,
    /// Angular component.
    pub angular: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    pub fn zero() -> Self {
        Self::default()
    }

    /// A motion from its linear and angular parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// Motion cross product `self x m` (the derivative of `m` moving with velocity `self`).
    #[inline]
    #[must_use]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Force cross product `self x* f`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// Power pairing `self . f` (W when `self` is a twist and `f` a wrench).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    /// The stacked 6-vector `(linear, angular)`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// The 6x6 matrix of `self x` (motion cross product), in `(linear, angular)` order.
    pub fn cross_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let w = skew(&self.angular);
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        out.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&skew(&self.linear));
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        out
    }

    /// The 6x6 matrix of `self x*` (force cross product), equal to `-cross_matrix()^T`.
    pub fn cross_force_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let w = skew(&self.angular);
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&skew(&self.linear));
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        out
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, rhs: Motion) -> Motion {
        Motion::new(self.linear + rhs.linear, self.angular + rhs.angular)
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, rhs: Motion) -> Motion {
        Motion::new(self.linear - rhs.linear, self.angular - rhs.angular)
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, rhs: f64) -> Motion {
        Motion::new(self.linear * rhs, self.angular * rhs)
    }
}

/// A spatial force vector (wrench or momentum): linear force (N) and torque about the frame
/// origin (N m).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// Linear component (force).
    pub linear: Vector3<f64>,
    /// Angular component (torque about the frame origin).
    pub angular: Vector3<f64>,
}

impl Force {
    /// The zero force.
    pub fn zero() -> Self {
        Self::default()
    }

    /// The stacked 6-vector `(linear, angular)`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// The 6x6 matrix `X` with `X m = m x* self` for every motion `m` (skew-symmetric).
    pub fn cross_bar_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let f = skew(&self.linear);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-f));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-f));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(-skew(&self.angular)));
        out
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, rhs: Force) -> Force {
        Force {
            linear: self.linear + rhs.linear,
            angular: self.angular + rhs.angular,
        }
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, rhs: Force) {
        self.linear += rhs.linear;
        self.angular += rhs.angular;
    }
}

/// A rigid placement `aMb` (rotation and translation), mapping frame `b` coordinates to
/// frame `a`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation matrix (orthonormal, det +1).
    pub rotation: Matrix3<f64>,
    /// Position of `b`'s origin in `a` (m).
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity placement.
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A placement from a URDF `<origin xyz rpy>`: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let [roll, pitch, yaw] = rpy;
        let rotation = *nalgebra::Rotation3::from_euler_angles(roll, pitch, yaw).matrix();
        Self {
            rotation,
            translation: Vector3::from(xyz),
        }
    }

    /// A pure rotation of `angle` (rad) about the unit `axis` (Rodrigues' formula).
    #[inline]
    pub fn rotation_about(axis: &Vector3<f64>, angle: f64) -> Self {
        let k = skew(axis);
        Self::rotation_from_skew(&k, &(k * k), angle)
    }

    /// [`Se3::rotation_about`] from `K = [axis]x` and `K^2` (a joint's constants, which the
    /// placement pass computes once per workspace instead of at every call).
    #[inline]
    pub(crate) fn rotation_from_skew(k: &Matrix3<f64>, k2: &Matrix3<f64>, angle: f64) -> Self {
        let (s, c) = satrise_core::math::sin_cos(angle);
        Self {
            rotation: Matrix3::identity() + k * s + k2 * (1.0 - c),
            translation: Vector3::zeros(),
        }
    }

    /// A pure translation of `distance` (m) along the unit `axis`.
    #[inline]
    pub fn translation_along(axis: &Vector3<f64>, distance: f64) -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: axis * distance,
        }
    }

    /// Composition `self * other` (`aMb * bMc = aMc`).
    #[inline]
    #[must_use]
    pub fn compose(&self, other: &Se3) -> Se3 {
        Se3 {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse placement `bMa`.
    #[must_use]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point from `b` to `a` coordinates.
    #[inline]
    pub fn act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Maps a motion vector from `b` to `a` (expressed at `a`'s origin).
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = self.rotation * m.angular;
        Motion {
            linear: self.rotation * m.linear + self.translation.cross(&angular),
            angular,
        }
    }
}

/// Rigid-body inertia in the body's own frame, in the URDF form: mass (kg), centre of mass
/// (m) and rotational inertia about the centre of mass (kg m^2, symmetric).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass (kg), `>= 0`.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body-frame axes (kg m^2).
    pub rotational: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    /// The inertia of a massless body.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// This inertia expressed in frame `a`, given the placement `aMb` of its frame `b`.
    #[must_use]
    pub fn transformed(&self, a_m_b: &Se3) -> Inertia {
        Inertia {
            mass: self.mass,
            com: a_m_b.act_point(&self.com),
            rotational: a_m_b.rotation * self.rotational * a_m_b.rotation.transpose(),
        }
    }

    /// The inertia of the union of two bodies expressed in the same frame (parallel-axis
    /// theorem). Two massless bodies give a massless body with the summed rotational inertia.
    #[must_use]
    pub fn combined(&self, other: &Inertia) -> Inertia {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Inertia {
                mass: 0.0,
                com: Vector3::zeros(),
                rotational: self.rotational + other.rotational,
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |m: f64, d: Vector3<f64>| {
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
        };
        Inertia {
            mass,
            com,
            rotational: self.rotational
                + other.rotational
                + shift(self.mass, self.com - com)
                + shift(other.mass, other.com - com),
        }
    }
}

/// A spatial inertia expressed at a frame origin in additive form: mass (kg), first moment
/// `h = m c` (kg m) and rotational inertia about the frame origin (kg m^2). Composite inertias
/// are plain sums in this form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First moment of mass `m c` (kg m).
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the frame origin (kg m^2).
    pub rotational: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }
}

impl SpatialInertia {
    /// The spatial inertia at `a`'s origin of a body with inertia `body` (in its frame `b`)
    /// placed at `aMb`.
    #[inline]
    pub fn from_body(body: &Inertia, a_m_b: &Se3) -> Self {
        let c = a_m_b.act_point(&body.com);
        let r = &a_m_b.rotation;
        let rot = r * body.rotational * r.transpose();
        let m = body.mass;
        let cc = c.norm_squared();
        let rotational = rot - c * c.transpose() * m + Matrix3::from_diagonal_element(m * cc);
        Self {
            mass: m,
            first_moment: c * m,
            rotational,
        }
    }

    /// The momentum `I v` of motion `v`.
    #[inline]
    pub fn apply(&self, v: &Motion) -> Force {
        Force {
            linear: v.linear * self.mass - self.first_moment.cross(&v.angular),
            angular: self.first_moment.cross(&v.linear) + self.rotational * v.angular,
        }
    }

    /// The 6x6 matrix, `(linear, angular)` order.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let h = skew(&self.first_moment);
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-h));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&h);
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotational);
        out
    }

    /// `Idot`-splitting matrix `B(v) = (v x* I - I v x + (I v) xbar*) / 2` of Echeandia &
    /// Wensing (2021): `B + B^T = d/dt I` for a body moving with twist `v`, and `B v = v x* I v`.
    pub fn coriolis_split(&self, v: &Motion) -> Matrix6<f64> {
        let i = self.to_matrix();
        let h = self.apply(v);
        (v.cross_force_matrix() * i - i * v.cross_matrix() + h.cross_bar_matrix()) * 0.5
    }
}

impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, rhs: SpatialInertia) {
        self.mass += rhs.mass;
        self.first_moment += rhs.first_moment;
        self.rotational += rhs.rotational;
    }
}
