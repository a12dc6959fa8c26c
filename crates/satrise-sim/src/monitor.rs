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
//!
//! Beside `V_L`, the monitor evaluates the SDP certificate (`certificate`, feature `sdp`)
//! when every joint has one. For one joint of constant inertia `m` the certificate is
//! `V_c = z'Xz + kappa P`, `kappa = 2 X[r,r] / m`, `z = (e1, e2, s, r)`. The monitor scales it
//! by `m / (2 X[r,r])`, so that `P` has weight 1 (`P_kappa = P`), and writes its `r` terms
//! with `M`, so that the `Nd` and `sgn(e2)` terms cancel against `P'` (29) as in (34)-(35)
//! for any `M(q)` and any number of joints:
//!
//! ```text
//! V_c = sum_i c_i w_i' W_i w_i + sum_i (X_i[e2,r] / X_i[r,r]) e2_i (M r)_i + 1/2 r'Mr + P
//! w_i = (e1_i, e2_i, s_i),   W_i = X_i on (e1, e2, s),   c_i = m_i / (2 X_i[r,r])
//! ```
//!
//! with `m_i = M(q(0))_ii`. For one joint of constant inertia this is `c (z'Xz + kappa P)`
//! exactly, and `V_c' < 0` on the sublevel set `{V_c <= c c*}` ([`crate::sublevel`]); for
//! general plants (several joints, `M(q)`, `Vm`, `G`, `F`) the verdict is an indication,
//! with the level `min_i c_i c*_i`. The report says whether `V_c` was non-increasing and
//! `P_kappa >= 0` within the tolerance, and from when the state stayed in that set. With the
//! `sdp` feature [`LyapunovMonitor::new`] computes the `X_i` (cached per gain set); without
//! it, or to check another `X`, pass them to [`LyapunovMonitor::with_certificates`].

use nalgebra::{DMatrix, DVector, Dyn, Matrix4, Vector4};
use satrise_core::math::{ln_cosh, sech2_from_tanh, tanh};
use satrise_core::{Bounds, ConditionReport, Gains, State, check_conditions};

use crate::bounds::NdEvaluator;
use crate::disturbance::Disturbance;
use crate::linalg::symmetric_eigen_range;
use crate::lyapunov::origin_rate_of;
use crate::plant::Plant;
use crate::sublevel::{JointGains, certified_level};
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
    /// `V_c(t)` summed over the certified joints (empty without a certificate; filled by a
    /// [`crate::sink::MemorySink`] like the other series).
    pub v_c: Vec<f64>,
    /// `P_kappa(t) = sum_i kappa_i P_i` over the certified joints.
    pub p_kappa: Vec<f64>,
    /// The certificate's verdict, `None` when no joint has a certificate.
    pub certificate: Option<CertificateVerdict>,
}

/// One joint's part of [`CertificateVerdict`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointCertificate {
    /// `X` in `z = (e1, e2, s, r)`.
    pub x: Matrix4<f64>,
    /// `m_i = M(q(0))_ii` (kg m^2, or kg; `NaN` before the first sample).
    pub inertia: f64,
    /// `c_i = m_i / (2 X[r,r])`, the factor on this joint's part of `V_c`.
    pub scale: f64,
    /// `c*` of the scalar loop ([`crate::sublevel::certified_level`]) for `z'Xz + kappa P`.
    pub level: f64,
}

/// What the monitor found for `V_c` along the run.
#[derive(Debug, Clone, PartialEq)]
pub struct CertificateVerdict {
    /// Per joint: its certificate, `None` for a joint without one.
    pub joints: Vec<Option<JointCertificate>>,
    /// Whether `P_kappa >= 0` held within the tolerance (`tolerance * V_c(0)`).
    pub p_kappa_nonnegative: bool,
    /// Smallest `P_kappa` and when.
    pub p_kappa_min: (f64, f64),
    /// Largest one-step increase of `V_c` and when (the step's start time).
    pub v_increase_max: (f64, f64),
    /// Steps where `V_c` increased beyond `tolerance * V_c(0)`, off the clamp.
    pub v_increases: usize,
    /// The same with the controller state at its clamp.
    pub v_increases_clamped: usize,
    /// First time `V_c` increased beyond the tolerance off the clamp, if ever.
    pub first_v_increase: Option<f64>,
    /// Whether `V_c` was non-increasing within the tolerance (off the clamp).
    pub v_non_increasing: bool,
    /// The certified level of `V_c`: `min_i c_i c*_i`.
    pub level: f64,
    /// The first sample time from which `V_c <= level` held to the end of the run, `None`
    /// when it did not hold at the last sample.
    pub inside_from: Option<f64>,
    /// Whether the run is the case the certificate is exact for (one joint, constant `M`);
    /// otherwise the verdict is an indication.
    pub exact: bool,
}

