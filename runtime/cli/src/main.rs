//! The `maarco` binary; all logic is in the `maarco_cli` library.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether the process was started without a standard output (`maarco eval >&-`).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Runs before `main` and before the Rust runtime starts, which opens `/dev/null` on a
/// closed standard descriptor: only here can a closed stdout be told from a redirection
/// to `/dev/null`.
#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".init_array")]
static SEE_STDOUT: extern "C" fn() = {
    extern "C" fn see_stdout() {
        // SAFETY: fcntl(F_GETFD) only queries the descriptor table.
        let closed = unsafe { libc::fcntl(1, libc::F_GETFD) } == -1;
        STDOUT_CLOSED.store(closed, Ordering::Relaxed);
    }
    see_stdout
};

/// Standard output when the process was started without one: every write fails, so a
/// command that prints says so and exits 1 instead of writing nothing and exiting 0.
struct Closed;

impl Write for Closed {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(std::io::Error::other(
            "it is closed (the process was started without file descriptor 1)",
        ))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn main() {
    let mut out: Box<dyn Write> = if STDOUT_CLOSED.load(Ordering::Relaxed) {
        Box::new(Closed)
    } else {
        Box::new(std::io::stdout().lock())
    };
    let code = maarco_cli::run_with(
        std::env::args_os(),
        &mut std::io::stdin().lock(),
        &mut out,
        &mut std::io::stderr(),
        &maarco_cli::interrupt::Interrupt::signals(),
    );
    drop(out);
    std::process::exit(code);
}
