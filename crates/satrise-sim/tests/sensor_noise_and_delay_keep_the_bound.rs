//! Measurement effects (noise, quantisation, differentiated velocity) and a one-sample delay:
//! the bound still holds at every sample and tracking degrades gracefully; runs are
//! reproducible from the seed.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::scenario::Scenario;

fn scenario(file: &str) -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    Scenario::from_file(&dir.join(file)).unwrap()
}

#[test]
fn noisy_measurements_keep_the_bound_and_are_reproducible() {
    let s = scenario("measurement_noise.toml");
    let a = s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    let b = s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    assert_eq!(a.log.u, b.log.u, "same seed, same run");
    assert_eq!(a.metrics.bound_violations, 0);
    assert!(a.metrics.rms_e1 < 1e-2, "RMS e1 {}", a.metrics.rms_e1);
    let mut other = s.clone();
    other.sensor.as_mut().unwrap().seed = 8;
    let c = other
        .build(Path::new("."))
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    assert_ne!(a.log.u, c.log.u, "another seed, another noise stream");
}

#[test]
fn one_sample_delay_keeps_the_bound() {
    let mut s = Scenario::default_scenario().unwrap();
    s.simulation.delay = true;
    s.simulation.duration = 5.0;
    let r = s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    assert_eq!(r.metrics.bound_violations, 0);
    assert!(
        r.log.u.iter().take(2).all(|u| *u == 0.0),
        "the first sample applies the held zero"
    );
    assert!(r.metrics.max_e1 < 1e-2);
}
