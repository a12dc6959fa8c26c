//! Measurement effects: seeded Gaussian noise, encoder quantisation and velocity estimation.
//!
//! The paper assumes `q` and `q'` are measured exactly; a [`Sensor`] degrades them the way a
//! real joint does, reproducibly from a `u64` seed:
//!
//! 1. position: `q_meas = Q(q_true + n_q)`, `n_q ~ N(0, sigma_q^2)`, and `Q` rounds to the
//!    encoder step `2 pi / counts_per_rev` (noise before quantisation models vibration and
//!    electronic noise at the read-head);
//! 2. velocity, by [`VelocitySource`]: either `qdot_true + n_v` (a tachometer or a drive's
//!    own estimate), or the backward difference `(q_meas_k - q_meas_{k-1}) / (t_k - t_{k-1})`
//!    of the measured position, optionally through a first-order low-pass filter
//!    `y_k = y_{k-1} + alpha (x_k - y_{k-1})` with the exact discretisation
//!    `alpha = 1 - exp(-2 pi fc (t_k - t_{k-1}))`.
//!
//! The noise stream is [`NoiseRng`] (xoshiro256++ seeded by SplitMix64, Box-Muller normals),
//! implemented here so that a seed gives the same samples on every platform and for every
//! version of the dependencies.

use std::f64::consts::TAU;

use nalgebra::DVector;

/// A small, fast, seedable pseudo-random generator with standard-normal samples.
///
/// xoshiro256++ (Blackman and Vigna, 2019), its 256-bit state filled from the seed by
/// SplitMix64; normals by the Box-Muller transform (both outputs used). Not for cryptography.
///
/// # Example
/// ```
/// use satrise_sim::measurement::NoiseRng;
/// let (mut a, mut b) = (NoiseRng::new(7), NoiseRng::new(7));
/// assert_eq!(a.standard_normal(), b.standard_normal());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseRng {
    s: [u64; 4],
    spare: Option<f64>,
}

impl NoiseRng {
    /// A generator seeded with `seed` (any value, including 0).
    pub fn new(seed: u64) -> Self {
        let mut sm = seed;
        let mut next = || {
            sm = sm.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = sm;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Self {
            s: [next(), next(), next(), next()],
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let [s0, s1, s2, s3] = &mut self.s;
        let result = s0.wrapping_add(*s3).rotate_left(23).wrapping_add(*s0);
        let t = *s1 << 17;
        *s2 ^= *s0;
        *s3 ^= *s1;
        *s1 ^= *s2;
        *s0 ^= *s3;
        *s2 ^= t;
        *s3 = s3.rotate_left(45);
        result
    }

    /// A uniform sample in `(0, 1]` (53 random bits; never 0, so `ln` is finite).
    pub fn uniform_open0(&mut self) -> f64 {
        // (k + 1) 2^-53 for k in [0, 2^53).
        let k = (self.next_u64() >> 11) as f64;
        (k + 1.0) * (1.0 / 9_007_199_254_740_992.0)
    }

    /// A standard-normal sample `N(0, 1)`.
    pub fn standard_normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.uniform_open0().ln()).sqrt();
        let (s, c) = (TAU * self.uniform_open0()).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// Where a [`Sensor`]'s velocity comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelocitySource {
    /// The true velocity plus Gaussian noise of [`SensorConfig::qdot_noise_std`].
    Measured,
    /// Backward difference of the measured (noisy, quantised) position, optionally low-pass
    /// filtered; [`SensorConfig::qdot_noise_std`] is not used.
    BackwardDifference {
        /// First-order low-pass cutoff `fc` in Hz (`None`: unfiltered difference).
        cutoff_hz: Option<f64>,
    },
}

/// Configuration of a [`Sensor`]. [`Default`] is a perfect sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Standard deviation of the position noise in rad (0 for none).
    pub q_noise_std: f64,
    /// Standard deviation of the velocity noise in rad/s (0 for none; used by
    /// [`VelocitySource::Measured`] only).
    pub qdot_noise_std: f64,
    /// Encoder resolution in counts per revolution (`None`: no quantisation).
    pub counts_per_rev: Option<f64>,
    /// How the velocity is obtained.
    pub velocity: VelocitySource,
    /// Seed of the noise stream.
    pub seed: u64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        Self {
            q_noise_std: 0.0,
            qdot_noise_std: 0.0,
            counts_per_rev: None,
            velocity: VelocitySource::Measured,
            seed: 0,
        }
    }
}

/// Why a [`Sensor`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SensorError {
    /// A configuration value was out of range.
    #[error("{field} must be {requirement}, got {value}")]
    InvalidConfig {
        /// The offending field.
        field: &'static str,
        /// What was expected.
        requirement: &'static str,
        /// What came.
        value: f64,
    },
}

