//! Scenario keys of issue #19 on the synthetic 3-joint arm: `[[payloads]]` on the plant, the
//! model or both; `[uncertainty]` sets (grid and random); `satrise robustness` (report, CSV,
//! SVG, exit code); `satrise gains --effort-limits` without a `[controller]` table; and the
//! typed errors naming the key.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::float_cmp,
    reason = "tests fail loudly"
)]

use nalgebra::{DMatrix, DVector};
use satrise_sim::any_plant::AnyPlant;
use satrise_sim::plant::Plant;
use satrise_sim::robustness::{cases, robustness, table_csv};
use satrise_sim::scenario::{Scenario, ScenarioError};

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
duration = 1.0
period = 0.001
q0 = [0.1, 0.4, 0.1]
monitor = false
"#;

const CONTROLLER: &str = r"
[controller]
alpha1 = 2.0
alpha2 = 1.0
alpha3 = 68.25
gamma1 = [90.0, 80.0, 70.0]
gamma2 = 67.5
beta = 4.0
";

fn scenario(extra: &str) -> Scenario {
    Scenario::from_toml(&format!("{ARM}{CONTROLLER}{extra}")).unwrap()
}

fn here() -> &'static std::path::Path {
    std::path::Path::new(".")
}

fn mass_matrix(p: &AnyPlant) -> DMatrix<f64> {
    let q = DVector::from_vec(vec![0.2, -0.3, 0.4]);
    let mut ws = p.workspace();
    let mut m = DMatrix::zeros(3, 3);
    p.mass_matrix(&mut ws, &q, &mut m);
    m
}

fn invalid_key(e: &ScenarioError) -> String {
    match e {
        ScenarioError::Invalid { key, .. } => key.clone(),
        other => panic!("not an Invalid error: {other}"),
    }
}

#[test]
fn payloads_go_to_the_plant_the_model_or_both() {
    let bare = scenario("").build(here()).unwrap();
    let m0 = mass_matrix(&bare.plant);
    let payload = |on: &str| {
        format!(
            "[[payloads]]\nlink = \"link3\"\nmass = 2.0\ncom = [0.1, 0.0, 0.0]\non = \"{on}\"\n"
        )
    };
    let plant_only = scenario(&payload("plant")).build(here()).unwrap();
    assert_ne!(mass_matrix(&plant_only.plant), m0);
    assert_eq!(mass_matrix(&plant_only.model.inner), m0);
    let model_only = scenario(&payload("model")).build(here()).unwrap();
    assert_eq!(mass_matrix(&model_only.plant), m0);
    assert_ne!(mass_matrix(&model_only.model.inner), m0);
    let both = scenario(&payload("both")).build(here()).unwrap();
    assert_eq!(mass_matrix(&both.plant), mass_matrix(&both.model.inner));
    assert_eq!(mass_matrix(&both.plant), mass_matrix(&plant_only.plant));
    // The default (on = "plant") written back reads back equal.
    let s = scenario("[[payloads]]\nlink = \"link3\"\nmass = 1.0\n");
    assert_eq!(Scenario::from_toml(&s.to_toml().unwrap()).unwrap(), s);
}

