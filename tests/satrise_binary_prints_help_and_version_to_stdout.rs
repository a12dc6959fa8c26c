//! `satrise --help`, `satrise run --help` and `satrise --version` print to stdout and exit 0,
//! as clap does; a usage error still goes to stderr with exit 2.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

fn satrise(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn help_and_version_go_to_stdout_with_exit_0() {
    let (code, out, err) = satrise(&["--help"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("Usage: satrise"), "{out}");
    assert!(err.is_empty(), "{err}");
    let (code, out, err) = satrise(&["run", "--help"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("metrics.json"), "{out}");
    let (code, out, err) = satrise(&["--version"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.trim(), format!("satrise {}", env!("CARGO_PKG_VERSION")));
    assert!(err.is_empty(), "{err}");
}

#[test]
fn a_usage_error_goes_to_stderr_with_exit_2() {
    let (code, out, err) = satrise(&["run", "--no-such-flag"]);
    assert_eq!(code, 2);
    assert!(out.is_empty(), "{out}");
    assert!(err.contains("--no-such-flag"), "{err}");
}
