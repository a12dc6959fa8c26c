//! Every trajectory's reported derivatives (orders 1 to 4) equal (4th-order) central finite
//! differences of the next-lower order, and the shapes meet their boundary conditions.

#![allow(clippy::float_cmp)] // exact equality is part of what these tests pin

use satrise_sim::trajectory::{
    Derivatives, JointSpec, JointTrajectory, PointToPoint, SmoothSine, Trajectory, TrajectorySample,
};

/// Checks `d[k]` against the 4th-order central difference of `d[k - 1]`,
/// `(-f(t + 2h) + 8 f(t + h) - 8 f(t - h) + f(t - 2h)) / 12h`, for `k = 1..=4` (the plain
/// 2-point difference's `h^2` error is too large for fast moves).
fn check_fd(f: impl Fn(f64) -> Derivatives, t: f64, what: &str) {
    let h = 1e-4;
    let (d, p1, p2, m1, m2) = (f(t), f(t + h), f(t + 2.0 * h), f(t - h), f(t - 2.0 * h));
    let stencil = p2
        .iter()
        .zip(p1.iter())
        .zip(m1.iter().zip(m2.iter()))
        .map(|((a, b), (c, e))| (-a + 8.0 * b - 8.0 * c + e) / (12.0 * h));
    for (k, (dk, fd)) in d.iter().skip(1).zip(stencil).enumerate() {
        let scale = dk.abs().max(fd.abs()).max(1.0);
        assert!(
            (dk - fd).abs() <= 1e-6 * scale,
            "{what}: order {} at t = {t}: analytic {dk} vs fd {fd}",
            k + 1
        );
    }
}

fn sines() -> Vec<SmoothSine> {
    vec![
        SmoothSine {
            offset: 0.3,
            amplitude: 0.8,
            omega: 2.0,
            phase: 0.4,
            start_rate: Some(2.0),
        },
        SmoothSine {
            offset: -1.0,
            amplitude: 1.5,
            omega: 0.7,
            phase: -1.2,
            start_rate: Some(0.5),
        },
        SmoothSine {
            offset: 0.0,
            amplitude: 0.2,
            omega: 6.0,
            phase: 0.0,
            start_rate: None,
        },
    ]
}

#[test]
fn smooth_sine_derivatives_match_finite_differences() {
    for (i, s) in sines().iter().enumerate() {
        for k in 1..200 {
            let t = f64::from(k) * 0.037;
            check_fd(|t| s.derivatives(t), t, &format!("sine {i}"));
        }
    }
}

#[test]
fn smooth_sine_starts_at_rest_and_becomes_the_sine() {
    let s = sines()[0];
    let d0 = s.derivatives(0.0);
    assert_eq!(d0[0], s.offset);
    assert_eq!(&d0[1..3], &[0.0, 0.0]);
    // Long after the start the factor is 1 to machine precision.
    let t = 20.0;
    let d = s.derivatives(t);
    let pure = s.offset + s.amplitude * s.omega.mul_add(t, s.phase).sin();
    assert!((d[0] - pure).abs() < 1e-15);
}

fn moves() -> Vec<PointToPoint> {
    vec![
        PointToPoint {
            start: 0.0,
            end: 1.2,
            t0: 0.5,
            duration: 2.0,
        },
        PointToPoint {
            start: 2.0,
            end: -1.0,
            t0: 0.0,
            duration: 0.8,
        },
    ]
}

#[test]
fn point_to_point_derivatives_match_finite_differences() {
    for (i, m) in moves().iter().enumerate() {
        for k in 1..200 {
            let t = f64::from(k) * 0.0173;
            check_fd(|t| m.derivatives(t), t, &format!("move {i}"));
        }
    }
}

#[test]
fn point_to_point_is_rest_to_rest_and_c4_at_the_ends() {
    for m in moves() {
        let before = m.derivatives(m.t0 - 1.0);
        let after = m.derivatives(m.t0 + m.duration + 1.0);
        assert_eq!(before, [m.start, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(after, [m.end, 0.0, 0.0, 0.0, 0.0]);
        // Approaching the ends from inside, derivative k vanishes like tau^(5-k): with
        // p^(k)(tau) ~= c_k tau^(5-k) near 0 (and p(1 - tau) = 1 - p(tau) near 1).
        let c = [1.0, 630.0, 2520.0, 7560.0, 15120.0];
        let eps: f64 = 1e-3;
        let delta = (m.end - m.start).abs();
        for d in [
            m.derivatives(m.t0 + eps * m.duration),
            m.derivatives(m.t0 + (1.0 - eps) * m.duration),
        ] {
            for k in 1..5_i32 {
                let i = usize::try_from(k).unwrap();
                let (ck, dk) = (c[i], d[i]);
                let bound = 1.01 * ck * eps.powi(5 - k) * delta / m.duration.powi(k);
                assert!(
                    dk.abs() <= bound,
                    "derivative {k} = {dk} near an end (bound {bound})"
                );
            }
        }
        // Peak speed 630/256 |delta| / T at mid-time.
        let mid = m.derivatives(m.t0 + 0.5 * m.duration);
        let peak = 630.0 / 256.0 * (m.end - m.start) / m.duration;
        assert!((mid[1] - peak).abs() < 1e-12 * peak.abs());
        assert!((mid[0] - 0.5 * (m.start + m.end)).abs() < 1e-12);
    }
}

#[test]
fn joint_trajectory_stacks_joint_specs() {
    let traj = JointTrajectory::new(vec![
        JointSpec::Sine(sines()[0]),
        JointSpec::PointToPoint(moves()[0]),
        JointSpec::Constant(0.25),
    ]);
    assert_eq!(traj.dof(), 3);
    let mut s = TrajectorySample::new(3);
    traj.eval(1.3, &mut s);
    let d0 = sines()[0].derivatives(1.3);
    let d1 = moves()[0].derivatives(1.3);
    assert_eq!([s.q[0], s.qd[0], s.qdd[0], s.q3[0], s.q4[0]], d0);
    assert_eq!([s.q[1], s.qd[1], s.qdd[1], s.q3[1], s.q4[1]], d1);
    assert_eq!(
        [s.q[2], s.qd[2], s.qdd[2], s.q3[2], s.q4[2]],
        [0.25, 0.0, 0.0, 0.0, 0.0]
    );
}
