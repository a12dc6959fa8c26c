//! The certificate along runs (feature `sdp`): on a 1 kg m^2 joint and on the default two-link
//! scenario's arm, each with designed gains, the monitor's `V_c` (`satrise_sim::monitor`) is
//! non-increasing within the tolerance while the paper's `V_L` (31) rises, `P_kappa >= 0`,
//! and the state is in the certified sublevel set; the same run replayed through the monitor
//! with a perturbed `X` (not a certificate) is seen to fail. On the default scenario as shipped
//! (torque limits 30 and 8) the designer's gains have no certificate on joint 1, so `V_c` is
//! not formed there (docs/lyapunov.md: the structural conflict with (25)).
#![cfg(feature = "sdp")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{DVector, Dyn, Matrix4};
use satrise_core::{Bounds, DesignSpec, Gains, State, design_gains, linearisation};
use satrise_sim::certificate::{decay_rate, design_max_decay};

use satrise_sim::monitor::{LyapunovMonitor, MonitorReport, Truth};
use satrise_sim::plant::Plant;
use satrise_sim::scenario::Scenario;
use satrise_sim::simulate::SimResult;

fn scenario_text(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    std::fs::read_to_string(p).unwrap()
}

fn run_toml(text: &str) -> SimResult {
    let s = Scenario::from_toml(text).unwrap();
    s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap()
}

