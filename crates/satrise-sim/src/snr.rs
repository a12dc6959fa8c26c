//! Position noise given by its signal-to-noise ratio (`sensor.q_noise_snr_db`) instead of its
//! standard deviation (`sensor.q_noise_std`).
//!
//! The ratio is of powers, in dB, against the signal the noise is added to, the joint
//! position:
//!
//! ```text
//! SNR_dB = 10 log10(P / sigma^2),   so   sigma = sqrt(P 10^(-SNR_dB / 10))
//! ```
//!
//! with `sigma` the standard deviation of the white noise added to each measured `q_i` at
//! each control sample, and `P` (rad^2) either given (`sensor.q_signal_power`) or measured:
//! the mean square of the desired trajectory `qd` over the run, all joints together, sampled
//! at the control period (at most [`MAX_POWER_SAMPLES`] samples, evenly spread), the power
//! the measured `q` has when it tracks `qd`. That is MATLAB's `awgn(q, snr, 'measured')`
//! with the power measured once on the reference (so the noise does not depend on the run).
//! Simulink's `AWGN Channel` block in its SNR mode (the authors' TAC 2014 model, 70 dB) uses
//! its parameter "input signal power" instead, 1 W by default: give
//! `q_signal_power = 1.0` to read it so (70 dB then is `sigma = 3.162e-4` rad). A `Band-Limited
//! White Noise` block of noise power `Pn` at sample time `Ts` is `q_noise_std = sqrt(Pn / Ts)`.

use crate::scenario::{ScenarioError, SensorSpec};
use crate::trajectory::{JointTrajectory, Trajectory, TrajectorySample};

/// The most samples of `qd` the measured power averages.
pub const MAX_POWER_SAMPLES: usize = 100_001;

/// `sigma = sqrt(power 10^(-snr_db / 10))`.
pub fn std_for_snr(snr_db: f64, power: f64) -> f64 {
    (power * 10f64.powf(-snr_db / 10.0)).sqrt()
}

/// The mean square of `qd` over `[0, duration]` at the control period, all joints together.
pub fn reference_power(trajectory: &JointTrajectory, duration: f64, period: f64) -> f64 {
    let n = trajectory.dof();
    if n == 0 || !(duration.is_finite() && duration >= 0.0 && period.is_finite() && period > 0.0) {
        return f64::NAN;
    }
    let steps = (duration / period).floor();
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "steps is finite, >= 0 and capped"
    )]
    let count = (steps.min((MAX_POWER_SAMPLES - 1) as f64) as usize) + 1;
    let dt = if count > 1 {
        (steps * period).min(duration) / (count - 1) as f64
    } else {
        0.0
    };
    let mut sample = TrajectorySample::new(n);
    let mut sum = 0.0;
    for k in 0..count {
        trajectory.eval(k as f64 * dt, &mut sample);
        sum += sample.q.norm_squared();
    }
    sum / (count * n) as f64
}

/// The position noise's standard deviation of a sensor section: `q_noise_std`, or the one
/// `q_noise_snr_db` gives (see the [module docs](self)).
///
/// # Errors
/// [`ScenarioError::Invalid`] naming `sensor.q_noise_snr_db` or `sensor.q_signal_power`.
pub fn q_noise_std(
    spec: &SensorSpec,
    trajectory: &JointTrajectory,
    duration: f64,
    period: f64,
) -> Result<f64, ScenarioError> {
    let invalid = |key: &str, message: &str| ScenarioError::Invalid {
        key: key.into(),
        message: message.into(),
    };
    let Some(snr) = spec.q_noise_snr_db else {
        if spec.q_signal_power.is_some() {
            return Err(invalid(
                "sensor.q_signal_power",
                "is used only with sensor.q_noise_snr_db",
            ));
        }
        return Ok(spec.q_noise_std);
    };
    if !snr.is_finite() {
        return Err(invalid("sensor.q_noise_snr_db", "must be finite (dB)"));
    }
    if spec.q_noise_std != 0.0 {
        return Err(invalid(
            "sensor.q_noise_snr_db",
            "give q_noise_std or q_noise_snr_db, not both",
        ));
    }
    let power = match spec.q_signal_power {
        Some(p) if p.is_finite() && p > 0.0 => p,
        Some(_) => {
            return Err(invalid(
                "sensor.q_signal_power",
                "must be finite and > 0 (rad^2)",
            ));
        }
        None => reference_power(trajectory, duration, period),
    };
    if !(power.is_finite() && power > 0.0) {
        return Err(invalid(
            "sensor.q_noise_snr_db",
            "the desired trajectory's power is 0 or not finite over the run: give sensor.q_signal_power (rad^2)",
        ));
    }
    let std = std_for_snr(snr, power);
    if std.is_finite() {
        Ok(std)
    } else {
        Err(invalid(
            "sensor.q_noise_snr_db",
            "gives a noise level that is not finite",
        ))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests")]
    use super::*;
    use crate::trajectory::{JointSpec, SmoothSine};

    #[test]
    fn seventy_db_of_unit_power_is_3_16e_4() {
        assert!((std_for_snr(70.0, 1.0) - 3.162_277_660_168_379_5e-4).abs() < 1e-18);
        assert!((std_for_snr(20.0, 4.0) - 0.2).abs() < 1e-15);
    }

    #[test]
    fn measured_power_of_a_sine_is_half_its_amplitude_squared() {
        let sine = SmoothSine {
            offset: 0.0,
            amplitude: 0.6,
            omega: 2.0 * std::f64::consts::PI,
            phase: 0.0,
            start_rate: None,
        };
        let traj = JointTrajectory::new(vec![JointSpec::Sine(sine), JointSpec::Constant(0.3)]);
        // Ten whole periods at 1 ms: (0.18 + 0.09) / 2 joints, up to the one extra sample.
        let p = reference_power(&traj, 10.0, 0.001);
        assert!((p - 0.135).abs() < 1e-5, "{p}");
    }
}
