//! Estimating the bounds the gain conditions need, by sampling the plant's model:
//! `m_lower` (2) over a region of joint space, and zeta_Nd1, zeta_Nd2 (22) along a desired
//! trajectory and disturbance. Fed to the core's gain designer, they take a user from
//! "torque limits + robot + trajectory" to gains whose sufficient conditions hold (for the
//! sampled bounds: sampling can miss a worse point, so a safety factor is applied).

use nalgebra::{DMatrix, DVector};
use satrise_core::{Bounds, Design, DesignSpec, GainError, design_gains};

use crate::disturbance::{Disturbance, DisturbanceSample};
use crate::linalg::symmetric_eigen_range;
use crate::measurement::NoiseRng;
use crate::plant::Plant;
use crate::trajectory::{Trajectory, TrajectorySample};

/// Finite-difference step (s) for `Sd'` and `Sd''` in [`NdEvaluator`].
pub const ND_STEP: f64 = 1e-4;

/// Evaluates `Nd = d/dt (Sd + d)` and `Nd'` at a time, where
/// `Sd = M(qd) qd'' + Vm(qd, qd') qd' + G(qd) + F(qd')` is the plant's inverse dynamics along
/// the desired trajectory: `Sd'`, `Sd''` by central differences of step [`ND_STEP`], `d'`,
/// `d''` analytic. Buffers are allocated once.
pub struct NdEvaluator<W> {
    ws: W,
    reference: TrajectorySample,
    dist: DisturbanceSample,
    sd: [DVector<f64>; 3],
    /// `Nd` at the last evaluation.
    pub nd: DVector<f64>,
    /// `Nd'` at the last evaluation.
    pub nd_dot: DVector<f64>,
}

impl<W> NdEvaluator<W> {
    /// Buffers for a plant with `n` joints and its workspace.
    pub fn new(n: usize, ws: W) -> Self {
        let v = || DVector::zeros(n);
        Self {
            ws,
            reference: TrajectorySample::new(n),
            dist: DisturbanceSample::new(n),
            sd: [v(), v(), v()],
            nd: v(),
            nd_dot: v(),
        }
    }

    /// Evaluates `Nd(t)` and `Nd'(t)` into [`NdEvaluator::nd`] and [`NdEvaluator::nd_dot`]:
    /// `Sd'`, `Sd''` in closed form where the plant has one
    /// ([`Plant::desired_dynamics_rates`]), else by central differences of step [`ND_STEP`].
    pub fn eval<P: Plant<Workspace = W>>(
        &mut self,
        plant: &P,
        trajectory: &dyn Trajectory,
        disturbance: &dyn Disturbance,
        t: f64,
    ) {
        self.eval_with(plant, trajectory, disturbance, t, None);
    }

    /// [`NdEvaluator::eval`] with the trajectory's sample at `t` given when the caller has
    /// it already (`reference`, which must be `trajectory` at `t`).
    pub fn eval_with<P: Plant<Workspace = W>, Di: Disturbance + ?Sized>(
        &mut self,
        plant: &P,
        trajectory: &dyn Trajectory,
        disturbance: &Di,
        t: f64,
        reference: Option<&TrajectorySample>,
    ) {
        // A given sample is read where it is (the monitor's hot path: no copy); otherwise
        // the trajectory is evaluated into our own.
        let reference = if let Some(r) = reference {
            r
        } else {
            trajectory.eval(t, &mut self.reference);
            &self.reference
        };
        let [sd_dot, sd_ddot, _] = &mut self.sd;
        if !plant.desired_dynamics_rates(&mut self.ws, reference, sd_dot, sd_ddot) {
            Self::differentiate(
                &mut self.ws,
                &mut self.sd,
                &mut self.reference,
                plant,
                trajectory,
                t,
            );
        }
        disturbance.eval(t, &mut self.dist);
        let [sd_dot, sd_ddot, _] = &self.sd;
        // Slices: nalgebra's matrix iterators are strided and cost more than the sums here.
        for ((nd, a), d1) in self
            .nd
            .as_mut_slice()
            .iter_mut()
            .zip(sd_dot.as_slice())
            .zip(self.dist.dd.as_slice())
        {
            *nd = a + d1;
        }
        for ((ndd, b), d2) in self
            .nd_dot
            .as_mut_slice()
            .iter_mut()
            .zip(sd_ddot.as_slice())
            .zip(self.dist.ddd.as_slice())
        {
            *ndd = b + d2;
        }
    }

