//! `satrise compare --tune`: every controller of the default scenario (shortened), SatRISE
//! included, tuned with the same small budget, cost and seed, ends below its own gains'
//! cost (SatRISE from admissible gains: the default's fail the Hurwitz test on joint 1, so
//! from them it is tuned from the designer's and its tuned gains are admissible); the same
//! seed gives the same tuning; the tuned gains land where each controller sits in the
//! scenario; the CLI prints and writes them with the table and the CSV.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use std::path::Path;

use satrise_sim::compare_tune::{CompareTuneSpec, tune_all};
use satrise_sim::scenario::DEFAULT_SCENARIO;
use toml::Value;

fn short_default_text() -> String {
    let text = DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 2.0");
    assert_ne!(text, DEFAULT_SCENARIO);
    text
}

fn short_default() -> Value {
    Value::Table(short_default_text().parse::<toml::Table>().unwrap())
}

/// [`short_default`] with saturated RISE gains that pass (23)-(26) and the Hurwitz test.
fn admissible_default() -> Value {
    let mut v = short_default();
    for (key, x) in [
        ("controller.alpha1", 1.0),
        ("controller.alpha3", 100.0),
        ("controller.gamma2", 5.0),
    ] {
        satrise_sim::scenario::set_dotted(&mut v, key, Some(Value::Float(x))).unwrap();
    }
    v
}

#[test]
fn every_controller_improves_from_admissible_gains() {
    let a = tune_all(&admissible_default(), &SPEC, Path::new("."), None, &|_| {}).unwrap();
    assert!(a.tuned[0].result.initial_admissible);
    for t in &a.tuned {
        let r = &t.result;
        assert!(
            r.cost < r.initial_cost,
            "{} ({}): {} vs {}",
            t.table,
            t.kind,
            r.cost,
            r.initial_cost
        );
    }
}

const SPEC: CompareTuneSpec = CompareTuneSpec {
    budget: 9,
    weight: 1e-6,
    seed: 5,
};

#[test]
fn every_controller_improves_deterministically() {
    let v = short_default();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let a = tune_all(&v, &SPEC, Path::new("."), None, &|k| {
        done.fetch_max(k, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(a.tuned.len(), 6);
    let tables: Vec<&str> = a.tuned.iter().map(|t| t.table.as_str()).collect();
    assert_eq!(
        tables,
        [
            "controller",
            "baselines.0",
            "baselines.1",
            "baselines.2",
            "baselines.3",
            "baselines.4"
        ]
    );
    // The default's SatRISE gains fail the Hurwitz test: its tuned gains are admissible ones.
    assert!(!a.tuned[0].result.initial_admissible);
    assert!(a.tuned[0].result.cost < satrise_sim::tune::FAILED_COST);
    for t in &a.tuned {
        let r = &t.result;
        assert!(
            r.evaluations <= SPEC.budget,
            "{}: {}",
            t.table,
            r.evaluations
        );
        assert!(
            !r.initial_admissible || r.cost < r.initial_cost,
            "{} ({}): {} vs {}",
            t.table,
            t.kind,
            r.cost,
            r.initial_cost
        );
        // The tuned values are written where the controller sits.
        for (key, x) in &r.best {
            assert!(key.starts_with(&t.table), "{key}");
            let mut cur = &a.scenario;
            for part in key.split('.') {
                cur = match part.parse::<usize>() {
                    Ok(i) if cur.is_array() => &cur[i],
                    _ => &cur[part],
                };
            }
            assert_eq!(cur.as_float(), Some(*x), "{key}");
        }
    }
    // Every gain of each kind is tuned; limits, gamma1 and anti_windup are kept.
    assert_eq!(a.tuned[0].result.best.len(), 5);
    assert_eq!(
        a.tuned[3].result.best.len(),
        4,
        "pd_feedforward: kp.0, kp.1, kd.0, kd.1"
    );
    assert_eq!(a.tuned[4].result.best.len(), 8);
    assert_eq!(a.tuned[5].result.best.len(), 2);
    assert_eq!(
        a.scenario["controller"]["gamma1"],
        v["controller"]["gamma1"]
    );
    assert_eq!(
        a.scenario["baselines"][1]["anti_windup"].as_bool(),
        Some(true)
    );
    let total: usize = a.tuned.iter().map(|t| t.result.evaluations).sum();
    assert_eq!(done.into_inner(), total);
    let b = tune_all(&v, &SPEC, Path::new("."), None, &|_| {}).unwrap();
    assert_eq!(a, b, "same seed, same tuning");
}

#[test]
fn bad_inputs_name_the_controller() {
    let v = short_default();
    let spec = CompareTuneSpec { budget: 2, ..SPEC };
    let e = tune_all(&v, &spec, Path::new("."), None, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("tune.budget"), "{e}");
    let mut w = v.clone();
    satrise_sim::scenario::set_dotted(&mut w, "baselines.4.kp", Some(Value::Float(-1.0))).unwrap();
    satrise_sim::scenario::set_dotted(&mut w, "baselines.4.kd", Some(Value::Float(0.0))).unwrap();
    let e = tune_all(&w, &SPEC, Path::new("."), None, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("baselines.4") && e.contains("no positive gain"),
        "{e}"
    );
    // Cancelled before it starts: no simulation, a cancellation error.
    let cancel = std::sync::atomic::AtomicBool::new(true);
    let e = tune_all(&v, &SPEC, Path::new("."), Some(&cancel), &|_| {}).unwrap_err();
    assert!(e.to_string().contains("cancel"), "{e}");
}

#[test]
fn the_cli_prints_and_writes_the_tuned_gains() {
    let dir = std::env::temp_dir().join(format!("satrise-compare-tune-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("short.toml");
    std::fs::write(&scenario, short_default_text()).unwrap();
    let out_dir = dir.join("out");
    let args = [
        "compare",
        scenario.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--tune",
        "4",
        "--seed",
        "2",
    ];
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code =
        satrise_sim::cli::main_with(args.iter().map(ToString::to_string), &mut out, &mut err);
    let (out, err) = (
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    );
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        out.contains("Tuned gains") && out.contains("seed 2"),
        "{out}"
    );
    assert!(out.contains("baselines.4.kp = "), "{out}");
    let md = std::fs::read_to_string(out_dir.join("compare.md")).unwrap();
    assert!(
        md.contains("| rise_anti_windup |") && md.contains("Tuned gains"),
        "{md}"
    );
    let csv = std::fs::read_to_string(out_dir.join("compare.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 7, "{csv}");
    assert!(lines[0].starts_with("controller,rms_e1,") && lines[0].contains("torque_variation_1"));
    assert!(lines[1].starts_with("satrise,"));
    let columns = lines[0].split(',').count();
    assert!(
        lines.iter().all(|l| l.split(',').count() == columns),
        "{csv}"
    );
    // The tuned scenario runs and compares as it is.
    let tuned = out_dir.join("tuned.toml");
    let s = satrise_sim::scenario::Scenario::from_file(&tuned).unwrap();
    assert_eq!(s.baselines.len(), 5);
    // --weight without --tune is a usage error.
    let (mut o, mut e) = (Vec::new(), Vec::new());
    let code = satrise_sim::cli::main_with(
        ["compare", "--weight", "1"].iter().map(ToString::to_string),
        &mut o,
        &mut e,
    );
    assert_eq!(code, 2, "{}", String::from_utf8_lossy(&e));
    std::fs::remove_dir_all(&dir).unwrap();
}