#[test]
fn bad_payloads_and_sets_name_the_key() {
    let e = scenario("[[payloads]]\nlink = \"nope\"\nmass = 1.0\n")
        .build(here())
        .unwrap_err();
    assert_eq!(invalid_key(&e), "payloads[0].link");
    assert!(
        e.to_string().contains("link \"nope\" is not in the robot"),
        "{e}"
    );
    let e = scenario("[[payloads]]\nlink = \"link1\"\nmass = -1.0\n")
        .build(here())
        .unwrap_err();
    assert_eq!(invalid_key(&e), "payloads[0].mass");
    assert!(
        e.to_string().contains("mass = -1 must be finite, >= 0"),
        "{e}"
    );
    let e = Scenario::from_toml(&format!(
        "{ARM}{CONTROLLER}[[payloads]]\nlink = \"link1\"\nmass = 1.0\nmas = 2.0\n"
    ))
    .unwrap_err();
    assert!(e.to_string().contains("unknown field `mas`"), "{e}");
    let e = Scenario::from_toml(&format!(
        "{ARM}{CONTROLLER}[[payloads]]\nlink = \"link1\"\nmass = 1.0\non = \"robot\"\n"
    ))
    .unwrap_err();
    assert!(e.to_string().contains("unknown variant `robot`"), "{e}");
    for (set, key) in [
        (
            "payload = { link = \"link3\", mass = [2.0, 1.0] }\ntolerance = 1e-3",
            "uncertainty.payload.mass",
        ),
        (
            "inertia_scale = [0.0, 1.0]\ntolerance = 1e-3",
            "uncertainty.inertia_scale",
        ),
        (
            "link_inertia_scale = { link2 = [1.0, -1.0] }\ntolerance = 1e-3",
            "uncertainty.link_inertia_scale.link2",
        ),
        (
            "inertia_scale = [0.5, 1.0]\ntolerance = -1.0",
            "uncertainty.tolerance",
        ),
        (
            "inertia_scale = [0.5, 1.0]\ntolerance = 1e-3\nmax_bound_share = 2.0",
            "uncertainty.max_bound_share",
        ),
        (
            "inertia_scale = [0.5, 1.0]\ntolerance = 1e-3\npoints = 0",
            "uncertainty.points",
        ),
        (
            "inertia_scale = [0.5, 1.0]\nlink_inertia_scale = { link1 = [1.0, 2.0], link2 = [1.0, 2.0], link3 = [1.0, 2.0] }\ntolerance = 1e-3\npoints = 11",
            "uncertainty.points",
        ),
        ("tolerance = 1e-3", "uncertainty"),
    ] {
        let s = scenario(&format!("[uncertainty]\n{set}\n"));
        let e = robustness(&s, here(), None, &mut |_| {}).unwrap_err();
        assert_eq!(invalid_key(&e), key, "{set}: {e}");
    }
    let e = robustness(&scenario(""), here(), None, &mut |_| {}).unwrap_err();
    assert_eq!(invalid_key(&e), "uncertainty");
    // A payload range on a link the robot does not have is refused before any run.
    let s = scenario(
        "[uncertainty]\npayload = { link = \"hand\", mass = [0.0, 1.0] }\ntolerance = 1e-3\n",
    );
    let e = robustness(&s, here(), None, &mut |_| panic!("ran")).unwrap_err();
    assert_eq!(invalid_key(&e), "uncertainty.payload.link");
}

#[test]
fn grids_put_the_payload_fastest_and_random_sets_follow_the_seed() {
    let s = scenario(
        "[uncertainty]\npayload = { link = \"link3\", mass = [0.0, 2.0] }\ninertia_scale = [0.5, 1.5]\npoints = 3\ntolerance = 1e-3\n",
    );
    let c = cases(s.uncertainty.as_ref().unwrap()).unwrap();
    let got: Vec<(f64, f64)> = c
        .iter()
        .map(|c| (c.payload_mass.unwrap(), c.inertia_scale.unwrap()))
        .collect();
    assert_eq!(
        got,
        [
            (0.0, 0.5),
            (1.0, 0.5),
            (2.0, 0.5),
            (0.0, 1.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (0.0, 1.5),
            (1.0, 1.5),
            (2.0, 1.5)
        ]
    );
    let r = |seed: u64| {
        let s = scenario(&format!(
            "[uncertainty]\ninertia_scale = [0.5, 1.5]\nsampling = \"random\"\npoints = 4\nseed = {seed}\ntolerance = 1e-3\n"
        ));
        cases(s.uncertainty.as_ref().unwrap()).unwrap()
    };
    assert_eq!(r(7), r(7));
    assert_ne!(r(7), r(8));
    assert!(
        r(7).iter()
            .all(|c| (0.5..=1.5).contains(&c.inertia_scale.unwrap()))
    );
}

#[test]
fn robustness_reports_the_worst_case_and_the_tolerated_range() {
    // Underestimated plants up to 10 x heavier, with a tolerance the nominal case meets.
    let s = scenario(
        "[uncertainty]\ninertia_scale = [1.0, 10.0]\npoints = 3\ntolerance = 1e-2\nmax_bound_share = 0.5\n",
    );
    let mut fractions = Vec::new();
    let r = robustness(&s, here(), None, &mut |f| fractions.push(f)).unwrap();
    assert_eq!(r.cases.len(), 3);
    assert!(fractions.windows(2).all(|w| w[0] <= w[1]) && fractions.last() == Some(&1.0));
    // The nominal case is exactly `satrise run`'s.
    let mut built = s.build(here()).unwrap();
    let alone = built.run(&mut |_| {}).unwrap();
    assert_eq!(r.cases[0].rms_e1, alone.metrics.rms_e1);
    assert_eq!(r.cases[0].rms_e1_joint, alone.metrics.rms_e1_joint);
    let worst = &r.cases[r.worst];
    assert!(
        r.cases
            .iter()
            .all(|c| c.worst_joint_rms <= worst.worst_joint_rms)
    );
    if let Some([lo, hi]) = r.tolerated_scale {
        assert_eq!(lo, 1.0);
        assert!(
            r.cases
                .iter()
                .filter(|c| c.case.inertia_scale.unwrap() <= hi)
                .all(|c| c.passed)
        );
    }
    let csv = table_csv(&r);
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "case,payload_mass,inertia_scale,rms_norm_e1,worst_joint_rms_e1,rms_e1_0,rms_e1_1,rms_e1_2,bound_share,max_torque_ratio,passed,error,failing_assumptions"
    );
    assert_eq!(csv.lines().count(), 4);
}

