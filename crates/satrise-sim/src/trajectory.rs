//! Desired trajectories `qd(t)` with analytic derivatives up to the 4th order.
//!
//! The paper's Assumption 3 needs `qd, qd', qd'', qd''', qd''''` bounded, and the gain
//! condition (26) uses bounds on `Nd = R'` and `Nd'`, which involve `qd''''`. So every
//! trajectory here is C4 (in fact C-infinity on `t > 0` apart from the point-to-point
//! hand-over times, where it is C4) and reports exact derivatives.
//!
//! * [`SmoothSine`]: `offset + amplitude sin(omega t + phase) (1 - exp(-c t^3))`.
//! * [`PointToPoint`]: a degree-9 polynomial rest-to-rest move, C4 at both ends.
//! * [`JointSpec`] chooses one per joint, [`JointTrajectory`] stacks `n` of them into a
//!   [`Trajectory`].

use nalgebra::DVector;

/// One joint's value and first four time derivatives `[q, q', q'', q''', q'''']`
/// (rad, rad/s, rad/s^2, rad/s^3, rad/s^4).
pub type Derivatives = [f64; 5];

/// A desired trajectory and its derivatives up to the 4th at time `t`, each of length `n`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySample {
    /// `qd(t)` in rad.
    pub q: DVector<f64>,
    /// `qd'(t)` in rad/s.
    pub qd: DVector<f64>,
    /// `qd''(t)` in rad/s^2.
    pub qdd: DVector<f64>,
    /// `qd'''(t)` in rad/s^3.
    pub q3: DVector<f64>,
    /// `qd''''(t)` in rad/s^4.
    pub q4: DVector<f64>,
}

impl TrajectorySample {
    /// Copies `other` (of the same length) into `self`.
    pub fn copy_from(&mut self, other: &Self) {
        self.q.copy_from(&other.q);
        self.qd.copy_from(&other.qd);
        self.qdd.copy_from(&other.qdd);
        self.q3.copy_from(&other.q3);
        self.q4.copy_from(&other.q4);
    }

    /// A zeroed sample for `n` joints (allocates; call once per run).
    pub fn new(n: usize) -> Self {
        Self {
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
            q3: DVector::zeros(n),
            q4: DVector::zeros(n),
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.q.len()
    }

    /// Writes joint `i`'s derivatives; ignored when `i >= dof`.
    pub fn set_joint(&mut self, i: usize, d: &Derivatives) {
        let [q, qd, qdd, q3, q4] = *d;
        for (v, x) in [
            (&mut self.q, q),
            (&mut self.qd, qd),
            (&mut self.qdd, qdd),
            (&mut self.q3, q3),
            (&mut self.q4, q4),
        ] {
            if let Some(slot) = v.get_mut(i) {
                *slot = x;
            }
        }
    }
}

/// A desired joint trajectory with analytic derivatives up to the 4th order.
pub trait Trajectory {
    /// Number of joints `n`.
    fn dof(&self) -> usize;

    /// Writes `qd(t)` and its first four derivatives into `out` (whose vectors have length
    /// [`Trajectory::dof`]). `t` in s. Allocates nothing.
    fn eval(&self, t: f64, out: &mut TrajectorySample);
}

/// `offset + amplitude sin(omega t + phase) s(t)` with the smooth start factor
/// `s(t) = 1 - exp(-c t^3)` (`s = 0` for `t <= 0`), or `s = 1` when `start_rate` is `None`.
///
/// With the start factor, `qd(0) = offset` and `qd'(0) = qd''(0) = 0`, so a plant at rest at
/// `offset` starts on the trajectory; derivatives follow from the product rule, exactly.
/// For `t <= 0` the joint rests at `offset` (the factor is then only C2 across `t = 0`;
/// evaluate on `t >= 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothSine {
    /// Constant offset in rad.
    pub offset: f64,
    /// Amplitude in rad.
    pub amplitude: f64,
    /// Angular frequency `omega` in rad/s.
    pub omega: f64,
    /// Phase `phi` in rad.
    pub phase: f64,
    /// Start-factor rate `c` in 1/s^3 (`s(t)` reaches 0.63 at `t = c^(-1/3)`); `None` for none.
    pub start_rate: Option<f64>,
}