/// A joint sensor with noise, quantisation and velocity estimation; see the
/// [module docs](crate::measurement).
///
/// Holds its own noise generator and estimator memory; [`Sensor::reset`] returns it to the
/// state right after construction, so a reset sensor reproduces the same measurements.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_sim::measurement::{Sensor, SensorConfig, VelocitySource};
///
/// let cfg = SensorConfig {
///     counts_per_rev: Some(4096.0),
///     velocity: VelocitySource::BackwardDifference { cutoff_hz: Some(50.0) },
///     ..SensorConfig::default()
/// };
/// let mut sensor = Sensor::new(1, cfg)?;
/// let (mut q, mut qd) = (DVector::zeros(1), DVector::zeros(1));
/// sensor.measure(0.0, &DVector::from_element(1, 0.1), &DVector::zeros(1), &mut q, &mut qd);
/// let step = std::f64::consts::TAU / 4096.0;
/// assert!((q[0] / step - (q[0] / step).round()).abs() < 1e-9);
/// # Ok::<(), satrise_sim::measurement::SensorError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Sensor {
    config: SensorConfig,
    rng: NoiseRng,
    prev_q: DVector<f64>,
    prev_t: Option<f64>,
    velocity: DVector<f64>,
}

fn invalid(field: &'static str, requirement: &'static str, value: f64) -> SensorError {
    SensorError::InvalidConfig {
        field,
        requirement,
        value,
    }
}

impl Sensor {
    /// A sensor for `n` joints (allocates; call once per run).
    ///
    /// # Errors
    /// [`SensorError::InvalidConfig`] when a noise level is negative or not finite, or the
    /// encoder resolution or low-pass cutoff is not finite and positive.
    pub fn new(n: usize, config: SensorConfig) -> Result<Self, SensorError> {
        for (field, v) in [
            ("q_noise_std", config.q_noise_std),
            ("qdot_noise_std", config.qdot_noise_std),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(field, "finite and non-negative", v));
            }
        }
        if let Some(c) = config.counts_per_rev {
            if !(c.is_finite() && c > 0.0) {
                return Err(invalid("counts_per_rev", "finite and positive", c));
            }
        }
        if let VelocitySource::BackwardDifference {
            cutoff_hz: Some(fc),
        } = config.velocity
        {
            if !(fc.is_finite() && fc > 0.0) {
                return Err(invalid("cutoff_hz", "finite and positive", fc));
            }
        }
        Ok(Self {
            config,
            rng: NoiseRng::new(config.seed),
            prev_q: DVector::zeros(n),
            prev_t: None,
            velocity: DVector::zeros(n),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.prev_q.len()
    }

    /// Forgets the estimator memory and restarts the noise stream from the seed.
    pub fn reset(&mut self) {
        self.rng = NoiseRng::new(self.config.seed);
        self.prev_t = None;
        self.prev_q.fill(0.0);
        self.velocity.fill(0.0);
    }

    /// Measures the true state `(q_true, qdot_true)` at time `t` (s) into `out_q` (rad) and
    /// `out_qdot` (rad/s); all vectors have length [`Sensor::dof`]. Allocates nothing.
    ///
    /// Call once per sample, with increasing `t`. With a backward-difference velocity the
    /// first call after construction or [`Sensor::reset`] has no predecessor and reports
    /// `qdot_true` (as if the estimator were initialised from the known initial state); a
    /// call with `t` not after the previous one repeats the previous velocity estimate.
    pub fn measure(
        &mut self,
        t: f64,
        q_true: &DVector<f64>,
        qdot_true: &DVector<f64>,
        out_q: &mut DVector<f64>,
        out_qdot: &mut DVector<f64>,
    ) {
        let cfg = self.config;
        let step = cfg.counts_per_rev.map(|c| TAU / c);
        for (o, &q) in out_q.iter_mut().zip(q_true.iter()) {
            let noisy = if cfg.q_noise_std > 0.0 {
                cfg.q_noise_std.mul_add(self.rng.standard_normal(), q)
            } else {
                q
            };
            *o = match step {
                Some(s) => (noisy / s).round() * s,
                None => noisy,
            };
        }
        match cfg.velocity {
            VelocitySource::Measured => {
                for (o, &v) in out_qdot.iter_mut().zip(qdot_true.iter()) {
                    *o = if cfg.qdot_noise_std > 0.0 {
                        cfg.qdot_noise_std.mul_add(self.rng.standard_normal(), v)
                    } else {
                        v
                    };
                }
            }
            VelocitySource::BackwardDifference { cutoff_hz } => {
                match self.prev_t {
                    None => self.velocity.copy_from(qdot_true),
                    Some(t_prev) if t > t_prev => {
                        let dt = t - t_prev;
                        let alpha = cutoff_hz.map_or(1.0, |fc| 1.0 - (-TAU * fc * dt).exp());
                        for ((y, &q), &qp) in self
                            .velocity
                            .iter_mut()
                            .zip(out_q.iter())
                            .zip(self.prev_q.iter())
                        {
                            let raw = (q - qp) / dt;
                            *y += alpha * (raw - *y);
                        }
                    }
                    Some(_) => {}
                }
                if self.prev_t.is_none_or(|tp| t > tp) {
                    self.prev_t = Some(t);
                    self.prev_q.copy_from(out_q);
                }
                out_qdot.copy_from(&self.velocity);
            }
        }
    }
}
