//! The `maarco` binary; all logic is in the `maarco_cli` library.

fn main() {
    let code = maarco_cli::run_with(
        std::env::args_os(),
        &mut std::io::stdin().lock(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr(),
        &maarco_cli::interrupt::Interrupt::signals(),
    );
    std::process::exit(code);
}
