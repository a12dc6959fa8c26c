//! A sinusoid plus offset whose smooth start factor multiplies the *whole* joint reference,
//! optionally given in degrees with a chosen value of pi:
//!
//! ```text
//! qd(t) = k (offset + amplitude sin(omega t + phase)) (1 - exp(-c t^3)),
//! k = 1 (rad) or pi / 180 (degrees)
//! ```
//!
//! The authors' simulation of the TAC 2014 paper writes its references this way
//! (`qd1 = (45 + 60 sin 2t)(1 - e^(-0.01 t^3)) 3.1415/180`): its start factor multiplies the
//! offset too, so `qd(0) = 0`, and its degree conversion uses `pi = 3.1415`. With
//! [`SmoothSine`](crate::trajectory::SmoothSine) the start factor multiplies only the
//! oscillation (`qd(0) = offset`). Derivatives up to the 4th are exact (Leibniz on the
//! product), so Assumption 3 and the bounds of (22) see the same C-infinity function on
//! `t > 0`.

use crate::trajectory::{Derivatives, start_factor};

/// `k (offset + amplitude sin(omega t + phase)) s(t)`, see the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WholeStartSine {
    /// Offset, in the reference's unit.
    pub offset: f64,
    /// Amplitude, in the reference's unit.
    pub amplitude: f64,
    /// rad/s.
    pub omega: f64,
    /// rad.
    pub phase: f64,
    /// `c` of `s(t) = 1 - exp(-c t^3)`, 1/s^3 (`None`: `s = 1`).
    pub start_rate: Option<f64>,
    /// `k`: 1 for radians, `pi / 180` for degrees.
    pub scale: f64,
}

impl WholeStartSine {
    /// Value and derivatives at `t` (s), in rad.
    pub fn derivatives(&self, t: f64) -> Derivatives {
        let (s, c) = satrise_core::math::sin_cos(self.omega.mul_add(t, self.phase));
        let (a, w) = (self.amplitude, self.omega);
        let w2 = w * w;
        let y = [
            self.offset + a * s,
            a * w * c,
            -a * w2 * s,
            -a * w2 * w * c,
            a * w2 * w2 * s,
        ];
        let [y0, y1, y2, y3, y4] = y;
        let [f0, f1, f2, f3, f4] = start_factor(self.start_rate, t);
        let k = self.scale;
        [
            k * (y0 * f0),
            k * (y1 * f0 + y0 * f1),
            k * (y2 * f0 + 2.0 * y1 * f1 + y0 * f2),
            k * (y3 * f0 + 3.0 * y2 * f1 + 3.0 * y1 * f2 + y0 * f3),
            k * (y4 * f0 + 4.0 * y3 * f1 + 6.0 * y2 * f2 + 4.0 * y1 * f3 + y0 * f4),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    // 3.1415 is the authors' pi, on purpose.
    #[allow(clippy::approx_constant)]
    fn matches_the_authors_closed_forms() {
        // The derivatives in the authors' TrajGen block (pi = 3.1415).
        let s = WholeStartSine {
            offset: 45.0,
            amplitude: 60.0,
            omega: 2.0,
            phase: 0.0,
            start_rate: Some(0.01),
            scale: 3.1415 / 180.0,
        };
        for t in [0.3, 1.7, 4.2, 12.5] {
            let d = s.derivatives(t);
            let e = (t * t * t / 100.0_f64).exp();
            let q = (45.0 + 60.0 * (2.0 * t).sin()) * (1.0 - 1.0 / e) * 3.1415 / 180.0;
            let qd = (6283.0 * t * t * (60.0 * (2.0 * t).sin() + 45.0)) / (12_000_000.0 * e)
                - (6283.0 * (2.0 * t).cos() * (1.0 / e - 1.0)) / 3000.0;
            assert!((d[0] - q).abs() < 1e-13, "{t}: {} vs {q}", d[0]);
            assert!((d[1] - qd).abs() < 1e-12, "{t}: {} vs {qd}", d[1]);
            // The authors' qd'' omits the offset's term (it feeds nothing in their model):
            // check ours by central differences of qd' instead.
            let h = 1e-5;
            let fd = (s.derivatives(t + h)[1] - s.derivatives(t - h)[1]) / (2.0 * h);
            assert!((d[2] - fd).abs() < 1e-7, "{t}: {} vs {fd}", d[2]);
        }
    }
}
