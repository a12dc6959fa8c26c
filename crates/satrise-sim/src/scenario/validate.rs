//! How a scenario is checked: one pass over the values the runtime objects would otherwise
//! accept silently (a negative damping, a zero width, a metric window outside the run),
//! shared by TOML files and Python dicts (both arrive as a [`Scenario`]). Each error names its
//! key. Checks that a constructor makes itself (gains, the sensor, URDF robots, the n-link
//! arm) stay with that constructor, so there is one rule per value.

use super::ScenarioError;
use super::spec::{
    AngleUnit, JointTrajectorySpec, ModeSpec, PlantSpec, Scenario, SumTermSpec, TermSpec,
};

fn invalid(key: String, message: &str) -> ScenarioError {
    ScenarioError::Invalid {
        key,
        message: message.into(),
    }
}

/// `x` finite and `>= 0`.
fn nonnegative(key: impl FnOnce() -> String, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(invalid(key(), "must be finite and >= 0"))
    }
}

/// `x` finite and `> 0`.
fn positive(key: impl FnOnce() -> String, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(key(), "must be finite and > 0"))
    }
}

fn finite(key: impl FnOnce() -> String, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(invalid(key(), "must be finite"))
    }
}

/// `pi` only with degrees, and then positive.
fn unit_pi(
    key: &dyn Fn(&str) -> String,
    units: AngleUnit,
    pi: Option<f64>,
) -> Result<(), ScenarioError> {
    match (units, pi) {
        (AngleUnit::Rad, Some(_)) => {
            Err(invalid(key("pi"), "is used only with units = \"degrees\""))
        }
        (AngleUnit::Degrees, Some(p)) => positive(|| key("pi"), p),
        _ => Ok(()),
    }
}