impl CertificateVerdict {
    /// Whether every joint has a certificate (then `V_c` was formed and evaluated).
    pub fn all_joints(&self) -> bool {
        self.joints.iter().all(Option::is_some)
    }
}

impl MonitorReport {
    /// The certificate's verdict as the lines `satrise run` prints under `V_L`'s.
    pub fn certificate_lines(&self) -> String {
        use core::fmt::Write as _;
        let yes_no = |b: bool| if b { "yes" } else { "NO" };
        let Some(c) = &self.certificate else {
            return if cfg!(feature = "sdp") {
                "certificate V_c: no joint has one (see satrise gains --max-decay)\n".into()
            } else {
                "certificate V_c: not computed (build with the `sdp` feature)\n".into()
            };
        };
        let mut s = String::new();
        let missing: Vec<String> = c
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.is_none())
            .map(|(i, _)| i.to_string())
            .collect();
        if !c.all_joints() {
            let _ = writeln!(
                s,
                "certificate V_c: not formed, no certificate for joint(s) {}",
                missing.join(", ")
            );
            return s;
        }
        let kind = if c.exact { "exact" } else { "an indication" };
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            format!("certificate V_c ({kind}): P_kappa >= 0"),
            yes_no(c.p_kappa_nonnegative)
        );
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            "  V_c non-increasing (off the clamp)",
            yes_no(c.v_non_increasing)
        );
        if let Some(t) = c.first_v_increase {
            let _ = writeln!(
                s,
                "{:<40} {:>14}",
                "  V_c increases (steps, first at s)",
                format!("{} @ {t:.3}", c.v_increases)
            );
        }
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            "  in {V_c <= c*} from (s)",
            c.inside_from
                .map_or_else(|| "not at the end".into(), |t| format!("{t:.3}"))
        );
        let _ = writeln!(s, "{:<40} {:>14.3e}", "  c*", c.level);
        s
    }
}