impl SmoothSine {
    /// Value and derivatives at `t` (s).
    pub fn derivatives(&self, t: f64) -> Derivatives {
        // y^(k) = A w^k sin(w t + phi + k pi/2).
        let (s, c) = satrise_core::math::sin_cos(self.omega.mul_add(t, self.phase));
        let a = self.amplitude;
        let w = self.omega;
        let w2 = w * w;
        let y = [
            a * s,
            a * w * c,
            -a * w2 * s,
            -a * w2 * w * c,
            a * w2 * w2 * s,
        ];
        let f = start_factor(self.start_rate, t);
        // Leibniz: (y f)^(k) = sum_j binom(k, j) y^(j) f^(k-j).
        let [y0, y1, y2, y3, y4] = y;
        let [f0, f1, f2, f3, f4] = f;
        [
            self.offset + y0 * f0,
            y1 * f0 + y0 * f1,
            y2 * f0 + 2.0 * y1 * f1 + y0 * f2,
            y3 * f0 + 3.0 * y2 * f1 + 3.0 * y1 * f2 + y0 * f3,
            y4 * f0 + 4.0 * y3 * f1 + 6.0 * y2 * f2 + 4.0 * y1 * f3 + y0 * f4,
        ]
    }
}

/// `s(t) = 1 - exp(-c t^3)` and its first four derivatives (`0` for `t <= 0`, `1` for `None`).
pub(crate) fn start_factor(rate: Option<f64>, t: f64) -> Derivatives {
    let Some(c) = rate else {
        return [1.0, 0.0, 0.0, 0.0, 0.0];
    };
    if t <= 0.0 {
        return [0.0; 5];
    }
    // e = exp(u), u = -c t^3: e' = u' e, e'' = (u'' + u'^2) e,
    // e''' = (u''' + 3 u' u'' + u'^3) e, e'''' = (4 u' u''' + 3 u''^2 + 6 u'^2 u'' + u'^4) e.
    let u1 = -3.0 * c * t * t;
    let u2 = -6.0 * c * t;
    let u3 = -6.0 * c;
    let e = (-c * t * t * t).exp();
    [
        1.0 - e,
        -u1 * e,
        -(u2 + u1 * u1) * e,
        -(u3 + 3.0 * u1 * u2 + u1 * u1 * u1) * e,
        -(4.0 * u1 * u3 + 3.0 * u2 * u2 + 6.0 * u1 * u1 * u2 + u1 * u1 * u1 * u1) * e,
    ]
}

/// A rest-to-rest move `q(t) = start + (end - start) p(tau)`, `tau = (t - t0) / duration`
/// clamped to `[0, 1]`, with
///
/// ```text
/// p(tau) = 126 tau^5 - 420 tau^6 + 540 tau^7 - 315 tau^8 + 70 tau^9
/// ```
///
/// the degree-9 polynomial with `p(0) = 0`, `p(1) = 1` and zero derivatives up to the 4th
/// at both ends, so the trajectory is C4 everywhere: at `start` before `t0`, at `end` after
/// `t0 + duration`. The peak speed, at mid-time, is `630/256 |end - start| / duration`
/// (about 2.46 times the mean speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointToPoint {
    /// Initial position in rad.
    pub start: f64,
    /// Final position in rad.
    pub end: f64,
    /// Start time `t0` in s.
    pub t0: f64,
    /// Duration `T` in s, positive (a non-positive or NaN duration holds `start` until `t0`
    /// and jumps to `end`, which is not C4: do not use).
    pub duration: f64,
}

impl PointToPoint {
    /// Value and derivatives at `t` (s): `q^(k) = (end - start) p^(k)(tau) / T^k`.
    pub fn derivatives(&self, t: f64) -> Derivatives {
        let delta = self.end - self.start;
        let big_t = self.duration;
        if t <= self.t0 {
            return [self.start, 0.0, 0.0, 0.0, 0.0];
        }
        if big_t.is_nan() || big_t <= 0.0 || t >= self.t0 + big_t {
            return [self.end, 0.0, 0.0, 0.0, 0.0];
        }
        let x = (t - self.t0) / big_t;
        let [p0, p1, p2, p3, p4] = smoothstep9(x);
        let inv = 1.0 / big_t;
        let inv2 = inv * inv;
        [
            self.start + delta * p0,
            delta * p1 * inv,
            delta * p2 * inv2,
            delta * p3 * inv2 * inv,
            delta * p4 * inv2 * inv2,
        ]
    }
}

