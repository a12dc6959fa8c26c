//! Acceptance of issue #19 on example-robot-data's Panda (fingers locked), in satrise's own
//! simulator: gains from `satrise gains --scenario F --effort-limits` (no `[controller]`
//! table), a sinusoidal trajectory around the home pose from 0.1 rad off at 1 kHz, and an
//! uncertainty set of 0 to 2 kg at the hand. The nominal design (the model without the
//! payload) fails the robustness report; the uncertainty-set design (`robustness::design`)
//! passes it (and the 2 kg case of the nominal design says Assumption 4 fails). Skips with a message when Python, `pin` or `example-robot-data` is missing (set
//! `SATRISE_PYTHON`).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::Command;

use satrise_sim::robustness::{design, summary, table_csv};
use satrise_sim::scenario::Scenario;

/// The Panda URDF of the installed example-robot-data, or `None` with a message.
fn panda_urdf() -> Option<PathBuf> {
    let py = std::env::var("SATRISE_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let script =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/pinocchio_payload_reference.py");
    let out = Command::new(&py).arg(script).arg("--robots-dir").output();
    match out {
        Ok(o) if o.status.success() => {
            let p = PathBuf::from(String::from_utf8_lossy(&o.stdout).trim())
                .join("panda_description/urdf/panda.urdf");
            if p.is_file() {
                Some(p)
            } else {
                eprintln!(
                    "skipped: {} missing (pip install example-robot-data)",
                    p.display()
                );
                None
            }
        }
        _ => {
            eprintln!(
                "skipped: example-robot-data not found with `{py}` (pip install pin example-robot-data, set SATRISE_PYTHON)"
            );
            None
        }
    }
}

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

fn base_toml(urdf: &std::path::Path) -> String {
    let joints: Vec<String> = HOME
        .iter()
        .enumerate()
        .map(|(i, q)| {
            format!(
                "  {{ kind = \"sine\", offset = {q}, amplitude = 0.2, omega = {}, start_rate = 1.0 }},",
                0.8 + 0.1 * i as f64
            )
        })
        .collect();
    let q0: Vec<String> = HOME.iter().map(|q| format!("{}", q + 0.1)).collect();
    format!(
        r#"[plant]
kind = "urdf"
path = "{}"
locked = {{ panda_finger_joint1 = 0.0, panda_finger_joint2 = 0.0 }}

[trajectory]
joints = [
{}
]

[simulation]
duration = 6.0
period = 0.001
q0 = [{}]
monitor = false

[metrics]
window_start = 3.0
"#,
        urdf.display(),
        joints.join("\n"),
        q0.join(", ")
    )
}

fn gains_from_cli(dir: &std::path::Path, text: &str) -> String {
    let path = dir.join("panda.toml");
    std::fs::write(&path, text).unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = satrise_sim::cli::main_with(
        [
            "gains".to_string(),
            "--scenario".into(),
            path.display().to_string(),
            "--effort-limits".into(),
            // The core designer's gains (with the sdp feature `satrise gains` returns certified
            // ones by default, which track this arm too slowly for the 1e-3 rad tolerance).
            "--no-certificate".into(),
        ],
        &mut out,
        &mut err,
    );
    let out = String::from_utf8(out).unwrap();
    assert_eq!(code, 0, "{out}{}", String::from_utf8_lossy(&err));
    let mut table = String::from("[controller]\n");
    for line in out.lines() {
        for key in ["alpha1", "alpha2", "alpha3", "gamma1", "gamma2", "beta"] {
            if let Some(v) = line.strip_prefix(&format!("{key} = ")) {
                writeln!(table, "{key} = {v}").unwrap();
            }
        }
    }
    assert_eq!(table.lines().count(), 7, "{out}");
    table
}

#[test]
fn nominal_design_fails_and_the_uncertainty_set_design_passes() {
    let Some(urdf) = panda_urdf() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("satrise-h19-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = base_toml(&urdf);
    let controller = gains_from_cli(&dir, &base);
    let text = format!(
        "{base}\n{controller}\n[uncertainty]\npayload = {{ link = \"panda_hand\", mass = [0.0, 2.0], com = [0.0, 0.0, 0.1] }}\npoints = 3\ntolerance = 1e-3\nmax_bound_share = 0.01\n"
    );
    let scenario = Scenario::from_toml(&text).unwrap();
    let here = std::path::Path::new(".");
    // The designer's first candidate is the nominal design itself (the scenario's model and
    // gains): its report is the robustness run of the nominal design, as `robustness` gives it.
    let d = design(&scenario, here, None, &mut |_| {}).unwrap();
    for (name, r) in &d.tried {
        eprintln!("{name}:\n{}", summary(r));
    }
    let (first, nominal) = &d.tried[0];
    assert_eq!(first, "nominal model");
    eprintln!("nominal model:\n{}{}", summary(nominal), table_csv(nominal));
    assert!(!nominal.all_pass(), "{}", summary(nominal));
    // Without payload the nominal design tracks within the tolerance; the 2 kg case fails.
    assert!(nominal.cases[0].passed, "{}", summary(nominal));
    assert_eq!(nominal.cases[nominal.worst].case.payload_mass, Some(2.0));
    // ... and says why the theorem does not cover it: the model lacks the payload.
    assert!(nominal.cases[0].assumptions.is_empty());
    assert_eq!(nominal.cases[2].assumptions[0].number, 4);
    let chosen = d
        .scenario
        .as_ref()
        .unwrap_or_else(|| panic!("{:?}", d.impossible));
    eprintln!("chosen: {:?}", d.chosen);
    // The chosen candidate's robustness run (the last tried) passes the whole set.
    let (_, verified) = d.tried.last().unwrap();
    assert!(verified.all_pass(), "{}", summary(verified));
    assert_eq!(verified.tolerated_payload, Some(2.0));
    // The chosen scenario, written as `designed.toml` and read back, is the verified one
    // (runs are deterministic: it passes the same way).
    assert_eq!(
        &Scenario::from_toml(&chosen.to_toml().unwrap()).unwrap(),
        chosen
    );
    // The first report equals a plain robustness run of the nominal design, case for case
    // on the failing one (one run, not the whole set again).
    let two_kg =
        satrise_sim::robustness::robustness_cases(&scenario, here, Some(&[2]), None, &mut |_| {})
            .unwrap();
    assert_eq!(two_kg[0], nominal.cases[2]);
    let _ = std::fs::remove_dir_all(&dir);
}
