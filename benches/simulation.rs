//! Closed loop: the default two-link scenario, 20 s simulated at 1 kHz control (goal: under
//! 4 ms, 5,000x real time), with and without the Lyapunov monitor.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use satrise::sim::scenario::Scenario;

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

criterion_group!(benches, simulation);
criterion_main!(benches);
