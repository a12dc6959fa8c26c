//! Random mutations of the shipped scenario files (truncated, bytes replaced, numbers replaced
//! by extremes, lines deleted, duplicated or swapped) parse, build and run to `Ok` or a
//! `ScenarioError`, never a panic. Runs are cut to a few control periods: the point is the
//! checks, not the dynamics.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use satrise_sim::scenario::Scenario;

/// Values a number in a scenario is replaced with.
const EXTREMES: &[&str] = &[
    "0",
    "-0.0",
    "1",
    "-1",
    "2",
    "7",
    "1e-320",
    "5e-324",
    "1e10",
    "-1e10",
    "1e200",
    "-1e200",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "1e400",
    "0x10",
    "9223372036854775807",
    "18446744073709551615",
    "-9223372036854775808",
    "1.0",
    "\"1\"",
    "[]",
    "[1.0]",
    "{}",
    "true",
];

/// Bytes a replaced byte becomes (TOML's syntax and digits, then anything).
const BYTES: &[u8] = b"0123456789-+.e\"'[]{}=,#\n \t";

#[derive(Clone, Debug)]
enum Mutation {
    Truncate(usize),
    Replace(usize, u8),
    Number(usize, usize),
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<usize>().prop_map(Mutation::Truncate),
        2 => (any::<usize>(), prop_oneof![prop::sample::select(BYTES), any::<u8>()])
            .prop_map(|(i, b)| Mutation::Replace(i, b)),
        4 => (any::<usize>(), any::<usize>()).prop_map(|(i, v)| Mutation::Number(i, v)),
        2 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
    ]
}

/// Byte ranges of the numbers (a digit run with its sign, point and exponent).
fn numbers(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let starts = s[i].is_ascii_digit() && (i == 0 || !s[i - 1].is_ascii_alphanumeric());
        if starts {
            let mut a = i;
            if a > 0 && (s[a - 1] == b'-' || s[a - 1] == b'+') {
                a -= 1;
            }
            let mut b = i;
            while b < s.len()
                && (s[b].is_ascii_digit()
                    || b".eE_".contains(&s[b])
                    || (matches!(s[b], b'-' | b'+') && matches!(s[b - 1], b'e' | b'E')))
            {
                b += 1;
            }
            out.push((a, b));
            i = b;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut s = text.as_bytes().to_vec();
    for m in mutations {
        if s.is_empty() {
            break;
        }
        match *m {
            Mutation::Truncate(i) => s.truncate(i % s.len()),
            Mutation::Replace(i, b) => {
                let k = i % s.len();
                s[k] = b;
            }
            Mutation::Number(i, v) => {
                let n = numbers(&s);
                if !n.is_empty() {
                    let (a, b) = n[i % n.len()];
                    s.splice(a..b, EXTREMES[v % EXTREMES.len()].bytes());
                }
            }
            Mutation::DeleteLine(i) | Mutation::DuplicateLine(i) | Mutation::SwapLines(i, _) => {
                let text = String::from_utf8_lossy(&s).into_owned();
                let mut lines: Vec<&str> = text.lines().collect();
                if lines.is_empty() {
                    continue;
                }
                let len = lines.len();
                let k = i % len;
                match *m {
                    Mutation::DeleteLine(_) => {
                        lines.remove(k);
                    }
                    Mutation::DuplicateLine(_) => lines.insert(k, lines[k]),
                    Mutation::SwapLines(_, j) => lines.swap(k, j % len),
                    _ => {}
                }
                s = lines.join("\n").into_bytes();
            }
        }
    }
    String::from_utf8_lossy(&s).into_owned()
}

fn shipped() -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut out: Vec<(PathBuf, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    out.sort();
    out
}

/// How far a scenario got.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Reached {
    /// Not TOML or not a scenario.
    Parse,
    /// Refused by `build` (a typed error).
    Build,
    /// Built and ran (to `Ok` or a typed error).
    Run,
}

/// Parse, build and (briefly) run; every failure must be a typed error.
fn exercise(base: &Path, text: &str) -> Reached {
    let Ok(mut scenario) = Scenario::from_toml(text) else {
        return Reached::Parse;
    };
    // A few periods only: long or fine-grained runs are the budget's business, tested
    // elsewhere.
    let s = &mut scenario.simulation;
    let full = s.duration;
    s.duration = s.duration.min(20.0 * s.period.abs()).min(0.05);
    s.substeps = s.substeps.min(4);
    // The metric window shrinks with the run, so that a scenario whose window starts late
    // (tac2014_*.toml: after 20 s of 35) still builds and runs. Only a window the full run
    // accepted (finite, inside it) is moved: a mutated, invalid one stays as it is, for
    // `build` to refuse.
    let short = s.duration;
    if let Some(w) = scenario.metrics.window_start.as_mut() {
        if w.is_finite() && *w >= 0.0 && *w < full && *w >= short && full.is_finite() {
            *w *= short / full;
        }
    }
    let Ok(mut built) = scenario.build(base) else {
        return Reached::Build;
    };
    let _ = built.run(&mut |_| {});
    Reached::Run
}

/// The shortening keeps every shipped scenario runnable, so that their mutants are exercised
/// past the build (before the metric window shrank with the run, tac2014_*.toml stopped at
/// the build: a 20 s window in a 0.05 s run).
#[test]
fn every_shipped_scenario_still_runs_when_shortened() {
    for (path, text) in shipped() {
        let base = path.parent().unwrap();
        assert_eq!(
            exercise(base, &text),
            Reached::Run,
            "{} does not run once shortened",
            path.display()
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_shipped_scenarios_never_panic(
        which in any::<usize>(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let files = shipped();
        let (path, text) = &files[which % files.len()];
        let base = path.parent().unwrap();
        let _ = exercise(base, &apply(text, &mutations));
    }
}

/// Every number of every shipped scenario, each replaced by three of the extremes (rotating,
/// so that every extreme lands on many keys).
#[test]
fn every_number_of_the_shipped_scenarios_replaced_by_extremes() {
    let mut k = 0;
    for (path, text) in shipped() {
        let base = path.parent().unwrap();
        for i in 0..numbers(text.as_bytes()).len() {
            for _ in 0..3 {
                k += 1;
                let _ = exercise(base, &apply(&text, &[Mutation::Number(i, k)]));
            }
        }
    }
    assert!(
        k > 300,
        "only {k} replacements: the number scanner is broken"
    );
}
