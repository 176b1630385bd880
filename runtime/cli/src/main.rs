//! The `maarco` binary; all logic is in the `maarco_cli` library.

// The rover model the binary runs: the generated MAARCO equations.
type Model = maarco_sim::Rover;

fn main() {
    let code = maarco_cli::run::<Model>(
        std::env::args_os(),
        &mut std::io::stdin().lock(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr(),
    );
    std::process::exit(code);
}
