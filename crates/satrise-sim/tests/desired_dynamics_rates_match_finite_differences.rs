//! The two-link arm's closed-form `Sd'` and `Sd''` (used by the Lyapunov monitor instead of
//! three inverse-dynamics evaluations per sample) equal central differences of its inverse
//! dynamics along smooth trajectories, friction included; plants without a closed form say so.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::DVector;
use satrise_sim::plant::Plant;
use satrise_sim::plants::{Pendulum, TwoLinkArm};
use satrise_sim::trajectory::{
    JointSpec, JointTrajectory, SmoothSine, Trajectory, TrajectorySample,
};

fn sd(arm: &TwoLinkArm, traj: &JointTrajectory, t: f64) -> DVector<f64> {
    let mut r = TrajectorySample::new(2);
    traj.eval(t, &mut r);
    let mut out = DVector::zeros(2);
    arm.inverse_dynamics(&mut (), &r.q, &r.qd, &r.qdd, &mut out);
    out
}

#[test]
fn two_link_rates_equal_central_differences() {
    let sine = |offset, amplitude, omega, phase, start_rate| {
        JointSpec::Sine(SmoothSine {
            offset,
            amplitude,
            omega,
            phase,
            start_rate,
        })
    };
    let trajectories = [
        JointTrajectory::new(vec![
            sine(0.0, 0.7, 1.0, 0.0, Some(0.3)),
            sine(0.0, 1.2, 1.0, 0.0, Some(0.3)),
        ]),
        JointTrajectory::new(vec![
            sine(0.4, 1.5, 2.3, 0.4, None),
            sine(-1.0, 0.9, 3.1, 1.1, Some(2.0)),
        ]),
    ];
    let arms = [TwoLinkArm::default(), TwoLinkArm::frictionless()];
    let h = 2e-4;
    let mut worst = (0.0_f64, 0.0_f64);
    for arm in &arms {
        for traj in &trajectories {
            for k in 0..200 {
                let t = 0.05 + 0.047 * f64::from(k);
                let mut r = TrajectorySample::new(2);
                traj.eval(t, &mut r);
                let (mut d1, mut d2) = (DVector::zeros(2), DVector::zeros(2));
                assert!(arm.desired_dynamics_rates(&mut (), &r, &mut d1, &mut d2));
                // Central differences at h and h/2, Richardson-extrapolated: error O(h^4).
                let central = |h: f64| {
                    let (lo, mid, hi) =
                        (sd(arm, traj, t - h), sd(arm, traj, t), sd(arm, traj, t + h));
                    ((&hi - &lo) / (2.0 * h), (&hi - &mid * 2.0 + &lo) / (h * h))
                };
                let ((a1, a2), (b1, b2)) = (central(h), central(h / 2.0));
                let fd1 = (&b1 * 4.0 - a1) / 3.0;
                let fd2 = (&b2 * 4.0 - a2) / 3.0;
                for i in 0..2 {
                    let e1 = (d1[i] - fd1[i]).abs() / (1.0 + fd1[i].abs());
                    let e2 = (d2[i] - fd2[i]).abs() / (1.0 + fd2[i].abs());
                    worst = (worst.0.max(e1), worst.1.max(e2));
                }
            }
        }
    }
    // Central differences of step 1e-4: truncation ~1e-8, round-off ~1e-11 (Sd') and ~1e-6
    // (Sd''), relative.
    assert!(
        worst.0 < 1e-6 && worst.1 < 1e-4,
        "worst relative differences {worst:?}"
    );
}

#[test]
fn plants_without_a_closed_form_return_false() {
    let p = Pendulum::default();
    let r = TrajectorySample::new(1);
    let (mut a, mut b) = (DVector::zeros(1), DVector::zeros(1));
    assert!(!p.desired_dynamics_rates(&mut (), &r, &mut a, &mut b));
}
