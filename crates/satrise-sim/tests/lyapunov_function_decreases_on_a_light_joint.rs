//! The monitor's check of the paper's proof, both ways. On the shipped light rotary joint
//! (`scenarios/lyapunov_light_joint.toml`), whose gains satisfy (25)-(26) for the bounds
//! measured along the run, `P >= 0` and `V_L` is non-increasing. On a joint 100 times heavier,
//! with gains that also satisfy (25)-(26), `V_L` rises: (25)-(26) alone do not make `V_L` a
//! Lyapunov function, as `satrise_sim::lyapunov` shows.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use std::path::Path;

use satrise_sim::lyapunov::origin_rate;
use satrise_sim::measurement::NoiseRng;
use satrise_sim::monitor::MonitorReport;
use satrise_sim::scenario::Scenario;
use satrise_sim::simulate::SimResult;

fn light_joint_toml() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/lyapunov_light_joint.toml");
    std::fs::read_to_string(p).unwrap()
}

fn run_toml(text: &str) -> SimResult {
    let s = Scenario::from_toml(text).unwrap();
    s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap()
}

fn replaced(text: &str, pairs: &[(&str, &str)]) -> String {
    pairs.iter().fold(text.to_string(), |t, (from, to)| {
        assert!(t.contains(from), "{from} not in the scenario");
        t.replace(from, to)
    })
}

fn assert_conditions_hold(mon: &MonitorReport) {
    let c = mon.conditions.as_ref().expect("conditions checked");
    assert!(
        c.all_hold(),
        "(25)-(26) must hold for the measured bounds: {c:?}"
    );
}

#[test]
fn v_l_is_non_increasing_and_p_nonnegative_when_the_gains_satisfy_25_26() {
    let r = run_toml(&light_joint_toml());
    assert_eq!(r.metrics.bound_violations, 0);
    assert!(r.metrics.rms_e1 < 1e-5, "tracks: {}", r.metrics.rms_e1);
    let mon = r.monitor.expect("the monitor runs");
    assert_conditions_hold(&mon);
    assert!(mon.p_nonnegative, "P >= 0, min P = {:?}", mon.p_min);
    assert!(mon.p_min.0 > 0.0, "P stays positive here: {:?}", mon.p_min);
    assert_eq!(mon.clamped_samples, 0, "the state never reaches its clamp");
    assert!(
        mon.v_non_increasing,
        "V_L non-increasing within {} V_L(0): {} rises, the largest {:?}",
        mon.tolerance, mon.v_increases, mon.v_increase_max
    );
    assert!(mon.consistent());
    let (v0, v_end) = (mon.v_l[0], *mon.v_l.last().unwrap());
    assert!(v_end < 0.25 * v0, "V_L falls: {v0} -> {v_end}");
    // The analysis agrees: V_L decreases near the origin for these gains and this inertia.
    assert!(mon.origin_rate < 0.0, "origin rate {}", mon.origin_rate);
}

/// The one-step rises of `V_L` in a run: (the sum of all rises, the largest rise at a step
/// that is not within one sample of a sign change of `e2`).
fn rises(r: &SimResult) -> (f64, f64) {
    let mon = r.monitor.as_ref().unwrap();
    let e2 = &r.log.e2;
    assert_eq!(
        e2.len(),
        mon.v_l.len(),
        "one joint, a monitor sample per log sample"
    );
    let flips = |k: usize| {
        e2.get(k)
            .zip(e2.get(k + 1))
            .is_some_and(|(a, b)| a * b <= 0.0)
    };
    let (mut total, mut off_switch) = (0.0, 0.0_f64);
    for (k, w) in mon.v_l.windows(2).enumerate() {
        let rise = w[1] - w[0];
        if rise > 0.0 {
            total += rise;
            let near = flips(k) || (k > 0 && flips(k - 1)) || flips(k + 1);
            if !near {
                off_switch = off_switch.max(rise);
            }
        }
    }
    (total, off_switch)
}

