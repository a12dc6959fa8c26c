//! The Routh-Hurwitz test of `satrise_core::hurwitz` against the eigenvalues of the
//! linearisation on random gain sets, its characteristic polynomial against the matrix, the
//! linearisation against the Lyapunov analysis of `satrise_sim::lyapunov`, and the closed loop:
//! gains that satisfy (25)-(26) but fail the test drive the error away from the origin.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::cast_precision_loss
)]

use std::path::Path;

use nalgebra::{Dyn, Matrix4};
use satrise_core::{Bounds, Gains, check_conditions, hurwitz_check, linearisation};
use satrise_sim::measurement::NoiseRng;
use satrise_sim::scenario::Scenario;
use satrise_sim::simulate::SimResult;

/// `10^u` for `u` uniform in `[lo, hi]`.
fn log_uniform(rng: &mut NoiseRng, lo: f64, hi: f64) -> f64 {
    10f64.powf(lo + (hi - lo) * rng.uniform_open0())
}

/// Random gains satisfying (25) for a random zeta: `(a1, a2, a3, g1, g2)`, over the decades
/// where the eigenvalues of the 4x4 are computed accurately (zeta^2 within a decade of the
/// designer's `2 / gamma1`).
fn gains_satisfying_25(rng: &mut NoiseRng) -> [f64; 5] {
    let a1 = 0.5 + log_uniform(rng, -2.0, 1.5);
    let a2 = log_uniform(rng, -2.0, 1.5);
    let g1 = log_uniform(rng, -1.0, 2.5);
    let z2 = 2.0 / g1 * log_uniform(rng, -1.0, 1.0);
    let a3 = (0.5 + g1 * g1 * z2 / 4.0) * (1.0 + log_uniform(rng, -2.0, 0.5));
    let g2 = (1.0 + log_uniform(rng, -2.0, 0.5)) / z2;
    [a1, a2, a3, g1, g2]
}

/// The largest real part of the eigenvalues of `a`, and the largest modulus.
fn spectral_abscissa(a: &Matrix4<f64>) -> (f64, f64) {
    let ev = a.complex_eigenvalues();
    let re = ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let modulus = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
    (re, modulus)
}

#[test]
fn the_test_agrees_with_the_eigenvalues_on_random_gain_sets() {
    let mut rng = NoiseRng::new(14);
    let (mut compared, mut failing) = (0, 0);
    for _ in 0..20_000 {
        let [a1, a2, a3, g1, g2] = gains_satisfying_25(&mut rng);
        let a = linearisation(a1, a2, a3, g1, g2);
        let (re, modulus) = spectral_abscissa(&a);
        // Leave out the sets within rounding of the boundary.
        if re.abs() < 1e-6 * modulus {
            continue;
        }
        compared += 1;
        let h = hurwitz_check(0, a1, a2, a3, g1, g2);
        assert_eq!(
            h.holds(),
            re < 0.0,
            "gains {:?}: test {:?}, largest real part {re}",
            [a1, a2, a3, g1, g2],
            h.checks
        );
        if !h.holds() {
            failing += 1;
        }
    }
    assert!(compared > 19_900, "{compared} compared");
    // A large share of the gain sets that satisfy (25) are not Hurwitz: 9,368 of 20,000 with
    // this sampling (docs/lyapunov.md; printed with --nocapture).
    let share = f64::from(failing) / f64::from(compared);
    println!("{failing} of {compared} gain sets satisfying (25) fail Routh-Hurwitz ({share:.3})");
    assert!(share > 0.4, "share failing {share}");
}

#[test]
fn the_polynomial_is_that_of_the_linearisation() {
    let mut rng = NoiseRng::new(7);
    for _ in 0..200 {
        let [a1, a2, a3, g1, g2] = gains_satisfying_25(&mut rng);
        let a = linearisation(a1, a2, a3, g1, g2);
        let [b1, b2, b3, b4] = hurwitz_check(0, a1, a2, a3, g1, g2).coefficients;
        // b1 = -trace, b4 = det, b2 = sum of the principal 2x2 minors, b3 = -sum of the 3x3.
        let minors2: f64 = (0..4)
            .flat_map(|i| (i + 1..4).map(move |j| (i, j)))
            .map(|(i, j)| a[(i, i)] * a[(j, j)] - a[(i, j)] * a[(j, i)])
            .sum();
        let minors3: f64 = (0..4)
            .map(|skip| {
                let idx: Vec<usize> = (0..4).filter(|&k| k != skip).collect();
                nalgebra::Matrix3::from_fn(|r, c| a[(idx[r], idx[c])]).determinant()
            })
            .sum();
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs()));
        assert!(close(b1, -a.trace()), "b1 {b1} vs {}", -a.trace());
        assert!(close(b2, minors2), "b2 {b2} vs {minors2}");
        assert!(close(b3, -minors3), "b3 {b3} vs {}", -minors3);
        assert!(close(b4, a.determinant()), "b4 {b4} vs {}", a.determinant());
    }
}

