//! How a Rust type of the C interface is spelled in C, and what a function returns when
//! it fails: the header's prototypes are written from the same declarations as the
//! functions themselves ([`crate::api`]), so the two cannot disagree.

use crate::codes::Code;
use crate::{maarco_model, maarco_workspace};
use std::ffi::{c_char, c_int};

/// A type that crosses the C boundary.
pub trait CType {
    /// Its C declaration of `name` (`const double q[6]`, `size_t i`; `name` empty for a
    /// return type).
    fn decl(name: &str) -> String;
}

/// A return type: what a function returns when it fails with `code` (the code itself
/// for `int`; NULL, NaN or 0 otherwise, as the header documents per function).
pub trait Returned: CType {
    /// The value for a failure.
    fn failed(code: Code) -> Self;
}

fn join(c: &str, name: &str) -> String {
    if name.is_empty() {
        c.to_string()
    } else if c.ends_with('*') {
        format!("{c}{name}")
    } else {
        format!("{c} {name}")
    }
}

macro_rules! plain {
    ($($t:ty => $c:literal, $failed:expr;)*) => {$(
        impl CType for $t {
            fn decl(name: &str) -> String {
                join($c, name)
            }
        }
        impl Returned for $t {
            fn failed(code: Code) -> Self {
                let f: fn(Code) -> $t = $failed;
                f(code)
            }
        }
    )*};
}

plain! {
    c_int => "int", |code| code.0;
    usize => "size_t", |_| 0;
    f64 => "double", |_| f64::NAN;
    () => "void", |_| ();
    *const c_char => "const char *", |_| std::ptr::null();
    *const maarco_model => "const maarco_model *", |_| std::ptr::null();
    *mut maarco_workspace => "maarco_workspace *", |_| std::ptr::null_mut();
}

macro_rules! argument {
    ($($t:ty => $c:literal;)*) => {$(
        impl CType for $t {
            fn decl(name: &str) -> String {
                join($c, name)
            }
        }
    )*};
}

argument! {
    *const f64 => "const double *";
    *mut f64 => "double *";
    *mut c_int => "int *";
    *const maarco_workspace => "const maarco_workspace *";
}

impl<const N: usize> CType for *const [f64; N] {
    fn decl(name: &str) -> String {
        format!("const double {name}[{N}]")
    }
}

impl<const N: usize> CType for *mut [f64; N] {
    fn decl(name: &str) -> String {
        format!("double {name}[{N}]")
    }
}

/// How a C type declares a name ([`CType::decl`]).
pub type Decl = fn(&str) -> String;

/// One exported function, as the header declares it.
pub struct Function {
    /// Its name.
    pub name: &'static str,
    /// Its documentation, line by line (the Rust doc comment).
    pub doc: &'static [&'static str],
    /// The C spelling of its return type.
    pub ret: Decl,
    /// Its arguments: name and C spelling.
    pub args: &'static [(&'static str, Decl)],
}

impl Function {
    /// Its C prototype, without the final semicolon.
    pub fn prototype(&self) -> String {
        let args: Vec<String> = self.args.iter().map(|(n, decl)| decl(n)).collect();
        let args = if args.is_empty() {
            "void".to_string()
        } else {
            args.join(", ")
        };
        let ret = (self.ret)("");
        let sep = if ret.ends_with('*') { "" } else { " " };
        format!("{ret}{sep}{}({args})", self.name)
    }

    /// The position of argument `name`.
    pub fn arg_index(&self, name: &str) -> Option<usize> {
        self.args.iter().position(|(n, _)| *n == name)
    }
}