impl MonitorReport {
    /// The series as CSV: a header `t,v_l,p,nd_norm,nd_dot_norm,v_c,p_kappa`
    /// ([`crate::sink::MONITOR_CSV_HEADER`]), then one row per sample in Rust's shortest
    /// round-trip number form; `v_c` and `p_kappa` are `NaN` without a certificate.
    pub fn to_csv(&self) -> String {
        use core::fmt::Write as _;
        let mut out = String::from(crate::sink::MONITOR_CSV_HEADER);
        let rows = self
            .t
            .iter()
            .zip(&self.v_l)
            .zip(&self.p)
            .zip(self.nd_norm.iter().zip(&self.nd_dot_norm));
        // V_c is formed at every sample or at none (`MonitorSeries` keeps the non-NaN ones).
        let certified = self.v_c.len() == self.t.len();
        for (i, (((t, v), p), (nd, ndd))) in rows.enumerate() {
            let (vc, pk) = if certified {
                (
                    self.v_c.get(i).copied().unwrap_or(f64::NAN),
                    self.p_kappa.get(i).copied().unwrap_or(f64::NAN),
                )
            } else {
                (f64::NAN, f64::NAN)
            };
            let _ = writeln!(out, "{t:?},{v:?},{p:?},{nd:?},{ndd:?},{vc:?},{pk:?}");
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
    /// `V_c(t)` over the certified joints (`NaN` without a certificate).
    pub v_c: f64,
    /// `P_kappa(t)` over the certified joints (`NaN` without a certificate).
    pub p_kappa: f64,
}

impl MonitorRow {
    /// The row's values in the order of [`crate::sink::MONITOR_CSV_HEADER`]'s columns (the
    /// CSV and `.npy` writers both take them from here).
    pub fn values(&self) -> [f64; 7] {
        [
            self.t,
            self.v_l,
            self.p,
            self.nd_norm,
            self.nd_dot_norm,
            self.v_c,
            self.p_kappa,
        ]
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
    cert: Option<CertState>,
}

/// The running state of `V_c`.
struct CertState {
    /// Per joint `(W_i, X_i[e2,r] / X_i[r,r])`; the scales `c_i` are fixed by the first sample.
    parts: Vec<(Matrix4<f64>, f64)>,
    /// The previous sample's `(t, V_c)`.
    prev: Option<(f64, f64)>,
    v0: Option<f64>,
    verdict: CertificateVerdict,
}

fn zeta_for(gains: &Gains<f64, Dyn>) -> f64 {
    let g = gains.gamma1_max();
    // (25) per joint: zeta^2 < 4 (alpha3_i - 1/2) / gamma1_i^2 on every joint.
    let upper = gains
        .alpha3()
        .iter()
        .zip(gains.gamma1().iter())
        .map(|(&a3, &g1)| 4.0 * (a3 - 0.5) / (g1 * g1))
        .fold(f64::INFINITY, f64::min);
    if upper > 0.0 && upper.is_finite() {
        // (25) per joint: zeta^2 > 1 / gamma2_i, so the smallest gamma2 binds.
        let lower = 1.0 / gains.gamma2_min();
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
                v_c: vec![],
                p_kappa: vec![],
                certificate: None,
            },
            cert: None,
        }
        .with_computed_certificates()
    }

    /// With the `sdp` feature: the SDP certificate of each joint, cached per gain set.
    #[cfg(feature = "sdp")]
    fn with_computed_certificates(self) -> Self {
        let xs = cached_certificates(&self.gains);
        self.with_certificate_levels(xs)
    }

    /// Without the `sdp` feature no certificate is computed.
    #[cfg(not(feature = "sdp"))]
    fn with_computed_certificates(self) -> Self {
        self
    }

    /// Evaluates `V_c` with the given `X_i` (one per joint, `None` for a joint without
    /// certificate) in place of the computed ones; each `c*_i` is computed here. `X_i` that is
    /// not positive definite or lacks the RISE structure (`X[e1,r] = X[s,r] = 0`,
    /// `X[e2,r] >= 0`) gets `c* = 0` (V_c is still evaluated, so that a wrong `X` can be seen
    /// to fail). A list of the wrong length, or all `None`, removes the certificate.
    #[must_use]
    pub fn with_certificates(self, xs: &[Option<Matrix4<f64>>]) -> Self {
        let g = &self.gains;
        let levels = xs
            .iter()
            .zip(
                g.gamma1()
                    .iter()
                    .zip(g.alpha3().iter())
                    .zip(g.gamma2().iter()),
            )
            .map(|(x, ((&g1, &a3), &g2))| {
                x.map(|x| {
                    let joint = JointGains {
                        alpha1: g.alpha1(),
                        alpha2: g.alpha2(),
                        alpha3: a3,
                        gamma1: g1,
                        gamma2: g2,
                    };
                    let structured =
                        x.m14 == 0.0 && x.m34 == 0.0 && x.m24 >= 0.0 && x == x.transpose();
                    let level = if structured {
                        certified_level(&x, &joint)
                    } else {
                        0.0
                    };
                    (x, level)
                })
            })
            .collect();
        let levels = if xs.len() == g.dof() { levels } else { vec![] };
        self.with_certificate_levels(levels)
    }

    fn with_certificate_levels(mut self, xs: Vec<Option<(Matrix4<f64>, f64)>>) -> Self {
        let n = self.gains.dof();
        if xs.len() != n || xs.iter().all(Option::is_none) {
            self.cert = None;
            return self;
        }
        let joints: Vec<_> = xs
            .into_iter()
            .map(|c| {
                c.map(|(x, level)| JointCertificate {
                    x,
                    inertia: f64::NAN,
                    scale: f64::NAN,
                    level,
                })
            })
            .collect();
        let parts = joints
            .iter()
            .flatten()
            .map(|j| {
                let mut w = j.x;
                w.set_column(3, &Vector4::zeros());
                w.set_row(3, &Vector4::zeros().transpose());
                (w, j.x.m24 / j.x.m44)
            })
            .collect();
        self.cert = Some(CertState {
            parts,
            prev: None,
            v0: None,
            verdict: CertificateVerdict {
                joints,
                p_kappa_nonnegative: true,
                p_kappa_min: (f64::INFINITY, 0.0),
                v_increase_max: (f64::NEG_INFINITY, 0.0),
                v_increases: 0,
                v_increases_clamped: 0,
                first_v_increase: None,
                v_non_increasing: true,
                level: f64::NAN,
                inside_from: None,
                exact: false,
            },
        });
        self
    }

    /// Adds the sample at `t` with the true state, the true acceleration and the
    /// controller's state; returns the sample's row of the series.
    #[allow(
        clippy::too_many_arguments,
        clippy::similar_names,
        clippy::too_many_lines
    )]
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
        truth
            .plant
            .mass_matrix(self.nd.workspace_mut(), q, &mut self.m);
        let g = &self.gains;
        let (a1, a2, beta) = (g.alpha1(), g.alpha2(), g.beta());
        let r = truth.reference.unwrap_or_else(|| self.nd.reference());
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
        // Every vector as a slice once: nalgebra's per-element `get` costs more than the
        // arithmetic of a joint here.
        let (rq, rqd, rqdd) = (r.q.as_slice(), r.qd.as_slice(), r.qdd.as_slice());
        let (q, qdot, qddot, ss) = (
            q.as_slice(),
            qdot.as_slice(),
            qddot.as_slice(),
            state.s.as_slice(),
        );
        let (gamma1, alpha3) = (g.gamma1().as_slice(), g.alpha3().as_slice());
        let gamma2 = g.gamma2().as_slice();
        let (nds, nd_dots) = (self.nd.nd.as_slice(), self.nd.nd_dot.as_slice());
        let (out_e1, out_e1d) = (self.e1.as_mut_slice(), self.e1d.as_mut_slice());
        let (out_e2, out_r) = (self.e2.as_mut_slice(), self.r.as_mut_slice());
        for i in 0..q.len() {
            let at = |v: &[f64]| v.get(i).copied().unwrap_or(0.0);
            let e1 = at(rq) - at(q);
            let e1d = at(rqd) - at(qdot);
            let e1dd = at(rqdd) - at(qddot);
            let s = at(ss);
            let gi = at(gamma1);
            // alpha3 per joint (A3 = diag(alpha3_i) in (8)).
            let a3 = at(alpha3);
            // gamma2 per joint (G2 = diag(gamma2_i) in (9)).
            let g2 = at(gamma2);
            let t1 = tanh(e1);
            let e2 = e1d + a1 * t1 + s;
            let sdot = -gi * e2 + t1 - g2 * s;
            let e2d = e1dd + a1 * sech2_from_tanh(t1) * e1d + sdot;
            let t2 = tanh(e2);
            let ri = e2d + a2 * t2 + a3 * e2;
            sum_lc += ln_cosh(e1) + ln_cosh(e2) + 0.5 * e2 * e2;
            s_sq += s * s;
            let nd = at(nds);
            let nd_dot = at(nd_dots);
            boundary += beta * gi * e2.abs() - e2 * nd;
            integrand += beta * gi * (a2 * t2.abs() + a3 * e2.abs()) + e2 * nd_dot
                - (a2 * t2 + a3 * e2) * nd;
            if let (Some(x), Some(y), Some(z), Some(w)) = (
                out_e1.get_mut(i),
                out_e2.get_mut(i),
                out_r.get_mut(i),
                out_e1d.get_mut(i),
            ) {
                *x = e1;
                *y = e2;
                *z = ri;
                *w = e1d;
            }
        }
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
        let v_c = self.observe_certificate(t, &state.s, rmr, clamped || self.last_clamped);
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
            v_c,
            p_kappa: if v_c.is_nan() { f64::NAN } else { self.p },
        };
        self.zeta_nd1 = self.zeta_nd1.max(row.nd_norm);
        self.zeta_nd2 = self.zeta_nd2.max(row.nd_dot_norm);
        row
    }

    /// `V_c` at this sample, added to the certificate's verdict (`NaN` without one).
    fn observe_certificate(&mut self, t: f64, s: &DVector<f64>, rmr: f64, clamped: bool) -> f64 {
        match self.cert.as_mut() {
            Some(c) if c.verdict.all_joints() => {
                let v_c = c.value(&self.m, &self.e1, &self.e2, s, &self.mr, rmr, self.p);
                c.observe(t, v_c, self.p, clamped);
                v_c
            }
            _ => f64::NAN,
        }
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
        if let Some(c) = self.cert {
            let mut verdict = c.verdict;
            verdict.exact =
                self.gains.dof() == 1 && self.m_upper - self.m_lower <= 1e-12 * self.m_upper;
            rep.certificate = Some(verdict);
        }
        self.report
    }
}

