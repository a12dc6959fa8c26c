//! Scenarios from Python: a dict (the TOML file's structure), a TOML path or None (the
//! embedded default), with dotted-key overrides such as `{"controller.beta": 3.0}`.
//!
//! Everything goes through `toml::Value`, so a dict scenario is deserialized by the same
//! serde code as a TOML file (same keys, same defaults, same errors) and floats are carried
//! bit for bit (no text round trip).
//!
//! Why not `pythonize::depythonize` straight into the scenario structs: the dotted-key
//! overrides (`controller.gamma1.1`, `baselines.0.kp`) must first be merged into a tree of
//! values, the base scenario may be a TOML file, and both must then meet one deserializer so
//! that a dict and a file give the same errors; `toml::Value` is that tree with TOML's own
//! types (an integer stays an integer), and the conversion below (`to_toml_at`) is one
//! recursive walk.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use satrise_sim::plant::Plant as _;
use satrise_sim::scenario::{Built, DEFAULT_SCENARIO, Scenario};
use satrise_sim::simulate::{Budget, ControlMode, Storage};
use toml::{Table, Value};

use crate::convert;
use crate::errors::{self, Kind};

/// A scenario ready to build, and the folder relative URDF paths resolve against.
#[derive(Debug, Clone)]
pub struct Source {
    /// The scenario as a TOML value.
    pub value: Value,
    /// Base folder for relative paths.
    pub base: PathBuf,
}

fn scenario_err(py: Python<'_>, message: impl Into<String>) -> PyErr {
    errors::new_err(py, Kind::Scenario, message)
}

/// Deepest nesting of dicts and lists a scenario may have (real ones have three or four
/// levels; a dict that contains itself would otherwise recurse until the stack overflows).
pub const MAX_DEPTH: usize = 64;

/// A Python value as a TOML value; `None` in a dict drops the key.
///
/// # Errors
/// `ScenarioError` naming `key` for a value TOML cannot hold, or nested deeper than
/// [`MAX_DEPTH`].
pub fn to_toml(py: Python<'_>, obj: &Bound<'_, PyAny>, key: &str) -> PyResult<Option<Value>> {
    to_toml_at(py, obj, key, 0)
}

fn to_toml_at(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    key: &str,
    depth: usize,
) -> PyResult<Option<Value>> {
    if depth > MAX_DEPTH {
        let shown: String = key.chars().take(120).collect();
        return Err(scenario_err(
            py,
            format!(
                "{shown}...: nested deeper than {MAX_DEPTH} levels (a dict or list that contains itself?)"
            ),
        ));
    }
    if obj.is_none() {
        return Ok(None);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Some(Value::Boolean(obj.extract()?)));
    }
    if obj.is_instance_of::<PyInt>() {
        return match obj.extract::<i64>() {
            Ok(i) => Ok(Some(Value::Integer(i))),
            Err(_) => Err(scenario_err(py, format!("{key}: integer out of range"))),
        };
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Some(Value::Float(obj.extract()?)));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Some(Value::String(obj.extract()?)));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut t = Table::new();
        for (k, v) in d.iter() {
            let Ok(k) = k.extract::<String>() else {
                return Err(scenario_err(
                    py,
                    format!(
                        "{key}: keys must be strings, got {}",
                        convert::type_name(&k)
                    ),
                ));
            };
            let sub = if key.is_empty() {
                k.clone()
            } else {
                format!("{key}.{k}")
            };
            if let Some(v) = to_toml_at(py, &v, &sub, depth + 1)? {
                t.insert(k, v);
            }
        }
        return Ok(Some(Value::Table(t)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            let v = v?;
            match to_toml_at(py, &v, &format!("{key}[{i}]"), depth + 1)? {
                Some(v) => items.push(v),
                None => {
                    return Err(scenario_err(
                        py,
                        format!("{key}[{i}]: None is not allowed in a list"),
                    ));
                }
            }
        }
        return Ok(Some(Value::Array(items)));
    }
    // NumPy arrays and scalars (and anything else with tolist()).
    if obj.hasattr("tolist")? && obj.hasattr("dtype")? {
        let plain = obj.call_method0("tolist")?;
        return to_toml_at(py, &plain, key, depth + 1);
    }
    // pathlib.Path and other os.PathLike values.
    if obj.hasattr("__fspath__")? {
        let plain = obj.call_method0("__fspath__")?;
        return to_toml_at(py, &plain, key, depth + 1);
    }
    Err(scenario_err(
        py,
        format!(
            "{}: a {} cannot be stored in a scenario (use numbers, strings, lists and dicts)",
            if key.is_empty() { "scenario" } else { key },
            convert::type_name(obj)
        ),
    ))
}

