//! `V_c` and `P_kappa` in what `satrise run` writes: the `v_c` and `p_kappa` columns of
//! `monitor.csv` and `monitor.npy`, and `monitor.certificate` of `metrics.json` (its verdict,
//! `level` c* and `inside_from`, the certified-sublevel entry time). With the `sdp` feature on
//! the light joint's scenario (certified with its own gains); without it, the columns are NaN
//! and the JSON key null.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use satrise_sim::cli::main_with;

fn run(name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("satrise-cert-files-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/lyapunov_light_joint.toml"),
    )
    .unwrap()
    .replace("duration = 10.0", "duration = 0.5");
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let args = [
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ];
    let code = main_with(args.iter().map(ToString::to_string), &mut out, &mut err);
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&err));
    dir
}

#[test]
fn monitor_csv_and_metrics_json_carry_the_certificate() {
    let dir = run("csv");
    let csv = std::fs::read_to_string(dir.join("monitor.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,v_l,p,nd_norm,nd_dot_norm,v_c,p_kappa"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    assert!(rows.len() > 1000);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    let cert = &json["monitor"]["certificate"];
    if cfg!(feature = "sdp") {
        // V_c is formed (one joint, certified) and non-increasing within the tolerance.
        assert!(rows.iter().all(|r| r[5].is_finite() && r[6].is_finite()));
        let v_c: Vec<f64> = rows.iter().map(|r| r[5]).collect();
        let tol = 1e-4 * v_c[0];
        assert!(v_c.windows(2).all(|w| w[1] <= w[0] + tol));
        assert!(rows.iter().all(|r| r[6] >= -tol), "P_kappa >= 0");
        assert_eq!(cert["formed"], true);
        assert_eq!(cert["v_non_increasing"], true);
        assert_eq!(cert["p_kappa_nonnegative"], true);
        assert!(cert["level"].as_f64().unwrap() > 0.0);
        assert!(cert["inside_from"].is_number(), "{cert}");
        assert_eq!(cert["joints"][0]["x"].as_array().unwrap().len(), 4);
    } else {
        assert!(rows.iter().all(|r| r[5].is_nan() && r[6].is_nan()));
        assert!(cert.is_null());
    }
}
