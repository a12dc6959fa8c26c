//! Closed loop on a hand-written two-link arm (RK4, no simulator crate): tracking below
//! 1e-3 rad under a smooth bounded disturbance with the torque saturating in the transient
//! and never above its bound; the sampled forward-Euler update converges to the continuous
//! law (controller state integrated with the plant in one RK4) as dt shrinks.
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

use common::{desired, mass, mass_dot, plant_rhs, rk4};
use nalgebra::{SVector, U2, Vector2, Vector4};
use satrise_core::{Gains, Law, Sample, SatRise, State};

const LIMITS: [f64; 2] = [30.0, 8.0];

fn gains() -> Gains<f64, U2> {
    Gains::new(4.0, 1.0, 20.0, Vector2::from(LIMITS), 20.0, 2.0).unwrap()
}

struct Run {
    max_e1_last_third: f64,
    saturated_samples_first_second: usize,
    max_ratio: f64,
    q_at: Vec<Vector2<f64>>,
}

/// Sampled control at period `dt` (zero-order hold), plant RK4 substeps of `h`.
fn sampled(law: Law, dt: f64, h: f64, t_end: f64) -> Run {
    let mut c = SatRise::new(gains(), law);
    let mut x = Vector4::new(0.5, -0.5, 0.0, 0.0);
    let substeps = (dt / h).round() as usize;
    let samples = (t_end / dt).round() as usize;
    let mut run = Run {
        max_e1_last_third: 0.0,
        saturated_samples_first_second: 0,
        max_ratio: 0.0,
        q_at: vec![],
    };
    let mut t = 0.0;
    let record_every = (0.1 / dt).round() as usize;
    for k in 0..samples {
        let q = Vector2::new(x[0], x[1]);
        let qdot = Vector2::new(x[2], x[3]);
        let (r, rd) = desired(t);
        let (m, md) = (mass(&q), mass_dot(&q, &qdot));
        let out = c
            .update(
                &Sample {
                    q: &q,
                    q_dot: &qdot,
                    qd: &r,
                    qd_dot: &rd,
                    m: &m,
                    m_dot: &md,
                },
                dt,
            )
            .unwrap();
        let u = out.u;
        for i in 0..2 {
            let ratio = u[i].abs() / LIMITS[i];
            run.max_ratio = run.max_ratio.max(ratio);
            if t < 1.0 && ratio > 0.99 {
                run.saturated_samples_first_second += 1;
            }
        }
        if k >= 2 * samples / 3 {
            run.max_e1_last_third = run.max_e1_last_third.max(out.e1.amax());
        }
        if k % record_every == 0 {
            run.q_at.push(q);
        }
        for j in 0..substeps {
            x = rk4(t + j as f64 * h, &x, &u, h);
        }
        t = k as f64 * dt + dt;
    }
    run
}

/// Continuous mode: the state z = [q; q'; w; s] integrated in one RK4 of step `h`.
fn continuous(h: f64, t_end: f64) -> Vec<Vector2<f64>> {
    let mut c = SatRise::new(gains(), Law::Derived);
    let mut z = SVector::<f64, 8>::zeros();
    z[0] = 0.5;
    z[1] = -0.5;
    let mut rhs = |t: f64, z: &SVector<f64, 8>| -> SVector<f64, 8> {
        let q = Vector2::new(z[0], z[1]);
        let qdot = Vector2::new(z[2], z[3]);
        let st = State {
            w: Vector2::new(z[4], z[5]),
            s: Vector2::new(z[6], z[7]),
        };
        let (r, rd) = desired(t);
        let (m, md) = (mass(&q), mass_dot(&q, &qdot));
        let mut d = State::zeros_generic(U2);
        let sample = Sample {
            q: &q,
            q_dot: &qdot,
            qd: &r,
            qd_dot: &rd,
            m: &m,
            m_dot: &md,
        };
        let u = c.derivative(&st, &sample, &mut d).unwrap().u;
        let xp = plant_rhs(t, &Vector4::new(z[0], z[1], z[2], z[3]), &u);
        SVector::<f64, 8>::from_column_slice(&[
            xp[0], xp[1], xp[2], xp[3], d.w[0], d.w[1], d.s[0], d.s[1],
        ])
    };
    let steps = (t_end / h).round() as usize;
    let record_every = (0.1 / h).round() as usize;
    let mut out = vec![];
    for k in 0..steps {
        let t = k as f64 * h;
        if k % record_every == 0 {
            out.push(Vector2::new(z[0], z[1]));
        }
        let k1 = rhs(t, &z);
        let k2 = rhs(t + h / 2.0, &(z + k1 * (h / 2.0)));
        let k3 = rhs(t + h / 2.0, &(z + k2 * (h / 2.0)));
        let k4 = rhs(t + h, &(z + k3 * h));
        z += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        for i in 4..8 {
            z[i] = z[i].clamp(-1.0, 1.0);
        }
    }
    out
}

#[test]
fn tracks_below_1e_3_with_saturated_transient_and_bound_never_exceeded() {
    for law in [Law::Derived, Law::AsPrinted] {
        let run = sampled(law, 1e-3, 1e-3, 30.0);
        assert!(
            run.max_ratio <= 1.0,
            "{law:?}: bound exceeded: {}",
            run.max_ratio
        );
        assert!(
            run.saturated_samples_first_second > 20,
            "{law:?}: no saturation in the transient"
        );
        if law == Law::Derived {
            assert!(
                run.max_e1_last_third < 1e-3,
                "max |e1| = {}",
                run.max_e1_last_third
            );
        }
    }
}

#[test]
fn sampled_update_converges_to_the_continuous_law_as_dt_shrinks() {
    let t_end = 2.0;
    let reference = continuous(1e-4, t_end);
    let mut errors = vec![];
    for dt in [4e-3, 2e-3, 1e-3, 5e-4] {
        let run = sampled(Law::Derived, dt, 1e-4, t_end);
        let err = run
            .q_at
            .iter()
            .zip(reference.iter())
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max);
        errors.push(err);
    }
    eprintln!("max q error vs continuous reference for dt = 4, 2, 1, 0.5 ms: {errors:?}");
    for pair in errors.windows(2) {
        assert!(pair[1] < 0.8 * pair[0], "no convergence: {errors:?}");
    }
    assert!(errors[3] < 5e-3, "errors {errors:?}");
}
