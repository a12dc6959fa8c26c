//! Which of the paper's assumptions a built scenario breaks by construction, so that
//! reports do not print the gain conditions as "holds" unqualified when the theorem cannot
//! apply.
//!
//! Today one check: Assumption 4 (`M(q)`, hence `Mdot`, is known exactly). It fails when the
//! controller's model (`[model]`: another plant, or `inertia_scale != 1`) has another inertia
//! matrix than the true plant. The check is numerical: `M` of both at a fixed set of
//! configurations, so it covers every plant kind (analytic, n-link, URDF) and ignores model
//! differences that the controller never reads (friction, gravity: Assumption 4 is about `M`
//! only). A payload on the plant that the model lacks fails it the same way.

use nalgebra::{DMatrix, DVector};

use crate::plant::Plant;
use crate::scenario::Built;

/// One assumption of the paper that does not hold for a scenario, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct AssumptionFailure {
    /// The paper's number of the assumption (1-4).
    pub number: u8,
    /// What the assumption says.
    pub statement: &'static str,
    /// Why it fails here.
    pub reason: String,
}

impl std::fmt::Display for AssumptionFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Assumption {} ({}) does not hold: {}",
            self.number, self.statement, self.reason
        )
    }
}

/// The configurations at which `M` is compared: zero and a few spread, irrational-ish
/// joint values (deterministic).
fn probes(n: usize) -> Vec<DVector<f64>> {
    let mut v = vec![DVector::zeros(n)];
    for k in 1..=4_u32 {
        let k = f64::from(k);
        #[allow(clippy::cast_precision_loss)]
        v.push(DVector::from_fn(n, |i, _| {
            (0.731 * k + 0.377 * i as f64).sin() * 1.9
        }));
    }
    v
}

/// The largest relative difference between the inertia matrices of the plant and the
/// controller's model over the probe configurations (`probes`); `None` when they have
/// different sizes.
pub fn inertia_mismatch(built: &Built) -> Option<f64> {
    let n = built.plant.dof();
    if built.model.dof() != n {
        return None;
    }
    let mut ws_p = built.plant.workspace();
    let mut ws_m = built.model.workspace();
    let (mut mp, mut mm) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    let mut worst = 0.0_f64;
    for q in probes(n) {
        built.plant.mass_matrix(&mut ws_p, &q, &mut mp);
        built.model.mass_matrix(&mut ws_m, &q, &mut mm);
        let scale = mp.amax().max(f64::MIN_POSITIVE);
        let d = (&mp - &mm).amax() / scale;
        worst = if d.is_nan() {
            f64::INFINITY
        } else {
            worst.max(d)
        };
    }
    Some(worst)
}

/// The paper's assumptions the built scenario breaks by construction (empty: none found).
/// Relative differences of `M` below `1e-12` count as equal (rounding of a rebuilt model).
pub fn failing_assumptions(built: &Built) -> Vec<AssumptionFailure> {
    let mut out = vec![];
    match inertia_mismatch(built) {
        Some(d) if d <= 1e-12 => {}
        found => out.push(AssumptionFailure {
            number: 4,
            statement: "M(q) is known",
            reason: match found {
                Some(d) => format!(
                    "the controller's model M differs from the plant's by up to {:.1}% \
                     (model mismatch); the conditions (25)-(26) then guarantee nothing",
                    100.0 * d
                ),
                None => "the controller's model has another number of joints".into(),
            },
        }),
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use std::path::Path;

    fn built(extra: &str) -> Built {
        let text = format!("{extra}\n{}", crate::scenario::DEFAULT_SCENARIO);
        Scenario::from_toml(&text)
            .unwrap()
            .build(Path::new("."))
            .unwrap()
    }

    #[test]
    fn the_default_scenario_breaks_no_assumption() {
        assert!(failing_assumptions(&built("")).is_empty());
    }

    #[test]
    fn an_inertia_scale_breaks_assumption_4() {
        let b = built("[model]\ninertia_scale = 1.1");
        let f = failing_assumptions(&b);
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].number, 4);
        assert!(f[0].to_string().contains("Assumption 4"), "{}", f[0]);
        assert!((inertia_mismatch(&b).unwrap() - 0.1).abs() < 1e-12);
    }

    #[test]
    fn a_model_differing_only_in_friction_keeps_assumption_4() {
        let b = built("[model.plant]\nkind = \"two_link\"\nfd = [1.0, 1.0]");
        assert!(failing_assumptions(&b).is_empty());
    }
}
