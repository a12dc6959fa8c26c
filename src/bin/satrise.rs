//! The `satrise` command line (see `satrise --help`).

fn main() {}