/// Sets (or, for `None`, removes) the dotted `key` in `value`
/// ([`satrise_sim::scenario::set_dotted`], shared with `satrise tune`).
///
/// # Errors
/// `ScenarioError` when a part of the path is not a table.
pub fn set_dotted(
    py: Python<'_>,
    value: &mut Value,
    key: &str,
    new: Option<Value>,
) -> PyResult<()> {
    satrise_sim::scenario::set_dotted(value, key, new).map_err(|e| scenario_err(py, e))
}

fn parse_text(py: Python<'_>, text: &str, what: &str) -> PyResult<Value> {
    text.parse::<Table>()
        .map(Value::Table)
        .map_err(|e| scenario_err(py, format!("invalid scenario {what}: {e}")))
}

/// The scenario given to `simulate`/`sweep`: a dict, a TOML path (str or os.PathLike) or
/// None (the default).
///
/// # Errors
/// `ScenarioError` for an unreadable file, invalid TOML or a value of another type.
pub fn source(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Source> {
    let Some(obj) = scenario.filter(|o| !o.is_none()) else {
        return Ok(Source {
            value: parse_text(py, DEFAULT_SCENARIO, "(default)")?,
            base: PathBuf::from("."),
        });
    };
    if obj.is_instance_of::<PyDict>() {
        let value = to_toml(py, obj, "")?.unwrap_or(Value::Table(Table::new()));
        return Ok(Source {
            value,
            base: PathBuf::from("."),
        });
    }
    if let Ok(path) = obj.extract::<PathBuf>() {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            scenario_err(py, format!("cannot read scenario {}: {e}", path.display()))
        })?;
        return Ok(Source {
            value: parse_text(py, &text, &path.display().to_string())?,
            base: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        });
    }
    Err(errors::input(
        py,
        format!(
            "scenario must be a dict, a path to a TOML file or None, got {}",
            convert::type_name(obj)
        ),
    ))
}

impl Source {
    /// Applies overrides `{dotted.key: value}`.
    ///
    /// # Errors
    /// As [`set_dotted`] and [`to_toml`].
    pub fn apply(&mut self, py: Python<'_>, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        if let Some(o) = overrides {
            for (k, v) in o.iter() {
                let key: String = k.extract()?;
                let new = to_toml(py, &v, &key)?;
                set_dotted(py, &mut self.value, &key, new)?;
            }
        }
        Ok(())
    }

    /// Deserializes the scenario.
    ///
    /// # Errors
    /// `ScenarioError` naming the offending key.
    pub fn scenario(&self, py: Python<'_>) -> PyResult<Scenario> {
        self.value.clone().try_into().map_err(|e: toml::de::Error| {
            scenario_err(
                py,
                format!(
                    "invalid scenario: {}",
                    e.to_string().trim_end().replace('\n', " ")
                ),
            )
        })
    }

    /// Deserializes and builds the scenario.
    ///
    /// # Errors
    /// `ScenarioError` (or `UrdfError`) naming the offending key.
    pub fn build(&self, py: Python<'_>) -> PyResult<Built> {
        let built = self
            .scenario(py)?
            .build(&self.base)
            .map_err(|e| errors::scenario(py, &e))?;
        Ok(built)
    }

    /// Builds the scenario's controller and each of its `[[baselines]]`, as
    /// `satrise compare` does.
    ///
    /// # Errors
    /// `ScenarioError` (or `UrdfError`) naming the offending key.
    pub fn build_comparison(&self, py: Python<'_>) -> PyResult<Vec<Built>> {
        let builds = satrise_sim::compare::build_all(&self.scenario(py)?, &self.base)
            .map_err(|e| errors::scenario(py, &e))?;
        for b in &builds {
            check_budget(py, b, Storage::Memory)?;
        }
        Ok(builds)
    }
}

/// Refuses a run over its [`Budget`] for logs kept in `storage` (an allocation failure aborts
/// the process, so it must not be attempted): the same rule as the CLI's. The work half is
/// checked when the scenario is built.
///
/// # Errors
/// `ScenarioError` naming the keys and the budget.
pub fn check_budget(py: Python<'_>, built: &Built, storage: Storage) -> PyResult<()> {
    let o = &built.options;
    let dt = match o.mode {
        ControlMode::Sampled { period, .. } => period,
        ControlMode::Continuous { step } => step,
    };
    if !(dt.is_finite() && dt > 0.0 && o.duration.is_finite() && o.duration > 0.0) {
        // The simulator reports these itself.
        return Ok(());
    }
    Budget::default()
        .plan(o, built.plant.dof(), storage)
        .map(|_| ())
        .map_err(|e| errors::sim(py, &e))
}