#[test]
fn the_cli_writes_the_table_and_the_plot_and_fails_a_failing_set() {
    let dir = std::env::temp_dir().join(format!("satrise-h19-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm.toml");
    // A tolerance no run meets: every case fails, exit code 1.
    std::fs::write(
        &path,
        format!("{ARM}{CONTROLLER}[uncertainty]\ninertia_scale = [0.5, 2.0]\npoints = 2\ntolerance = 1e-12\n"),
    )
    .unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = satrise_sim::cli::main_with(
        [
            "robustness".to_string(),
            path.display().to_string(),
            "--out".into(),
            dir.join("out").display().to_string(),
        ],
        &mut out,
        &mut err,
    );
    let (out, err) = (
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    );
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("robustness: 0 of 2 cases pass"), "{out}");
    assert!(out.contains("verdict: FAIL"), "{out}");
    assert!(
        err.contains("the robustness report fails: 2 of 2 cases fail"),
        "{err}"
    );
    let svg = std::fs::read_to_string(dir.join("out/robustness.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}",
        &svg[..40]
    );
    assert!(svg.contains("tolerance"));
    let csv = std::fs::read_to_string(dir.join("out/robustness.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn gains_with_effort_limits_need_no_controller_table() {
    let dir = std::env::temp_dir().join(format!("satrise-h19-gains-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm.toml");
    std::fs::write(&path, ARM).unwrap();
    let run = |extra: &[&str]| {
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let mut args = vec![
            "gains".to_string(),
            "--scenario".into(),
            path.display().to_string(),
        ];
        args.extend(extra.iter().map(|s| (*s).to_string()));
        let code = satrise_sim::cli::main_with(args, &mut out, &mut err);
        (
            code,
            String::from_utf8(out).unwrap(),
            String::from_utf8(err).unwrap(),
        )
    };
    let (code, out, err) = run(&["--effort-limits"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("gamma1 = [90.0, 80.0, 70.0]"), "{out}");
    // Without --effort-limits the controller is still required, as before.
    let (code, _, err) = run(&[]);
    assert_eq!(code, 1);
    assert!(err.contains("missing field `controller`"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_cli_design_option_says_when_no_model_passes() {
    let dir = std::env::temp_dir().join(format!("satrise-h19-design-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm.toml");
    std::fs::write(
        &path,
        format!("{ARM}{CONTROLLER}[uncertainty]\ninertia_scale = [0.5, 1.0]\npoints = 2\ntolerance = 1e-12\n"),
    )
    .unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = satrise_sim::cli::main_with(
        [
            "robustness".to_string(),
            path.display().to_string(),
            "--design".into(),
            "--out".into(),
            dir.join("out").display().to_string(),
        ],
        &mut out,
        &mut err,
    );
    let (out, err) = (
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    );
    assert_eq!(code, 1, "{out}{err}");
    for line in [
        "nominal model: 0 of 2 cases pass",
        "upper model (heaviest payload, largest scale): 0 of 2 cases pass",
        "model M scaled by 4: 0 of 2 cases pass",
        "bounds over the set (safety 1.2): m_lower = ",
        "gains designed for the set: alpha1 = ",
        "nominal model, gains designed for the set: 0 of 2 cases pass",
        "model M scaled by 4, gains designed for the set: 0 of 2 cases pass",
        "no candidate model passes, although the set needs at most",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    assert!(!dir.join("out/designed.toml").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_designer_says_when_the_torque_limits_make_it_impossible() {
    // 1 N m per joint cannot hold the arm up against gravity along the trajectory.
    let s = Scenario::from_toml(&format!(
        "{ARM}{}[uncertainty]\ninertia_scale = [1.0, 1.0]\npoints = 1\ntolerance = 1e-3\n",
        CONTROLLER.replace("gamma1 = [90.0, 80.0, 70.0]", "gamma1 = [1.0, 1.0, 1.0]")
    ))
    .unwrap();
    let d = satrise_sim::robustness::design(&s, here(), None, &mut |_| {}).unwrap();
    assert!(d.scenario.is_none() && d.chosen.is_none());
    // Six models with the scenario's gains, and six again with gains designed for the set
    // when the designer finds some.
    assert_eq!(d.tried.len(), if d.set_gains.is_some() { 12 } else { 6 });
    let why = d.impossible.unwrap();
    assert!(
        why.starts_with("impossible with these torque limits: a case of the set needs"),
        "{why}"
    );
}
