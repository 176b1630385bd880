//! The boundary: instance handles, the checks every pointer argument goes through, and
//! [`call`], which runs a function's body so that nothing unwinds into C and every
//! failure is logged (`logStatusError`) and returned as `fmi3Error`.

use crate::instance::Instance;
use crate::logger::Category;
use crate::types::{FMI3_ERROR, FMI3_OK, fmi3Instance, fmi3Status};
use std::any::Any;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// What an `fmi3Instance` points to: a marker, then the instance. The marker is checked
/// on every call, so a pointer that is no live instance (freed, or not ours) is refused
/// instead of used, as far as that can be seen from inside.
#[repr(C)]
pub struct Handle {
    magic: u64,
    /// The instance.
    pub instance: Instance,
}

/// The marker of a live instance.
const LIVE: u64 = 0x4d41_4152_434f_464d;

impl Handle {
    /// A new handle for `instance`, as the pointer C holds.
    pub fn into_raw(instance: Instance) -> fmi3Instance {
        Box::into_raw(Box::new(Handle {
            magic: LIVE,
            instance,
        }))
        .cast()
    }

    /// Free the instance behind `p` (a no-op for NULL or a pointer that is no live
    /// instance).
    ///
    /// # Safety
    /// `p` is NULL or a pointer [`Handle::into_raw`] returned that was not freed.
    pub unsafe fn free(p: fmi3Instance) {
        let h = p.cast::<Handle>();
        // SAFETY: the caller's contract; the marker tells a live handle.
        if !h.is_null() && unsafe { (*h).magic } == LIVE {
            // SAFETY: made by `Box::into_raw` in `into_raw`, freed once (the marker goes).
            unsafe {
                (*h).magic = 0;
                drop(Box::from_raw(h));
            }
        }
    }

    /// The instance behind `p`, if it is a live one.
    ///
    /// # Safety
    /// `p` is NULL or a pointer [`Handle::into_raw`] returned that was not freed, used by
    /// one thread at a time (the standard's rule for an instance).
    pub unsafe fn get<'a>(p: fmi3Instance) -> Option<&'a mut Instance> {
        let h = p.cast::<Handle>();
        if h.is_null() {
            return None;
        }
        // SAFETY: the caller's contract.
        let h = unsafe { &mut *h };
        (h.magic == LIVE).then_some(&mut h.instance)
    }
}

/// The text of a panic's payload.
fn panic_text(p: &(dyn Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// Run the body `f` of the function `name` on the instance `p`: `fmi3OK`, or on an error
/// its message logged and `fmi3Error`; a panic (a bug) is caught, logged and `fmi3Error`.
/// A NULL or dead instance is `fmi3Error` (there is no logger to tell).
///
/// # Safety
/// As [`Handle::get`].
pub unsafe fn call(
    p: fmi3Instance,
    name: &str,
    f: impl FnOnce(&mut Instance) -> Result<(), String>,
) -> fmi3Status {
    // SAFETY: the caller's contract.
    let Some(instance) = (unsafe { Handle::get(p) }) else {
        return FMI3_ERROR;
    };
    let logger = instance.logger;
    let message = match catch_unwind(AssertUnwindSafe(|| f(instance))) {
        Ok(Ok(())) => return FMI3_OK,
        Ok(Err(m)) => m,
        Err(panic) => format!(
            "internal error (a bug: please report it): {}",
            panic_text(&*panic)
        ),
    };
    logger.log(FMI3_ERROR, Category::Error, &format!("{name}: {message}"));
    FMI3_ERROR
}

/// Catch a panic in `f` (for the functions that have no instance yet): `Err` with its
/// text.
pub fn catching<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(panic) => Err(format!(
            "internal error (a bug: please report it): {}",
            panic_text(&*panic)
        )),
    }
}

/// The `n` values at `p` (argument `what`); NULL only with `n = 0`.
///
/// # Safety
/// `p` is NULL or points to `n` readable values.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL (with {n} entries)"));
    }
    // SAFETY: non-NULL, and the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// The `n` writable values at `p` (argument `what`); NULL only with `n = 0`.
///
/// # Safety
/// `p` is NULL or points to `n` writable values nothing else uses during the call.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL (with {n} entries)"));
    }
    // SAFETY: non-NULL, and the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The place `p` (argument `what`), which must not be NULL.
///
/// # Safety
/// `p` is NULL or points to one writable value.
pub unsafe fn place<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-NULL, and the caller's contract.
    Ok(unsafe { &mut *p })
}

/// The C string at `p` (argument `what`), which must not be NULL.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
pub unsafe fn text(p: *const c_char, what: &str) -> Result<String, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-NULL, and the caller's contract.
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}
