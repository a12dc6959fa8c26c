//! The torque smoothness metrics on synthetic signals with known values: a sine's total
//! variation (4 A f per second) and RMS rate (A w / sqrt 2), the share of power above the
//! cutoff for sums of sines on either side of it, a constant torque (all zero), and the
//! metrics of real runs (SatRISE's sampled sgn chatter versus the smooth PD baseline).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss,
    clippy::float_cmp,
    clippy::manual_midpoint
)]

use std::f64::consts::{PI, SQRT_2};

use satrise_sim::scenario::Scenario;
use satrise_sim::smoothness::SmoothnessAccumulator;

/// Feeds `u(t)` sampled every `dt` over `[0, t_end]` to one joint.
fn run(u: impl Fn(f64) -> f64, dt: f64, t_end: f64, cutoff: f64) -> (f64, f64, f64) {
    let mut acc = SmoothnessAccumulator::new(1, cutoff);
    let steps = (t_end / dt).round() as usize;
    for k in 0..=steps {
        let t = k as f64 * dt;
        acc.observe(t, &[u(t)]);
    }
    let s = acc.finish();
    (s.variation_per_s[0], s.rate_rms[0], s.high_share[0])
}

#[test]
fn a_sine_has_its_known_variation_and_rate() {
    let (a, f) = (3.0, 2.0);
    let w = 2.0 * PI * f;
    let (tv, rate, high) = run(|t| a * (w * t).sin(), 1e-3, 10.0, 50.0);
    assert!((tv / (4.0 * a * f) - 1.0).abs() < 1e-4, "variation {tv}");
    assert!((rate / (a * w / SQRT_2) - 1.0).abs() < 1e-3, "rate {rate}");
    // 2 Hz is far below 50 Hz: |H|^2 ~ (2/50)^4 ~ 3e-6.
    assert!(high < 1e-4, "share {high}");
}

#[test]
fn the_share_above_the_cutoff_splits_two_sines() {
    let (a1, a2) = (2.0, 0.5);
    let u = |t: f64| a1 * (2.0 * PI * 1.0 * t).sin() + a2 * (2.0 * PI * 200.0 * t).sin();
    let (_, _, high) = run(u, 1e-3, 20.0, 50.0);
    let want = a2 * a2 / (a1 * a1 + a2 * a2);
    assert!(
        (high / want - 1.0).abs() < 0.02,
        "share {high}, expected {want}"
    );
    // With a mean torque, the mean counts in the total power (and nothing of it above).
    let (_, _, with_mean) = run(|t| 4.0 + u(t), 1e-3, 20.0, 50.0);
    let want = a2 * a2 / 2.0 / (16.0 + (a1 * a1 + a2 * a2) / 2.0);
    assert!(
        (with_mean / want - 1.0).abs() < 0.02,
        "share {with_mean}, expected {want}"
    );
}

#[test]
fn a_constant_torque_is_perfectly_smooth() {
    assert_eq!(run(|_| 7.5, 1e-3, 2.0, 50.0), (0.0, 0.0, 0.0));
    // Alternating at Nyquist: everything above any cutoff, variation 2 A per sample.
    let (tv, rate, high) = run(
        |t| {
            if ((t / 1e-3).round() as i64) % 2 == 0 {
                1.0
            } else {
                -1.0
            }
        },
        1e-3,
        1.0,
        50.0,
    );
    assert!((tv - 2000.0).abs() < 1e-6 * 2000.0, "{tv}");
    assert!((rate - 2000.0).abs() < 1e-6 * 2000.0, "{rate}");
    assert!(high > 0.99, "{high}");
}

#[test]
fn satrise_chatters_where_pd_feedforward_is_smooth() {
    let mut scenario = Scenario::default_scenario().unwrap();
    scenario.simulation.duration = 6.0;
    scenario.simulation.monitor = false;
    let rows = satrise_sim::compare::compare(&scenario, std::path::Path::new(".")).unwrap();
    let ours = rows[0].result.metrics.clone();
    assert_eq!(ours.smoothness_cutoff, 50.0);
    assert_eq!(ours.torque_variation.len(), 2);
    let pd = rows
        .iter()
        .find(|r| r.name.to_lowercase().contains("feedforward"))
        .map(|r| r.result.metrics.clone());
    let pd = pd.expect("the default scenario has a PD + feedforward baseline");
    for j in 0..2 {
        assert!(
            ours.torque_variation[j] > 2.0 * pd.torque_variation[j],
            "joint {j}: SatRISE {} vs PD {}",
            ours.torque_variation[j],
            pd.torque_variation[j]
        );
        assert!(
            ours.torque_high_share[j] > pd.torque_high_share[j],
            "joint {j}"
        );
    }
}
