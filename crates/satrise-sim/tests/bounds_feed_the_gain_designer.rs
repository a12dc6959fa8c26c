//! Bound estimation: `m_lower` of the two-link arm against its analytic minimum eigenvalue,
//! zeta_Nd along the default trajectory against the monitor's measurement, and the path
//! "torque limits + robot + trajectory -> gains whose conditions hold".
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use nalgebra::{DVector, Matrix2};
use satrise_core::DesignSpec;
use satrise_sim::bounds::{design_for_plant, estimate_m_lower, estimate_nd_bounds};
use satrise_sim::plants::TwoLinkArm;
use satrise_sim::scenario::{PerJoint, Scenario};

#[test]
fn m_lower_matches_the_analytic_minimum_eigenvalue() {
    let arm = TwoLinkArm::default();
    // M depends on q2 only; its smallest eigenvalue is smallest at cos(q2) = 1 or -1.
    let exact = [-1.0_f64, 1.0]
        .iter()
        .map(|c| {
            let m = Matrix2::new(
                arm.p1 + 2.0 * arm.p3 * c,
                arm.p2 + arm.p3 * c,
                arm.p2 + arm.p3 * c,
                arm.p2,
            );
            m.symmetric_eigenvalues().min()
        })
        .fold(f64::INFINITY, f64::min);
    let lower = DVector::from_vec(vec![-3.2, -3.2]);
    let upper = DVector::from_vec(vec![3.2, 3.2]);
    let est = estimate_m_lower(&arm, &lower, &upper, 4000, 3).unwrap();
    assert!(
        est >= exact - 1e-12,
        "a sampled minimum cannot be below the true one"
    );
    assert!(est < exact * 1.01, "estimate {est} vs exact {exact}");
    assert!(
        estimate_m_lower(&arm, &upper, &lower, 10, 1).is_none(),
        "empty box"
    );
    assert!(
        estimate_m_lower(&arm, &DVector::zeros(3), &upper, 10, 1).is_none(),
        "wrong size"
    );
}

#[test]
fn nd_bounds_match_the_monitor_and_designed_gains_satisfy_the_conditions() {
    let scenario = Scenario::default_scenario().unwrap();
    let mut built = scenario.build(Path::new(".")).unwrap();
    let (z1, z2) = estimate_nd_bounds(
        &built.plant,
        &built.trajectory,
        &built.disturbance,
        20.0,
        1e-3,
    );
    let mon = built.run(&mut |_| {}).unwrap().monitor.unwrap();
    assert!(
        (z1 - mon.measured_bounds.zeta_nd1).abs() < 1e-6 * z1,
        "{z1} vs {}",
        mon.measured_bounds.zeta_nd1
    );
    assert!((z2 - mon.measured_bounds.zeta_nd2).abs() < 1e-6 * z2);

    let limits = DVector::from_vec(vec![30.0, 8.0]);
    let (bounds, design) = design_for_plant(
        &built.plant,
        &built.trajectory,
        &built.disturbance,
        20.0,
        &DVector::from_vec(vec![-1.0, -2.0]),
        &DVector::from_vec(vec![1.5, 2.0]),
        limits.clone(),
        1.2,
        &DesignSpec::new(mon.measured_bounds),
    )
    .unwrap();
    assert!(design.report.all_hold());
    assert!(bounds.zeta_nd1 >= 1.2 * z1 * (1.0 - 1e-12));
    // Run the designed gains: the monitor, with its own measured bounds, agrees that (25)-(26)
    // hold, and the bound holds.
    let mut s = scenario.clone();
    let g = &design.gains;
    s.controller.alpha1 = Some(g.alpha1());
    s.controller.alpha2 = Some(g.alpha2());
    s.controller.alpha3 = Some(PerJoint::Each(g.alpha3().iter().copied().collect()));
    s.controller.gamma1 = Some(PerJoint::Each(g.gamma1().iter().copied().collect()));
    s.controller.gamma2 = Some(satrise_sim::scenario::PerJoint::One(g.gamma2_max()));
    s.controller.beta = Some(g.beta());
    let r = s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    assert_eq!(r.metrics.bound_violations, 0);
    assert!(r.monitor.unwrap().conditions.unwrap().all_hold());
}
