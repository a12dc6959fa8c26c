//! Issue #19, the rest of the robustness report on the synthetic 3-joint arm (small, fast
//! cases; the Panda test `robustness_report_on_a_panda_with_payload` stays the acceptance
//! test): the designer chooses the gains as well as the model (gains designed for the bounds
//! over the whole set, verified by the robustness run); per-link tolerated ranges; the
//! Assumption 4 flag of each case whose model differs from its plant (report line and CSV
//! column); the pieces of a distributed run put together equal the whole run.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::float_cmp,
    reason = "tests fail loudly"
)]

use satrise_sim::robustness::{
    design, report_of, robustness, robustness_cases, set_bounds, summary, table_csv,
};
use satrise_sim::scenario::{PerJoint, Scenario, ScenarioError};

const ARM: &str = r#"
[plant]
kind = "synthetic_arm"
dof = 3

[trajectory]
joints = [
  { kind = "sine", amplitude = 0.3, omega = 1.0, start_rate = 1.0 },
  { kind = "sine", offset = 0.3, amplitude = 0.2, omega = 1.2, start_rate = 1.0 },
  { kind = "sine", amplitude = 0.3, omega = 0.8, start_rate = 1.0 },
]

[simulation]
duration = 2.0
period = 0.001
q0 = [0.1, 0.4, 0.1]
monitor = false

[metrics]
window_start = 1.0
"#;

/// Admissible for the nominal arm but slow (alpha1 = 0.3): it tracks the 2x heavier arm
/// with 6e-2 rad RMS, whatever the model.
const SLOW: &str = r"
[controller]
alpha1 = 0.3
alpha2 = 1.0
alpha3 = 68.25
gamma1 = [90.0, 80.0, 70.0]
gamma2 = 67.5
beta = 4.0
";

fn here() -> &'static std::path::Path {
    std::path::Path::new(".")
}

fn scenario(controller: &str, set: &str) -> Scenario {
    Scenario::from_toml(&format!("{ARM}{controller}[uncertainty]\n{set}\n")).unwrap()
}

#[test]
fn the_designer_chooses_gains_for_the_set_when_no_model_passes_with_the_given_ones() {
    let s = scenario(
        SLOW,
        "inertia_scale = [1.0, 2.0]\npoints = 2\ntolerance = 1e-2\nmax_bound_share = 0.05",
    );
    let d = design(&s, here(), None, &mut |_| {}).unwrap();
    let names: Vec<&str> = d.tried.iter().map(|(n, _)| n.as_str()).collect();
    // Every model with the scenario's gains fails; then the nominal model with the gains
    // designed for the set passes.
    assert_eq!(
        names,
        [
            "nominal model",
            "upper model (heaviest payload, largest scale)",
            "model M scaled by 1.5",
            "model M scaled by 2",
            "model M scaled by 3",
            "model M scaled by 4",
            "nominal model, gains designed for the set",
        ]
    );
    for (name, r) in &d.tried[..6] {
        assert!(!r.all_pass(), "{name}: {}", summary(r));
    }
    let (_, verified) = d.tried.last().unwrap();
    assert!(verified.all_pass(), "{}", summary(verified));
    assert_eq!(
        d.chosen.as_deref(),
        Some("nominal model, gains designed for the set")
    );
    // The bounds cover the worst case of the set: the smallest m_lower and the largest
    // zeta_Nd1, zeta_Nd2 over its plants (the 2x heavier arm has the larger Nd).
    let bounds = d.set_bounds.unwrap();
    assert_eq!(bounds, set_bounds(&s, here(), 1.2).unwrap());
    let one = |scale: f64| {
        let alone = scenario(
            SLOW,
            &format!("inertia_scale = [{scale}, {scale}]\npoints = 1\ntolerance = 1e-2"),
        );
        set_bounds(&alone, here(), 1.2).unwrap()
    };
    let (light, heavy) = (one(1.0), one(2.0));
    assert_eq!(bounds.m_lower, light.m_lower.min(heavy.m_lower));
    assert_eq!(bounds.zeta_nd1, light.zeta_nd1.max(heavy.zeta_nd1));
    assert_eq!(bounds.zeta_nd2, light.zeta_nd2.max(heavy.zeta_nd2));
    // The designed gains meet the paper's conditions (23)-(26) for those bounds, keep the
    // torque limits, and are the chosen scenario's controller.
    let g = d.set_gains.as_ref().unwrap();
    assert!(satrise_sim::admissible::check(g, &bounds).holds());
    assert_eq!(g.gamma1().as_slice(), [90.0, 80.0, 70.0]);
    let chosen = d.scenario.as_ref().unwrap();
    assert_eq!(chosen.controller.alpha1, Some(g.alpha1()));
    assert_eq!(chosen.controller.beta, Some(g.beta()));
    assert_eq!(
        chosen.controller.alpha3,
        Some(PerJoint::Each(g.alpha3().as_slice().to_vec()))
    );
    assert_eq!(chosen.model, s.model);
    // `designed.toml` reads back as the verified scenario.
    assert_eq!(
        &Scenario::from_toml(&chosen.to_toml().unwrap()).unwrap(),
        chosen
    );
}

