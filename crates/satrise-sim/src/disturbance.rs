//! Additive disturbances `d(t)` of the paper's plant (1), with analytic `d'` and `d''`.
//!
//! Assumption 2 needs `d, d', d''` bounded (and the gain condition (26) uses bounds on
//! `Nd = R'` with `R = Sd + d`, hence `d'` and, through `Nd'`, `d''`). Every term here is
//! C-infinity and bounded, with exact derivatives; [`DisturbanceTerm::bound`] gives an upper
//! bound on `|d|`, `|d'|`, `|d''|` per term for gain design.

use nalgebra::DVector;

/// `d(t)`, `d'(t)`, `d''(t)` for every joint, in N m, N m/s, N m/s^2, each of length `n`.
#[derive(Debug, Clone, PartialEq)]
pub struct DisturbanceSample {
    /// `d(t)` in N m.
    pub d: DVector<f64>,
    /// `d'(t)` in N m/s.
    pub dd: DVector<f64>,
    /// `d''(t)` in N m/s^2.
    pub ddd: DVector<f64>,
}

impl DisturbanceSample {
    /// A zeroed sample for `n` joints (allocates; call once per run).
    pub fn new(n: usize) -> Self {
        Self {
            d: DVector::zeros(n),
            dd: DVector::zeros(n),
            ddd: DVector::zeros(n),
        }
    }
}

/// A time-varying additive disturbance with analytic first and second derivatives.
pub trait Disturbance {
    /// Number of joints `n`.
    fn dof(&self) -> usize;

    /// Writes `d(t)`, `d'(t)`, `d''(t)` into `out` (vectors of length [`Disturbance::dof`]).
    /// `t` in s. Allocates nothing.
    fn eval(&self, t: f64, out: &mut DisturbanceSample);

    /// Writes only `d(t)` into `d` (length [`Disturbance::dof`]), the cheap call for a
    /// plant's right-hand side. The default evaluates all derivatives into `scratch`.
    fn value(&self, t: f64, scratch: &mut DisturbanceSample, d: &mut DVector<f64>) {
        self.eval(t, scratch);
        d.copy_from(&scratch.d);
    }
}

/// One C-infinity disturbance component (values in N m, times in s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum DisturbanceTerm {
    /// A constant bias `amplitude`.
    Constant {
        /// Bias in N m.
        amplitude: f64,
    },
    /// `amplitude sin(omega t + phase)`.
    Sine {
        /// Amplitude in N m.
        amplitude: f64,
        /// Angular frequency in rad/s.
        omega: f64,
        /// Phase in rad.
        phase: f64,
    },
    /// Gaussian pulse `amplitude exp(-((t - center) / width)^2)`.
    Gaussian {
        /// Peak in N m.
        amplitude: f64,
        /// Time of the peak in s.
        center: f64,
        /// Width in s (positive).
        width: f64,
    },
    /// Compactly supported C-infinity bump
    /// `amplitude exp(1 - 1 / (1 - s^2))` for `|s| < 1`, `s = (t - center) / half_width`,
    /// and exactly zero outside.
    Bump {
        /// Peak in N m (reached at `center`).
        amplitude: f64,
        /// Time of the peak in s.
        center: f64,
        /// Half the support's length in s (positive).
        half_width: f64,
    },
}

impl DisturbanceTerm {
    /// `[d, d', d'']` at `t` (s).
    pub fn derivatives(&self, t: f64) -> [f64; 3] {
        match *self {
            Self::Constant { amplitude } => [amplitude, 0.0, 0.0],
            Self::Sine {
                amplitude,
                omega,
                phase,
            } => {
                let (s, c) = satrise_core::math::sin_cos(omega.mul_add(t, phase));
                [
                    amplitude * s,
                    amplitude * omega * c,
                    -amplitude * omega * omega * s,
                ]
            }
            Self::Gaussian {
                amplitude,
                center,
                width,
            } => {
                let z = (t - center) / width;
                let e = amplitude * (-z * z).exp();
                [
                    e,
                    -2.0 * z * e / width,
                    (4.0 * z * z - 2.0) * e / (width * width),
                ]
            }
            Self::Bump {
                amplitude,
                center,
                half_width,
            } => {
                let s = (t - center) / half_width;
                let one_minus = 1.0 - s * s;
                if one_minus.is_nan() || one_minus <= 0.0 {
                    return [0.0; 3];
                }
                // b = A exp(g), g = 1 - 1/(1 - s^2), g' = -2 s/(1 - s^2)^2,
                // g'' = -(2 + 6 s^2)/(1 - s^2)^3 (derivatives in s).
                let e = amplitude * (1.0 - 1.0 / one_minus).exp();
                if e == 0.0 {
                    return [0.0; 3];
                }
                let g1 = -2.0 * s / (one_minus * one_minus);
                let g2 = -(2.0 + 6.0 * s * s) / (one_minus * one_minus * one_minus);
                [
                    e,
                    e * g1 / half_width,
                    e * (g2 + g1 * g1) / (half_width * half_width),
                ]
            }
        }
    }

