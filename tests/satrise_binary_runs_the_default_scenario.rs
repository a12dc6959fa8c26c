//! The `satrise` binary itself: `satrise run` with no scenario exits 0, prints the summary and
//! writes the log and the plots; a missing scenario file exits non-zero with a clear message.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use std::process::Command;

#[test]
fn satrise_run_without_arguments_writes_log_and_plots() {
    let out_dir = std::env::temp_dir().join(format!("satrise-bin-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args(["run", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("bound violations"), "{stdout}");
    for f in [
        "log.csv",
        "tracking.svg",
        "error.svg",
        "torque.svg",
        "lyapunov.svg",
    ] {
        assert!(out_dir.join(f).metadata().unwrap().len() > 100, "{f}");
    }
    let missing = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args(["run", "/nonexistent.toml"])
        .output()
        .unwrap();
    assert!(!missing.status.success());
    assert!(
        String::from_utf8_lossy(&missing.stderr).contains("cannot read scenario /nonexistent.toml")
    );
}

#[test]
fn the_facade_reexports_the_simulator() {
    let s = satrise::sim::scenario::Scenario::default_scenario().unwrap();
    let mut built = s.build(std::path::Path::new(".")).unwrap();
    let r = built.run(&mut |_| {}).unwrap();
    assert_eq!(r.metrics.bound_violations, 0);
    assert!(r.metrics.rms_e1 < 1e-3);
}

/// Reads a `.npy` file of `<f8` records: its field names and its values, row-major.
fn read_npy(path: &std::path::Path) -> (Vec<String>, Vec<f64>) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00", "{}", path.display());
    let len = usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
    assert_eq!((10 + len) % 64, 0, "header not 64-byte aligned");
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    let fields: Vec<String> = header
        .split("('")
        .skip(1)
        .map(|f| f.split('\'').next().unwrap().to_owned())
        .collect();
    let rows: usize = header
        .split("'shape': (")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .unwrap()
        .parse()
        .unwrap();
    let values: Vec<f64> = bytes[10 + len..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(values.len(), rows * fields.len(), "row count in the header");
    (fields, values)
}

#[test]
fn satrise_run_format_npy_holds_the_csv_columns_bit_for_bit() {
    let base = std::env::temp_dir().join(format!("satrise-npy-{}", std::process::id()));
    let scenario = base.join("short.toml");
    std::fs::create_dir_all(&base).unwrap();
    let text =
        satrise::sim::scenario::DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 0.5");
    assert_ne!(text, satrise::sim::scenario::DEFAULT_SCENARIO);
    std::fs::write(&scenario, text).unwrap();
    for format in ["csv", "npy"] {
        let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
            .args(["run", "--format", format, "--out"])
            .arg(base.join(format))
            .arg(&scenario)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains(&format!("monitor.{format}")));
    }
    for name in ["log", "monitor"] {
        let csv = std::fs::read_to_string(base.join("csv").join(format!("{name}.csv"))).unwrap();
        let mut lines = csv.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect();
        let want: Vec<f64> = lines
            .flat_map(|l| {
                l.split(',')
                    .map(|v| v.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()
            })
            .collect();
        let (fields, values) = read_npy(&base.join("npy").join(format!("{name}.npy")));
        assert_eq!(fields, header, "{name}");
        assert_eq!(values.len(), want.len(), "{name}");
        assert!(
            values.len() > 500 * header.len(),
            "{name}: {} values",
            values.len()
        );
        for (a, b) in values.iter().zip(&want) {
            assert_eq!(a.to_bits(), b.to_bits(), "{name}");
        }
    }
    let _ = std::fs::remove_dir_all(&base);
}
