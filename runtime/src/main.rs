//! The `maarco` binary; all logic is in `maarco_runtime::cli`.

// The rover model the binary runs: the generated MAARCO equations.
type Model = maarco_runtime::rover::Rover;

fn main() {
    let code = maarco_runtime::cli::run::<Model>(
        std::env::args_os(),
        &mut std::io::stdin().lock(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr(),
    );
    std::process::exit(code);
}