/// `p(x)` and its first four derivatives for the degree-9 smoothstep, in factored forms that
/// stay accurate near both ends (no cancellation between the large monomial coefficients).
fn smoothstep9(x: f64) -> Derivatives {
    // With u = x (1 - x) and u' = 1 - 2x: p' = 630 u^4, p'' = 2520 u^3 u',
    // p''' = 2520 u^2 (3 u'^2 - 2 u), p'''' = 15120 u u' (u'^2 - 3 u); p by Horner on the
    // half nearer its end, using the symmetry p(1 - x) = 1 - p(x).
    let horner = |y: f64| {
        y.powi(5)
            * [70.0, -315.0, 540.0, -420.0, 126.0]
                .iter()
                .fold(0.0_f64, |acc, &c| acc.mul_add(y, c))
    };
    let p = if x <= 0.5 {
        horner(x)
    } else {
        1.0 - horner(1.0 - x)
    };
    let u = x * (1.0 - x);
    let du = 1.0 - 2.0 * x;
    let u2 = u * u;
    [
        p,
        630.0 * u2 * u2,
        2520.0 * u2 * u * du,
        2520.0 * u2 * (3.0 * du * du - 2.0 * u),
        15120.0 * u * du * (du * du - 3.0 * u),
    ]
}

/// One joint's desired trajectory.
#[derive(Debug, Clone, PartialEq)]
pub enum JointSpec {
    /// Constant position in rad.
    Constant(f64),
    /// Smoothly started sinusoid.
    Sine(SmoothSine),
    /// Rest-to-rest C4 polynomial move.
    PointToPoint(PointToPoint),
    /// A sinusoid plus offset with the start factor on the whole reference, in rad or
    /// degrees ([`crate::whole_start`]).
    WholeStart(crate::whole_start::WholeStartSine),
    /// A sum of constants and sinusoids with a start factor ([`crate::trajectory_sum`]).
    Sum(crate::trajectory_sum::SumOfTerms),
    /// A sampled reference, natural cubic spline ([`crate::sampled`]), in rad.
    Sampled(std::sync::Arc<crate::sampled::CubicSpline>),
}

impl JointSpec {
    /// Value and derivatives at `t` (s).
    pub fn derivatives(&self, t: f64) -> Derivatives {
        match self {
            Self::Constant(c) => [*c, 0.0, 0.0, 0.0, 0.0],
            Self::Sine(s) => s.derivatives(t),
            Self::PointToPoint(p) => p.derivatives(t),
            Self::WholeStart(w) => w.derivatives(t),
            Self::Sum(s) => s.derivatives(t),
            Self::Sampled(s) => s.derivatives(t),
        }
    }
}

/// `n` independent joint trajectories stacked into one [`Trajectory`].
///
/// # Example
/// ```
/// use satrise_sim::trajectory::{JointSpec, JointTrajectory, SmoothSine, Trajectory, TrajectorySample};
///
/// let sine = SmoothSine { offset: 0.0, amplitude: 0.5, omega: 1.0, phase: 0.0, start_rate: Some(1.0) };
/// let traj = JointTrajectory::new(vec![JointSpec::Sine(sine), JointSpec::Constant(0.2)]);
/// let mut s = TrajectorySample::new(traj.dof());
/// traj.eval(0.0, &mut s);
/// assert_eq!(s.q[1], 0.2);
/// assert_eq!(s.qd[0], 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    joints: Vec<JointSpec>,
}

impl JointTrajectory {
    /// One spec per joint.
    pub fn new(joints: Vec<JointSpec>) -> Self {
        Self { joints }
    }

    /// The per-joint specs.
    pub fn joints(&self) -> &[JointSpec] {
        &self.joints
    }
}

impl Trajectory for JointTrajectory {
    fn dof(&self) -> usize {
        self.joints.len()
    }

    fn eval(&self, t: f64, out: &mut TrajectorySample) {
        for (i, j) in self.joints.iter().enumerate() {
            out.set_joint(i, &j.derivatives(t));
        }
    }
}
