//! The boundary itself: model handles, the checks every pointer argument goes through,
//! and [`guard`], which runs a function's body so that nothing unwinds into C.

use crate::codes::Code;
use crate::ctype::Returned;
use maarco_sim::vehicles::{self, ErrorKind, VehicleModel};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// A vehicle model, as C holds it: `const maarco_model *`, pointing into [`MODELS`]
/// (static, immutable), so a handle is valid for the whole program and the same model
/// always has the same handle.
#[allow(non_camel_case_types)]
#[repr(C)]
pub struct maarco_model {
    index: usize,
}

/// One handle per vehicle model, in registry order.
pub static MODELS: [maarco_model; maarco_generated::VEHICLES.len()] = {
    let mut m = [const { maarco_model { index: 0 } }; maarco_generated::VEHICLES.len()];
    let mut i = 0;
    while i < m.len() {
        m[i].index = i;
        i += 1;
    }
    m
};

/// The handle of the model at registry position `i`.
pub fn handle(i: usize) -> *const maarco_model {
    MODELS.get(i).map_or(std::ptr::null(), |m| m as *const _)
}

/// The exported function being called, for the error codes of its arguments.
#[derive(Clone, Copy)]
pub struct Here(pub &'static str);

impl Here {
    /// The model of handle `m` (argument `arg`): NULL and pointers that are no handle
    /// are refused. Only the address is compared, never dereferenced before it is known
    /// to be one of [`MODELS`].
    pub fn model(
        self,
        m: *const maarco_model,
        arg: &str,
    ) -> Result<(usize, &'static dyn VehicleModel), Code> {
        if m.is_null() {
            return Err(Code::at_argument(ErrorKind::NullPointer, self.0, arg));
        }
        let i = MODELS
            .iter()
            .position(|h| std::ptr::eq(h, m))
            .ok_or_else(|| Code::at_argument(ErrorKind::UnknownModel, self.0, arg))?;
        let model = vehicles::at(i).ok_or_else(|| Code::internal(self.0))?;
        Ok((i, model))
    }

    /// The `N` values at `p` (argument `arg`), copied.
    ///
    /// # Safety
    /// `p` is NULL or points to `N` readable doubles.
    pub unsafe fn array<const N: usize>(
        self,
        p: *const [f64; N],
        arg: &str,
    ) -> Result<[f64; N], Code> {
        if p.is_null() {
            return Err(Code::at_argument(ErrorKind::NullPointer, self.0, arg));
        }
        // SAFETY: non-NULL, and the caller's contract: N readable doubles.
        Ok(unsafe { p.read_unaligned() })
    }

    /// The `n` values at `p` (argument `arg`); NULL is allowed only when `n` is 0.
    ///
    /// # Safety
    /// `p` is NULL or points to `n` readable doubles that nothing writes during the call.
    pub unsafe fn slice<'a>(self, p: *const f64, n: usize, arg: &str) -> Result<&'a [f64], Code> {
        if n == 0 {
            return Ok(&[]);
        }
        if p.is_null() {
            return Err(Code::at_argument(ErrorKind::NullPointer, self.0, arg));
        }
        // SAFETY: non-NULL, and the caller's contract.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }

    /// `Err` when the output pointer `p` (argument `arg`) is NULL and `n > 0`.
    pub fn out<T>(self, p: *mut T, n: usize, arg: &str) -> Result<(), Code> {
        if p.is_null() && n > 0 {
            return Err(Code::at_argument(ErrorKind::NullPointer, self.0, arg));
        }
        Ok(())
    }
}

/// Write `values` to `p` (checked by [`Here::out`] before anything was computed).
///
/// # Safety
/// `p` points to `values.len()` writable doubles (or `values` is empty).
pub unsafe fn write(p: *mut f64, values: &[f64]) {
    if !values.is_empty() {
        // SAFETY: the caller's contract; `values` lives in Rust memory, not the caller's.
        unsafe { std::ptr::copy_nonoverlapping(values.as_ptr(), p, values.len()) }
    }
}

/// Run the body `f` of the exported function `here`: its value, or on an error the
/// function's failure value for the code, or on a panic (a bug) the failure value for
/// [`Code::internal`]. Nothing unwinds across the boundary.
pub fn guard<R: Returned>(here: Here, f: impl FnOnce() -> Result<R, Code>) -> R {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => v,
        Ok(Err(code)) => R::failed(code),
        Err(_) => R::failed(Code::internal(here.0)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::c_int;

    #[test]
    fn a_panic_becomes_the_internal_code() {
        let here = Here("maarco_eval");
        let code: c_int = guard(here, || -> Result<c_int, Code> { panic!("a planted bug") });
        assert_eq!(Code(code), Code::internal("maarco_eval"));
        assert_eq!(Code(code).kind(), Some(ErrorKind::Internal));
        let p: *const maarco_model = guard(here, || -> Result<*const maarco_model, Code> {
            panic!("a planted bug")
        });
        assert!(p.is_null());
        let x: f64 = guard(here, || -> Result<f64, Code> { Err(Code::OK) });
        assert!(x.is_nan());
    }
}
