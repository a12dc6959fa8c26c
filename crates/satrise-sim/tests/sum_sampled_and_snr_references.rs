//! Trajectories as sums of terms, sampled (tabulated) references from arrays, CSV and `.npy`
//! files, and sensor noise by SNR: each equals the form it generalises, and each bad value is
//! a typed error naming its key.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::format_push_string,
    reason = "tests fail loudly; small positive step counts"
)]

use std::path::{Path, PathBuf};

use satrise_sim::scenario::{DEFAULT_SCENARIO, Scenario, ScenarioError};
use satrise_sim::simulate::SimResult;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

fn run(s: &Scenario, base: &Path) -> SimResult {
    s.build(base).unwrap().run(&mut |_| {}).unwrap()
}

fn error(s: &Scenario, base: &Path) -> String {
    match s.build(base) {
        Ok(mut b) => match b.run(&mut |_| {}) {
            Ok(_) => panic!("accepted"),
            Err(e) => e.to_string(),
        },
        Err(e) => {
            assert!(
                matches!(e, ScenarioError::Invalid { .. }),
                "not a typed Invalid error: {e:?}"
            );
            e.to_string()
        }
    }
}

/// The default scenario with its two joint trajectories replaced and the run shortened.
fn default_with(joints: &str, duration: f64) -> Scenario {
    let from = "joints = [
  { kind = \"sine\", amplitude = 0.7, omega = 1.0, start_rate = 0.3 },
  { kind = \"sine\", amplitude = 1.2, omega = 1.0, start_rate = 0.3 },
]";
    assert!(DEFAULT_SCENARIO.contains(from));
    let mut s = Scenario::from_toml(&DEFAULT_SCENARIO.replacen(from, joints, 1)).unwrap();
    s.simulation.duration = duration;
    s.metrics.window_start = None;
    s
}

#[test]
fn a_sum_of_one_sine_and_an_offset_is_the_authors_reference_bit_for_bit() {
    let text = std::fs::read_to_string(scenarios().join("tac2014_authors.toml")).unwrap();
    let mut a = Scenario::from_toml(&text).unwrap();
    a.simulation.duration = 3.0;
    a.metrics.window_start = None;
    let from = "{ kind = \"sine\", offset = 45.0, amplitude = 60.0, omega = 2.0, start_rate = 0.01, start_on = \"whole\", units = \"degrees\", pi = 3.1415 },";
    assert!(text.contains(from));
    let to = "{ kind = \"sum\", start_rate = 0.01, start_on = \"whole\", units = \"degrees\", pi = 3.1415, terms = [{ kind = \"constant\", value = 45.0 }, { kind = \"sine\", amplitude = 60.0, omega = 2.0 }] },";
    let mut b = Scenario::from_toml(&text.replacen(from, to, 1)).unwrap();
    b.simulation.duration = 3.0;
    b.metrics.window_start = None;
    let (ra, rb) = (run(&a, &scenarios()), run(&b, &scenarios()));
    assert_eq!(ra.log.q, rb.log.q);
    assert_eq!(ra.log.u, rb.log.u);
    // The round trip through TOML keeps the new kind.
    assert_eq!(Scenario::from_toml(&b.to_toml().unwrap()).unwrap(), b);
}

#[test]
fn a_sum_of_two_sines_runs_and_starts_at_its_offset() {
    let s = default_with(
        "joints = [
  { kind = \"sum\", start_rate = 0.3, terms = [{ kind = \"constant\", value = 0.1 }, { kind = \"sine\", amplitude = 0.5, omega = 1.0 }, { kind = \"sine\", amplitude = 0.2, omega = 3.0, phase = 0.5 }] },
  { kind = \"sine\", amplitude = 1.2, omega = 1.0, start_rate = 0.3 },
]",
        2.0,
    );
    let r = run(&s, &scenarios());
    // qd_0(0) = 0.1 (the start factor on the oscillation only) and e1 = qd - q.
    let n = 2;
    assert!((r.log.qd[0] - 0.1).abs() < 1e-15, "{}", r.log.qd[0]);
    assert!(r.log.qd.len() > 100 * n);
    assert!(r.metrics.rms_e1.is_finite());
}

/// `times` and `values` of joint `i`'s default sine at `dt` over `[0, t_end]`.
fn default_sine_table(amplitude: f64, dt: f64, t_end: f64) -> (Vec<f64>, Vec<f64>) {
    let steps = (t_end / dt).round() as usize;
    let t: Vec<f64> = (0..=steps).map(|k| k as f64 * dt).collect();
    let y = t
        .iter()
        .map(|&x| amplitude * x.sin() * (1.0 - (-0.3 * x * x * x).exp()))
        .collect();
    (t, y)
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

#[test]
fn a_sampled_reference_tracks_like_the_analytic_one_and_files_equal_arrays() {
    let duration = 3.0;
    let (t, y0) = default_sine_table(0.7, 0.002, duration);
    let (_, y1) = default_sine_table(1.2, 0.002, duration);
    let inline = default_with(
        &format!(
            "joints = [
  {{ kind = \"sampled\", times = {}, values = {} }},
  {{ kind = \"sampled\", times = {}, values = {} }},
]",
            list(&t),
            list(&y0),
            list(&t),
            list(&y1)
        ),
        duration,
    );
    let analytic = default_with(
        "joints = [
  { kind = \"sine\", amplitude = 0.7, omega = 1.0, start_rate = 0.3 },
  { kind = \"sine\", amplitude = 1.2, omega = 1.0, start_rate = 0.3 },
]",
        duration,
    );
    let (rs, ra) = (run(&inline, &scenarios()), run(&analytic, &scenarios()));
    let worst_qd = rs
        .log
        .qd
        .iter()
        .zip(&ra.log.qd)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let worst_q = rs
        .log
        .q
        .iter()
        .zip(&ra.log.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "sampled at 2 ms against analytic: max |qd| diff {worst_qd:e}, max |q| diff {worst_q:e}"
    );
    assert!(worst_qd < 1e-7, "{worst_qd}");
    assert!(worst_q < 1e-5, "{worst_q}");

    // The same table from a CSV file and from a .npy file (C order), both relative to the
    // scenario's folder: the same log bit for bit.
    let dir = std::env::temp_dir().join(format!("satrise-sampled-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from("t,q0,q1\n");
    for k in 0..t.len() {
        csv.push_str(&format!("{:?},{:?},{:?}\n", t[k], y0[k], y1[k]));
    }
    std::fs::write(dir.join("ref.csv"), csv).unwrap();
    let mut header = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, 3), }}",
        t.len()
    );
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut npy = b"\x93NUMPY\x01\x00".to_vec();
    npy.extend(u16::try_from(header.len()).unwrap().to_le_bytes());
    npy.extend(header.bytes());
    for k in 0..t.len() {
        for x in [t[k], y0[k], y1[k]] {
            npy.extend(x.to_le_bytes());
        }
    }
    std::fs::write(dir.join("ref.npy"), npy).unwrap();
    for file in ["ref.csv", "ref.npy"] {
        let s = default_with(
            &format!(
                "joints = [
  {{ kind = \"sampled\", file = \"{file}\" }},
  {{ kind = \"sampled\", file = \"{file}\", column = 2 }},
]"
            ),
            duration,
        );
        let rf = run(&s, &dir);
        assert_eq!(rf.log.q, rs.log.q, "{file}");
        // resolved() makes the file path absolute, so the scenario runs from anywhere.
        let moved = s.resolved(&dir);
        assert_eq!(
            run(&moved, Path::new("/")).log.q,
            rs.log.q,
            "{file} resolved"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_sums_and_tables_are_errors_naming_their_key() {
    let ok_row = "{ kind = \"sine\", amplitude = 1.2, omega = 1.0, start_rate = 0.3 }";
    let cases: &[(&str, &str)] = &[
        (
            "{ kind = \"sum\", terms = [] }",
            "trajectory.joints[0].terms: is empty",
        ),
        (
            "{ kind = \"sum\", terms = [{ kind = \"sine\", amplitude = nan, omega = 1.0 }] }",
            "trajectory.joints[0].terms[0].amplitude: must be finite",
        ),
        (
            "{ kind = \"sum\", terms = [{ kind = \"constant\", value = inf }] }",
            "trajectory.joints[0].terms[0].value: must be finite",
        ),
        (
            "{ kind = \"sum\", start_rate = -1.0, terms = [{ kind = \"constant\", value = 1.0 }] }",
            "trajectory.joints[0].start_rate",
        ),
        (
            "{ kind = \"sum\", pi = 3.0, terms = [{ kind = \"constant\", value = 1.0 }] }",
            "trajectory.joints[0].pi: is used only with units = \"degrees\"",
        ),
        (
            "{ kind = \"sampled\", times = [0.0, 1.0, 0.5, 3.0], values = [0.0, 0.0, 0.0, 0.0] }",
            "trajectory.joints[0].times: times must increase strictly: time 2 (0.5) is not after time 1 (1)",
        ),
        (
            "{ kind = \"sampled\", times = [0.0, 1.0, 3.0], values = [0.0, nan, 0.0] }",
            "trajectory.joints[0].times: value 1 is not finite",
        ),
        (
            "{ kind = \"sampled\", times = [0.0, 3.0], values = [0.0, 0.0] }",
            "trajectory.joints[0].times: has 2 samples, at least 3 are needed",
        ),
        (
            "{ kind = \"sampled\", times = [0.0, 1.0, 2.0], values = [0.0, 0.0, 0.0] }",
            "trajectory.joints[0].times: ends at t = 2 s, before simulation.duration = 3 s",
        ),
        (
            "{ kind = \"sampled\", times = [0.5, 1.0, 3.0], values = [0.0, 0.0, 0.0] }",
            "trajectory.joints[0].times: starts at t = 0.5 s",
        ),
        (
            "{ kind = \"sampled\", times = [0.0, 1.0, 3.0] }",
            "trajectory.joints[0].values: is missing",
        ),
        (
            "{ kind = \"sampled\", times = [0.0, 1.0, 3.0], values = [0.0, 0.0, 0.0], column = 1 }",
            "trajectory.joints[0].column: is used only with file",
        ),
        (
            "{ kind = \"sampled\", times = [0.0, 1.0, 3.0], values = [0.0, 0.0, 0.0], file = \"x.csv\" }",
            "trajectory.joints[0].file: give either file or times and values",
        ),
        (
            "{ kind = \"sampled\" }",
            "trajectory.joints[0].times: a sampled trajectory needs times and values, or a file",
        ),
        (
            "{ kind = \"sampled\", file = \"no-such-table.csv\" }",
            "trajectory.joints[0].file: cannot read",
        ),
        (
            "{ kind = \"sampled\", file = \"default.toml\" }",
            "trajectory.joints[0].file: ",
        ),
        (
            "{ kind = \"sampled\", file = \"table.txt\" }",
            "unknown file type (expected .csv or .npy)",
        ),
    ];
    for (row, expected) in cases {
        let s = default_with(&format!("joints = [\n  {row},\n  {ok_row},\n]"), 3.0);
        let e = error(&s, &scenarios());
        assert!(e.contains(expected), "{row}: {e}");
    }
    // A file with too few columns, and with a time going back.
    let dir = std::env::temp_dir().join(format!("satrise-bad-tables-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("one.csv"), "0,1\n1,2\n2,3\n3,4\n").unwrap();
    std::fs::write(dir.join("back.csv"), "0,1\n2,2\n1,3\n3,4\n").unwrap();
    for (row, expected) in [
        (
            "{ kind = \"sampled\", file = \"one.csv\", column = 2 }",
            "trajectory.joints[0].file: ",
        ),
        (
            "{ kind = \"sampled\", file = \"back.csv\" }",
            "trajectory.joints[0].file: times must increase strictly",
        ),
    ] {
        let s = default_with(&format!("joints = [\n  {row},\n  {ok_row},\n]"), 3.0);
        let e = error(&s, &dir);
        assert!(e.contains(expected), "{row}: {e}");
        if row.contains("one.csv") {
            assert!(e.contains("has 2 columns"), "{e}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn noisy(sensor: &str) -> Scenario {
    let text = std::fs::read_to_string(scenarios().join("measurement_noise.toml")).unwrap();
    let start = text.find("[sensor]").expect("a [sensor] section");
    let end = text[start + 1..]
        .find("\n[")
        .map_or(text.len(), |k| start + 1 + k);
    let mut s = Scenario::from_toml(&format!(
        "{}[sensor]\n{sensor}\n{}",
        &text[..start],
        &text[end..]
    ))
    .unwrap();
    s.simulation.duration = 1.0;
    s.metrics.window_start = None;
    s
}

#[test]
fn noise_by_snr_is_noise_by_its_standard_deviation() {
    // Against a given power: 70 dB of 1 rad^2 (Simulink's AWGN Channel default) is
    // sigma = 3.162e-4 rad.
    let sigma = satrise_sim::snr::std_for_snr(70.0, 1.0);
    assert!((sigma - 3.162_277_660_168_38e-4).abs() < 1e-15);
    let by_snr = noisy("q_noise_snr_db = 70.0\nq_signal_power = 1.0\nseed = 7");
    let by_std = noisy(&format!("q_noise_std = {sigma:?}\nseed = 7"));
    let (a, b) = (run(&by_snr, &scenarios()), run(&by_std, &scenarios()));
    assert_eq!(a.log.q, b.log.q);
    assert_eq!(a.log.u, b.log.u);
    // Against the reference's measured power: the same as its std from reference_power.
    let measured = noisy("q_noise_snr_db = 40.0\nseed = 7");
    let built = measured.build(&scenarios()).unwrap();
    let p = satrise_sim::snr::reference_power(&built.trajectory, 1.0, measured.simulation.period);
    assert!(p > 0.0);
    let by_std = noisy(&format!(
        "q_noise_std = {:?}\nseed = 7",
        satrise_sim::snr::std_for_snr(40.0, p)
    ));
    assert_eq!(
        run(&measured, &scenarios()).log.q,
        run(&by_std, &scenarios()).log.q
    );
}

#[test]
fn bad_snr_values_are_errors_naming_their_key() {
    for (sensor, expected) in [
        (
            "q_noise_snr_db = nan",
            "sensor.q_noise_snr_db: must be finite",
        ),
        (
            "q_noise_snr_db = 70.0\nq_noise_std = 0.001",
            "sensor.q_noise_snr_db: give q_noise_std or q_noise_snr_db, not both",
        ),
        (
            "q_noise_snr_db = 70.0\nq_signal_power = 0.0",
            "sensor.q_signal_power: must be finite and > 0",
        ),
        (
            "q_noise_snr_db = 70.0\nq_signal_power = -inf",
            "sensor.q_signal_power: must be finite and > 0",
        ),
        (
            "q_signal_power = 1.0",
            "sensor.q_signal_power: is used only with sensor.q_noise_snr_db",
        ),
        (
            "q_noise_snr_db = -1e308",
            "sensor.q_noise_snr_db: gives a noise level that is not finite",
        ),
    ] {
        let e = error(&noisy(sensor), &scenarios());
        assert!(e.contains(expected), "{sensor}: {e}");
    }
    // A reference at rest at 0 has no power to be relative to.
    let mut s = noisy("q_noise_snr_db = 70.0");
    let zero = default_with(
        "joints = [
  { kind = \"constant\", value = 0.0 },
  { kind = \"constant\", value = 0.0 },
]",
        1.0,
    );
    s.trajectory = zero.trajectory;
    let e = error(&s, &scenarios());
    assert!(
        e.contains("sensor.q_noise_snr_db: the desired trajectory's power is 0"),
        "{e}"
    );
}

/// The noise level 70 dB would give on the authors' TAC 2014 study, under either reading of
/// the ratio (docs/reproduction.md): `cargo test -p satrise-sim --test
/// sum_sampled_and_snr_references seventy_db -- --nocapture`.
#[test]
fn seventy_db_on_the_authors_reference() {
    let s = Scenario::from_file(&scenarios().join("tac2014_authors.toml")).unwrap();
    let built = s.build(&scenarios()).unwrap();
    let p = satrise_sim::snr::reference_power(
        &built.trajectory,
        s.simulation.duration,
        s.simulation.period,
    );
    let measured = satrise_sim::snr::std_for_snr(70.0, p);
    let unit = satrise_sim::snr::std_for_snr(70.0, 1.0);
    println!(
        "tac2014 reference: mean square {p:.6} rad^2; 70 dB -> sigma {measured:.4e} rad (measured), {unit:.4e} rad (1 rad^2)"
    );
    assert!(p > 0.1 && p < 2.0, "{p}");
    assert!((measured / unit - p.sqrt()).abs() < 1e-12);
}
