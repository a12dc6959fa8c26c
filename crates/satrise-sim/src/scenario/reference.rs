//! How the `kind = "sum"` and `kind = "sampled"` joint trajectories are built (their values
//! are checked in `validate`; a sampled file is read and checked here, naming its key).

use std::path::Path;
use std::sync::Arc;

use super::ScenarioError;
use super::spec::{AngleUnit, JointTrajectorySpec, StartOn, SumTermSpec};
use crate::sampled::{CubicSpline, check_covers, read_table};
use crate::trajectory::JointSpec;
use crate::trajectory_sum::{SumOfTerms, SumTerm};

fn scale(units: AngleUnit, pi: Option<f64>) -> f64 {
    match units {
        AngleUnit::Rad => 1.0,
        AngleUnit::Degrees => pi.unwrap_or(std::f64::consts::PI) / 180.0,
    }
}

/// Joint `i`'s trajectory from a `sum` or `sampled` spec (other kinds are built in `build`);
/// relative files are read from `base`, and a table must cover `[0, duration]`.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming `trajectory.joints[i].<key>`.
pub(super) fn build_joint(
    i: usize,
    spec: &JointTrajectorySpec,
    base: &Path,
    duration: f64,
) -> Result<JointSpec, ScenarioError> {
    let key = |name: &str| format!("trajectory.joints[{i}].{name}");
    let invalid = |name: &str, message: String| ScenarioError::Invalid {
        key: key(name),
        message,
    };
    match spec {
        JointTrajectorySpec::Sum {
            terms,
            start_rate,
            start_on,
            units,
            pi,
        } => Ok(JointSpec::Sum(SumOfTerms {
            terms: terms
                .iter()
                .map(|t| match *t {
                    SumTermSpec::Constant { value } => SumTerm::Constant(value),
                    SumTermSpec::Sine {
                        amplitude,
                        omega,
                        phase,
                    } => SumTerm::Sine {
                        amplitude,
                        omega,
                        phase,
                    },
                })
                .collect(),
            start_rate: *start_rate,
            whole: *start_on == StartOn::Whole,
            scale: scale(*units, *pi),
        })),
        JointTrajectorySpec::Sampled {
            times,
            values,
            file,
            column,
            units,
            pi,
        } => {
            let (times, values, name) = match (times, values, file) {
                (Some(t), Some(v), None) => (t.clone(), v.clone(), "times"),
                (None, None, Some(f)) => {
                    let (t, v) = read_table(&base.join(f), column.unwrap_or(1))
                        .map_err(|e| invalid("file", e.0))?;
                    (t, v, "file")
                }
                // validate() refuses the other combinations, naming the key.
                _ => {
                    return Err(invalid(
                        "times",
                        "a sampled trajectory needs times and values, or a file".into(),
                    ));
                }
            };
            let k = scale(*units, *pi);
            let values: Vec<f64> = values.iter().map(|v| k * v).collect();
            let spline = CubicSpline::new(&times, &values).map_err(|e| invalid(name, e.0))?;
            check_covers(&times, duration).map_err(|e| invalid(name, e.0))?;
            Ok(JointSpec::Sampled(Arc::new(spline)))
        }
        _ => Err(invalid(
            "kind",
            "is built with the other trajectory kinds".into(),
        )),
    }
}
