//! The Lyapunov monitor: `V_L(t)` (31) and `P(t)` (29) of the paper along a run, computed
//! from the plant's truth model, as a numerical check of the proof.
//!
//! ```text
//! V_L = sum ln cosh(e1_i) + sum ln cosh(e2_i) + 1/2 e2'e2 + 1/2 r' M r + 1/2 s's + P
//! P'  = -r' (Nd - beta G1 sgn(e2)),   P(0) = beta sum gamma1_i |e2_i(0)| - e2(0)' Nd(0)
//! r   = e2' + a2 Tanh(e2) + a3 e2,    e2' = e1'' + a1 Sech2(e1) e1' + s'
//! Nd  = d/dt (Sd + d),                Sd = M(qd) qd'' + Vm(qd, qd') qd' + G(qd) + F(qd')
//! ```
//!
//! `q''` is known in simulation, so `r` is computable. `Sd'` and `Sd''` are central finite
//! differences in time of the plant's inverse dynamics along the desired trajectory (step
//! `1e-4` s); `d'`, `d''` are analytic. `P` is integrated by parts as in the paper's Appendix
//! (43), so that only continuous functions of `e2` are integrated (trapezoid rule between
//! samples): the sgn term becomes `beta sum gamma1_i |e2_i|`, exact even when `e2` chatters.
//!
//! (25)-(26) make `P >= 0` but do not make `V_L` non-increasing: see [`crate::lyapunov`] and
//! `docs/lyapunov.md`. The report carries [`MonitorReport::origin_rate`], the local analysis
//! for the gains and the inertia range seen, so that a reported rise can be told apart from a
//! numerical one.

use nalgebra::{DMatrix, DVector, Dyn};
use satrise_core::math::{ln_cosh, sech2_from_tanh, tanh};
use satrise_core::{Bounds, ConditionReport, Gains, State, check_conditions};

use crate::bounds::NdEvaluator;
use crate::disturbance::Disturbance;
use crate::linalg::symmetric_eigen_range;
use crate::lyapunov::origin_rate_of;
use crate::plant::Plant;
use crate::trajectory::{Trajectory, TrajectorySample};

/// The truth the monitor evaluates against.
pub struct Truth<'a, P: Plant, Di: ?Sized = dyn Disturbance> {
    /// The true plant.
    pub plant: &'a P,
    /// The desired trajectory.
    pub trajectory: &'a dyn Trajectory,
    /// The disturbance.
    pub disturbance: &'a Di,
    /// The trajectory's sample at the observed time, when the caller has it (saves
    /// evaluating it again); `None` evaluates `trajectory`.
    pub reference: Option<&'a TrajectorySample>,
}

/// What the monitor found.
#[derive(Debug, Clone, PartialEq)]
pub struct MonitorReport {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// `V_L(t)` (31).
    pub v_l: Vec<f64>,
    /// `P(t)` (29).
    pub p: Vec<f64>,
    /// `||Nd(t)||`.
    pub nd_norm: Vec<f64>,
    /// `||Nd'(t)||`.
    pub nd_dot_norm: Vec<f64>,
    /// Relative tolerance used: a step counts as an increase of `V_L` when
    /// `V_L(t_k+1) - V_L(t_k) > tolerance * V_L(0)`, and `P` as negative below
    /// `-tolerance * V_L(0)`.
    pub tolerance: f64,
    /// Smallest `P` and when.
    pub p_min: (f64, f64),
    /// Whether `P >= 0` held within the tolerance at every sample.
    pub p_nonnegative: bool,
    /// Largest one-step increase of `V_L` and when (the step's start time).
    pub v_increase_max: (f64, f64),
    /// Number of steps where `V_L` increased beyond the tolerance, not counting steps with
    /// the controller state at its clamp (`|w_i| = 1` at either end): there `u' = gamma1 h`
    /// no longer holds and the proof's derivative of `V_L` does not apply.
    pub v_increases: usize,
    /// Steps where `V_L` increased beyond the tolerance while the clamp was active.
    pub v_increases_clamped: usize,
    /// Samples with the state at its clamp.
    pub clamped_samples: usize,
    /// First time `V_L` increased beyond the tolerance, if ever.
    pub first_v_increase: Option<f64>,
    /// Whether `V_L` was non-increasing within the tolerance.
    pub v_non_increasing: bool,
    /// The bounds measured along the run: smallest eigenvalue of `M(q)` seen, max `||Nd||`,
    /// max `||Nd'||` (estimates of `m_lower`, zeta_Nd1, zeta_Nd2 for this run only).
    pub measured_bounds: Bounds<f64>,
    /// Largest eigenvalue of `M(q)` seen along the run.
    pub m_upper: f64,
    /// [`crate::lyapunov::origin_rate_of`] for these gains at the smallest and the largest
    /// eigenvalue of `M` seen, the larger of the two (the worst joint's `gamma1`). Positive
    /// means `V_L` can increase near the origin whatever the run (exact for a constant-inertia
    /// joint without Coriolis, gravity and friction, an indication otherwise).
    pub origin_rate: f64,
    /// The zeta used for the conditions (the middle of the admissible interval when it
    /// exists).
    pub zeta: f64,
    /// (23)-(26) for the gains and the measured bounds.
    pub conditions: Option<ConditionReport<f64>>,
}