    /// `d(t)` alone: [`DisturbanceTerm::derivatives`]`(t)[0]` with the same arithmetic, without
    /// the derivatives' work (a sine needs no cosine).
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Self::Sine {
                amplitude,
                omega,
                phase,
            } => amplitude * satrise_core::math::sin(omega.mul_add(t, phase)),
            _ => self.derivatives(t)[0],
        }
    }

    /// Upper bounds `[sup |d|, sup |d'|, sup |d''|]` over all `t`, for gain design
    /// (eq. 26's `zeta_Nd1`, `zeta_Nd2` include these). Exact for sines, Gaussians and
    /// constants; for bumps the derivative bounds are numerical maxima rounded up.
    pub fn bound(&self) -> [f64; 3] {
        match *self {
            Self::Constant { amplitude } => [amplitude.abs(), 0.0, 0.0],
            Self::Sine {
                amplitude, omega, ..
            } => {
                let a = amplitude.abs();
                [a, a * omega.abs(), a * omega * omega]
            }
            Self::Gaussian {
                amplitude, width, ..
            } => {
                // max |2 z e^{-z^2}| = sqrt(2/e) at z = 1/sqrt 2; max |(4z^2-2) e^{-z^2}| = 2 at 0.
                let a = amplitude.abs();
                let w = width.abs();
                [
                    a,
                    a * (2.0 / std::f64::consts::E).sqrt() / w,
                    2.0 * a / (w * w),
                ]
            }
            Self::Bump {
                amplitude,
                half_width,
                ..
            } => {
                // Numerical maxima over |s| < 1 (grid of 2e6 points): max |g' e^g| = 2.1704 at
                // |s| ~= 0.76, max |(g'' + g'^2) e^g| = 21.066 at |s| ~= 0.90; the bump is much
                // steeper than its peak suggests. Rounded up.
                let a = amplitude.abs();
                let w = half_width.abs();
                [a, 2.171 * a / w, 21.07 * a / (w * w)]
            }
        }
    }
}

/// Per-joint sums of [`DisturbanceTerm`]s.
///
/// # Example
/// ```
/// use satrise_sim::disturbance::{Disturbance, DisturbanceSample, DisturbanceTerm, JointDisturbance};
///
/// let d = JointDisturbance::new(vec![
///     vec![DisturbanceTerm::Sine { amplitude: 0.5, omega: 2.0, phase: 0.0 }],
///     vec![DisturbanceTerm::Gaussian { amplitude: 1.0, center: 3.0, width: 0.2 }],
/// ]);
/// let mut s = DisturbanceSample::new(d.dof());
/// d.eval(3.0, &mut s);
/// assert_eq!(s.d[1], 1.0);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointDisturbance {
    joints: Vec<Vec<DisturbanceTerm>>,
}

impl JointDisturbance {
    /// One list of terms per joint (summed); an empty list means no disturbance on that joint.
    pub fn new(joints: Vec<Vec<DisturbanceTerm>>) -> Self {
        Self { joints }
    }

    /// No disturbance on `n` joints.
    pub fn zero(n: usize) -> Self {
        Self {
            joints: vec![Vec::new(); n],
        }
    }

    /// The per-joint terms.
    pub fn joints(&self) -> &[Vec<DisturbanceTerm>] {
        &self.joints
    }

    /// Per-joint upper bounds on `|d_i|`, `|d_i'|`, `|d_i''|` (sums of the terms' bounds).
    pub fn bounds(&self) -> Vec<[f64; 3]> {
        self.joints
            .iter()
            .map(|terms| {
                terms.iter().fold([0.0; 3], |[a, b, c], term| {
                    let [x, y, z] = term.bound();
                    [a + x, b + y, c + z]
                })
            })
            .collect()
    }

    /// Writes only `d(t)` into `out` (length `n`), the cheap call for the plant's right-hand
    /// side.
    pub fn value(&self, t: f64, out: &mut DVector<f64>) {
        for (o, terms) in out.as_mut_slice().iter_mut().zip(self.joints.iter()) {
            *o = terms.iter().map(|term| term.value(t)).sum();
        }
    }
}

impl Disturbance for JointDisturbance {
    fn dof(&self) -> usize {
        self.joints.len()
    }

    fn value(&self, t: f64, _scratch: &mut DisturbanceSample, d: &mut DVector<f64>) {
        JointDisturbance::value(self, t, d);
    }

    fn eval(&self, t: f64, out: &mut DisturbanceSample) {
        // Slices: nalgebra's matrix iterators are strided and cost more than a term here.
        for (((d, dd), ddd), terms) in out
            .d
            .as_mut_slice()
            .iter_mut()
            .zip(out.dd.as_mut_slice())
            .zip(out.ddd.as_mut_slice())
            .zip(self.joints.iter())
        {
            let [a, b, c] = terms.iter().fold([0.0; 3], |[a, b, c], term| {
                let [x, y, z] = term.derivatives(t);
                [a + x, b + y, c + z]
            });
            (*d, *dd, *ddd) = (a, b, c);
        }
    }
}
