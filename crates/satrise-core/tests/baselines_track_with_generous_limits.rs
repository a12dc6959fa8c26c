//! Closed loop of each baseline on the hand-written two-link arm (RK4, 1 kHz zero-order
//! hold, smooth bounded disturbance that no baseline models): with generous limits (200 N m)
//! each tracks, max |e1| over the last third below the threshold stated per controller; with
//! the tight limits of the saturated-RISE test (30, 8 N m) and a 0.5 rad initial offset,
//! each clamped baseline's own command exceeds the limit (the clamp is active) while the
//! applied torque never does. Under the tight limits RISE without anti-windup winds up and
//! loses the trajectory; with conditional integration it recovers and tracks.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss,
    clippy::indexing_slicing,
    clippy::too_many_lines
)]

mod common;

use common::{bias, desired, desired_acc, inverse_dynamics, mass, rk4};
use nalgebra::{U2, Vector2, Vector4};
use satrise_core::{
    AntiWindup, BaselineSample, ComputedTorque, PdFeedforward, PdGains, Rise, RiseGains,
    SaturatedPd,
};

const GENEROUS: [f64; 2] = [200.0, 200.0];
const TIGHT: [f64; 2] = [30.0, 8.0];
const DT: f64 = 1e-3;
const T_END: f64 = 20.0;

