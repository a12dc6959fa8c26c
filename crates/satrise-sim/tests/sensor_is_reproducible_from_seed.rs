//! A [`Sensor`] is reproducible from its seed (and after `reset`), its noise has the
//! configured statistics, quantisation rounds to the encoder step, and the backward-difference
//! velocity with low-pass filter follows the exact discretisation.

#![allow(clippy::float_cmp)] // exact equality is part of what these tests pin

use std::f64::consts::TAU;

use nalgebra::DVector;
use satrise_sim::measurement::{NoiseRng, Sensor, SensorConfig, VelocitySource};

fn noisy(seed: u64) -> SensorConfig {
    SensorConfig {
        q_noise_std: 1e-3,
        qdot_noise_std: 1e-2,
        seed,
        ..SensorConfig::default()
    }
}

fn record(sensor: &mut Sensor, steps: u32) -> Vec<f64> {
    let n = sensor.dof();
    let (mut q, mut qd) = (DVector::zeros(n), DVector::zeros(n));
    let mut out = Vec::new();
    for k in 0..steps {
        let t = f64::from(k) * 1e-3;
        let q_true = DVector::from_fn(n, |i, _| (t + i as f64).sin());
        let qd_true = DVector::from_fn(n, |i, _| (t + i as f64).cos());
        sensor.measure(t, &q_true, &qd_true, &mut q, &mut qd);
        out.extend(q.iter().chain(qd.iter()));
    }
    out
}

#[test]
fn sensor_is_reproducible_from_seed_and_after_reset() {
    let mut a = Sensor::new(3, noisy(42)).expect("valid");
    let mut b = Sensor::new(3, noisy(42)).expect("valid");
    let mut c = Sensor::new(3, noisy(43)).expect("valid");
    let ra = record(&mut a, 200);
    assert_eq!(ra, record(&mut b, 200));
    assert_ne!(ra, record(&mut c, 200));
    a.reset();
    assert_eq!(ra, record(&mut a, 200));
}

#[test]
fn noise_has_the_configured_statistics() {
    let mut rng = NoiseRng::new(1);
    let n = 200_000_u32;
    let xs: Vec<f64> = (0..n).map(|_| rng.standard_normal()).collect();
    let mean = xs.iter().sum::<f64>() / f64::from(n);
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / f64::from(n);
    assert!(mean.abs() < 0.01, "mean {mean}");
    assert!((var - 1.0).abs() < 0.01, "variance {var}");
    assert!(xs.iter().all(|x| x.is_finite()));

    let mut s = Sensor::new(1, noisy(5)).expect("valid");
    let (mut q, mut qd) = (DVector::zeros(1), DVector::zeros(1));
    let (z, zd) = (DVector::zeros(1), DVector::zeros(1));
    let (mut sq, mut sqd) = (0.0, 0.0);
    let m = 20_000_u32;
    for k in 0..m {
        s.measure(f64::from(k) * 1e-3, &z, &zd, &mut q, &mut qd);
        sq += q[0] * q[0];
        sqd += qd[0] * qd[0];
    }
    let (std_q, std_qd) = ((sq / f64::from(m)).sqrt(), (sqd / f64::from(m)).sqrt());
    assert!(
        (std_q / 1e-3 - 1.0).abs() < 0.03,
        "position noise std {std_q}"
    );
    assert!(
        (std_qd / 1e-2 - 1.0).abs() < 0.03,
        "velocity noise std {std_qd}"
    );
}

#[test]
fn a_perfect_sensor_passes_the_state_through() {
    let mut s = Sensor::new(2, SensorConfig::default()).expect("valid");
    let q_true = DVector::from_vec(vec![0.123_456_789, -2.0]);
    let qd_true = DVector::from_vec(vec![1.5, 0.25]);
    let (mut q, mut qd) = (DVector::zeros(2), DVector::zeros(2));
    s.measure(0.0, &q_true, &qd_true, &mut q, &mut qd);
    assert_eq!(q, q_true);
    assert_eq!(qd, qd_true);
}

