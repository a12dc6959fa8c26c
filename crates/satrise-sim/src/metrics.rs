//! Tracking and torque metrics of a run.

use nalgebra::{DVector, DVectorView};

use crate::smoothness::SmoothnessAccumulator;

/// Windows and thresholds of the metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsOptions {
    /// Start of the tracking window in s (`None`: the last third of the run).
    pub window_start: Option<f64>,
    /// `|u_i| >= threshold * limit_i` counts as near saturation (default 0.95).
    pub saturation_threshold: f64,
    /// Cutoff frequency in Hz of [`Metrics::torque_high_share`] (default 50; capped just
    /// below the Nyquist frequency of the samples).
    pub smoothness_cutoff: f64,
}

impl Default for MetricsOptions {
    fn default() -> Self {
        Self {
            window_start: None,
            saturation_threshold: 0.95,
            smoothness_cutoff: 50.0,
        }
    }
}

/// The metrics of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// Start of the tracking window in s.
    pub window_start: f64,
    /// RMS over the window of `|e1|` (Euclidean norm over joints), rad.
    pub rms_e1: f64,
    /// Max over the window of `max_i |e1_i|`, rad.
    pub max_e1: f64,
    /// Per joint RMS of `e1_i` over the window.
    pub rms_e1_joint: Vec<f64>,
    /// Per joint max `|e1_i|` over the window.
    pub max_e1_joint: Vec<f64>,
    /// Max `|e1_i|` over the whole run (the transient included).
    pub max_e1_overall: f64,
    /// Per joint max `|u_i|` applied, N m.
    pub max_u: Vec<f64>,
    /// Per joint max `|u_i|` commanded by the controller.
    pub max_u_commanded: Vec<f64>,
    /// The controller's own bound per joint (gamma1 for SatRISE).
    pub limit: Vec<f64>,
    /// Share of samples (over the run, over joints) with `|u_i| >= threshold * limit_i`.
    pub saturation_share: f64,
    /// The `threshold` of [`Metrics::saturation_share`] (a share of the bound, in (0, 1]).
    pub saturation_threshold: f64,
    /// Time of the last sample with any joint near saturation (s), if any.
    pub last_saturated: Option<f64>,
    /// Control energy `sum_k |u(t_k)|^2 dt` (N^2 m^2 s).
    pub control_energy: f64,
    /// Samples where a commanded `|u_i|` exceeded `limit_i` (0 for SatRISE, by construction).
    pub bound_violations: usize,
    /// Number of samples.
    pub samples: usize,
    /// Per joint total variation of the applied torque per second over the window, N m/s
    /// ([`crate::smoothness`]).
    pub torque_variation: Vec<f64>,
    /// Per joint RMS of the applied torque's sampled rate over the window, N m/s.
    pub torque_rate_rms: Vec<f64>,
    /// Per joint share of the applied torque's power above [`Metrics::smoothness_cutoff`]
    /// over the window, in [0, 1].
    pub torque_high_share: Vec<f64>,
    /// The cutoff of [`Metrics::torque_high_share`], Hz.
    pub smoothness_cutoff: f64,
}

impl Metrics {
    /// The name of the first metric that is NaN or infinite, if any: with every input
    /// finite, sums of squares can still overflow (`q0 = [1e200, -1e200]` gives an RMS error
    /// of infinity), which would otherwise be reported as a number.
    ///
    /// # Example
    /// ```
    /// use nalgebra::DVector;
    /// use satrise_sim::metrics::{Metrics, MetricsOptions};
    /// let mut acc = Metrics::new(DVector::from_element(1, 1.0), MetricsOptions::default(), 1.0);
    /// acc.observe(1.0, &[1e200], &[0.0], &[0.0]);
    /// assert_eq!(acc.finish().first_non_finite(), Some("rms_e1"));
    /// ```
    pub fn first_non_finite(&self) -> Option<&'static str> {
        let all = |v: &[f64]| v.iter().all(|x| x.is_finite());
        [
            ("rms_e1", self.rms_e1.is_finite()),
            ("max_e1", self.max_e1.is_finite()),
            ("rms_e1_joint", all(&self.rms_e1_joint)),
            ("max_e1_joint", all(&self.max_e1_joint)),
            ("max_e1_overall", self.max_e1_overall.is_finite()),
            ("max_u", all(&self.max_u)),
            ("max_u_commanded", all(&self.max_u_commanded)),
            ("control_energy", self.control_energy.is_finite()),
            ("torque_variation", all(&self.torque_variation)),
            ("torque_rate_rms", all(&self.torque_rate_rms)),
        ]
        .into_iter()
        .find(|(_, ok)| !ok)
        .map(|(name, _)| name)
    }
}

