//! `satrise run` and `satrise compare` check `--out` before they simulate: a file in place of
//! the directory, a path under a file, or a directory without write permission fail at once
//! with the path in the message, and no run is reported (`run` prints "simulated ... s" on
//! stderr after its run, `compare` prints its table).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn satrise(args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("satrise-out-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A directory nobody may write to, or `None` when permissions are not enforced (root).
fn read_only_dir(parent: &Path) -> Option<PathBuf> {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = parent.join("read-only");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).unwrap();
    if std::fs::write(dir.join("probe"), "x").is_ok() {
        return None;
    }
    Some(dir)
}

fn assert_refused_before_running(what: &str, out: &Output, path: &Path, reason: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success(), "{what}: exit 0; stdout {stdout}");
    assert!(
        stderr.contains(&path.display().to_string()) && stderr.contains(reason),
        "{what}: {stderr}"
    );
    assert!(
        !stderr.contains("simulated"),
        "{what}: the run went ahead: {stderr}"
    );
    assert!(
        !stdout.contains("rms"),
        "{what}: the run went ahead: {stdout}"
    );
}

#[test]
fn a_bad_out_directory_fails_before_the_run() {
    let dir = scratch("bad");
    let file = dir.join("a-file");
    std::fs::write(&file, "not a directory").unwrap();
    let under_file = file.join("sub");
    let read_only = read_only_dir(&dir);
    for command in [&["run"][..], &["compare"][..]] {
        let what = command[0];
        let out = satrise(command, &file);
        assert_refused_before_running(what, &out, &file, "cannot create");
        let out = satrise(command, &under_file);
        assert_refused_before_running(what, &out, &under_file, "cannot create");
        if let Some(ro) = &read_only {
            let out = satrise(command, ro);
            assert_refused_before_running(what, &out, ro, "cannot write");
        }
    }
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "not a directory",
        "the file given as --out is left alone"
    );
    if let Some(ro) = &read_only {
        use std::os::unix::fs::PermissionsExt as _;
        std::fs::set_permissions(ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
