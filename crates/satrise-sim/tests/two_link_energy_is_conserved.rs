//! With `u = 0`, no friction and no disturbance the two-link arm is conservative: RK4 at 1 ms
//! over 10 s must keep `1/2 q'^T M q'` constant to a relative 1e-8.

use nalgebra::DVector;
use satrise_sim::integrator::{PlantRhs, Rk4};
use satrise_sim::plant::Plant;
use satrise_sim::plants::TwoLinkArm;

#[test]
fn two_link_energy_is_conserved_under_rk4_at_1ms() {
    let arm = TwoLinkArm::frictionless();
    let mut rhs = PlantRhs::new(&arm);
    let mut rk4 = Rk4::new(4);
    let tau = DVector::zeros(2);
    let mut x = DVector::from_vec(vec![0.3, -0.5, 1.0, -2.0]);
    let energy = |x: &DVector<f64>| {
        arm.energy(
            &mut (),
            &x.rows(0, 2).clone_owned(),
            &x.rows(2, 2).clone_owned(),
        )
    };
    let e0 = energy(&x);
    assert!(e0 > 0.1);
    let h = 1e-3;
    let mut max_drift: f64 = 0.0;
    for k in 0..10_000 {
        let t = f64::from(k) * h;
        rk4.step(|t, x, dx| rhs.eval(&arm, t, x, &tau, dx), t, h, &mut x)
            .expect("M(q) is SPD everywhere");
        max_drift = max_drift.max((energy(&x) - e0).abs() / e0);
    }
    assert!(max_drift < 1e-8, "relative energy drift {max_drift:e}");
    // The arm really moved (the test is not vacuous).
    assert!(x.iter().all(|v| v.is_finite()));
    assert!((x[1] + 0.5).abs() > 0.1 || (x[0] - 0.3).abs() > 0.1);
}