#[test]
fn the_linearisation_gives_the_lyapunov_quadratic_form() {
    // V_L = 1/2 z' D z near the origin, D = diag(1, 2, 1, m), so V_L' = z' (A'D + DA)/2 z must be
    // the Q of satrise_sim::lyapunov, whose largest scaled eigenvalue origin_rate returns.
    let mut rng = NoiseRng::new(3);
    for _ in 0..200 {
        let [a1, a2, a3, g1, g2] = gains_satisfying_25(&mut rng);
        let m = log_uniform(&mut rng, -2.0, 1.0);
        let a = linearisation(a1, a2, a3, g1, g2);
        let d = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 2.0, 1.0, m));
        let q = (a.transpose() * d + d * a) * 0.5;
        let s = Matrix4::from_diagonal(&nalgebra::Vector4::new(
            1.0,
            0.5f64.sqrt(),
            1.0,
            1.0 / m.sqrt(),
        ));
        let rate = 2.0 * (s * q * s).symmetric_eigenvalues().max();
        let reference = satrise_sim::lyapunov::origin_rate(a1, a2, a3, g1, g2, m);
        assert!(
            (rate - reference).abs() <= 1e-9 * (1.0 + reference.abs()),
            "{rate} vs {reference}"
        );
    }
}

#[test]
fn the_example_of_issue_14_satisfies_25_26_and_is_flagged() {
    let g = Gains::<f64, Dyn>::new(
        3.0,
        0.1,
        1.0,
        nalgebra::DVector::from_element(1, 1.0),
        1.0,
        0.3,
    )
    .unwrap();
    let b = Bounds {
        m_lower: 1.0,
        zeta_nd1: 0.052,
        zeta_nd2: 0.141,
    };
    let r = check_conditions(&g, &b, 1.5f64.sqrt(), 0.5).unwrap();
    assert!(r.all_hold(), "{r:?}");
    assert!(!r.is_hurwitz() && !r.all_hold_and_hurwitz());
    assert!(!r.hurwitz.checks[0].holds(), "gamma1 = 1 < alpha1 = 3");
    let (re, _) = spectral_abscissa(&linearisation(3.0, 0.1, 1.0, 1.0, 1.0));
    assert!(
        (re - 0.714).abs() < 1e-3,
        "unstable pair at 0.714 +- 2.575i: {re}"
    );
}

/// One joint of 1 kg m^2 (a 3 kg, 1 m rod), no gravity, a small sine to track, gamma1 = 1.
fn one_joint(gains: &str) -> SimResult {
    let text = format!(
        r#"
[plant]
kind = "pendulum"
length = 1.0
mass = 3.0
gravity = 0.0

[controller]
law = "derived"
gamma1 = [1.0]
{gains}

[trajectory]
joints = [{{ kind = "sine", amplitude = 0.01, omega = 1.0, start_rate = 0.3 }}]

[simulation]
duration = 20.0
mode = "continuous"
period = 0.001
q0 = [0.05]
qdot0 = [0.0]
"#
    );
    let s = Scenario::from_toml(&text).unwrap();
    s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap()
}

/// (min |e1| over the first 5 s, max |e1| over the last 5 s).
fn e1_early_min_late_max(r: &SimResult) -> (f64, f64) {
    let (mut early, mut late) = (f64::INFINITY, 0.0_f64);
    for (t, e) in r.log.t.iter().zip(&r.log.e1) {
        if *t < 5.0 {
            early = early.min(e.abs());
        }
        if *t > 15.0 {
            late = late.max(e.abs());
        }
    }
    (early, late)
}

#[test]
fn gains_failing_the_test_drive_the_loop_away_from_the_origin() {
    // (3, 0.1, 1, 1, 1) with beta = 0.3, which satisfies (26) for the bounds the monitor
    // measures: the error passes close to zero, then grows until the torque saturates.
    let r = one_joint("alpha1 = 3.0\nalpha2 = 0.1\nalpha3 = 1.0\ngamma2 = 1.0\nbeta = 0.3");
    let mon = r.monitor.as_ref().unwrap();
    let c = mon.conditions.as_ref().unwrap();
    assert!(c.all_hold() && !c.is_hurwitz(), "{c:?}");
    let (early, late) = e1_early_min_late_max(&r);
    assert!(early < 1e-4, "passes near the origin: min |e1| = {early}");
    assert!(
        late > 0.3,
        "then leaves it: max |e1| over the last 5 s = {late}"
    );
    assert!(
        r.metrics.saturation_share > 0.3,
        "at the torque bound: {}",
        r.metrics.saturation_share
    );

    // The designer's gains for the same torque bound and bounds pass the test and track.
    let b = Bounds {
        m_lower: mon.measured_bounds.m_lower,
        zeta_nd1: mon.measured_bounds.zeta_nd1,
        zeta_nd2: mon.measured_bounds.zeta_nd2,
    };
    let d = satrise_core::design_gains(
        nalgebra::DVector::from_element(1, 1.0),
        &satrise_core::DesignSpec::new(b),
    )
    .unwrap();
    assert!(d.report.all_hold_and_hurwitz());
    let g = &d.gains;
    let designed = one_joint(&format!(
        "alpha1 = {}\nalpha2 = {}\nalpha3 = {}\ngamma2 = {}\nbeta = {}",
        g.alpha1(),
        g.alpha2(),
        g.alpha3()[0],
        g.gamma2()[0],
        g.beta()
    ));
    let (_, late) = e1_early_min_late_max(&designed);
    assert!(late < 5e-3, "the designed gains keep |e1| small: {late}");
}
