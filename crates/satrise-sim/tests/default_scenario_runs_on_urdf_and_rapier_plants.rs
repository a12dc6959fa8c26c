//! The default scenario's two-link arm as a URDF robot: on our URDF plant it reproduces the
//! analytic arm (same M, Vm, friction); on the rapier engine (f32, its own integrator, no URDF
//! friction) it still tracks within the bound.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::scenario::{EngineSpec, PlantSpec, Scenario};

fn urdf_default() -> Scenario {
    let mut s = Scenario::default_scenario().unwrap();
    if let PlantSpec::TwoLink { urdf, .. } = &mut s.plant {
        *urdf = true;
    } else {
        panic!("the default plant is the two-link arm");
    }
    s.simulation.monitor = false;
    s
}

#[test]
fn urdf_two_link_reproduces_the_analytic_arm() {
    let mut analytic = Scenario::default_scenario().unwrap();
    analytic.simulation.monitor = false;
    let a = analytic
        .build(Path::new("."))
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    let b = urdf_default()
        .build(Path::new("."))
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    let max_dq = a
        .log
        .q
        .iter()
        .zip(&b.log.q)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    // Same equations through different algorithms (closed form vs RNEA/CRBA): agreement to
    // rounding, amplified over 20 s of a chattering-free but high-gain closed loop.
    assert!(max_dq < 1e-6, "max |q_urdf - q_analytic| = {max_dq}");
    assert_eq!(b.metrics.bound_violations, 0);
}

#[test]
fn default_scenario_tracks_on_the_rapier_engine() {
    let mut s = urdf_default();
    s.simulation.engine = EngineSpec::Rapier;
    s.simulation.substeps = 4;
    let r = s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    let m = &r.metrics;
    assert_eq!(m.bound_violations, 0);
    assert!(m.max_u.iter().zip(&m.limit).all(|(u, l)| u <= l));
    assert!(m.rms_e1 < 1e-3, "RMS e1 on rapier = {}", m.rms_e1);
}

/// `friction_sharpness = 0` turns the Coulomb term off on both forms of the arm alike (the URDF
/// loader refused 0 while the analytic arm took it).
#[test]
fn zero_friction_sharpness_means_the_same_on_both_forms() {
    let run = |urdf_form: bool| {
        let mut s = Scenario::default_scenario().unwrap();
        s.simulation.monitor = false;
        s.simulation.duration = 2.0;
        if let PlantSpec::TwoLink {
            urdf,
            friction_sharpness,
            ..
        } = &mut s.plant
        {
            *urdf = urdf_form;
            *friction_sharpness = Some(0.0);
        }
        s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap()
    };
    let (a, b) = (run(false), run(true));
    let max_dq = a
        .log
        .q
        .iter()
        .zip(&b.log.q)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(max_dq < 1e-8, "max |q_urdf - q_analytic| = {max_dq}");
}
