//! Closed loop: the default two-link scenario, 20 s simulated at 1 kHz control (goal: under
//! 4 ms, 5,000x real time), with and without the Lyapunov monitor; and one closed-loop second
//! at 1 kHz of the 7-DoF arm on our URDF plant (RK4) and on the rapier engine.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use satrise::sim::scenario::{EngineSpec, LinkSpec, PlantSpec, Scenario};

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

/// One closed-loop run of the pendulum (the shipped `lyapunov_light_joint` scenario, 1 s of
/// continuous mode at 10 kHz) and of a two-link `n_link` arm (the default scenario's gains and
/// trajectory, 5 s at 1 kHz): the other plants of the fixed-size path.
fn other_plants(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/satrise-sim/scenarios/lyapunov_light_joint.toml"
    );
    let Ok(mut pendulum) = Scenario::from_file(Path::new(path)) else {
        unreachable!("the shipped pendulum scenario parses");
    };
    pendulum.simulation.duration = 1.0;
    pendulum.simulation.monitor = false;
    let Ok(mut n_link) = Scenario::default_scenario() else {
        unreachable!("the embedded scenario parses");
    };
    n_link.plant = PlantSpec::NLink {
        links: vec![
            LinkSpec {
                length: 1.0,
                mass: 2.0,
                viscous: 0.5,
                coulomb: 0.3,
            },
            LinkSpec {
                length: 0.8,
                mass: 1.0,
                viscous: 0.2,
                coulomb: 0.1,
            },
        ],
        gravity: None,
    };
    n_link.simulation.duration = 5.0;
    n_link.simulation.monitor = false;
    let mut g = c.benchmark_group("closed_loop/other_plants");
    g.sample_size(10);
    for (scenario, name) in [
        (pendulum, "pendulum_1s_10khz_continuous"),
        (n_link, "n_link_2_5s_1khz"),
    ] {
        let Ok(mut built) = scenario.build(Path::new(".")) else {
            unreachable!("the scenario builds");
        };
        g.bench_function(name, |b| {
            b.iter(|| black_box(built.run(&mut |_| {}).is_ok()));
        });
    }
    g.finish();
}

criterion_group!(benches, simulation, seven_dof, other_plants);
criterion_main!(benches);