#[test]
fn per_link_scales_get_their_tolerated_range() {
    let controller = SLOW.replace("alpha1 = 0.3", "alpha1 = 2.0");
    // Mild per-link errors: every case tracks within 1e-2 rad, each link's whole range is
    // tolerated.
    let s = scenario(
        &controller,
        "link_inertia_scale = { link2 = [0.5, 1.0], link3 = [1.0, 1.5] }\npoints = 2\ntolerance = 1e-2\nmax_bound_share = 0.05",
    );
    let r = robustness(&s, here(), None, &mut |_| {}).unwrap();
    assert_eq!(r.cases.len(), 4);
    assert!(r.all_pass(), "{}", summary(&r));
    assert_eq!(
        r.tolerated_link_scales,
        [
            ("link2".to_string(), Some([0.5, 1.0])),
            ("link3".to_string(), Some([1.0, 1.5]))
        ]
    );
    let text = summary(&r);
    assert!(
        text.contains("tolerated inertia scale of link2: 0.500 to 1.000\n"),
        "{text}"
    );
    assert!(
        text.contains("tolerated inertia scale of link3: 1.000 to 1.500\n"),
        "{text}"
    );
    // The last link 40x heavier breaks tracking (RMS e1 of 3 rad): its range stops at 1;
    // a range is tolerated only where every case of the set at that value passes.
    let s = scenario(
        &controller,
        "link_inertia_scale = { link2 = [1.0, 1.0], link3 = [1.0, 40.0] }\npoints = 2\ntolerance = 1e-2\nmax_bound_share = 0.05",
    );
    let r = robustness(&s, here(), None, &mut |_| {}).unwrap();
    let passed: Vec<bool> = r.cases.iter().map(|c| c.passed).collect();
    assert_eq!(passed, [true, false], "{}", summary(&r));
    assert_eq!(
        r.tolerated_link_scales,
        [
            ("link2".to_string(), None),
            ("link3".to_string(), Some([1.0, 1.0]))
        ]
    );
    assert!(
        summary(&r).contains("tolerated inertia scale of link2: none\n"),
        "{}",
        summary(&r)
    );
}

#[test]
fn each_case_whose_model_differs_from_its_plant_says_assumption_4_fails() {
    let controller = SLOW.replace("alpha1 = 0.3", "alpha1 = 2.0");
    let s = scenario(
        &controller,
        "inertia_scale = [0.5, 1.5]\npoints = 3\ntolerance = 1e-1",
    );
    let r = robustness(&s, here(), None, &mut |_| {}).unwrap();
    let scales: Vec<f64> = r
        .cases
        .iter()
        .map(|c| c.case.inertia_scale.unwrap())
        .collect();
    assert_eq!(scales, [0.5, 1.0, 1.5]);
    // The nominal plant is the model: no assumption fails there; 0.5x and 1.5x break
    // Assumption 4, by |1 - 1/s| of the plant's M.
    assert!(r.cases[1].assumptions.is_empty());
    assert!(r.cases[1].inertia_mismatch.unwrap() <= 1e-12);
    for (k, expected) in [(0, 1.0), (2, 1.0 / 3.0)] {
        let c = &r.cases[k];
        assert_eq!(c.assumptions.len(), 1);
        assert_eq!(c.assumptions[0].number, 4);
        assert!((c.inertia_mismatch.unwrap() - expected).abs() < 1e-9);
    }
    let text = summary(&r);
    assert!(
        text.contains("Assumption 4 (M(q) is known) does not hold in 2 of 3 cases (the model's M differs from the plant's by up to 100.0%)"),
        "{text}"
    );
    let csv = table_csv(&r);
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .ends_with(",passed,error,failing_assumptions")
    );
    let rows: Vec<&str> = lines.collect();
    assert!(rows[0].ends_with("\"Assumption 4 (M(q) is known) does not hold: the controller's model M differs from the plant's by up to 100.0% (model mismatch); the conditions (25)-(26) then guarantee nothing\""), "{}", rows[0]);
    assert!(rows[1].ends_with(",\"\""), "{}", rows[1]);
    assert!(rows[2].contains("\"Assumption 4 "), "{}", rows[2]);
    // The same scenario without a mismatching case prints no such line.
    let nominal = scenario(
        &controller,
        "inertia_scale = [1.0, 1.0]\npoints = 1\ntolerance = 1e-1",
    );
    let r = robustness(&nominal, here(), None, &mut |_| {}).unwrap();
    assert!(!summary(&r).contains("Assumption"), "{}", summary(&r));
}

#[test]
fn the_pieces_of_a_distributed_run_make_the_whole_report() {
    let controller = SLOW.replace("alpha1 = 0.3", "alpha1 = 2.0");
    let s = scenario(
        &controller,
        "payload = { link = \"link3\", mass = [0.0, 2.0], com = [0.1, 0.0, 0.0] }\npoints = 3\ntolerance = 1e-2",
    );
    let whole = robustness(&s, here(), None, &mut |_| {}).unwrap();
    let mut results = robustness_cases(&s, here(), Some(&[2, 0]), None, &mut |_| {}).unwrap();
    let middle = robustness_cases(&s, here(), Some(&[1]), None, &mut |_| {}).unwrap();
    results.swap(0, 1);
    results.insert(1, middle.into_iter().next().unwrap());
    assert_eq!(report_of(&s, here(), results).unwrap(), whole);
    let e = robustness_cases(&s, here(), Some(&[3]), None, &mut |_| {}).unwrap_err();
    match e {
        ScenarioError::Invalid { key, message } => {
            assert_eq!(key, "cases");
            assert_eq!(message, "index 3 is past the set's 3 cases");
        }
        other => panic!("{other}"),
    }
}
