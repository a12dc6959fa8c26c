//! The 7-DoF arm scenario runs on our URDF plant (RK4 on our own dynamics) and on the rapier
//! engine (no URDF friction there); the bound holds on both and both track with the gains
//! the designer chose from the URDF's effort limits.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::scenario::{EngineSpec, Scenario};

fn scenario() -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    Scenario::from_file(&dir.join("synthetic_arm_7dof.toml")).unwrap()
}

#[test]
fn seven_dof_arm_tracks_on_the_urdf_plant_within_its_bound() {
    let r = scenario()
        .build(Path::new("."))
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    let m = &r.metrics;
    assert_eq!(m.bound_violations, 0);
    assert!(m.max_u.iter().zip(&m.limit).all(|(u, l)| u <= l));
    assert!(m.saturation_share > 0.0, "the transient saturates");
    assert!(m.rms_e1 < 2e-3, "RMS e1 over the last third = {}", m.rms_e1);
}

#[test]
fn seven_dof_arm_runs_on_the_rapier_engine_within_its_bound() {
    let mut s = scenario();
    s.simulation.engine = EngineSpec::Rapier;
    s.simulation.substeps = 4;
    s.simulation.duration = 4.0;
    s.metrics.window_start = Some(3.0);
    let r = s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    let m = &r.metrics;
    assert_eq!(m.bound_violations, 0);
    assert!(m.max_u.iter().zip(&m.limit).all(|(u, l)| u <= l));
    assert!(r.monitor.is_none(), "the monitor needs the truth's q''");
    assert_eq!(r.log.len(), 4001);
    eprintln!("rapier, 4 s: RMS e1 over t >= 3 s {:.3e} rad", m.rms_e1);
    assert!(
        m.rms_e1 < 1e-2,
        "the designed gains track in rapier too: {}",
        m.rms_e1
    );
}