/// One update returning (commanded, applied) torque.
trait Baseline {
    fn step(&mut self, s: &BaselineSample<'_, f64, U2>) -> (Vector2<f64>, Vector2<f64>);
}

impl Baseline for Rise<f64, U2> {
    fn step(&mut self, s: &BaselineSample<'_, f64, U2>) -> (Vector2<f64>, Vector2<f64>) {
        let o = self.update(s, DT).unwrap();
        (o.u_commanded, o.u)
    }
}
impl Baseline for PdFeedforward<f64, U2> {
    fn step(&mut self, s: &BaselineSample<'_, f64, U2>) -> (Vector2<f64>, Vector2<f64>) {
        let o = self.update(s, DT).unwrap();
        (o.u_commanded, o.u)
    }
}
impl Baseline for SaturatedPd<f64, U2> {
    fn step(&mut self, s: &BaselineSample<'_, f64, U2>) -> (Vector2<f64>, Vector2<f64>) {
        let o = self.update(s, DT).unwrap();
        (o.u_commanded, o.u)
    }
}
impl Baseline for ComputedTorque<f64, U2> {
    fn step(&mut self, s: &BaselineSample<'_, f64, U2>) -> (Vector2<f64>, Vector2<f64>) {
        let o = self.update(s, DT).unwrap();
        (o.u_commanded, o.u)
    }
}

#[derive(Debug)]
struct Run {
    /// max |e1| over the last third of the run (rad).
    max_e1_last_third: f64,
    /// max over samples and joints of |u_cmd_i| / limit_i.
    max_command_ratio: f64,
    /// max over samples and joints of |u_i| / limit_i (must be <= 1).
    max_applied_ratio: f64,
    /// Samples in which some joint's command exceeded its limit.
    clamped_samples: usize,
}

fn simulate(c: &mut dyn Baseline, limit: [f64; 2], x0: Vector4<f64>) -> Run {
    let mut x = x0;
    let samples = (T_END / DT).round() as usize;
    let mut run = Run {
        max_e1_last_third: 0.0,
        max_command_ratio: 0.0,
        max_applied_ratio: 0.0,
        clamped_samples: 0,
    };
    for k in 0..samples {
        let t = k as f64 * DT;
        let q = Vector2::new(x[0], x[1]);
        let q_dot = Vector2::new(x[2], x[3]);
        let (qd, qd_dot) = desired(t);
        let qd_ddot = desired_acc(t);
        let m = mass(&q);
        let n = bias(&q, &q_dot);
        let ff = inverse_dynamics(&qd, &qd_dot, &qd_ddot);
        let gravity = Vector2::zeros(); // the arm is planar
        let s = BaselineSample {
            q: &q,
            q_dot: &q_dot,
            qd: &qd,
            qd_dot: &qd_dot,
            qd_ddot: &qd_ddot,
            m: &m,
            bias: &n,
            gravity: &gravity,
            feedforward: &ff,
        };
        let (cmd, u) = c.step(&s);
        let mut clamped = false;
        for i in 0..2 {
            let rc = cmd[i].abs() / limit[i];
            run.max_command_ratio = run.max_command_ratio.max(rc);
            run.max_applied_ratio = run.max_applied_ratio.max(u[i].abs() / limit[i]);
            clamped |= rc > 1.0;
        }
        run.clamped_samples += usize::from(clamped);
        if k >= 2 * samples / 3 {
            run.max_e1_last_third = run.max_e1_last_third.max((qd - q).amax());
        }
        x = rk4(t, &x, &u, DT);
    }
    run
}

fn rise(limit: [f64; 2], aw: AntiWindup) -> Rise<f64, U2> {
    let gains = RiseGains::new(100.0, 10.0, 10.0, 10.0).unwrap();
    Rise::new(gains, U2, Some(Vector2::from(limit)), aw).unwrap()
}

fn pd_ff(limit: [f64; 2]) -> PdFeedforward<f64, U2> {
    let gains = PdGains::new(Vector2::new(400.0, 100.0), Vector2::new(40.0, 10.0)).unwrap();
    PdFeedforward::new(gains, Vector2::from(limit)).unwrap()
}

fn saturated_pd(limit: [f64; 2]) -> SaturatedPd<f64, U2> {
    let gains = PdGains::new(Vector2::new(2000.0, 500.0), Vector2::new(100.0, 20.0)).unwrap();
    SaturatedPd::new(
        gains,
        Vector2::new(100.0, 30.0),
        Vector2::new(50.0, 15.0),
        Vector2::from(limit),
    )
    .unwrap()
}

fn computed_torque(limit: [f64; 2]) -> ComputedTorque<f64, U2> {
    let gains = PdGains::new(Vector2::new(900.0, 900.0), Vector2::new(60.0, 60.0)).unwrap();
    ComputedTorque::new(gains, Vector2::from(limit)).unwrap()
}

fn offset() -> Vector4<f64> {
    Vector4::new(0.5, -0.5, 0.0, 0.0)
}

#[test]
fn each_baseline_tracks_with_generous_limits() {
    let cases: [(&str, Box<dyn Baseline>, f64); 5] = [
        ("RISE", Box::new(rise(GENEROUS, AntiWindup::None)), 1e-4),
        (
            "RISE + conditional integration",
            Box::new(rise(GENEROUS, AntiWindup::ConditionalIntegration)),
            1e-4,
        ),
        ("PD + feedforward", Box::new(pd_ff(GENEROUS)), 5e-3),
        ("saturated PD + G", Box::new(saturated_pd(GENEROUS)), 5e-3),
        ("computed torque", Box::new(computed_torque(GENEROUS)), 5e-3),
    ];
    let runs: Vec<_> = cases
        .into_iter()
        .map(|(name, mut c, threshold)| {
            let run = simulate(c.as_mut(), GENEROUS, offset());
            eprintln!("generous 200 N m, {name}: {run:?}");
            (name, run, threshold)
        })
        .collect();
    for (name, run, threshold) in runs {
        assert!(run.max_applied_ratio <= 1.0, "{name}: {run:?}");
        assert!(
            run.max_e1_last_third < threshold,
            "{name}: max |e1| over the last third {} >= {threshold}",
            run.max_e1_last_third
        );
    }
}

#[test]
fn with_tight_limits_each_clamped_baseline_commands_beyond_its_limit() {
    let cases: [(&str, Box<dyn Baseline>); 5] = [
        ("RISE", Box::new(rise(TIGHT, AntiWindup::None))),
        (
            "RISE + conditional integration",
            Box::new(rise(TIGHT, AntiWindup::ConditionalIntegration)),
        ),
        ("PD + feedforward", Box::new(pd_ff(TIGHT))),
        ("saturated PD + G", Box::new(saturated_pd(TIGHT))),
        ("computed torque", Box::new(computed_torque(TIGHT))),
    ];
    let runs: Vec<_> = cases
        .into_iter()
        .map(|(name, mut c)| {
            let run = simulate(c.as_mut(), TIGHT, offset());
            eprintln!("tight (30, 8) N m, {name}: {run:?}");
            (name, run)
        })
        .collect();
    for (name, run) in runs {
        assert!(run.max_applied_ratio <= 1.0, "{name}: {run:?}");
        assert!(
            run.max_command_ratio > 1.0 && run.clamped_samples > 0,
            "{name}: the clamp was never active: {run:?}"
        );
    }
}

#[test]
fn under_tight_limits_rise_winds_up_without_anti_windup_and_recovers_with_it() {
    let plain = simulate(&mut rise(TIGHT, AntiWindup::None), TIGHT, offset());
    let ci = simulate(
        &mut rise(TIGHT, AntiWindup::ConditionalIntegration),
        TIGHT,
        offset(),
    );
    eprintln!("tight, RISE: {plain:?}\ntight, RISE + conditional integration: {ci:?}");
    assert!(plain.max_e1_last_third > 0.1, "{plain:?}");
    assert!(plain.max_command_ratio > 100.0, "{plain:?}");
    assert!(ci.max_e1_last_third < 1e-4, "{ci:?}");
}
