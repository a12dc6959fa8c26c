//! `dist/satrise.pc.in` names this version, and, filled in, is a valid pkg-config file that
//! gives the header's directory and the library (checked when pkg-config is installed).

#![allow(clippy::panic, clippy::unwrap_used)]

use std::path::Path;
use std::process::Command;

#[test]
fn pkg_config_file_names_this_version_and_resolves() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(dir.join("dist/satrise.pc.in")).unwrap();
    assert!(
        text.lines()
            .any(|l| l == format!("Version: {}", env!("CARGO_PKG_VERSION"))),
        "dist/satrise.pc.in: Version must be {}",
        env!("CARGO_PKG_VERSION")
    );
    let Ok(probe) = Command::new("pkg-config").arg("--version").output() else {
        eprintln!("SKIPPED: pkg-config not installed; only the version was checked");
        return;
    };
    assert!(probe.status.success());
    let out_dir = std::env::temp_dir().join(format!("satrise-pc-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    std::fs::write(
        out_dir.join("satrise.pc"),
        text.replace("@PREFIX@", "/opt/satrise"),
    )
    .unwrap();
    let out = Command::new("pkg-config")
        .args(["--cflags", "--libs", "--static", "satrise"])
        .env("PKG_CONFIG_PATH", &out_dir)
        .env_remove("PKG_CONFIG_LIBDIR")
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&out_dir);
    let flags = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for want in [
        "-I/opt/satrise/include",
        "-L/opt/satrise/lib",
        "-lsatrise_ffi",
        "-lm",
    ] {
        assert!(flags.contains(want), "{want} missing from {flags:?}");
    }
}
