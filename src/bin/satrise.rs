//! The `satrise` command line (see `satrise --help`).

fn main() {
    let code = satrise::sim::cli::main_with(
        std::env::args().skip(1),
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    );
    std::process::exit(code);
}
