//! The extreme inertias of a scenario's plant: per joint, the smallest and largest diagonal
//! entry `M(q)_ii`, and the extreme eigenvalues of `M(q)`, over the region
//! [`crate::admissible::scenario_bounds`] samples `m_lower` on (the box spanned by `q0 +- 1`
//! rad and the desired trajectory `+- 0.1` rad). The per-joint linearisation and its
//! certificate ([`satrise_core::hurwitz`], `certificate`) do not depend on the inertia; the
//! weight `kappa = 2 X[r,r] / m` of `P` in `V_c` does, and these are the `m` it is given at.

use nalgebra::{DMatrix, DVector};

use crate::linalg::symmetric_eigen_range;
use crate::measurement::NoiseRng;
use crate::plant::Plant as _;
use crate::scenario::Built;
use crate::trajectory::{Trajectory as _, TrajectorySample};

/// Extreme inertias over the sampled region.
#[derive(Debug, Clone, PartialEq)]
pub struct InertiaRange {
    /// Per joint, the smallest `M(q)_ii` sampled.
    pub diag_min: DVector<f64>,
    /// Per joint, the largest `M(q)_ii` sampled.
    pub diag_max: DVector<f64>,
    /// The smallest eigenvalue of `M(q)` sampled (`m_lower` of (2) before any safety factor).
    pub eig_min: f64,
    /// The largest eigenvalue of `M(q)` sampled.
    pub eig_max: f64,
}

/// The region of [`crate::admissible::scenario_bounds`] (written again here so that the two
/// stay independent modules): `(lower, upper)` per joint.
fn region(built: &Built) -> (DVector<f64>, DVector<f64>) {
    let n = built.plant.dof();
    let mut lower = &built.options.q0 - DVector::from_element(n, 1.0);
    let mut upper = &built.options.q0 + DVector::from_element(n, 1.0);
    let mut sample = TrajectorySample::new(n);
    let duration = built.options.duration;
    for k in 0..=1000 {
        built
            .trajectory
            .eval(duration * f64::from(k) / 1000.0, &mut sample);
        lower.zip_apply(&sample.q, |l, q| *l = l.min(q - 0.1));
        upper.zip_apply(&sample.q, |u, q| *u = u.max(q + 0.1));
    }
    (lower, upper)
}

/// [`InertiaRange`] over the region's centre and `samples` uniformly random points of it
/// (seeded, reproducible). `None` when the region is not finite or `M` is not finite and
/// symmetric positive definite somewhere.
pub fn scenario_inertia_range(built: &Built, samples: usize, seed: u64) -> Option<InertiaRange> {
    let plant = &built.plant;
    let n = plant.dof();
    let (lower, upper) = region(built);
    if lower
        .iter()
        .zip(upper.iter())
        .any(|(l, u)| !(l.is_finite() && u.is_finite() && l <= u))
    {
        return None;
    }
    let mut ws = plant.workspace();
    let mut rng = NoiseRng::new(seed);
    let mut q = (&lower + &upper) * 0.5;
    let mut m = DMatrix::zeros(n, n);
    let mut scratch = DMatrix::zeros(n, n);
    let mut out = InertiaRange {
        diag_min: DVector::from_element(n, f64::INFINITY),
        diag_max: DVector::from_element(n, f64::NEG_INFINITY),
        eig_min: f64::INFINITY,
        eig_max: f64::NEG_INFINITY,
    };
    for k in 0..=samples {
        if k > 0 {
            for ((qi, l), u) in q.iter_mut().zip(lower.iter()).zip(upper.iter()) {
                *qi = l + (u - l) * rng.uniform_open0();
            }
        }
        plant.mass_matrix(&mut ws, &q, &mut m);
        if m.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let (lo, hi) = symmetric_eigen_range(&m, &mut scratch)?;
        if lo <= 0.0 {
            return None;
        }
        out.eig_min = out.eig_min.min(lo);
        out.eig_max = out.eig_max.max(hi);
        let d = m.diagonal();
        out.diag_min.zip_apply(&d, |x, y| *x = x.min(y));
        out.diag_max.zip_apply(&d, |x, y| *x = x.max(y));
    }
    Some(out)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    #[test]
    fn default_scenario_range_brackets_its_diagonal_and_matches_the_m_lower_estimate() {
        let built = Scenario::default_scenario()
            .unwrap()
            .build(std::path::Path::new("."))
            .unwrap();
        let r = scenario_inertia_range(&built, 2000, 1).unwrap();
        assert_eq!(r.diag_min.len(), 2);
        for i in 0..2 {
            assert!(0.0 < r.diag_min[i] && r.diag_min[i] <= r.diag_max[i]);
            // The eigenvalues of a symmetric matrix bracket its diagonal.
            assert!(r.eig_min <= r.diag_min[i] && r.diag_max[i] <= r.eig_max);
        }
        // The same region, samples and seed as admissible::scenario_bounds.
        let b = crate::admissible::scenario_bounds(&built, 1.0).unwrap();
        assert!((r.eig_min - b.m_lower).abs() <= 1e-12 * b.m_lower);
    }
}