impl CertState {
    /// `V_c` at a sample (see the [module docs](self)); the first sample fixes `m_i`, `c_i`
    /// and the level.
    #[allow(clippy::too_many_arguments)]
    fn value(
        &mut self,
        m: &DMatrix<f64>,
        e1: &DVector<f64>,
        e2: &DVector<f64>,
        s: &DVector<f64>,
        mr: &DVector<f64>,
        rmr: f64,
        p: f64,
    ) -> f64 {
        if self.prev.is_none() {
            let mut level = f64::INFINITY;
            for (i, j) in self.verdict.joints.iter_mut().flatten().enumerate() {
                j.inertia = m.get((i, i)).copied().unwrap_or(f64::NAN);
                j.scale = j.inertia / (2.0 * j.x.m44);
                level = level.min(j.scale * j.level);
            }
            self.verdict.level = level;
        }
        let mut v = 0.5 * rmr + p;
        for (i, ((w, ratio), j)) in self
            .parts
            .iter()
            .zip(self.verdict.joints.iter().flatten())
            .enumerate()
        {
            let at = |v: &DVector<f64>| v.get(i).copied().unwrap_or(0.0);
            let z = Vector4::new(at(e1), at(e2), at(s), 0.0);
            v += j.scale * z.dot(&(w * z)) + ratio * at(e2) * at(mr);
        }
        v
    }

