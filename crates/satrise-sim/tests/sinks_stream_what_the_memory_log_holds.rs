//! Every sink sees the same samples: the CSV streamed by `CsvSink` is byte-for-byte the memory
//! log's `to_csv` (and the monitor's), decimation thins the monitor's series like the log,
//! metrics and the monitor's verdicts do not depend on the sink, and a cancel flag stops a run
//! with `SimError::Cancelled`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;
use std::sync::atomic::AtomicBool;

use satrise_sim::scenario::{Built, Scenario, ScenarioError};
use satrise_sim::simulate::{RunControl, SimError};
use satrise_sim::sink::{CsvSink, MemorySink, NullSink, Tee, Thinned};

fn built(duration: f64, decimation: usize) -> Built {
    let mut s = Scenario::default_scenario().unwrap();
    s.simulation.duration = duration;
    s.simulation.decimation = decimation;
    s.build(Path::new(".")).unwrap()
}

#[test]
fn csv_sink_streams_exactly_the_memory_log() {
    for decimation in [1, 7] {
        let memory = built(2.0, decimation).run(&mut |_| {}).unwrap();
        let mut csv = CsvSink::new(Vec::new(), Some(Vec::new()));
        let report = built(2.0, decimation)
            .run_into(&mut csv, &mut RunControl::new(&mut |_| {}))
            .unwrap();
        let (log, mon) = csv.into_inner();
        assert_eq!(String::from_utf8(log).unwrap(), memory.log.to_csv());
        let mon_report = memory.monitor.as_ref().unwrap();
        assert_eq!(
            String::from_utf8(mon.unwrap()).unwrap(),
            mon_report.to_csv()
        );
        // Decimation thins the monitor's series exactly like the log.
        assert_eq!(mon_report.t, memory.log.t);
        assert_eq!(memory.log.len(), 2000 / decimation + 1);
        // The metrics and the monitor's verdicts see every sample, whatever the sink.
        assert_eq!(report.metrics, memory.metrics);
        let streamed = report.monitor.unwrap();
        assert!(streamed.t.is_empty(), "a streaming run keeps no series");
        assert_eq!(streamed.p_min, mon_report.p_min);
        assert_eq!(streamed.v_increases, mon_report.v_increases);
        assert_eq!(streamed.measured_bounds, mon_report.measured_bounds);
    }
}

#[test]
fn decimation_leaves_metrics_and_monitor_verdicts_unchanged() {
    let every = built(2.0, 1).run(&mut |_| {}).unwrap();
    let thin = built(2.0, 10).run(&mut |_| {}).unwrap();
    assert_eq!(every.metrics, thin.metrics);
    let (a, b) = (every.monitor.unwrap(), thin.monitor.unwrap());
    assert_eq!(a.measured_bounds, b.measured_bounds);
    assert_eq!(a.v_increases, b.v_increases);
    assert_eq!(a.p_min, b.p_min);
    assert_eq!(b.t.len(), 201);
}

#[test]
fn null_and_thinned_sinks_keep_the_metrics() {
    let memory = built(1.0, 1).run(&mut |_| {}).unwrap();
    let report = built(1.0, 1)
        .run_into(&mut NullSink, &mut RunControl::new(&mut |_| {}))
        .unwrap();
    assert_eq!(report.metrics, memory.metrics);
    let mut tee = Tee(NullSink, Thinned::new(MemorySink::default(), 100));
    built(1.0, 1)
        .run_into(&mut tee, &mut RunControl::new(&mut |_| {}))
        .unwrap();
    let kept = &tee.1.inner.log;
    assert_eq!(kept.len(), 11, "samples 0, 100, ..., 1000");
    assert_eq!(kept.t.get(1), memory.log.t.get(100));
    assert_eq!(kept.u.get(2..4), memory.log.u.get(200..202));
}

#[test]
fn a_set_cancel_flag_stops_the_run() {
    let cancel = AtomicBool::new(true);
    let mut quiet = |_| {};
    let mut control = RunControl {
        cancel: Some(&cancel),
        ..RunControl::new(&mut quiet)
    };
    let mut sink = MemorySink::default();
    let e = built(20.0, 1)
        .run_into(&mut sink, &mut control)
        .unwrap_err();
    assert!(
        matches!(e, ScenarioError::Simulation(SimError::Cancelled { t }) if t == 0.0),
        "{e}"
    );
}

#[test]
fn progress_reaches_one() {
    let mut seen = Vec::new();
    built(1.0, 1).run(&mut |f| seen.push(f)).unwrap();
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "monotone");
    assert_eq!(seen.last().copied(), Some(1.0));
    assert!(seen.len() >= 100);
}