impl MonitorReport {
    /// The series as CSV: a header `t,v_l,p,nd_norm,nd_dot_norm`, then one row per sample in
    /// Rust's shortest round-trip number form.
    pub fn to_csv(&self) -> String {
        use core::fmt::Write as _;
        let mut out = String::from("t,v_l,p,nd_norm,nd_dot_norm\n");
        let rows = self
            .t
            .iter()
            .zip(&self.v_l)
            .zip(&self.p)
            .zip(self.nd_norm.iter().zip(&self.nd_dot_norm));
        for (((t, v), p), (nd, ndd)) in rows {
            let _ = writeln!(out, "{t:?},{v:?},{p:?},{nd:?},{ndd:?}");
        }
        out
    }

    /// Whether the run is consistent with the proof: conditions hold, `P >= 0`, `V_L`
    /// non-increasing (all within the tolerance).
    pub fn consistent(&self) -> bool {
        self.p_nonnegative
            && self.v_non_increasing
            && self
                .conditions
                .as_ref()
                .is_some_and(ConditionReport::all_hold)
    }
}

/// One sample of the monitor's series, handed to a [`crate::sink::Sink`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonitorRow {
    /// Time in s.
    pub t: f64,
    /// `V_L(t)` (31).
    pub v_l: f64,
    /// `P(t)` (29).
    pub p: f64,
    /// `||Nd(t)||`.
    pub nd_norm: f64,
    /// `||Nd'(t)||`.
    pub nd_dot_norm: f64,
}

impl MonitorRow {
    /// The row's values in the order of [`crate::sink::MONITOR_CSV_HEADER`]'s columns (the
    /// CSV and `.npy` writers both take them from here).
    pub fn values(&self) -> [f64; 5] {
        [self.t, self.v_l, self.p, self.nd_norm, self.nd_dot_norm]
    }
}

/// Accumulates the monitor along a run. It keeps running aggregates only (memory
/// independent of the duration); each sample's values are returned by
/// [`LyapunovMonitor::observe`] for a sink to store or stream.
pub struct LyapunovMonitor<W> {
    gains: Gains<f64, Dyn>,
    e1: DVector<f64>,
    e1d: DVector<f64>,
    e2: DVector<f64>,
    r: DVector<f64>,
    mr: DVector<f64>,
    nd: NdEvaluator<W>,
    m: DMatrix<f64>,
    eig_scratch: DMatrix<f64>,
    last_pdot: Option<f64>,
    p_integral: f64,
    last_clamped: bool,
    p: f64,
    m_lower: f64,
    m_upper: f64,
    /// The previous sample's `(t, V_L)`, and `V_L(0)`.
    prev: Option<(f64, f64)>,
    v0: Option<f64>,
    zeta_nd1: f64,
    zeta_nd2: f64,
    report: MonitorReport,
}

