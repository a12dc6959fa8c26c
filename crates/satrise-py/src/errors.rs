//! The Python exception tree, rooted at `SatriseError`, and the mapping from the Rust crates'
//! typed errors onto it.
//!
//! ```text
//! SatriseError(Exception)
//! +-- GainError(SatriseError, ValueError)      gains or design inputs rejected
//! +-- ShapeError(SatriseError, ValueError)     an array of the wrong shape
//! +-- InputError(SatriseError, ValueError)     NaN/inf, a bad dtype, dt <= 0, M not SPD
//! +-- ScenarioError(SatriseError, ValueError)  a scenario that cannot be parsed or built
//! +-- UrdfError(SatriseError)                  a URDF that cannot be loaded
//! +-- SimulationError(SatriseError)            a run that diverged (.t, .signal)
//! +-- FaultedError(SatriseError)               a controller latched in "faulted"
//! +-- CertificateError(SatriseError)           no SDP certificate (or no `sdp` feature)
//! ```
//!
//! The classes are created once, when the module is imported, with `type(...)`, because
//! pyo3's `create_exception!` cannot give a class two bases.

use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use satrise_core::{Error as CoreError, GainError, Input};
use satrise_sim::robot::RobotError;
use satrise_sim::scenario::ScenarioError;
use satrise_sim::simulate::SimError;

/// The exception classes, in the order of [`Kind`].
static CLASSES: PyOnceLock<Vec<Py<PyType>>> = PyOnceLock::new();

/// One class of the tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The root.
    Satrise,
    /// Gains or design inputs rejected.
    Gain,
    /// An array of the wrong shape.
    Shape,
    /// A bad value: NaN/inf, a wrong dtype, `dt <= 0`, `M` not SPD.
    Input,
    /// A scenario that cannot be parsed or built.
    Scenario,
    /// A URDF that cannot be loaded.
    Urdf,
    /// A run that diverged.
    Simulation,
    /// A controller latched in "faulted".
    Faulted,
    /// No Lyapunov certificate, or an extension built without the `sdp` feature.
    Certificate,
}

/// Name, docstring and whether the class also derives from `ValueError`.
const SPECS: [(Kind, &str, &str, bool); 9] = [
    (
        Kind::Satrise,
        "SatriseError",
        "Base class of every error raised by satrise.",
        false,
    ),
    (
        Kind::Gain,
        "GainError",
        "Gains or gain-design inputs were rejected (NaN, <= 0, infeasible conditions).",
        true,
    ),
    (
        Kind::Shape,
        "ShapeError",
        "An array argument has the wrong shape; the message gives the expected and the actual shape.",
        true,
    ),
    (
        Kind::Input,
        "InputError",
        "An argument has a bad value: NaN or infinity, a non-numeric dtype, dt <= 0, M not symmetric positive definite.",
        true,
    ),
    (
        Kind::Scenario,
        "ScenarioError",
        "A scenario could not be read, parsed or built; the message names the key.",
        true,
    ),
    (
        Kind::Urdf,
        "UrdfError",
        "A URDF robot could not be loaded (missing file, malformed XML, invalid tree or joint names).",
        false,
    ),
    (
        Kind::Simulation,
        "SimulationError",
        "A simulation failed while running. `.t` is the time (s) and `.signal` the signal that became non-finite or the controller input that was refused (None when unknown).",
        false,
    ),
    (
        Kind::Faulted,
        "FaultedError",
        "The controller is latched in mode 'faulted' after an earlier error; call reset().",
        false,
    ),
    (
        Kind::Certificate,
        "CertificateError",
        "No RISE-type Lyapunov certificate (the message names the joint and why), or the extension was built without the `sdp` feature.",
        false,
    ),
];

/// Creates the classes and adds them to `module`.
///
/// # Errors
/// When Python cannot create a class.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    let builtins = py.import("builtins")?;
    let type_ = builtins.getattr("type")?;
    let mut classes: Vec<Py<PyType>> = Vec::with_capacity(SPECS.len());
    for (_, name, doc, value_error) in SPECS {
        let bases = match classes.first() {
            None => PyTuple::new(py, [py.get_type::<PyException>()])?,
            Some(root) if value_error => {
                PyTuple::new(py, [root.bind(py).clone(), py.get_type::<PyValueError>()])?
            }
            Some(root) => PyTuple::new(py, [root.bind(py).clone()])?,
        };
        let ns = PyDict::new(py);
        ns.set_item("__doc__", doc)?;
        ns.set_item("__module__", "satrise")?;
        let cls = type_.call1((name, bases, ns))?.cast_into::<PyType>()?;
        module.add(name, &cls)?;
        classes.push(cls.unbind());
    }
    // A second import (e.g. a sub-interpreter) keeps the first classes.
    let _ = CLASSES.set(py, classes);
    Ok(())
}

