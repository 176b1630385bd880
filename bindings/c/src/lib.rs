//! `maarco-c`: the generated vehicle models as a C library, `libmaarco_c.a` and
//! `libmaarco_c.so` (`cargo build --release -p maarco-c`), declared by
//! `bindings/c/include/maarco.h`. Every function translates its arguments for the
//! value-in/value-out core (`maarco_sim::vehicles`, what `maarco eval` uses too), so the
//! two cannot disagree; nothing here knows a model.
//!
//! - [`api`]: every exported function, declared once (their documentation is the
//!   header's).
//! - [`boundary`]: model handles, argument checks, and the guard that keeps every panic
//!   from unwinding into C.
//! - [`codes`]: error codes and their messages.
//! - [`strings`]: the metadata's strings as C strings.
//! - [`ctype`]: how each Rust type of the interface is spelled in C.
//! - [`header`]: the header's text, from [`api::FUNCTIONS`] and the metadata
//!   (`cargo xtask regenerate` writes it through the `maarco-c-header` program).
#![warn(missing_docs)]

pub mod api;
pub mod boundary;
pub mod codes;
pub mod ctype;
pub mod header;
pub mod strings;

pub use api::maarco_workspace;
pub use boundary::maarco_model;
