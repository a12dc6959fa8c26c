//! Building the C++ programs of `cpp/` with g++ against the staticlib cargo built for the
//! tests, under `target/<profile>/satrise-ffi-cpp/` (never in the source tree).

#![allow(clippy::panic, dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The header cbindgen generates from the crate's source now.
pub fn generated_header() -> Vec<u8> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("cbindgen.toml: {e}"));
    let bindings = cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen: {e}"));
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    generated
}

/// `include/satrise.h`.
pub fn header_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("include/satrise.h")
}

/// Panics unless the committed header is the generated one (C++ compiled against a stale
/// header would disagree with the library on struct layouts).
pub fn assert_header_current() {
    let committed = std::fs::read(header_path()).unwrap_or_default();
    assert!(
        committed == generated_header(),
        "{} differs from what cbindgen generates; regenerate it with \
         SATRISE_BLESS_HEADER=1 cargo test -p satrise-ffi --test header_matches_cbindgen",
        header_path().display()
    );
}

/// The C++ compiler (`$CXX`, else `g++`), or `None` with a message when there is none.
pub fn cxx() -> Option<PathBuf> {
    let cxx = std::env::var_os("CXX").map_or_else(|| PathBuf::from("g++"), PathBuf::from);
    match Command::new(&cxx).arg("--version").output() {
        Ok(out) if out.status.success() => Some(cxx),
        _ => {
            eprintln!(
                "SKIPPED: no C++ compiler ({} not found); the C++ example was not built",
                cxx.display()
            );
            None
        }
    }
}

/// `target/<profile>`: the test binary lives in its `deps/`.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap_or_else(|e| panic!("current_exe: {e}"));
    match exe.parent().and_then(Path::parent) {
        Some(dir) => dir.to_path_buf(),
        None => panic!("no profile directory above {}", exe.display()),
    }
}

/// The staticlib cargo built as a dependency of this test: `deps/libsatrise_ffi.a` beside
/// the test binary (rustc's own output of this build; the copy one level up is only
/// refreshed by `cargo build`, so it can be stale or absent).
pub fn staticlib() -> PathBuf {
    let lib = profile_dir().join("deps").join("libsatrise_ffi.a");
    assert!(
        lib.is_file(),
        "{} not found: cargo builds it with the tests (crate-type staticlib)",
        lib.display()
    );
    lib
}

/// The C compiler (`$CC`, else `gcc`), or `None` with a message when there is none.
pub fn cc() -> Option<PathBuf> {
    let cc = std::env::var_os("CC").map_or_else(|| PathBuf::from("gcc"), PathBuf::from);
    match Command::new(&cc).arg("--version").output() {
        Ok(out) if out.status.success() => Some(cc),
        _ => {
            eprintln!(
                "SKIPPED: no C compiler ({} not found); the header was not compiled as C",
                cc.display()
            );
            None
        }
    }
}

/// Compiles `cpp/<name>.c` as strict C11 into `target/<profile>/satrise-ffi-cpp/<name>`.
pub fn build_c(cc: &Path, name: &str) -> PathBuf {
    compile(
        cc,
        &[
            "-std=c11",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Wpedantic",
            "-Werror",
        ],
        &format!("{name}.c"),
        name,
    )
}

/// Compiles `cpp/<name>.cpp` into `target/<profile>/satrise-ffi-cpp/<exe_name>`.
pub fn build(cxx: &Path, name: &str, exe_name: &str) -> PathBuf {
    compile(
        cxx,
        &[
            "-std=c++17",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Wpedantic",
            "-Werror",
        ],
        &format!("{name}.cpp"),
        exe_name,
    )
}

fn compile(compiler: &Path, flags: &[&str], source: &str, exe_name: &str) -> PathBuf {
    assert_header_current();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out_dir = profile_dir().join("satrise-ffi-cpp");
    std::fs::create_dir_all(&out_dir).unwrap_or_else(|e| panic!("{}: {e}", out_dir.display()));
    let exe = out_dir.join(exe_name);
    let out = Command::new(compiler)
        .args(flags)
        // No contraction into FMA, so that the C++ side rounds as the Rust side does.
        .arg("-ffp-contract=off")
        .arg("-I")
        .arg(dir.join("include"))
        .arg("-I")
        .arg(dir.join("cpp"))
        .arg(dir.join("cpp").join(source))
        .arg(staticlib())
        .args(["-lpthread", "-ldl", "-lm", "-o"])
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("running {}: {e}", compiler.display()));
    assert!(
        out.status.success(),
        "compiling {source} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// Runs `exe` with `args`; its stdout (it must exit 0).
pub fn run(exe: &Path, args: &[&std::ffi::OsStr]) -> String {
    let out = Command::new(exe)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("running {}: {e}", exe.display()));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{} failed ({}):\n{stdout}\n{}",
        exe.display(),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}
