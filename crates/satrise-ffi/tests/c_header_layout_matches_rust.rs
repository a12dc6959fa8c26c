//! The committed header compiles as strict C99 and C11, links from C, and its structs have
//! the sizes, alignments and field offsets of the Rust definitions (the ABI both sides
//! assume).

#![allow(clippy::panic, clippy::unwrap_used)]

mod support;

use std::collections::HashMap;
use std::mem::{align_of, offset_of, size_of};

use satrise_ffi::*;

#[test]
fn header_is_strict_c99() {
    let Some(cc) = support::cc() else { return };
    support::assert_header_current();
    let out = std::process::Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Wpedantic",
            "-Werror",
            "-fsyntax-only",
        ])
        .args(["-x", "c"])
        .arg(support::header_path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn c_layout_of_every_struct_equals_rust() {
    let Some(cc) = support::cc() else { return };
    let exe = support::build_c(&cc, "abi_layout");
    let stdout = support::run(&exe, &[]);
    let mut c: HashMap<String, Vec<usize>> = HashMap::new();
    let mut version = None;
    for line in stdout.lines() {
        let mut words = line.split_whitespace();
        let name = words.next().unwrap().to_owned();
        if name == "version" {
            version = words.next().map(str::to_owned);
            continue;
        }
        c.insert(name, words.map(|w| w.parse().unwrap()).collect());
    }
    assert_eq!(version.as_deref(), Some(env!("CARGO_PKG_VERSION")));

    let mut checked = 0;
    macro_rules! layout {
        ($($t:ty),*) => {$(
            let name = stringify!($t);
            assert_eq!(
                c.get(name).map(Vec::as_slice),
                Some([size_of::<$t>(), align_of::<$t>()].as_slice()),
                "{name}: C (size, align) vs Rust"
            );
            checked += 1;
        )*};
    }
    macro_rules! offset {
        ($($t:ident . $f:ident),*) => {$(
            let name = concat!(stringify!($t), ".", stringify!($f));
            assert_eq!(
                c.get(name).map(Vec::as_slice),
                Some([offset_of!($t, $f)].as_slice()),
                "{name}: C offset vs Rust"
            );
            checked += 1;
        )*};
    }
    layout!(
        SatriseF64,
        SatriseF32,
        SatriseGainsF64,
        SatriseGainsF32,
        SatriseBoundsF64,
        SatriseBoundsF32,
        SatriseCheckF64,
        SatriseCheckF32,
        SatriseHurwitzCheckF64,
        SatriseHurwitzCheckF32,
        SatriseConditionReportF64,
        SatriseConditionReportF32,
        SatriseDesignSpecF64,
        SatriseDesignSpecF32,
        SatriseDesignF64,
        SatriseDesignF32,
        SatriseErrorDetail,
        SatriseStatus,
        SatriseMode
    );
    offset!(
        SatriseGainsF64.gamma1,
        SatriseGainsF64.beta,
        SatriseGainsF32.gamma1,
        SatriseGainsF32.beta,
        SatriseErrorDetail.which,
        SatriseErrorDetail.joint,
        SatriseErrorDetail.message,
        SatriseConditionReportF64.hurwitz,
        SatriseConditionReportF64.all_hold_and_hurwitz,
        SatriseDesignF64.report,
        SatriseDesignSpecF64.beta
    );
    assert_eq!(
        checked,
        c.len(),
        "every line the C program printed was compared"
    );
}
