//! `set_dotted` indexes arrays (`baselines.0.kp`, `controller.kp.1`), names the key, the
//! array and its length for an index out of range, refuses a part that is not an index and
//! the removal of an array element; `satrise tune` refuses the baselines' keys (a run does
//! not use them).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use std::path::Path;

use satrise_sim::scenario::{DEFAULT_SCENARIO, set_dotted};
use satrise_sim::tune::{TuneParam, TuneSpec, tune};
use toml::Value;

fn default_value() -> Value {
    Value::Table(DEFAULT_SCENARIO.parse::<toml::Table>().unwrap())
}

#[test]
fn indices_reach_array_entries() {
    let mut v = default_value();
    set_dotted(&mut v, "baselines.0.ks", Some(Value::Float(55.0))).unwrap();
    assert_eq!(v["baselines"][0]["ks"].as_float(), Some(55.0));
    set_dotted(&mut v, "baselines__2__kp__1", Some(Value::Float(123.0))).unwrap();
    assert_eq!(v["baselines"][2]["kp"][1].as_float(), Some(123.0));
    assert_eq!(v["baselines"][2]["kp"][0].as_float(), Some(400.0));
    set_dotted(&mut v, "controller.gamma1.0", Some(Value::Float(25.0))).unwrap();
    assert_eq!(v["controller"]["gamma1"][0].as_float(), Some(25.0));
    // A new key in an entry's table, and its removal.
    set_dotted(
        &mut v,
        "baselines.4.anti_windup",
        Some(Value::Boolean(true)),
    )
    .unwrap();
    assert_eq!(v["baselines"][4]["anti_windup"].as_bool(), Some(true));
    set_dotted(&mut v, "baselines.4.anti_windup", None).unwrap();
    assert!(v["baselines"][4].get("anti_windup").is_none());
    // The result still parses as a scenario.
    let s: satrise_sim::scenario::Scenario = v.try_into().unwrap();
    assert_eq!(s.baselines.len(), 5);
}

#[test]
fn bad_indices_are_named() {
    let mut v = default_value();
    let e = set_dotted(&mut v, "baselines.5.kp", Some(Value::Float(1.0))).unwrap_err();
    assert!(
        e.contains("baselines.5.kp") && e.contains("index 5") && e.contains("5 entries"),
        "{e}"
    );
    let e = set_dotted(&mut v, "controller.gamma1.2", Some(Value::Float(1.0))).unwrap_err();
    assert!(
        e.contains("controller.gamma1.2") && e.contains("controller.gamma1 has 2 entries"),
        "{e}"
    );
    let e = set_dotted(&mut v, "baselines.first.kp", Some(Value::Float(1.0))).unwrap_err();
    assert!(
        e.contains("baselines.first.kp") && e.contains("not an index"),
        "{e}"
    );
    let e = set_dotted(&mut v, "baselines.-1.kp", Some(Value::Float(1.0))).unwrap_err();
    assert!(e.contains("not an index"), "{e}");
    let e = set_dotted(&mut v, "controller.gamma1.0", None).unwrap_err();
    assert!(
        e.contains("controller.gamma1.0") && e.contains("shift"),
        "{e}"
    );
    let e = set_dotted(&mut v, "controller.beta.x", Some(Value::Float(1.0))).unwrap_err();
    assert!(
        e.contains("controller.beta is not a table or an array"),
        "{e}"
    );
    // Nothing was changed by the failed calls.
    assert_eq!(v, default_value());
}

#[test]
fn tune_refuses_the_baselines_keys() {
    let spec = TuneSpec {
        params: vec![TuneParam::parse("baselines.2.kp.0=100:1000").unwrap()],
        budget: 3,
        weight: 1e-6,
        seed: 1,
    };
    let e = tune(&default_value(), &spec, Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("baselines.2.kp.0") && e.contains("compare --tune"),
        "{e}"
    );
}