#[test]
fn what_rises_remain_are_rk4_crossing_the_switch_and_shrink_with_the_step() {
    // V_L goes up (by less than the tolerance) only at steps where e2 changes sign: RK4 is
    // first order across sgn(e2), so those are the integrator's, not the closed loop's. Their
    // sum shrinks as the step does.
    let base = replaced(
        &light_joint_toml(),
        &[("duration = 10.0", "duration = 2.0")],
    );
    let with_period = |period: &str| run_toml(&replaced(&base, &[("period = 0.0001", period)]));
    let (fine_total, fine_off) = rises(&with_period("period = 0.0001"));
    assert!(
        fine_off == 0.0,
        "V_L rose by {fine_off:e} away from a sign change of e2"
    );
    let (coarse_total, _) = rises(&with_period("period = 0.0004"));
    let (finest_total, _) = rises(&with_period("period = 0.00005"));
    eprintln!(
        "sum of V_L's one-step rises over 2 s: {coarse_total:.3e} at 0.4 ms, \
         {fine_total:.3e} at 0.1 ms, {finest_total:.3e} at 0.05 ms"
    );
    assert!(finest_total > 0.0, "the switch is crossed");
    assert!(
        finest_total < 0.5 * coarse_total,
        "{coarse_total} -> {finest_total}"
    );
}

#[test]
fn on_a_heavy_joint_gains_satisfying_25_26_still_let_v_l_rise() {
    // Inertia 1 kg m^2 (mass 3 kg instead of 30 g); gains rescaled so that (25)-(26) hold
    // again for the measured bounds.
    let text = replaced(
        &light_joint_toml(),
        &[
            ("mass = 0.03", "mass = 3.0"),
            ("alpha3 = 8.0", "alpha3 = 40.0"),
            ("gamma1 = [15.0]", "gamma1 = [60.0]"),
            ("gamma2 = 8.5", "gamma2 = 30.0"),
            ("beta = 0.02", "beta = 0.05"),
        ],
    );
    let r = run_toml(&text);
    assert!(
        r.metrics.rms_e1 < 1e-5,
        "still tracks: {}",
        r.metrics.rms_e1
    );
    let mon = r.monitor.unwrap();
    assert_conditions_hold(&mon);
    assert!(mon.p_nonnegative, "P >= 0 still, as (26) promises");
    assert!(!mon.v_non_increasing, "V_L rises");
    assert!(mon.v_increases > 100, "{} rises", mon.v_increases);
    assert!(!mon.consistent());
    assert!(mon.origin_rate > 0.0, "origin rate {}", mon.origin_rate);
}

#[test]
fn no_gains_satisfying_25_make_v_l_decrease_near_the_origin_at_inertia_0_62() {
    // 20,000 gain sets drawn to satisfy (25) strictly, over several decades: the origin rate is
    // positive for each (the 2x2 minor argument of satrise_sim::lyapunov).
    let mut rng = NoiseRng::new(0x5eed);
    let mut decade = |lo: f64, hi: f64| 10f64.powf(lo + (hi - lo) * rng.uniform_open0());
    let mut least = f64::INFINITY;
    for _ in 0..20_000 {
        let a1 = 0.5 + decade(-3.0, 2.0);
        let a2 = decade(-4.0, 2.0);
        let a3 = 0.5 + decade(-3.0, 3.0);
        let g1 = decade(-2.0, 3.0);
        // zeta^2 in (1/g2, 4 (a3 - 1/2) / g1^2) is non-empty iff g2 > g1^2 / (4 (a3 - 1/2)).
        let g2 = g1 * g1 / (4.0 * (a3 - 0.5)) * (1.0 + decade(-4.0, 2.0));
        for m in [0.62, 1.0, 10.0] {
            let rate = origin_rate(a1, a2, a3, g1, g2, m);
            assert!(
                rate > 0.0,
                "rate {rate} at m = {m}: {a1} {a2} {a3} {g1} {g2}"
            );
            least = least.min(rate);
        }
    }
    eprintln!("smallest origin rate over the draws: {least:.3e}");
    // Below the threshold, decreasing gains exist (the light joint's).
    assert!(origin_rate(2.0, 0.01, 8.0, 15.0, 8.5, 0.01) < 0.0);
}
