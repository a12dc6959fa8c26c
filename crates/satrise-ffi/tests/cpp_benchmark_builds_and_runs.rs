//! The C++ benchmark of one update through the ABI (`cpp/bench_update.cpp`) compiles and
//! runs (a few calls per case, so that it cannot rot); its timings are not asserted.

#![allow(clippy::panic)]

mod support;

#[test]
fn cpp_benchmark_builds_and_runs_every_case() {
    let Some(cxx) = support::cxx() else { return };
    let exe = support::build(&cxx, "bench_update", "bench_update");
    let stdout = support::run(&exe, &["100".as_ref(), "3".as_ref()]);
    for case in [
        "f64/n=2", "f64/n=6", "f64/n=7", "f32/n=2", "f32/n=6", "f32/n=7",
    ] {
        let prefix = format!("through_c_abi/{case}/checked/derived: median ");
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(&prefix) && l.ends_with("(3 rounds of 100 calls)")),
            "no line for {case} in\n{stdout}"
        );
    }
}