/// `text` with its `[controller]` gains replaced by `g`'s.
fn with_gains(text: &str, g: &Gains<f64, Dyn>) -> String {
    let mut out = String::new();
    let mut in_controller = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_controller = line.trim() == "[controller]";
            out.push_str(line);
            out.push('\n');
            if in_controller {
                let g1: Vec<String> = g.gamma1().iter().map(|v| format!("{v:?}")).collect();
                let a3: Vec<String> = g.alpha3().iter().map(|v| format!("{v:?}")).collect();
                let _ = write!(
                    out,
                    "law = \"derived\"\nalpha1 = {:?}\nalpha2 = {:?}\nalpha3 = [{}]\ngamma1 = [{}]\ngamma2 = {:?}\nbeta = {:?}\n",
                    g.alpha1(),
                    g.alpha2(),
                    a3.join(", "),
                    g1.join(", "),
                    g.gamma2_max(),
                    g.beta()
                );
            }
            continue;
        }
        if !in_controller {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The bounds measured by a first run, times 1.2.
fn measured(r: &SimResult) -> Bounds<f64> {
    let b = r.monitor.as_ref().unwrap().measured_bounds;
    Bounds {
        m_lower: b.m_lower / 1.2,
        zeta_nd1: b.zeta_nd1 * 1.2,
        zeta_nd2: b.zeta_nd2 * 1.2,
    }
}

fn heavy_joint() -> String {
    // The light joint of lyapunov_light_joint.toml, 100 times heavier: 1 kg m^2.
    scenario_text("lyapunov_light_joint.toml")
        .replace("mass = 0.03", "mass = 3.0")
        .replace("gamma1 = [15.0]", "gamma1 = [60.0]")
        .replace("alpha3 = 8.0", "alpha3 = 40.0")
        .replace("gamma2 = 8.5", "gamma2 = 30.0")
        .replace("beta = 0.02", "beta = 0.05")
}

/// The run's `V_L` rises and `V_c` does not; `P_kappa >= 0`; in the sublevel set.
fn assert_v_c_holds_where_v_l_rises(name: &str, mon: &MonitorReport) {
    let c = mon.certificate.as_ref().expect("a certificate");
    let tol = mon.tolerance * mon.v_c[0];
    println!(
        "{name}: V_L rises at {} steps (first at {:?} s); V_c {:.4} -> {:.4}, largest one-step \
         rise {:.3e} (tolerance {:.3e}), {} rises; min P_kappa {:.4}; c* {:.4e}, inside from \
         {:?} s; exact: {}",
        mon.v_increases,
        mon.first_v_increase,
        mon.v_c[0],
        mon.v_c.last().unwrap(),
        c.v_increase_max.0,
        tol,
        c.v_increases,
        c.p_kappa_min.0,
        c.level,
        c.inside_from,
        c.exact
    );
    assert!(c.all_joints());
    assert!(mon.v_increases > 10, "V_L rises: {}", mon.v_increases);
    assert!(c.v_non_increasing, "V_c rises: {c:?}");
    assert_eq!(c.v_increases, 0);
    assert!(c.p_kappa_nonnegative && c.p_kappa_min.0 > 0.0);
    assert!(c.inside_from.is_some());
    assert!(*mon.v_c.last().unwrap() < 0.3 * mon.v_c[0], "V_c falls");
}

/// The run replayed through a fresh monitor with `xs` in place of the certificates
/// (`q''` from the plant's forward dynamics under the logged torque and the disturbance).
fn replay(
    text: &str,
    gains: &Gains<f64, Dyn>,
    r: &SimResult,
    xs: &[Option<Matrix4<f64>>],
) -> MonitorReport {
    let built = Scenario::from_toml(text)
        .unwrap()
        .build(Path::new("."))
        .unwrap();
    let plant = &built.plant;
    let n = plant.dof();
    let mut mon = LyapunovMonitor::new(plant, gains).with_certificates(xs);
    let mut ws = plant.workspace();
    let (mut d, mut qdd) = (DVector::zeros(n), DVector::zeros(n));
    let log = &r.log;
    let truth = Truth {
        plant,
        trajectory: &built.trajectory,
        disturbance: &built.disturbance,
        reference: None,
    };
    for (k, &t) in log.t.iter().enumerate() {
        let row = |v: &[f64]| DVector::from_column_slice(&v[k * n..(k + 1) * n]);
        let (q, qdot, u) = (row(&log.q), row(&log.qdot), row(&log.u));
        built.disturbance.value(t, &mut d);
        assert!(plant.forward_dynamics(&mut ws, &q, &qdot, &(u - &d), &mut qdd));
        let state = State {
            w: row(&log.w),
            s: row(&log.s),
        };
        mon.observe(&truth, t, &q, &qdot, &qdd, &state);
    }
    mon.finish()
}

#[test]
fn on_a_1_kg_m2_joint_v_c_decreases_where_v_l_rises_and_a_perturbed_x_fails() {
    let first = run_toml(&heavy_joint());
    let spec = DesignSpec::new(measured(&first));
    let d = design_max_decay(&DVector::from_element(1, 60.0), &spec).unwrap();
    let g = &d.design.gains;
    println!(
        "designed gains {g:?}, certified decay rate {:.4} /s",
        d.sigma
    );
    let text = with_gains(&heavy_joint(), g);
    let r = run_toml(&text);
    let mon = r.monitor.as_ref().unwrap();
    assert!(mon.conditions.as_ref().unwrap().all_hold_and_hurwitz());
    assert_v_c_holds_where_v_l_rises("1 kg m^2 joint", mon);
    assert!(mon.certificate.as_ref().unwrap().exact);

    // The same run through the monitor again: with the certificate's X it holds again; with
    // X perturbed inside the structure (a large (e1, e2) term: still X > 0, not a
    // certificate) V_c rises.
    let x = d.certificates[0].x;
    let again = replay(&text, g, &r, &[Some(x)]);
    assert!(again.certificate.as_ref().unwrap().v_non_increasing);
    let mut bad = x;
    let t = -0.9 * (x[(0, 0)] * x[(1, 1)]).sqrt();
    bad[(0, 1)] += t;
    bad[(1, 0)] += t;
    assert!(bad.symmetric_eigenvalues().min() > 0.0);
    let a = linearisation(
        g.alpha1(),
        g.alpha2(),
        g.alpha3()[0],
        g.gamma1()[0],
        g.gamma2()[0],
    );
    let rate = decay_rate(&a, &bad);
    assert!(rate < 0.0, "the perturbed X certifies no decay: {rate}");
    let failed = replay(&text, g, &r, &[Some(bad)]);
    let c = failed.certificate.as_ref().unwrap();
    println!(
        "perturbed X (decay rate {rate:.3} /s): V_c rises at {} steps, first at {:?} s",
        c.v_increases, c.first_v_increase
    );
    assert!(!c.v_non_increasing && c.v_increases > 0);
}

#[test]
fn on_the_default_arm_v_c_decreases_where_v_l_rises() {
    // The default scenario's arm, trajectory and disturbance, with joint 1's torque limit
    // raised to joint 0's (30 N m: with 30 and 8 no gains satisfying (25) have a certificate
    // on joint 1), in continuous mode (RK4 at 0.1 ms: the proof is for the continuous loop;
    // at the scenario's sampled 1 kHz the zero-order hold of the switching term makes both
    // V_L and V_c rise at most steps), for 5 s.
    let text = scenario_text("default.toml")
        .replace("limit = [30.0, 8.0]", "limit = [30.0, 30.0]")
        .replace("mode = \"sampled\"", "mode = \"continuous\"")
        .replace("period = 0.001 ", "period = 0.0001 ")
        .replace("duration = 20.0", "duration = 5.0");
    assert!(text.contains("mode = \"continuous\"") && text.contains("period = 0.0001 "));
    let first = run_toml(&text);
    let spec = DesignSpec::new(measured(&first));
    let d = design_gains(DVector::from_vec(vec![30.0, 30.0]), &spec).unwrap();
    println!("designed gains {:?}", d.gains);
    let r = run_toml(&with_gains(&text, &d.gains));
    let mon = r.monitor.as_ref().unwrap();
    assert!(mon.conditions.as_ref().unwrap().all_hold_and_hurwitz());
    assert_v_c_holds_where_v_l_rises("default arm, limits 30 and 30", mon);
    assert!(
        !mon.certificate.as_ref().unwrap().exact,
        "an indication here"
    );
}

#[test]
fn on_the_default_scenario_as_shipped_v_c_is_not_formed() {
    let text = scenario_text("default.toml");
    let first = run_toml(&text);
    let spec = DesignSpec::new(measured(&first));
    let d = design_gains(DVector::from_vec(vec![30.0, 8.0]), &spec).unwrap();
    let r = run_toml(&with_gains(&text, &d.gains));
    let mon = r.monitor.as_ref().unwrap();
    let c = mon.certificate.as_ref().unwrap();
    assert!(c.joints[0].is_some() && c.joints[1].is_none());
    assert!(mon.v_c.is_empty());
    assert!(
        mon.certificate_lines()
            .contains("no certificate for joint(s) 1")
    );
}