fn zeta_for(gains: &Gains<f64, Dyn>) -> f64 {
    let g = gains.gamma1_max();
    let a3 = gains.alpha3();
    if a3 > 0.5 {
        let upper = 4.0 * (a3 - 0.5) / (g * g);
        let lower = 1.0 / gains.gamma2();
        (upper * lower).sqrt().sqrt()
    } else {
        (2.0 / g).sqrt()
    }
}

impl<W> LyapunovMonitor<W> {
    /// A monitor for a plant with the controller's gains; default tolerance `1e-4`.
    pub fn new<P: Plant<Workspace = W>>(plant: &P, gains: &Gains<f64, Dyn>) -> Self {
        let n = plant.dof();
        let v = || DVector::zeros(n);
        Self {
            gains: gains.clone(),
            e1: v(),
            e1d: v(),
            e2: v(),
            r: v(),
            mr: v(),
            nd: NdEvaluator::new(n, plant.workspace()),
            m: DMatrix::zeros(n, n),
            eig_scratch: DMatrix::zeros(n, n),
            last_pdot: None,
            p_integral: 0.0,
            last_clamped: false,
            p: 0.0,
            m_lower: f64::INFINITY,
            m_upper: 0.0,
            prev: None,
            v0: None,
            zeta_nd1: 0.0,
            zeta_nd2: 0.0,
            report: MonitorReport {
                t: vec![],
                v_l: vec![],
                p: vec![],
                nd_norm: vec![],
                nd_dot_norm: vec![],
                tolerance: 1e-4,
                p_min: (f64::INFINITY, 0.0),
                p_nonnegative: true,
                v_increase_max: (f64::NEG_INFINITY, 0.0),
                v_increases: 0,
                v_increases_clamped: 0,
                clamped_samples: 0,
                first_v_increase: None,
                v_non_increasing: true,
                measured_bounds: Bounds {
                    m_lower: 0.0,
                    zeta_nd1: 0.0,
                    zeta_nd2: 0.0,
                },
                m_upper: 0.0,
                origin_rate: f64::NAN,
                zeta: zeta_for(gains),
                conditions: None,
            },
        }
    }