impl Scenario {
    /// Checks the values no constructor checks: the analytic plants' friction, the
    /// trajectory and disturbance terms, the metric window and threshold, and the options
    /// continuous mode ignores.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the first offending key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_plant()?;
        self.validate_trajectory()?;
        self.validate_disturbance()?;
        self.validate_simulation()
    }

    fn validate_plant(&self) -> Result<(), ScenarioError> {
        match &self.plant {
            PlantSpec::TwoLink {
                fd,
                fs,
                friction_sharpness,
                ..
            } => {
                for (name, v) in [("fd", fd), ("fs", fs)] {
                    for (i, x) in v.iter().flatten().enumerate() {
                        nonnegative(|| format!("plant.{name}[{i}]"), *x)?;
                    }
                }
                // k = 0 turns the Coulomb term fs tanh(k q') off, on the analytic arm and on its
                // URDF form alike.
                if let Some(k) = friction_sharpness {
                    nonnegative(|| "plant.friction_sharpness".into(), *k)?;
                }
            }
            PlantSpec::Pendulum {
                viscous, coulomb, ..
            } => {
                nonnegative(|| "plant.viscous".into(), *viscous)?;
                nonnegative(|| "plant.coulomb".into(), *coulomb)?;
            }
            _ => {}
        }
        Ok(())
    }

    fn validate_trajectory(&self) -> Result<(), ScenarioError> {
        for (i, j) in self.trajectory.joints.iter().enumerate() {
            let key = |name: &str| format!("trajectory.joints[{i}].{name}");
            match *j {
                JointTrajectorySpec::Sine {
                    offset,
                    amplitude,
                    omega,
                    phase,
                    start_rate,
                    units,
                    pi,
                    ..
                } => {
                    match (units, pi) {
                        (AngleUnit::Rad, Some(_)) => {
                            return Err(invalid(
                                key("pi"),
                                "is used only with units = \"degrees\"",
                            ));
                        }
                        (AngleUnit::Degrees, Some(p)) => positive(|| key("pi"), p)?,
                        _ => {}
                    }
                    for (name, x) in [
                        ("offset", offset),
                        ("amplitude", amplitude),
                        ("omega", omega),
                        ("phase", phase),
                    ] {
                        finite(|| key(name), x)?;
                    }
                    if let Some(c) = start_rate {
                        nonnegative(|| key("start_rate"), c)?;
                    }
                }
                JointTrajectorySpec::PointToPoint {
                    start,
                    end,
                    t0,
                    duration,
                } => {
                    finite(|| key("start"), start)?;
                    finite(|| key("end"), end)?;
                    finite(|| key("t0"), t0)?;
                    positive(|| key("duration"), duration)?;
                }
                JointTrajectorySpec::Constant { value } => finite(|| key("value"), value)?,
                JointTrajectorySpec::Sum { .. } | JointTrajectorySpec::Sampled { .. } => {
                    self.validate_sum_or_sampled(i, j)?;
                }
            }
        }
        Ok(())
    }

    /// The `sum` and `sampled` trajectory kinds (a sampled file is read and checked when the
    /// scenario is built).
    fn validate_sum_or_sampled(
        &self,
        i: usize,
        j: &JointTrajectorySpec,
    ) -> Result<(), ScenarioError> {
        let key = |name: &str| format!("trajectory.joints[{i}].{name}");
        match *j {
            JointTrajectorySpec::Sum {
                ref terms,
                start_rate,
                units,
                pi,
                ..
            } => {
                unit_pi(&key, units, pi)?;
                if terms.is_empty() {
                    return Err(invalid(key("terms"), "is empty (give at least one term)"));
                }
                for (k, term) in terms.iter().enumerate() {
                    let key = |name: &str| key(&format!("terms[{k}].{name}"));
                    match *term {
                        SumTermSpec::Constant { value } => finite(|| key("value"), value)?,
                        SumTermSpec::Sine {
                            amplitude,
                            omega,
                            phase,
                        } => {
                            finite(|| key("amplitude"), amplitude)?;
                            finite(|| key("omega"), omega)?;
                            finite(|| key("phase"), phase)?;
                        }
                    }
                }
                if let Some(c) = start_rate {
                    nonnegative(|| key("start_rate"), c)?;
                }
            }
            JointTrajectorySpec::Sampled {
                ref times,
                ref values,
                ref file,
                column,
                units,
                pi,
            } => {
                unit_pi(&key, units, pi)?;
                match (times, values, file) {
                    (Some(t), Some(v), None) => {
                        if column.is_some() {
                            return Err(invalid(key("column"), "is used only with file"));
                        }
                        crate::sampled::check_table(t, v)
                            .and_then(|()| {
                                crate::sampled::check_covers(t, self.simulation.duration)
                            })
                            .map_err(|e| invalid(key("times"), &e.0))?;
                    }
                    (None, None, Some(_)) => {}
                    (_, _, Some(_)) => {
                        return Err(invalid(
                            key("file"),
                            "give either file or times and values, not both",
                        ));
                    }
                    (Some(_), None, None) => {
                        return Err(invalid(key("values"), "is missing (times is given)"));
                    }
                    (None, Some(_), None) => {
                        return Err(invalid(key("times"), "is missing (values is given)"));
                    }
                    (None, None, None) => {
                        return Err(invalid(
                            key("times"),
                            "a sampled trajectory needs times and values, or a file",
                        ));
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn validate_disturbance(&self) -> Result<(), ScenarioError> {
        for (i, terms) in self.disturbance.joints.iter().enumerate() {
            for (k, term) in terms.iter().enumerate() {
                let key = |name: &str| format!("disturbance.joints[{i}][{k}].{name}");
                match *term {
                    TermSpec::Constant { amplitude } => finite(|| key("amplitude"), amplitude)?,
                    TermSpec::Sine {
                        amplitude,
                        omega,
                        phase,
                    } => {
                        finite(|| key("amplitude"), amplitude)?;
                        finite(|| key("omega"), omega)?;
                        finite(|| key("phase"), phase)?;
                    }
                    TermSpec::Gaussian {
                        amplitude,
                        center,
                        width,
                    } => {
                        finite(|| key("amplitude"), amplitude)?;
                        finite(|| key("center"), center)?;
                        positive(|| key("width"), width)?;
                    }
                    TermSpec::Bump {
                        amplitude,
                        center,
                        half_width,
                    } => {
                        finite(|| key("amplitude"), amplitude)?;
                        finite(|| key("center"), center)?;
                        positive(|| key("half_width"), half_width)?;
                    }
                }
            }
        }
        Ok(())
    }

    fn validate_simulation(&self) -> Result<(), ScenarioError> {
        let s = &self.simulation;
        if let Some(w) = self.metrics.window_start {
            if !(w.is_finite() && w >= 0.0 && w < s.duration) {
                return Err(invalid(
                    "metrics.window_start".into(),
                    "must be finite, >= 0 and before simulation.duration (the window would be empty)",
                ));
            }
        }
        if let Some(x) = self.metrics.saturation_threshold {
            if !(x.is_finite() && x > 0.0 && x <= 1.0) {
                return Err(invalid(
                    "metrics.saturation_threshold".into(),
                    "must be in (0, 1] (a share of the torque bound)",
                ));
            }
        }
        if s.mode == ModeSpec::Continuous {
            if s.substeps != 1 {
                return Err(invalid(
                    "simulation.substeps".into(),
                    "is not used in continuous mode (its RK4 step is simulation.period)",
                ));
            }
            if s.delay {
                return Err(invalid(
                    "simulation.delay".into(),
                    "is not used in continuous mode (the controller runs on the true state)",
                ));
            }
        }
        Ok(())
    }
}
