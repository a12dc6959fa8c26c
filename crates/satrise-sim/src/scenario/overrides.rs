//! Dotted-key overrides of a scenario's TOML value (`controller.beta`, `simulation__q0`),
//! shared by Python's `simulate`/`sweep` overrides and `satrise tune`.

use toml::{Table, Value};

/// Sets (or, for `None`, removes) the dotted `key` in `value`, creating tables on the way.
/// `simulation.q0` and `simulation__q0` are the same key. A part that meets an array is an
/// index into it: `baselines.0.kp` is the first `[[baselines]]` entry's `kp`,
/// `controller.gamma1.1` the second joint's torque bound.
///
/// # Errors
/// A message naming the key when it is empty, has an empty part, a part of its path is
/// neither a table nor an array, an index is not a number or is out of range (naming the
/// array and its length), or `None` would remove an array element (the later entries would
/// shift).
///
/// # Example
/// ```
/// use satrise_sim::scenario::set_dotted;
/// let mut v: toml::Value = toml::from_str("[[baselines]]\nkp = [400.0, 100.0]").unwrap();
/// set_dotted(&mut v, "controller.beta", Some(toml::Value::Float(3.0))).unwrap();
/// assert_eq!(v["controller"]["beta"].as_float(), Some(3.0));
/// set_dotted(&mut v, "baselines.0.kp.1", Some(toml::Value::Float(50.0))).unwrap();
/// assert_eq!(v["baselines"][0]["kp"][1].as_float(), Some(50.0));
/// assert!(set_dotted(&mut v, "controller.beta.x", None).is_err());
/// let e = set_dotted(&mut v, "baselines.3.kp", None).unwrap_err();
/// assert!(e.contains("baselines.3") && e.contains("1 entry"), "{e}");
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
        let here = || parts.get(..i).unwrap_or(&[]).join(".");
        cur = match cur {
            Value::Table(t) => t
                .entry((*part).to_string())
                .or_insert_with(|| Value::Table(Table::new())),
            Value::Array(a) => {
                let j = index(&key, &here(), part, a.len())?;
                a.get_mut(j)
                    .ok_or_else(|| format!("cannot override {key}"))?
            }
            _ => {
                return Err(format!(
                    "cannot override {key}: {} is not a table or an array",
                    here()
                ));
            }
        };
    }
    match cur {
        Value::Table(t) => match new {
            Some(v) => {
                t.insert((*last).to_string(), v);
            }
            None => {
                t.remove(*last);
            }
        },
        Value::Array(a) => {
            let j = index(&key, &path.join("."), last, a.len())?;
            let Some(v) = new else {
                return Err(format!(
                    "cannot remove {key}: removing an array element would shift the later ones"
                ));
            };
            let slot = a
                .get_mut(j)
                .ok_or_else(|| format!("cannot override {key}"))?;
            *slot = v;
        }
        _ => {
            return Err(format!(
                "cannot override {key}: {} is not a table or an array",
                path.join(".")
            ));
        }
    }
    Ok(())
}

/// `part` of `key` as an index into the array `array` of `len` entries.
fn index(key: &str, array: &str, part: &str, len: usize) -> Result<usize, String> {
    let entries = if len == 1 { "entry" } else { "entries" };
    match part.parse::<usize>() {
        Ok(j) if j < len => Ok(j),
        Ok(j) => Err(format!(
            "cannot override {key}: index {j} is out of range, {array} has {len} {entries}"
        )),
        Err(_) => Err(format!(
            "cannot override {key}: {array} is an array, {part:?} is not an index (0, 1, ...)"
        )),
    }
}
