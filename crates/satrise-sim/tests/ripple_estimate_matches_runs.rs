//! The sampled limit cycle's estimate (`satrise_core::ripple`: a per-sample torque step of
//! gamma1_i beta T, total variation gamma1_i beta per second) against runs of the default
//! scenario over a grid of beta and control period; and the designer's ripple budget.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use satrise_core::{Bounds, DesignSpec, GainError, design_gains, torque_ripple};
use satrise_sim::scenario::Scenario;

#[test]
fn the_per_sample_torque_step_is_gamma1_beta_t_within_five_percent() {
    for period in [0.5e-3, 1e-3, 2e-3] {
        for beta in [5.0, 26.0, 50.0] {
            let mut scenario = Scenario::default_scenario().unwrap();
            scenario.simulation.duration = 6.0;
            scenario.simulation.period = period;
            scenario.simulation.monitor = false;
            scenario.controller.beta = Some(beta);
            let mut built = scenario.build(std::path::Path::new(".")).unwrap();
            let gains = built.controller.satrise().unwrap().gains().clone();
            let est = torque_ripple(&gains, period);
            let m = built.run(&mut |_| {}).unwrap().metrics;
            for j in 0..2 {
                // RMS of du/dt times T is the RMS per-sample step.
                let measured = m.torque_rate_rms[j] * period;
                let ratio = measured / est[j];
                assert!(
                    (0.95..1.05).contains(&ratio),
                    "T = {period}, beta = {beta}, joint {j}: measured {measured}, estimate {}",
                    est[j]
                );
                // Total variation per second: gamma1_i beta, whatever the period.
                let tv = m.torque_variation[j] / (gains.gamma1()[j] * beta);
                assert!(
                    (0.95..1.05).contains(&tv),
                    "T = {period}, beta = {beta}: {tv}"
                );
            }
        }
    }
}

#[test]
fn the_designer_keeps_the_ripple_within_a_budget_or_says_it_cannot() {
    let gamma1 = nalgebra::DVector::from_vec(vec![30.0, 8.0]);
    let bounds = Bounds {
        m_lower: 0.1,
        zeta_nd1: 10.0,
        zeta_nd2: 50.0,
    };
    let free = design_gains(gamma1.clone(), &DesignSpec::new(bounds)).unwrap();
    let free_ripple = torque_ripple(&free.gains, 1e-3).max();
    // 80 % of the free design's ripple: beta drops from 1.5 to 1.2 times (26)'s right-hand
    // side; the conditions still hold.
    let budget = 0.8 * free_ripple;
    let spec = DesignSpec {
        ripple: Some((budget, 1e-3)),
        ..DesignSpec::new(bounds)
    };
    let d = design_gains(gamma1.clone(), &spec).unwrap();
    assert!(torque_ripple(&d.gains, 1e-3).max() <= budget * (1.0 + 1e-12));
    assert!(d.gains.beta() < free.gains.beta());
    assert!(d.report.all_hold());
    // Half of it would put beta below (26)'s right-hand side.
    let spec = DesignSpec {
        ripple: Some((0.5 * free_ripple, 1e-3)),
        ..DesignSpec::new(bounds)
    };
    assert_eq!(
        design_gains(gamma1.clone(), &spec).unwrap_err(),
        GainError::RippleBudget
    );
    // A budget far below what (26) needs cannot be met.
    let spec = DesignSpec {
        ripple: Some((1e-6, 1e-3)),
        ..DesignSpec::new(bounds)
    };
    assert_eq!(
        design_gains(gamma1.clone(), &spec).unwrap_err(),
        GainError::RippleBudget
    );
    let bad = DesignSpec {
        ripple: Some((f64::NAN, 1e-3)),
        ..DesignSpec::new(bounds)
    };
    assert!(matches!(
        design_gains(gamma1, &bad),
        Err(GainError::NonFinite { .. })
    ));
}