#[test]
fn encoder_quantisation_rounds_to_the_step() {
    let counts = 2000.0;
    let cfg = SensorConfig {
        counts_per_rev: Some(counts),
        ..SensorConfig::default()
    };
    let mut s = Sensor::new(1, cfg).expect("valid");
    let step = TAU / counts;
    let (mut q, mut qd) = (DVector::zeros(1), DVector::zeros(1));
    for k in 0..1000 {
        let x = -3.0 + f64::from(k) * 0.006_123;
        s.measure(
            f64::from(k),
            &DVector::from_element(1, x),
            &DVector::zeros(1),
            &mut q,
            &mut qd,
        );
        let counts_read = q[0] / step;
        assert!((counts_read - counts_read.round()).abs() < 1e-9);
        assert!((q[0] - x).abs() <= 0.5 * step + 1e-12);
    }
}

#[test]
fn backward_difference_with_lowpass_follows_the_exact_discretisation() {
    let fc = 20.0;
    let dt = 1e-3;
    let cfg = SensorConfig {
        velocity: VelocitySource::BackwardDifference {
            cutoff_hz: Some(fc),
        },
        ..SensorConfig::default()
    };
    let mut s = Sensor::new(1, cfg).expect("valid");
    let (mut q, mut qd) = (DVector::zeros(1), DVector::zeros(1));
    // Ramp q = v t from rest: the raw difference is v every step after the first; the filter
    // output is v (1 - (1 - alpha)^k) starting from the initial true velocity 0.
    let v = 2.0;
    let alpha = 1.0 - (-TAU * fc * dt).exp();
    s.measure(0.0, &DVector::zeros(1), &DVector::zeros(1), &mut q, &mut qd);
    assert_eq!(qd[0], 0.0);
    for k in 1..200 {
        let t = f64::from(k) * dt;
        s.measure(
            t,
            &DVector::from_element(1, v * t),
            &DVector::from_element(1, v),
            &mut q,
            &mut qd,
        );
        let expected = v * (1.0 - (1.0 - alpha).powi(k));
        assert!(
            (qd[0] - expected).abs() < 1e-9,
            "k = {k}: {} vs {expected}",
            qd[0]
        );
    }
    // A repeated time stamp holds the estimate.
    let held = qd[0];
    s.measure(
        199.0 * dt,
        &DVector::from_element(1, 5.0),
        &DVector::zeros(1),
        &mut q,
        &mut qd,
    );
    assert_eq!(qd[0], held);

    // Unfiltered: the plain backward difference.
    let cfg = SensorConfig {
        velocity: VelocitySource::BackwardDifference { cutoff_hz: None },
        ..SensorConfig::default()
    };
    let mut s = Sensor::new(1, cfg).expect("valid");
    s.measure(
        0.0,
        &DVector::from_element(1, 1.0),
        &DVector::from_element(1, 7.0),
        &mut q,
        &mut qd,
    );
    assert_eq!(qd[0], 7.0, "first sample reports the true velocity");
    s.measure(
        0.01,
        &DVector::from_element(1, 1.03),
        &DVector::zeros(1),
        &mut q,
        &mut qd,
    );
    assert!((qd[0] - 3.0).abs() < 1e-9);
}

#[test]
fn invalid_configurations_are_rejected() {
    let bad = [
        SensorConfig {
            q_noise_std: -1.0,
            ..SensorConfig::default()
        },
        SensorConfig {
            qdot_noise_std: f64::NAN,
            ..SensorConfig::default()
        },
        SensorConfig {
            counts_per_rev: Some(0.0),
            ..SensorConfig::default()
        },
        SensorConfig {
            velocity: VelocitySource::BackwardDifference {
                cutoff_hz: Some(-5.0),
            },
            ..SensorConfig::default()
        },
    ];
    for cfg in bad {
        assert!(Sensor::new(1, cfg).is_err(), "{cfg:?}");
    }
}
