//! Closed loop: the default two-link scenario, 20 s simulated at 1 kHz control (goal: under
//! 4 ms, 5,000x real time), with and without the Lyapunov monitor; and one closed-loop second
//! at 1 kHz of the 7-DoF arm on our URDF plant (RK4) and on the rapier engine.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use satrise::sim::scenario::{EngineSpec, Scenario};

fn simulation(c: &mut Criterion) {
    let Ok(mut scenario) = Scenario::default_scenario() else {
        unreachable!("the embedded scenario parses");
    };
    let mut g = c.benchmark_group("closed_loop/two_link_default_20s_1khz");
    g.sample_size(20);
    for monitor in [false, true] {
        scenario.simulation.monitor = monitor;
        let Ok(mut built) = scenario.build(Path::new(".")) else {
            unreachable!("the default scenario builds");
        };
        let name = if monitor {
            "with_monitor"
        } else {
            "no_monitor"
        };
        g.bench_function(name, |b| {
            b.iter(|| black_box(built.run(&mut |_| {}).is_ok()));
        });
    }
    g.finish();
}

fn seven_dof(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/satrise-sim/scenarios/synthetic_arm_7dof.toml"
    );
    let Ok(mut scenario) = Scenario::from_file(Path::new(path)) else {
        unreachable!("the shipped 7-DoF scenario parses");
    };
    scenario.simulation.duration = 1.0;
    scenario.simulation.monitor = false;
    let mut g = c.benchmark_group("closed_loop/seven_dof_1s_1khz");
    g.sample_size(10);
    for (engine, name) in [
        (EngineSpec::Rk4, "urdf_plant_rk4"),
        (EngineSpec::Rapier, "rapier_4_substeps"),
    ] {
        scenario.simulation.engine = engine;
        scenario.simulation.substeps = if engine == EngineSpec::Rapier { 4 } else { 1 };
        let Ok(mut built) = scenario.build(Path::new(".")) else {
            unreachable!("the 7-DoF scenario builds");
        };
        g.bench_function(name, |b| {
            b.iter(|| black_box(built.run(&mut |_| {}).is_ok()));
        });
    }
    g.finish();
}

criterion_group!(benches, simulation, seven_dof);
criterion_main!(benches);
