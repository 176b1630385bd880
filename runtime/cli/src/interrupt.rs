//! SIGINT and SIGTERM as a flag the simulation polls: the first signal asks the running
//! command to stop cleanly (the rows so far are kept, the files are marked incomplete,
//! exit code 130); a second one ends the process at once (exit code 130). The simulator
//! core never sees a signal: it gets a plain flag through its observer.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Once};

/// The exit code of an interrupted command (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: i32 = 130;

/// Whether the command was asked to stop.
pub struct Interrupt {
    flag: Arc<AtomicBool>,
    signals: bool,
    armed: Once,
}

impl Interrupt {
    /// A flag set by SIGINT and SIGTERM, once [`Interrupt::arm`] installed the handlers
    /// (a command that simulates arms it; `eval` and `--help` keep the default handling).
    pub fn signals() -> Interrupt {
        Interrupt {
            flag: Arc::new(AtomicBool::new(false)),
            signals: true,
            armed: Once::new(),
        }
    }

    /// A flag only the caller sets (through [`Interrupt::flag`]): for running commands
    /// in-process, where signal handlers would be the test harness's business.
    pub fn manual() -> Interrupt {
        Interrupt {
            flag: Arc::new(AtomicBool::new(false)),
            signals: false,
            armed: Once::new(),
        }
    }

    /// The flag itself.
    pub fn flag(&self) -> &Arc<AtomicBool> {
        &self.flag
    }

    /// True once a stop was asked for.
    pub fn is_set(&self) -> bool {
        self.flag.load(Ordering::Relaxed)
    }

    /// Install the signal handlers (once; a no-op for [`Interrupt::manual`]). Should the
    /// operating system refuse them, the default handling stays.
    pub fn arm(&self) {
        if !self.signals {
            return;
        }
        self.armed.call_once(|| {
            for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
                // Registered first, so it sees the flag as the earlier signal left it:
                // the second signal exits at once.
                let _ = signal_hook::flag::register_conditional_shutdown(
                    sig,
                    EXIT_INTERRUPTED,
                    Arc::clone(&self.flag),
                );
                let _ = signal_hook::flag::register(sig, Arc::clone(&self.flag));
            }
        });
    }
}
