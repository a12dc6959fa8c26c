//! A frictionless, unforced n-link arm under gravity conserves `T + U`: RK4 at 1 ms over 10 s
//! (and semi-implicit Euler keeps a bounded, first-order energy error).

use nalgebra::DVector;
use satrise_sim::integrator::{ForwardDynamicsError, PlantRhs, Rk4, SemiImplicitEuler};
use satrise_sim::plant::Plant;
use satrise_sim::plants::{Link, NLinkArm, NLinkError};

fn arm() -> Result<NLinkArm, NLinkError> {
    NLinkArm::new(
        vec![
            Link::uniform_rod(0.6, 2.0),
            Link::uniform_rod(0.5, 1.5),
            Link::point_mass(0.4, 0.8),
        ],
        9.81,
    )
}

#[test]
fn n_link_energy_with_gravity_is_conserved_under_rk4_at_1ms() -> Result<(), NLinkError> {
    let arm = arm()?;
    let mut rhs = PlantRhs::new(&arm);
    let mut ws = arm.workspace();
    let mut rk4 = Rk4::new(6);
    let tau = DVector::zeros(3);
    let mut x = DVector::from_vec(vec![0.8, -0.4, 1.0, 0.0, 1.0, -1.5]);
    let mut energy = |x: &DVector<f64>| {
        arm.energy(
            &mut ws,
            &x.rows(0, 3).clone_owned(),
            &x.rows(3, 3).clone_owned(),
        )
    };
    let e0 = energy(&x);
    assert!(e0 > 1.0);
    let h = 1e-3;
    let mut max_drift: f64 = 0.0;
    for k in 0..10_000 {
        let t = f64::from(k) * h;
        rk4.step(|t, x, dx| rhs.eval(&arm, t, x, &tau, dx), t, h, &mut x)
            .expect("M(q) is SPD everywhere");
        max_drift = max_drift.max((energy(&x) - e0).abs() / e0);
    }
    assert!(max_drift < 1e-8, "relative energy drift {max_drift:e}");
    Ok(())
}

#[test]
fn semi_implicit_euler_energy_error_stays_bounded() -> Result<(), NLinkError> {
    let arm = arm()?;
    let mut ws = arm.workspace();
    let mut ws_e = arm.workspace();
    let mut euler = SemiImplicitEuler::new(3);
    let tau = DVector::zeros(3);
    let mut q = DVector::from_vec(vec![0.8, -0.4, 1.0]);
    let mut v = DVector::from_vec(vec![0.0, 1.0, -1.5]);
    let e0 = arm.energy(&mut ws_e, &q, &v);
    let h = 1e-4;
    let mut max_drift: f64 = 0.0;
    for k in 0..20_000 {
        euler
            .step(
                |t, q, v, a| {
                    if arm.forward_dynamics(&mut ws, q, v, &tau, a) {
                        Ok(())
                    } else {
                        Err(ForwardDynamicsError { t })
                    }
                },
                f64::from(k) * h,
                h,
                &mut q,
                &mut v,
            )
            .expect("M(q) is SPD everywhere");
        max_drift = max_drift.max((arm.energy(&mut ws_e, &q, &v) - e0).abs() / e0);
    }
    assert!(max_drift < 1e-3, "relative energy error {max_drift:e}");
    Ok(())
}
