//! # satrise-py: the Python module `satrise._satrise`
//!
//! pyo3 bindings of the saturated RISE controller (`satrise-core`) and the simulator
//! (`satrise-sim`), built with maturin into the mixed Python package `satrise` (see
//! `python/satrise/`, whose `__init__.py` re-exports this module and adds the plots).
//!
//! Design goals: NumPy in and out; every input checked (shape, dtype, finiteness) before it
//! reaches Rust, so no input can panic; typed exceptions rooted at `SatriseError` (see
//! [`errors`]); simulations and sweeps run with the GIL released, sweeps in parallel with
//! rayon. A plant written in Python (the user's own model) runs in the same loop through
//! [`own_model`], one callback per term and step.
#![allow(clippy::needless_pass_by_value)] // pyo3 extracts arguments by value

pub mod certificate;
pub mod compare;
pub mod controller;
pub mod convert;
pub mod errors;
pub mod fast;
pub mod gains;
pub mod interrupt;
pub mod own_model;
pub mod plants;
pub mod robustness;
pub mod scenario;
pub mod simulate;
pub mod tune;

use pyo3::prelude::*;

/// The module `satrise._satrise`.
#[pymodule]
fn _satrise(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<gains::Gains>()?;
    m.add_class::<gains::ConditionCheck>()?;
    m.add_class::<gains::ConditionReport>()?;
    m.add_class::<gains::Design>()?;
    m.add_function(wrap_pyfunction!(gains::check_conditions, m)?)?;
    m.add_function(wrap_pyfunction!(gains::design_gains, m)?)?;
    m.add_function(wrap_pyfunction!(gains::lyapunov_origin_rate, m)?)?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<plants::Plant>()?;
    m.add_class::<plants::TwoLinkArm>()?;
    m.add_class::<plants::Pendulum>()?;
    m.add_class::<plants::NLinkArm>()?;
    m.add_class::<plants::UrdfRobot>()?;
    m.add_class::<simulate::SimResult>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(own_model::simulate_model, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune, m)?)?;
    m.add_class::<compare::Comparison>()?;
    m.add_function(wrap_pyfunction!(compare::compare_controllers, m)?)?;
    m.add_function(wrap_pyfunction!(robustness::robustness, m)?)?;
    m.add_function(wrap_pyfunction!(robustness::robustness_report, m)?)?;
    m.add_function(wrap_pyfunction!(certificate::certificate, m)?)?;
    m.add_function(wrap_pyfunction!(certificate::has_sdp, m)?)?;
    m.add_function(wrap_pyfunction!(certificate::certify, m)?)?;
    Ok(())
}
