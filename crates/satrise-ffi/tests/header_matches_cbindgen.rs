//! The committed C header is what cbindgen generates from the crate's source now.

#![allow(clippy::panic)]

mod support;

#[test]
fn committed_header_matches_cbindgen() {
    if std::env::var_os("SATRISE_BLESS_HEADER").is_some() {
        let path = support::header_path();
        std::fs::write(&path, support::generated_header())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    support::assert_header_current();
}
