//! How smooth the applied torque is, per joint, over the metrics window: what an actuator
//! suffers from a chattering `beta sgn(e2)` term that tracking metrics do not show.
//!
//! - total variation per second, `sum_k |u_k - u_{k-1}| / T` (N m/s): the torque travelled;
//! - RMS of the sampled rate `(u_k - u_{k-1}) / dt` (N m/s);
//! - the share of torque power above a cutoff frequency: `sum y_k^2 / sum u_k^2`, with `y`
//!   the torque through a 2nd-order Butterworth high-pass at the cutoff (bilinear transform,
//!   prewarped), the mean torque included in the total. A streaming estimate of the share of
//!   the power spectrum above the cutoff, exact up to the filter's transition band (tested
//!   on sums of sines, `tests/torque_smoothness_metrics.rs`).
//!
//! All three stream sample by sample with a few numbers of state per joint: no log needed.

/// A 2nd-order Butterworth high-pass, direct form I.
#[derive(Debug, Clone, Copy, Default)]
struct HighPass {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
}

impl HighPass {
    /// Cutoff `fc` (Hz) for samples `dt` (s) apart; `fc` below Nyquist.
    fn new(fc: f64, dt: f64) -> Self {
        let k = (std::f64::consts::PI * fc * dt).tan();
        let s2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + s2 * k + k * k);
        Self {
            b: [norm, -2.0 * norm, norm],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - s2 * k + k * k) * norm],
            x: [0.0; 2],
            y: [0.0; 2],
        }
    }

    /// Starts the filter at rest on `u` (a constant input gives zero output from the start).
    fn settle(&mut self, u: f64) {
        self.x = [u, u];
        self.y = [0.0; 2];
    }

    fn step(&mut self, u: f64) -> f64 {
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let y = b0 * u + b1 * self.x[0] + b2 * self.x[1] - a1 * self.y[0] - a2 * self.y[1];
        self.x = [u, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }
}

/// One joint's running sums.
#[derive(Debug, Clone, Copy, Default)]
struct Joint {
    prev: Option<f64>,
    variation: f64,
    rate_sq: f64,
    rates: usize,
    power: f64,
    high_power: f64,
    filter: HighPass,
}

/// Streams the torque smoothness metrics of a run.
#[derive(Debug, Clone)]
pub struct SmoothnessAccumulator {
    cutoff: f64,
    joints: Vec<Joint>,
    first_t: Option<f64>,
    last_t: Option<f64>,
}

/// The torque smoothness metrics, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothness {
    /// Total variation of the applied torque per second over the window, N m/s.
    pub variation_per_s: Vec<f64>,
    /// RMS over the window of the sampled torque rate `du/dt`, N m/s.
    pub rate_rms: Vec<f64>,
    /// Share of the torque's power above [`Smoothness::cutoff`] over the window, in [0, 1].
    pub high_share: Vec<f64>,
    /// The cutoff frequency of [`Smoothness::high_share`], Hz.
    pub cutoff: f64,
}

impl SmoothnessAccumulator {
    /// An accumulator for `n` joints with the high-pass cutoff `cutoff` Hz.
    pub fn new(n: usize, cutoff: f64) -> Self {
        Self {
            cutoff,
            joints: vec![Joint::default(); n],
            first_t: None,
            last_t: None,
        }
    }

    /// Adds the applied torque `u` at time `t` (call only for samples inside the window, in
    /// time order).
    pub fn observe(&mut self, t: f64, u: &[f64]) {
        let dt = self.last_t.map(|l| t - l);
        if self.first_t.is_none() {
            self.first_t = Some(t);
        }
        self.last_t = Some(t);
        for (j, &x) in self.joints.iter_mut().zip(u) {
            match (j.prev, dt) {
                (Some(p), Some(dt)) if dt > 0.0 => {
                    if j.rates == 0 {
                        // The filter's coefficients need the sample spacing: set at the
                        // second sample, from rest at the first one.
                        j.filter = HighPass::new(self.cutoff.min(0.49 / dt), dt);
                        j.filter.settle(p);
                    }
                    let d = x - p;
                    j.variation += d.abs();
                    j.rate_sq += (d / dt) * (d / dt);
                    j.rates += 1;
                    let y = j.filter.step(x);
                    j.high_power += y * y;
                    j.power += x * x;
                }
                _ => j.power += x * x,
            }
            j.prev = Some(x);
        }
    }

    /// The metrics (zeros for a window of fewer than two samples).
    #[allow(clippy::cast_precision_loss)]
    pub fn finish(&self) -> Smoothness {
        let span = match (self.first_t, self.last_t) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => 0.0,
        };
        let per = |v: f64, d: f64| if d > 0.0 { v / d } else { 0.0 };
        Smoothness {
            variation_per_s: self.joints.iter().map(|j| per(j.variation, span)).collect(),
            rate_rms: self
                .joints
                .iter()
                .map(|j| per(j.rate_sq, j.rates as f64).sqrt())
                .collect(),
            high_share: self
                .joints
                .iter()
                .map(|j| per(j.high_power, j.power).min(1.0))
                .collect(),
            cutoff: self.cutoff,
        }
    }
}