    /// Adds the sample at `t` with the true state, the true acceleration and the
    /// controller's state; returns the sample's row of the series.
    #[allow(clippy::too_many_arguments, clippy::similar_names)]
    pub fn observe<P: Plant<Workspace = W>, Di: Disturbance + ?Sized>(
        &mut self,
        truth: &Truth<'_, P, Di>,
        t: f64,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        state: &State<f64, Dyn>,
    ) -> MonitorRow {
        self.nd.eval_with(
            truth.plant,
            truth.trajectory,
            truth.disturbance,
            t,
            truth.reference,
        );
        let g = &self.gains;
        let (a1, a2, a3, g2, beta) = (g.alpha1(), g.alpha2(), g.alpha3(), g.gamma2(), g.beta());
        let r = self.nd.reference();
        let mut sum_lc = 0.0;
        let mut s_sq = 0.0;
        // P by parts (the Appendix's (43)): with r = e2' + a2 Tanh(e2) + a3 e2 and
        // sgn(e2_i) e2_i' = d|e2_i|/dt,
        //   P(t) = beta sum g_i |e2_i(t)| - e2(t)' Nd(t)
        //        + int_0^t [beta sum g_i (a2 |tanh e2_i| + a3 |e2_i|) + e2' Nd' - (a2 Tanh(e2) + a3 e2)' Nd].
        // Every integrand is continuous in e2: no sgn and no r, so sampling a chattering e2
        // integrates exactly what (29) means in Filippov's sense.
        let mut boundary = 0.0;
        let mut integrand = 0.0;
        for i in 0..q.len() {
            let at = |v: &DVector<f64>| v.get(i).copied().unwrap_or(0.0);
            let e1 = at(&r.q) - at(q);
            let e1d = at(&r.qd) - at(qdot);
            let e1dd = at(&r.qdd) - at(qddot);
            let s = at(&state.s);
            let gi = at(g.gamma1());
            let t1 = tanh(e1);
            let e2 = e1d + a1 * t1 + s;
            let sdot = -gi * e2 + t1 - g2 * s;
            let e2d = e1dd + a1 * sech2_from_tanh(t1) * e1d + sdot;
            let t2 = tanh(e2);
            let ri = e2d + a2 * t2 + a3 * e2;
            sum_lc += ln_cosh(e1) + ln_cosh(e2) + 0.5 * e2 * e2;
            s_sq += s * s;
            let nd = at(&self.nd.nd);
            let nd_dot = at(&self.nd.nd_dot);
            boundary += beta * gi * e2.abs() - e2 * nd;
            integrand += beta * gi * (a2 * t2.abs() + a3 * e2.abs()) + e2 * nd_dot
                - (a2 * t2 + a3 * e2) * nd;
            if let (Some(x), Some(y), Some(z)) =
                (self.e1.get_mut(i), self.e2.get_mut(i), self.r.get_mut(i))
            {
                *x = e1;
                *y = e2;
                *z = ri;
            }
            if let Some(x) = self.e1d.get_mut(i) {
                *x = e1d;
            }
        }
        truth
            .plant
            .mass_matrix(self.nd.workspace_mut(), q, &mut self.m);
        self.mr.gemv(1.0, &self.m, &self.r, 0.0);
        let rmr = self.r.dot(&self.mr);
        if let Some((lo, hi)) = symmetric_eigen_range(&self.m, &mut self.eig_scratch) {
            self.m_lower = self.m_lower.min(lo);
            self.m_upper = self.m_upper.max(hi);
        }
        if let (Some(prev), Some((tp, _))) = (self.last_pdot, self.prev) {
            self.p_integral += 0.5 * (prev + integrand) * (t - tp);
        }
        self.last_pdot = Some(integrand);
        self.p = boundary + self.p_integral;
        let v = sum_lc + 0.5 * rmr + 0.5 * s_sq + self.p;
        let clamped = state.w.iter().any(|w| w.abs() >= 1.0);
        let rep = &mut self.report;
        let scale = self.v0.get_or_insert(v).abs().max(1e-12);
        let tol = rep.tolerance * scale;
        if let Some((tp, prev)) = self.prev {
            let inc = v - prev;
            if inc > rep.v_increase_max.0 {
                rep.v_increase_max = (inc, tp);
            }
            if inc > tol {
                if clamped || self.last_clamped {
                    rep.v_increases_clamped += 1;
                } else {
                    rep.v_increases += 1;
                    rep.first_v_increase.get_or_insert(tp);
                    rep.v_non_increasing = false;
                }
            }
        }
        if clamped {
            rep.clamped_samples += 1;
        }
        self.last_clamped = clamped;
        if self.p < rep.p_min.0 {
            rep.p_min = (self.p, t);
        }
        if self.p < -tol {
            rep.p_nonnegative = false;
        }
        self.prev = Some((t, v));
        let row = MonitorRow {
            t,
            v_l: v,
            p: self.p,
            nd_norm: self.nd.nd.norm(),
            nd_dot_norm: self.nd.nd_dot.norm(),
        };
        self.zeta_nd1 = self.zeta_nd1.max(row.nd_norm);
        self.zeta_nd2 = self.zeta_nd2.max(row.nd_dot_norm);
        row
    }

    /// The report, with (23)-(26) checked against the bounds measured along the run (over
    /// every sample). Its series are empty: a [`crate::sink::MemorySink`] fills them.
    pub fn finish(mut self) -> MonitorReport {
        let rep = &mut self.report;
        rep.measured_bounds = Bounds {
            m_lower: self.m_lower,
            zeta_nd1: self.zeta_nd1,
            zeta_nd2: self.zeta_nd2,
        };
        rep.m_upper = self.m_upper;
        rep.origin_rate = origin_rate_of(&self.gains, self.m_lower)
            .max(origin_rate_of(&self.gains, self.m_upper));
        rep.conditions = check_conditions(&self.gains, &rep.measured_bounds, rep.zeta, 0.5).ok();
        self.report
    }
}