    /// The verdict's aggregates after a sample with `V_c = v`, `P_kappa = p`; `clamped` when
    /// the controller state was at its clamp at either end of the step.
    fn observe(&mut self, t: f64, v: f64, p: f64, clamped: bool) {
        const TOLERANCE: f64 = 1e-4;
        let rep = &mut self.verdict;
        let tol = TOLERANCE * self.v0.get_or_insert(v).abs().max(1e-12);
        if let Some(prev) = self.prev {
            let inc = v - prev.1;
            if inc > rep.v_increase_max.0 {
                rep.v_increase_max = (inc, prev.0);
            }
            if inc > tol {
                if clamped {
                    rep.v_increases_clamped += 1;
                } else {
                    rep.v_increases += 1;
                    rep.first_v_increase.get_or_insert(prev.0);
                    rep.v_non_increasing = false;
                }
            }
        }
        if p < rep.p_kappa_min.0 {
            rep.p_kappa_min = (p, t);
        }
        if p < -tol {
            rep.p_kappa_nonnegative = false;
        }
        if v <= rep.level {
            rep.inside_from.get_or_insert(t);
        } else {
            rep.inside_from = None;
        }
        self.prev = Some((t, v));
    }
}

/// The certificates of `gains`' joints (`X`, `c*`), computed once per gain set in a process.
#[cfg(feature = "sdp")]
fn cached_certificates(gains: &Gains<f64, Dyn>) -> Vec<Option<(Matrix4<f64>, f64)>> {
    use std::sync::{Mutex, OnceLock};
    type Entry = ([u64; 5], Option<(Matrix4<f64>, f64)>);
    static CACHE: OnceLock<Mutex<Vec<Entry>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    gains
        .gamma1()
        .iter()
        .zip(gains.alpha3().iter())
        .zip(gains.gamma2().iter())
        .map(|((&g1, &a3), &g2)| {
            let joint = JointGains {
                alpha1: gains.alpha1(),
                alpha2: gains.alpha2(),
                alpha3: a3,
                gamma1: g1,
                gamma2: g2,
            };
            let key = [
                joint.alpha1,
                joint.alpha2,
                joint.alpha3,
                joint.gamma1,
                joint.gamma2,
            ]
            .map(f64::to_bits);
            if let Ok(c) = cache.lock() {
                if let Some((_, hit)) = c.iter().find(|(k, _)| *k == key) {
                    return *hit;
                }
            }
            let found = crate::certificate::certify(
                joint.alpha1,
                joint.alpha2,
                joint.alpha3,
                joint.gamma1,
                joint.gamma2,
            )
            .ok()
            .map(|c| (c.x, certified_level(&c.x, &joint)));
            if let Ok(mut c) = cache.lock() {
                if c.len() >= 256 {
                    c.clear();
                }
                c.push((key, found));
            }
            found
        })
        .collect()
}