    /// `Sd'` and `Sd''` at `t` by central differences into `sd[0]`, `sd[1]`; leaves
    /// `reference` at `t`.
    fn differentiate<P: Plant<Workspace = W>>(
        ws: &mut W,
        sd: &mut [DVector<f64>; 3],
        reference: &mut TrajectorySample,
        plant: &P,
        trajectory: &dyn Trajectory,
        t: f64,
    ) {
        // t - h, t + h, then t last, so that `reference` is the sample at t.
        let [minus, plus, mid] = sd;
        for (sd, dt) in [
            (&mut *minus, -ND_STEP),
            (&mut *plus, ND_STEP),
            (&mut *mid, 0.0),
        ] {
            trajectory.eval(t + dt, reference);
            plant.inverse_dynamics(ws, &reference.q, &reference.qd, &reference.qdd, sd);
        }
        let h = ND_STEP;
        // Into sd[0] (Sd') and sd[1] (Sd''), in place: each entry reads only its own index.
        for ((a, c), b) in minus.iter_mut().zip(plus.iter_mut()).zip(mid.iter()) {
            let (lo, hi) = (*a, *c);
            *a = (hi - lo) / (2.0 * h);
            *c = (hi - 2.0 * b + lo) / (h * h);
        }
    }

    /// The plant workspace (for other evaluations between calls).
    pub fn workspace_mut(&mut self) -> &mut W {
        &mut self.ws
    }

    /// The desired trajectory sample at the last time this evaluator evaluated the trajectory
    /// itself (a sample given to [`NdEvaluator::eval_with`] is not copied here).
    pub fn reference(&self) -> &TrajectorySample {
        &self.reference
    }
}

/// The smallest eigenvalue of `M(q)` over `samples` uniformly random points of the box
/// `lower <= q <= upper` plus its centre (seeded, reproducible). Returns `None` when sizes
/// mismatch, the box is empty or not finite, or `M` is not finite somewhere.
pub fn estimate_m_lower<P: Plant>(
    plant: &P,
    lower: &DVector<f64>,
    upper: &DVector<f64>,
    samples: usize,
    seed: u64,
) -> Option<f64> {
    let n = plant.dof();
    if lower.len() != n || upper.len() != n {
        return None;
    }
    if lower
        .iter()
        .zip(upper.iter())
        .any(|(l, u)| !(l.is_finite() && u.is_finite() && l <= u))
    {
        return None;
    }
    let mut ws = plant.workspace();
    let mut rng = NoiseRng::new(seed);
    let mut q = (lower + upper) * 0.5;
    let mut m = DMatrix::zeros(n, n);
    let mut scratch = DMatrix::zeros(n, n);
    let mut min = f64::INFINITY;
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
        let (lo, _) = symmetric_eigen_range(&m, &mut scratch)?;
        min = min.min(lo);
    }
    Some(min)
}

/// Max `||Nd||` and `||Nd'||` over `t = 0, dt, ..., t_end` (zeta_Nd1, zeta_Nd2 of (22)).
pub fn estimate_nd_bounds<P: Plant>(
    plant: &P,
    trajectory: &dyn Trajectory,
    disturbance: &dyn Disturbance,
    t_end: f64,
    dt: f64,
) -> (f64, f64) {
    let mut ev = NdEvaluator::new(plant.dof(), plant.workspace());
    let (mut z1, mut z2) = (0.0_f64, 0.0_f64);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let steps = if dt > 0.0 && t_end.is_finite() {
        (t_end / dt).ceil().max(0.0) as usize
    } else {
        0
    };
    for k in 0..=steps {
        #[allow(clippy::cast_precision_loss)]
        let t = (k as f64 * dt).min(t_end);
        ev.eval(plant, trajectory, disturbance, t);
        z1 = z1.max(ev.nd.norm());
        z2 = z2.max(ev.nd_dot.norm());
    }
    (z1, z2)
}

/// Estimates the bounds (`m_lower` over `[lower, upper]`, zeta_Nd1/2 along the trajectory
/// over `[0, t_end]`), multiplies the zeta_Nd by `safety >= 1` and divides `m_lower` by it,
/// then designs gains for the torque limits `gamma1` with `spec` (its `bounds` are replaced).
///
/// # Errors
/// [`GainError`] from the designer, or [`GainError::NonFinite`] for `m_lower` when the
/// region is invalid or `M` is not finite there.
#[allow(clippy::too_many_arguments)]
pub fn design_for_plant<P: Plant>(
    plant: &P,
    trajectory: &dyn Trajectory,
    disturbance: &dyn Disturbance,
    t_end: f64,
    lower: &DVector<f64>,
    upper: &DVector<f64>,
    gamma1: DVector<f64>,
    safety: f64,
    spec: &DesignSpec<f64>,
) -> Result<(Bounds<f64>, Design<f64, nalgebra::Dyn>), GainError> {
    let m_lower = estimate_m_lower(plant, lower, upper, 2000, 1).ok_or(GainError::NonFinite {
        param: satrise_core::Param::MLower,
    })?;
    let (z1, z2) = estimate_nd_bounds(plant, trajectory, disturbance, t_end, 1e-3);
    let s = if safety.is_finite() && safety >= 1.0 {
        safety
    } else {
        1.0
    };
    let bounds = Bounds {
        m_lower: m_lower / s,
        zeta_nd1: z1 * s,
        zeta_nd2: z2 * s,
    };
    let design = design_gains(gamma1, &DesignSpec { bounds, ..*spec })?;
    Ok((bounds, design))
}
