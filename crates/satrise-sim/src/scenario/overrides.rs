//! Dotted-key overrides of a scenario's TOML value (`controller.beta`, `simulation__q0`),
//! shared by Python's `simulate`/`sweep` overrides and `satrise tune`.

use toml::{Table, Value};

/// Sets (or, for `None`, removes) the dotted `key` in `value`, creating tables on the way.
/// `simulation.q0` and `simulation__q0` are the same key.
///
/// # Errors
/// A message naming the key when it is empty, has an empty part, or a part of its path is
/// not a table.
///
/// # Example
/// ```
/// use satrise_sim::scenario::set_dotted;
/// let mut v = toml::Value::Table(toml::Table::new());
/// set_dotted(&mut v, "controller.beta", Some(toml::Value::Float(3.0))).unwrap();
/// assert_eq!(v["controller"]["beta"].as_float(), Some(3.0));
/// assert!(set_dotted(&mut v, "controller.beta.x", None).is_err());
/// ```
pub fn set_dotted(value: &mut Value, key: &str, new: Option<Value>) -> Result<(), String> {
    let key = key.replace("__", ".");
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!(
            "override key {key:?} is empty or has an empty part"
        ));
    }
    let Some((last, path)) = parts.split_last() else {
        return Err("empty override key".into());
    };
    let mut cur = value;
    for (i, part) in path.iter().enumerate() {
        let Value::Table(t) = cur else {
            return Err(format!(
                "cannot override {key}: {} is not a table",
                parts.get(..i).unwrap_or(&[]).join(".")
            ));
        };
        cur = t
            .entry((*part).to_string())
            .or_insert_with(|| Value::Table(Table::new()));
    }
    let Value::Table(t) = cur else {
        return Err(format!(
            "cannot override {key}: {} is not a table",
            path.join(".")
        ));
    };
    match new {
        Some(v) => {
            t.insert((*last).to_string(), v);
        }
        None => {
            t.remove(*last);
        }
    }
    Ok(())
}
