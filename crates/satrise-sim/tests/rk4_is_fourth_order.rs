//! Classical RK4's global error must scale as `h^4`: halving `h` divides the error against
//! a fine-step reference by about 16 (observed order between 3.5 and 4.5).

use nalgebra::DVector;
use satrise_sim::integrator::{ForwardDynamicsError, PlantRhs, Rk4};
use satrise_sim::plants::TwoLinkArm;

/// Integrates the default (frictional) two-link arm under a constant torque for `steps`
/// steps of size `h`.
fn run(h: f64, steps: u32) -> Result<DVector<f64>, ForwardDynamicsError> {
    let arm = TwoLinkArm::default();
    let mut rhs = PlantRhs::new(&arm);
    let mut rk4 = Rk4::new(4);
    let tau = DVector::from_vec(vec![12.0, -3.0]);
    let mut x = DVector::from_vec(vec![0.2, 0.4, 1.5, -1.0]);
    for k in 0..steps {
        let t = f64::from(k) * h;
        rk4.step(|t, x, dx| rhs.eval(&arm, t, x, &tau, dx), t, h, &mut x)?;
    }
    Ok(x)
}

#[test]
fn rk4_error_drops_sixteenfold_when_halving_h() -> Result<(), ForwardDynamicsError> {
    // All runs end at t = 1 s.
    let reference = run(1e-4, 10_000)?;
    let mut errors = Vec::new();
    for (h, steps) in [(0.04, 25), (0.02, 50), (0.01, 100)] {
        errors.push((run(h, steps)? - &reference).norm());
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (3.5..=4.5).contains(&order),
            "observed order {order} from errors {errors:?}"
        );
    }
    Ok(())
}

#[test]
fn rk4_matches_exponential_decay() {
    // x' = -2 x: after 1 s with h = 0.01 the RK4 error is ~ 1e-9 relative.
    let mut rk4 = Rk4::new(1);
    let mut x = DVector::from_element(1, 1.0);
    for k in 0..100 {
        rk4.step(
            |_t, x, dx| {
                dx.copy_from(&(x * -2.0));
                Ok::<(), ()>(())
            },
            f64::from(k) * 0.01,
            0.01,
            &mut x,
        )
        .expect("infallible");
    }
    assert!((x[0] - (-2.0f64).exp()).abs() < 1e-8);
}