/// A new exception of `kind` with `message`.
pub fn new_err(py: Python<'_>, kind: Kind, message: impl Into<String>) -> PyErr {
    let message = message.into();
    let Some(classes) = CLASSES.get(py) else {
        return PyException::new_err(message);
    };
    let index = SPECS.iter().position(|s| s.0 == kind).unwrap_or(0);
    match classes
        .get(index)
        .map(|c| c.bind(py).call1((message.clone(),)))
    {
        Some(Ok(value)) => PyErr::from_value(value),
        Some(Err(e)) => e,
        None => PyException::new_err(message),
    }
}

/// Shorthand: a [`Kind::Shape`] error.
pub fn shape(py: Python<'_>, message: impl Into<String>) -> PyErr {
    new_err(py, Kind::Shape, message)
}

/// Shorthand: a [`Kind::Input`] error.
pub fn input(py: Python<'_>, message: impl Into<String>) -> PyErr {
    new_err(py, Kind::Input, message)
}

/// The Python name of a controller input.
pub fn input_name(input: Input) -> &'static str {
    match input {
        Input::Q => "q",
        Input::QDot => "qdot",
        Input::Qd => "qd",
        Input::QdDot => "qd_dot",
        Input::M => "M",
        Input::MDot => "Mdot",
        Input::Dt => "dt",
        _ => "state",
    }
}

/// The message of a controller error, with the Python names of the inputs.
pub fn core_message(e: CoreError) -> String {
    match e {
        CoreError::NonFinite { input } => format!(
            "{} contains a non-finite value (NaN or infinity)",
            input_name(input)
        ),
        CoreError::DimensionMismatch {
            input,
            expected,
            got,
        } => format!(
            "{} has dimension {got}, expected {expected}",
            input_name(input)
        ),
        other => other.to_string(),
    }
}

/// A controller error as a Python exception.
pub fn core(py: Python<'_>, e: CoreError) -> PyErr {
    let kind = match e {
        CoreError::Faulted => Kind::Faulted,
        CoreError::DimensionMismatch { .. } => Kind::Shape,
        _ => Kind::Input,
    };
    new_err(py, kind, core_message(e))
}

/// A gain error as a Python `GainError`.
pub fn gain(py: Python<'_>, e: GainError) -> PyErr {
    new_err(py, Kind::Gain, e.to_string())
}

/// A robot error as a Python `UrdfError` (or `ShapeError` for a dimension mismatch).
pub fn robot(py: Python<'_>, e: &RobotError) -> PyErr {
    match e {
        RobotError::DimensionMismatch { .. } => shape(py, e.to_string()),
        _ => new_err(py, Kind::Urdf, e.to_string()),
    }
}

/// A `SimulationError` with its `t` and `signal` attributes.
pub fn simulation(py: Python<'_>, message: String, t: Option<f64>, signal: Option<&str>) -> PyErr {
    let err = new_err(py, Kind::Simulation, message);
    let value = err.value(py);
    if value.setattr("t", t).is_err() || value.setattr("signal", signal).is_err() {
        return PyException::new_err("cannot set SimulationError attributes");
    }
    err
}

/// A simulator signal under its Python name (`q'` is `qdot`, `q''` is `qddot`).
pub fn python_signal(signal: &str) -> &str {
    match signal {
        "q'" => "qdot",
        "q''" => "qddot",
        "Vm(q, q') q' + F(q')" => "Vm(q, qdot) qdot + F(qdot)",
        other => other,
    }
}

/// A simulator error: setup problems are `ScenarioError`, failures while running are
/// `SimulationError`.
pub fn sim(py: Python<'_>, e: &SimError) -> PyErr {
    match e {
        SimError::Diverged { t, signal, .. } => {
            let signal = python_signal(signal);
            simulation(py, e.to_string(), Some(*t), Some(signal))
        }
        SimError::Controller { t, source } => {
            let signal = match source {
                CoreError::NonFinite { input } | CoreError::DimensionMismatch { input, .. } => {
                    Some(input_name(*input))
                }
                CoreError::NotSymmetric | CoreError::NotPositiveDefinite => Some("M"),
                CoreError::Overflow { signal } => Some(signal.name()),
                _ => None,
            };
            simulation(
                py,
                format!(
                    "controller error at t = {t:.6} s: {}",
                    core_message(*source)
                ),
                Some(*t),
                signal,
            )
        }
        _ => new_err(py, Kind::Scenario, e.to_string()),
    }
}

/// A scenario error as a Python exception.
pub fn scenario(py: Python<'_>, e: &ScenarioError) -> PyErr {
    match e {
        ScenarioError::Simulation(s) => sim(py, s),
        ScenarioError::Overflow { metric } => simulation(py, e.to_string(), None, Some(metric)),
        ScenarioError::Robot(r) => new_err(py, Kind::Urdf, format!("invalid scenario: plant: {r}")),
        _ => new_err(py, Kind::Scenario, e.to_string()),
    }
}
