//! A joint reference written as a sum of terms (constants and sinusoids), with the smooth
//! start factor on the oscillating terms or on the whole reference, in rad or degrees:
//!
//! ```text
//! qd(t) = k ( C + (sum_j A_j sin(w_j t + phi_j)) s(t) )     start_on = "oscillation"
//! qd(t) = k ( C + sum_j A_j sin(w_j t + phi_j) ) s(t)       start_on = "whole"
//! s(t) = 1 - exp(-c t^3) (s = 1 without a start rate),  C = sum of the constant terms,
//! k = 1 (rad) or pi / 180 (degrees)
//! ```
//!
//! This generalises [`SmoothSine`](crate::trajectory::SmoothSine) (one sine term, start factor
//! on the oscillation) and [`WholeStartSine`](crate::whole_start::WholeStartSine) (one sine term,
//! start factor on the whole reference) to any number of sinusoids, as published studies write
//! their references (e.g. `qd = 0.5 sin(t) + 0.2 sin(3t)`). The derivatives up to the 4th are
//! exact: each sine's derivatives in closed form, summed, then Leibniz's rule on the product
//! with `s(t)` (Assumption 3 needs `qd` to `qd''''` bounded; the bounds of (22) and the monitor
//! use them).

use crate::trajectory::{Derivatives, start_factor};

/// One term of a [`SumOfTerms`], in the reference's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SumTerm {
    /// A constant.
    Constant(f64),
    /// `amplitude sin(omega t + phase)`, `omega` in rad/s, `phase` in rad.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// rad/s.
        omega: f64,
        /// rad.
        phase: f64,
    },
}

/// A sum of terms with a start factor, see the [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct SumOfTerms {
    /// The terms (summed).
    pub terms: Vec<SumTerm>,
    /// `c` of `s(t) = 1 - exp(-c t^3)`, 1/s^3 (`None`: `s = 1`).
    pub start_rate: Option<f64>,
    /// Whether the start factor multiplies the constant terms too (`qd(0) = 0`).
    pub whole: bool,
    /// `k`: 1 for radians, `pi / 180` for degrees.
    pub scale: f64,
}

impl SumOfTerms {
    /// Value and derivatives at `t` (s), in rad.
    pub fn derivatives(&self, t: f64) -> Derivatives {
        let mut constant = 0.0;
        // y = the oscillating part and its derivatives: y^(k) = A w^k sin(w t + phi + k pi/2).
        let mut y = [0.0; 5];
        for term in &self.terms {
            match *term {
                SumTerm::Constant(c) => constant += c,
                SumTerm::Sine {
                    amplitude: a,
                    omega: w,
                    phase,
                } => {
                    let (s, c) = satrise_core::math::sin_cos(w.mul_add(t, phase));
                    let w2 = w * w;
                    y[0] += a * s;
                    y[1] += a * w * c;
                    y[2] -= a * w2 * s;
                    y[3] -= a * w2 * w * c;
                    y[4] += a * w2 * w2 * s;
                }
            }
        }
        let outside = if self.whole {
            y[0] += constant;
            0.0
        } else {
            constant
        };
        let [y0, y1, y2, y3, y4] = y;
        let [f0, f1, f2, f3, f4] = start_factor(self.start_rate, t);
        let k = self.scale;
        // Leibniz: (y f)^(k) = sum_j binom(k, j) y^(j) f^(k-j).
        [
            k * (outside + y0 * f0),
            k * (y1 * f0 + y0 * f1),
            k * (y2 * f0 + 2.0 * y1 * f1 + y0 * f2),
            k * (y3 * f0 + 3.0 * y2 * f1 + 3.0 * y1 * f2 + y0 * f3),
            k * (y4 * f0 + 4.0 * y3 * f1 + 6.0 * y2 * f2 + 4.0 * y1 * f3 + y0 * f4),
        ]
    }
}

#[cfg(test)]
mod tests {
    #![allow(
        clippy::indexing_slicing,
        clippy::float_cmp,
        reason = "fixed-size arrays; bit-for-bit equality is the claim"
    )]
    use super::*;
    use crate::trajectory::SmoothSine;
    use crate::whole_start::WholeStartSine;

    #[test]
    fn one_sine_and_an_offset_are_the_single_sine_forms_bit_for_bit() {
        let (offset, amplitude, omega, phase, c) = (0.3, 0.7, 1.3, 0.2, Some(0.5));
        let terms = vec![
            SumTerm::Constant(offset),
            SumTerm::Sine {
                amplitude,
                omega,
                phase,
            },
        ];
        let osc = SumOfTerms {
            terms: terms.clone(),
            start_rate: c,
            whole: false,
            scale: 1.0,
        };
        let whole = SumOfTerms {
            terms,
            start_rate: c,
            whole: true,
            scale: 2.0,
        };
        let sine = SmoothSine {
            offset,
            amplitude,
            omega,
            phase,
            start_rate: c,
        };
        let ws = WholeStartSine {
            offset,
            amplitude,
            omega,
            phase,
            start_rate: c,
            scale: 2.0,
        };
        for t in [0.0, 0.1, 0.9, 2.5, 11.0] {
            assert_eq!(osc.derivatives(t), sine.derivatives(t), "t = {t}");
            assert_eq!(whole.derivatives(t), ws.derivatives(t), "t = {t}");
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        let sum = SumOfTerms {
            terms: vec![
                SumTerm::Constant(0.4),
                SumTerm::Sine {
                    amplitude: 0.5,
                    omega: 1.0,
                    phase: 0.0,
                },
                SumTerm::Sine {
                    amplitude: -0.2,
                    omega: 3.0,
                    phase: 0.7,
                },
                SumTerm::Constant(-0.1),
            ],
            start_rate: Some(0.8),
            whole: true,
            scale: 1.0,
        };
        let h = 1e-5;
        for t in [0.4, 1.1, 2.9, 6.0] {
            let d = sum.derivatives(t);
            for k in 0..4 {
                let fd = (sum.derivatives(t + h)[k] - sum.derivatives(t - h)[k]) / (2.0 * h);
                assert!(
                    (d[k + 1] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "t = {t}, order {}: {} vs {fd}",
                    k + 1,
                    d[k + 1]
                );
            }
        }
        // The start factor on the whole reference: at rest at 0 at t = 0.
        assert_eq!(sum.derivatives(0.0), [0.0; 5]);
    }
}