/// Accumulates [`Metrics`] sample by sample, allocation-free per sample.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    opts: MetricsOptions,
    window_start: f64,
    limit: DVector<f64>,
    sum_sq: f64,
    sum_sq_joint: Vec<f64>,
    max_e1: f64,
    max_e1_joint: Vec<f64>,
    max_e1_overall: f64,
    window_samples: usize,
    max_u: Vec<f64>,
    max_u_cmd: Vec<f64>,
    near: usize,
    last_saturated: Option<f64>,
    energy: f64,
    violations: usize,
    samples: usize,
    last_t: Option<f64>,
    smoothness: SmoothnessAccumulator,
}

impl Metrics {
    /// A fresh accumulator for a run of `duration` s with the controller's bound `limit`.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(limit: DVector<f64>, opts: MetricsOptions, duration: f64) -> MetricsAccumulator {
        let n = limit.len();
        let window_start = opts.window_start.unwrap_or(duration * 2.0 / 3.0);
        MetricsAccumulator {
            smoothness: SmoothnessAccumulator::new(n, opts.smoothness_cutoff),
            opts,
            window_start,
            limit,
            sum_sq: 0.0,
            sum_sq_joint: vec![0.0; n],
            max_e1: 0.0,
            max_e1_joint: vec![0.0; n],
            max_e1_overall: 0.0,
            window_samples: 0,
            max_u: vec![0.0; n],
            max_u_cmd: vec![0.0; n],
            near: 0,
            last_saturated: None,
            energy: 0.0,
            violations: 0,
            samples: 0,
            last_t: None,
        }
    }
}

impl MetricsAccumulator {
    /// Adds the sample at `t` with true error `e1`, commanded and applied torque.
    pub fn observe(&mut self, t: f64, e1: &[f64], commanded: &[f64], applied: &[f64]) {
        // Views over the slices: the same nalgebra reductions as on the vectors themselves.
        let e1 = DVectorView::from_slice(e1, e1.len());
        let applied = DVectorView::from_slice(applied, applied.len());
        let dt = self.last_t.map_or(0.0, |l| t - l);
        self.last_t = Some(t);
        self.samples += 1;
        let e_inf = e1.amax();
        self.max_e1_overall = self.max_e1_overall.max(e_inf);
        if t >= self.window_start {
            self.smoothness.observe(t, applied.as_slice());
            self.window_samples += 1;
            self.sum_sq += e1.norm_squared();
            self.max_e1 = self.max_e1.max(e_inf);
            for ((s, m), e) in self
                .sum_sq_joint
                .iter_mut()
                .zip(self.max_e1_joint.iter_mut())
                .zip(e1.iter())
            {
                *s += e * e;
                *m = m.max(e.abs());
            }
        }
        let mut any_near = false;
        let mut violated = false;
        for ((((mu, mc), l), c), a) in self
            .max_u
            .iter_mut()
            .zip(self.max_u_cmd.iter_mut())
            .zip(self.limit.iter())
            .zip(commanded.iter())
            .zip(applied.iter())
        {
            *mu = mu.max(a.abs());
            *mc = mc.max(c.abs());
            if a.abs() >= self.opts.saturation_threshold * l {
                self.near += 1;
                any_near = true;
            }
            if c.abs() > *l {
                violated = true;
            }
        }
        if any_near {
            self.last_saturated = Some(t);
        }
        if violated {
            self.violations += 1;
        }
        self.energy += applied.norm_squared() * dt;
    }

    /// The metrics.
    #[allow(clippy::cast_precision_loss)]
    pub fn finish(self) -> Metrics {
        let w = self.window_samples.max(1) as f64;
        let n = self.limit.len().max(1) as f64;
        let smooth = self.smoothness.finish();
        Metrics {
            window_start: self.window_start,
            rms_e1: (self.sum_sq / w).sqrt(),
            max_e1: self.max_e1,
            rms_e1_joint: self.sum_sq_joint.iter().map(|s| (s / w).sqrt()).collect(),
            max_e1_joint: self.max_e1_joint,
            max_e1_overall: self.max_e1_overall,
            max_u: self.max_u,
            max_u_commanded: self.max_u_cmd,
            limit: self.limit.iter().copied().collect(),
            saturation_share: self.near as f64 / (self.samples.max(1) as f64 * n),
            saturation_threshold: self.opts.saturation_threshold,
            last_saturated: self.last_saturated,
            control_energy: self.energy,
            bound_violations: self.violations,
            samples: self.samples,
            torque_variation: smooth.variation_per_s,
            torque_rate_rms: smooth.rate_rms,
            torque_high_share: smooth.high_share,
            smoothness_cutoff: smooth.cutoff,
        }
    }
}
