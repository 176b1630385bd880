//! Every exported function, declared once: `c_api!` makes each an `extern "C"`
//! function whose body runs inside [`guard`], and lists them all in [`FUNCTIONS`], from
//! which the header's prototypes and documentation are written. Each body is a thin
//! translation to the core, `maarco_sim::vehicles`.

use crate::boundary::{Here, guard, handle, maarco_model, write};
use crate::codes::{Code, message_ptr};
use crate::ctype::{CType, Function};
use maarco_generated::model::{DefaultValue, Domain};
use maarco_sim::vehicles::{self, ErrorKind, Given, Workspace};
use std::ffi::{CStr, c_char, c_int};

/// A workspace, as C holds it: `maarco_workspace *`, made by `maarco_workspace_new`,
/// released by `maarco_workspace_free`.
#[allow(non_camel_case_types)]
pub struct maarco_workspace {
    ws: Workspace,
    model: usize,
}

/// Define the exported functions and [`FUNCTIONS`]. Syntax per function: its doc
/// comment (it becomes the header's), `fn name(arg: Type, ...) -> Ret |here| { body }`,
/// the body returning `Result<Ret, Code>` with `here` the function's [`Here`].
macro_rules! c_api {
    ($(
        $(#[doc = $doc:literal])*
        fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty |$here:ident| $body:block
    )*) => {
        $(
            $(#[doc = $doc])*
            // C's names (`M`, `dM_dinputs`) and C's contract: every pointer valid for the
            // length its documentation gives (the header says it once for all).
            #[allow(non_snake_case, clippy::too_many_arguments, clippy::missing_safety_doc)]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                let $here = Here(stringify!($name));
                guard($here, move || -> Result<$ret, Code> { $body })
            }
        )*

        /// Every exported function, in header order.
        pub const FUNCTIONS: &[Function] = &[$(
            Function {
                name: stringify!($name),
                doc: &[$($doc),*],
                ret: <$ret as CType>::decl,
                args: &[$((stringify!($arg), <$ty as CType>::decl)),*],
            }
        ),*];
    };
}

/// A static C string of the metadata (`NULL` when `s` has a NUL: never for identifiers
/// and units, which the generator writes).
fn text(s: Option<&'static CStr>) -> *const c_char {
    s.map_or(std::ptr::null(), CStr::as_ptr)
}

/// The name `name` as a Rust string (`None`: NULL or not UTF-8).
///
/// # Safety
/// `name` is NULL or a NUL-terminated string.
unsafe fn rust_str<'a>(name: *const c_char) -> Option<&'a str> {
    if name.is_null() {
        return None;
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(name) }.to_str().ok()
}

/// Write an evaluation to the three output arrays.
///
/// # Safety
/// The pointers are valid for 36, 6 and 6 doubles.
unsafe fn write_eval(
    e: &vehicles::Evaluation,
    m: *mut [f64; 36],
    f: *mut [f64; 6],
    qd: *mut [f64; 6],
) {
    // SAFETY: the caller's contract; [f64; 36] and [[f64; 6]; 6] have one layout, and
    // the arrays are written whole (fixed-size moves, no call), unaligned-safe.
    unsafe {
        m.cast::<[[f64; 6]; 6]>().write_unaligned(e.m);
        f.write_unaligned(e.f);
        qd.write_unaligned(e.qdot);
    }
}

/// Write Jacobians to the output arrays (`dm` may be NULL: not wanted).
///
/// # Safety
/// The pointers are valid for their documented lengths.
#[allow(clippy::too_many_arguments)]
unsafe fn write_jacobians(
    j: &vehicles::Jacobians,
    df_dq: *mut [f64; 36],
    df_du: *mut [f64; 36],
    df_dinputs: *mut f64,
    dm: *mut f64,
    dqdot_dq: *mut [f64; 36],
    dqdot_du: *mut [f64; 36],
) {
    // SAFETY: the caller's contract.
    unsafe {
        write(df_dq.cast(), j.df_dq.as_flattened());
        write(df_du.cast(), j.df_du.as_flattened());
        write(df_dinputs, &j.df_dinputs);
        if !dm.is_null() {
            write(dm, j.dm_dinputs.as_flattened().as_flattened());
        }
        write(dqdot_dq.cast(), j.dqdot_dq.as_flattened());
        write(dqdot_du.cast(), j.dqdot_du.as_flattened());
    }
}

/// The parameters at `params` for `model` as the core takes them (NAN: its default).
///
/// # Safety
/// `params` is NULL or points to the model's parameter count of doubles.
unsafe fn given<'a>(
    here: Here,
    model: &dyn vehicles::VehicleModel,
    params: *const f64,
) -> Result<Given<'a>, Code> {
    let n = model.params().len();
    // SAFETY: the caller's contract.
    Ok(Given::NanIsDefault(unsafe {
        here.slice(params, n, "params")
    }?))
}

/// The arguments of a point, checked: the model (its registry index), the parameters,
/// `q`, `u` and the inputs.
struct Point<'a> {
    index: usize,
    model: &'static dyn vehicles::VehicleModel,
    given: Given<'a>,
    q: [f64; 6],
    u: [f64; 6],
    inputs: &'a [f64],
}

/// The [`Point`] of a stateless call's first five arguments.
///
/// # Safety
/// Each pointer is NULL or valid for its documented length.
unsafe fn point<'a>(
    here: Here,
    m: *const maarco_model,
    params: *const f64,
    q: *const [f64; 6],
    u: *const [f64; 6],
    inputs: *const f64,
) -> Result<Point<'a>, Code> {
    let (index, model) = here.model(m, "m")?;
    // SAFETY (all four): the caller's contract.
    Ok(Point {
        index,
        model,
        given: unsafe { given(here, model, params) }?,
        q: unsafe { here.array(q, "q") }?,
        u: unsafe { here.array(u, "u") }?,
        inputs: unsafe { here.slice(inputs, model.inputs().len(), "inputs") }?,
    })
}

/// A workspace call's workspace, `q`, `u` and inputs.
type WorkspacePoint<'a> = (&'a mut maarco_workspace, [f64; 6], [f64; 6], &'a [f64]);

/// A workspace call's workspace, `q`, `u` and inputs, checked.
///
/// # Safety
/// `w` is NULL or a live workspace used by this thread alone; the others are NULL or valid
/// for their documented lengths.
unsafe fn at_workspace<'a>(
    here: Here,
    w: *mut maarco_workspace,
    q: *const [f64; 6],
    u: *const [f64; 6],
    inputs: *const f64,
) -> Result<WorkspacePoint<'a>, Code> {
    // SAFETY (all four): the caller's contract.
    let w = unsafe { w.as_mut() }
        .ok_or_else(|| Code::at_argument(ErrorKind::NullPointer, here.0, "w"))?;
    let n = w.ws.info().input_scalars.len();
    let q = unsafe { here.array(q, "q") }?;
    let u = unsafe { here.array(u, "u") }?;
    let inputs = unsafe { here.slice(inputs, n, "inputs") }?;
    Ok((w, q, u, inputs))
}

c_api! {
    /// The library's version (the crate's, e.g. "0.1.0"), a static string.
    fn maarco_version() -> *const c_char |_here| {
        Ok(concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast())
    }

    /// The number of vehicle models.
    fn maarco_model_count() -> usize |_here| {
        Ok(vehicles::count())
    }

    /// The model at position `i` (0 .. maarco_model_count() - 1, the order of
    /// `maarco models`); NULL out of range. Handles are static: never freed, valid
    /// for the whole program, one per model (compare them with ==).
    fn maarco_model_at(i: usize) -> *const maarco_model |_here| {
        Ok(handle(i))
    }

    /// The model called `name` ("maarco", "maarco_strip", ...); NULL if there is none
    /// or `name` is NULL.
    fn maarco_model_find(name: *const c_char) -> *const maarco_model |_here| {
        // SAFETY: the caller's contract (NULL or a C string).
        let found = unsafe { rust_str(name) }.and_then(vehicles::find);
        Ok(found.map_or(std::ptr::null(), |m| handle(m.index())))
    }

    /// The model's name; NULL for a NULL or invalid handle.
    fn maarco_model_name(m: *const maarco_model) -> *const c_char |here| {
        let (i, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(i).map(|s| s.name.as_c_str())))
    }

    /// One line saying what the model is; NULL for a NULL or invalid handle.
    fn maarco_model_title(m: *const maarco_model) -> *const c_char |here| {
        let (i, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(i).map(|s| s.title.as_c_str())))
    }

    /// The number of parameters (0 for a NULL or invalid handle). Every parameter array
    /// (`params` below) has this many entries, in this order: `maarco models` order.
    fn maarco_param_count(m: *const maarco_model) -> usize |here| {
        Ok(here.model(m, "m")?.1.params().len())
    }

    /// The name of parameter `i`; NULL out of range.
    fn maarco_param_name(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(k).and_then(|s| s.params.get(i)).map(|p| p.name.as_c_str())))
    }

    /// The unit of parameter `i` (SI; "-" for a pure number); NULL out of range.
    fn maarco_param_unit(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(k).and_then(|s| s.params.get(i)).map(|p| p.unit.as_c_str())))
    }

    /// A one-line description of parameter `i`; NULL out of range.
    fn maarco_param_description(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(k).and_then(|s| s.params.get(i)).map(|p| p.description.as_c_str())))
    }

    /// The default of parameter `i`; NAN for a derived one (its default is a formula of
    /// the others: maarco_param_formula, maarco_resolve_params) and out of range.
    fn maarco_param_default(m: *const maarco_model, i: usize) -> f64 |here| {
        let p = here.model(m, "m")?.1.params().get(i);
        Ok(match p.map(|p| p.default) {
            Some(DefaultValue::Number(x)) => x,
            _ => f64::NAN,
        })
    }

    /// The formula of a derived parameter `i` (text, in the other parameters' names);
    /// NULL for one with a number as its default, and out of range.
    fn maarco_param_formula(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        let s = crate::strings::model(k).and_then(|s| s.params.get(i));
        Ok(text(s.and_then(|p| p.formula.as_deref())))
    }

    /// The domain of parameter `i`: MAARCO_DOMAIN_POSITIVE, MAARCO_DOMAIN_NON_NEGATIVE or
    /// MAARCO_DOMAIN_ANY (every value finite); -1 out of range.
    fn maarco_param_domain(m: *const maarco_model, i: usize) -> c_int |here| {
        let Ok((_, model)) = here.model(m, "m") else {
            return Ok(-1);
        };
        Ok(match model.params().get(i).map(|p| p.domain) {
            Some(Domain::Positive) => 0,
            Some(Domain::NonNegative) => 1,
            Some(Domain::Any) => 2,
            None => -1,
        })
    }

    /// The index of the parameter called `name`; -1 if there is none (or a NULL
    /// argument).
    fn maarco_param_index(m: *const maarco_model, name: *const c_char) -> c_int |here| {
        let Ok((_, model)) = here.model(m, "m") else {
            return Ok(-1);
        };
        // SAFETY: the caller's contract (NULL or a C string).
        let name = unsafe { rust_str(name) };
        Ok(name.and_then(|n| model.info().param_index(n)).map_or(-1, |i| i as c_int))
    }

    /// The number of scalar inputs (0 for a NULL or invalid handle): each input's value
    /// and the derivatives the equations use, vector components as `_x`, `_y`, `_z`, in
    /// `maarco models` order. Every input array (`inputs` below) has this many entries.
    fn maarco_input_count(m: *const maarco_model) -> usize |here| {
        Ok(here.model(m, "m")?.1.inputs().len())
    }

    /// The name of scalar input `i`; NULL out of range.
    fn maarco_input_name(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(k).and_then(|s| s.inputs.get(i)).map(|p| p.name.as_c_str())))
    }

    /// The unit of scalar input `i`; NULL out of range.
    fn maarco_input_unit(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(k).and_then(|s| s.inputs.get(i)).map(|p| p.unit.as_c_str())))
    }

    /// The default of scalar input `i`; NAN out of range.
    fn maarco_input_default(m: *const maarco_model, i: usize) -> f64 |here| {
        Ok(here.model(m, "m")?.1.inputs().get(i).map_or(f64::NAN, |s| s.default))
    }

    /// The index of the scalar input called `name`; -1 if there is none (or a NULL
    /// argument).
    fn maarco_input_index(m: *const maarco_model, name: *const c_char) -> c_int |here| {
        let Ok((_, model)) = here.model(m, "m") else {
            return Ok(-1);
        };
        // SAFETY: the caller's contract (NULL or a C string).
        let name = unsafe { rust_str(name) };
        Ok(name.and_then(|n| model.info().scalar_index(n)).map_or(-1, |i| i as c_int))
    }

    /// The number of configuration inputs, the inputs M depends on (0 for a NULL or
    /// invalid handle): `dM_dinputs` has one 6x6 matrix for each.
    fn maarco_configuration_input_count(m: *const maarco_model) -> usize |here| {
        Ok(here.model(m, "m")?.1.configuration_inputs().len())
    }

    /// The scalar input index of configuration input `i`; -1 out of range.
    fn maarco_configuration_input(m: *const maarco_model, i: usize) -> c_int |here| {
        let Ok((_, model)) = here.model(m, "m") else {
            return Ok(-1);
        };
        let name = model.configuration_inputs().get(i);
        Ok(name.and_then(|n| model.info().scalar_index(n)).map_or(-1, |k| k as c_int))
    }

    /// The name of generalized coordinate `i` (0..5: x, y, z and the Euler angles);
    /// NULL out of range.
    fn maarco_coordinate_name(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(k).and_then(|s| s.coordinates.get(i)).map(|p| p.as_c_str())))
    }

    /// The name of generalized speed `i` (0..5: the chassis velocity and angular
    /// velocity in chassis components); NULL out of range.
    fn maarco_speed_name(m: *const maarco_model, i: usize) -> *const c_char |here| {
        let (k, _) = here.model(m, "m")?;
        Ok(text(crate::strings::model(k).and_then(|s| s.speeds.get(i)).map(|p| p.as_c_str())))
    }

    /// Every parameter's value: `out[i]` = `params[i]`, or its default where `params[i]`
    /// is NAN (a derived one from its formula of the values given), each checked against
    /// its domain. Returns 0 or an error code (`out` is then unspecified).
    fn maarco_resolve_params(m: *const maarco_model, params: *const f64, out: *mut f64) -> c_int |here| {
        let (i, model) = here.model(m, "m")?;
        let n = model.params().len();
        // SAFETY: the caller's contract: `params` holds the parameter count of doubles.
        let given = unsafe { given(here, model, params) }?;
        here.out(out, n, "out")?;
        let mut values = [0.0; 64];
        let mut heap = Vec::new();
        let values: &mut [f64] = if n <= values.len() {
            &mut values[..n]
        } else {
            heap.resize(n, 0.0);
            &mut heap
        };
        model.resolve_params(given, values).map_err(|e| Code::of(i, &e))?;
        // SAFETY: `out` holds `n` doubles.
        unsafe { write(out, values) };
        Ok(0)
    }

    /// `M` (6x6, row-major), `f` and `q'` of `M u' = f`, `q' = W(q) u` at the coordinates
    /// `q`, speeds `u` and scalar inputs `inputs` (maarco_input_count values), with the
    /// parameters `params` (maarco_param_count values; a NAN entry means its default, a
    /// derived one from its formula of the values given). Returns 0, or an error code for
    /// maarco_error_message: a NULL pointer, a parameter outside its domain (named), a
    /// non-finite entry of q, u or inputs, an M that is not symmetric positive definite,
    /// a non-finite result; the outputs are then unspecified. Nothing is kept between
    /// calls: in a loop, a workspace (maarco_workspace_new) is faster.
    fn maarco_eval(
        m: *const maarco_model,
        params: *const f64,
        q: *const [f64; 6],
        u: *const [f64; 6],
        inputs: *const f64,
        M: *mut [f64; 36],
        f: *mut [f64; 6],
        qdot: *mut [f64; 6],
    ) -> c_int |here| {
        // SAFETY: the caller's contract, the documented lengths.
        let p = unsafe { point(here, m, params, q, u, inputs) }?;
        here.out(M, 1, "M")?;
        here.out(f, 1, "f")?;
        here.out(qdot, 1, "qdot")?;
        let e = p.model.eval(p.given, &p.q, &p.u, p.inputs).map_err(|e| Code::of(p.index, &e))?;
        // SAFETY: checked non-NULL above; the documented lengths.
        unsafe { write_eval(&e, M, f, qdot) };
        Ok(0)
    }

    /// The first derivatives at the point of maarco_eval (the same arguments), row-major,
    /// row = output component, column = variable: `df_dq`, `df_du` (6x6), `df_dinputs`
    /// (6 x maarco_input_count), `dqdot_dq`, `dqdot_du` (6x6); the attitude enters through
    /// the Euler angles of `q`. Exact (generated, no step size), the meaning of `maarco
    /// eval --jacobians`. Returns 0 or an error code, as maarco_eval (M must be symmetric
    /// positive definite here too). For dM/dinputs: maarco_workspace_jacobians.
    fn maarco_jacobians(
        m: *const maarco_model,
        params: *const f64,
        q: *const [f64; 6],
        u: *const [f64; 6],
        inputs: *const f64,
        df_dq: *mut [f64; 36],
        df_du: *mut [f64; 36],
        df_dinputs: *mut f64,
        dqdot_dq: *mut [f64; 36],
        dqdot_du: *mut [f64; 36],
    ) -> c_int |here| {
        // SAFETY: the caller's contract, the documented lengths.
        let p = unsafe { point(here, m, params, q, u, inputs) }?;
        here.out(df_dq, 1, "df_dq")?;
        here.out(df_du, 1, "df_du")?;
        here.out(df_dinputs, p.inputs.len(), "df_dinputs")?;
        here.out(dqdot_dq, 1, "dqdot_dq")?;
        here.out(dqdot_du, 1, "dqdot_du")?;
        let fail = |e| Code::of(p.index, &e);
        let mut ws = p.model.workspace(p.given).map_err(fail)?;
        let j = ws.jacobians(&p.q, &p.u, p.inputs).map_err(fail)?;
        // SAFETY: checked non-NULL above; the documented lengths.
        unsafe { write_jacobians(j, df_dq, df_du, df_dinputs, std::ptr::null_mut(), dqdot_dq, dqdot_du) };
        Ok(0)
    }

    /// The message of an error code: what is wrong and where (the function and argument,
    /// or the model and the parameter, input, state entry or result). A static string,
    /// never NULL; "no error" for 0, a note for a number that is no code of this library.
    /// MAARCO_ERROR_KIND(code) is the code's kind, one of MAARCO_ERR_*.
    fn maarco_error_message(code: c_int) -> *const c_char |_here| {
        Ok(message_ptr(Code(code)))
    }

    /// A workspace for the model `m` with the parameters `params` (as maarco_eval's:
    /// NAN for a default), checked once: the parameter-only work is done here, and the
    /// configuration (M and what depends on the same inputs) is cached between calls and
    /// rebuilt only when the configuration inputs change. NULL on an error, its code in
    /// `*err` (0 on success; `err` may be NULL). Free it with maarco_workspace_free.
    fn maarco_workspace_new(m: *const maarco_model, params: *const f64, err: *mut c_int) -> *mut maarco_workspace |here| {
        let report = |code: Code| {
            if !err.is_null() {
                // SAFETY: the caller's contract: NULL or a writable int.
                unsafe { err.write(code.0) };
            }
        };
        report(Code::internal(here.0));
        let made = (|| {
            let (i, model) = here.model(m, "m")?;
            // SAFETY: the caller's contract: the parameter count of doubles.
            let given = unsafe { given(here, model, params) }?;
            let ws = model.workspace(given).map_err(|e| Code::of(i, &e))?;
            Ok::<_, Code>(Box::into_raw(Box::new(maarco_workspace { ws, model: i })))
        })();
        match made {
            Ok(w) => {
                report(Code::OK);
                Ok(w)
            }
            Err(code) => {
                report(code);
                Ok(std::ptr::null_mut())
            }
        }
    }

    /// The model of a workspace; NULL for NULL.
    fn maarco_workspace_model(w: *const maarco_workspace) -> *const maarco_model |_here| {
        // SAFETY: the caller's contract: NULL or a live workspace.
        Ok(unsafe { w.as_ref() }.map_or(std::ptr::null(), |w| handle(w.model)))
    }

    /// Replace the workspace's parameters (as maarco_workspace_new checks them; on an
    /// error the old ones stay). Cheap when they do not change. Returns 0 or a code.
    fn maarco_workspace_set_params(w: *mut maarco_workspace, params: *const f64) -> c_int |here| {
        // SAFETY: the caller's contract: NULL or a live workspace, used by one thread.
        let w = unsafe { w.as_mut() }
            .ok_or_else(|| Code::at_argument(ErrorKind::NullPointer, here.0, "w"))?;
        let model = vehicles::at(w.model).ok_or_else(|| Code::internal(here.0))?;
        // SAFETY: the caller's contract: the parameter count of doubles.
        let given = unsafe { given(here, model, params) }?;
        w.ws.set_params(given).map_err(|e| Code::of(w.model, &e))?;
        Ok(0)
    }

    /// maarco_eval with the workspace's parameters: what a simulator calls in its loop.
    /// No allocation, nothing computed twice for an unchanged configuration.
    fn maarco_workspace_eval(
        w: *mut maarco_workspace,
        q: *const [f64; 6],
        u: *const [f64; 6],
        inputs: *const f64,
        M: *mut [f64; 36],
        f: *mut [f64; 6],
        qdot: *mut [f64; 6],
    ) -> c_int |here| {
        // SAFETY: the caller's contract, the documented lengths.
        let (w, q, u, inputs) = unsafe { at_workspace(here, w, q, u, inputs) }?;
        here.out(M, 1, "M")?;
        here.out(f, 1, "f")?;
        here.out(qdot, 1, "qdot")?;
        let mut e = vehicles::Evaluation::ZERO;
        w.ws.eval_into(&q, &u, inputs, &mut e)
            .map_err(|e| Code::of(w.model, &e))?;
        // SAFETY: checked non-NULL above; the documented lengths.
        unsafe { write_eval(&e, M, f, qdot) };
        Ok(0)
    }

    /// maarco_jacobians with the workspace's parameters, and `dM_dinputs`: for each
    /// configuration input n (maarco_configuration_input) the 6x6 dM/dz_n, row-major,
    /// one after the other (maarco_configuration_input_count x 36 values; NULL when not
    /// wanted). No allocation.
    fn maarco_workspace_jacobians(
        w: *mut maarco_workspace,
        q: *const [f64; 6],
        u: *const [f64; 6],
        inputs: *const f64,
        df_dq: *mut [f64; 36],
        df_du: *mut [f64; 36],
        df_dinputs: *mut f64,
        dM_dinputs: *mut f64,
        dqdot_dq: *mut [f64; 36],
        dqdot_du: *mut [f64; 36],
    ) -> c_int |here| {
        // SAFETY: the caller's contract, the documented lengths.
        let (w, q, u, inputs) = unsafe { at_workspace(here, w, q, u, inputs) }?;
        here.out(df_dq, 1, "df_dq")?;
        here.out(df_du, 1, "df_du")?;
        here.out(df_dinputs, inputs.len(), "df_dinputs")?;
        here.out(dqdot_dq, 1, "dqdot_dq")?;
        here.out(dqdot_du, 1, "dqdot_du")?;
        let model = w.model;
        let j = w.ws.jacobians(&q, &u, inputs).map_err(|e| Code::of(model, &e))?;
        // SAFETY: checked non-NULL above (dM_dinputs may be NULL); the documented lengths.
        unsafe { write_jacobians(j, df_dq, df_du, df_dinputs, dM_dinputs, dqdot_dq, dqdot_du) };
        Ok(0)
    }

    /// The simulator's state derivative `ydot` of the state `y` = [x, y, z, qw, qx, qy,
    /// qz, u1..u6] (13: the position, the attitude as a quaternion `O[C]R` scalar first, the
    /// speeds): what `maarco simulate` integrates, through pitch +-90 degrees. The
    /// quaternion need not have unit norm (the attitude is built from q / |q|) but must not
    /// be zero. Returns 0 or a code, as maarco_workspace_eval.
    fn maarco_workspace_derivative(
        w: *mut maarco_workspace,
        y: *const [f64; 13],
        inputs: *const f64,
        ydot: *mut [f64; 13],
    ) -> c_int |here| {
        // SAFETY: the caller's contract: NULL or a live workspace, used by one thread.
        let w = unsafe { w.as_mut() }
            .ok_or_else(|| Code::at_argument(ErrorKind::NullPointer, here.0, "w"))?;
        let n = w.ws.info().input_scalars.len();
        // SAFETY (both): the caller's contract, the documented lengths.
        let y = unsafe { here.array(y, "y") }?;
        let inputs = unsafe { here.slice(inputs, n, "inputs") }?;
        here.out(ydot, 1, "ydot")?;
        let mut d = [0.0; 13];
        w.ws
            .derivative(vehicles::StateLayout::Quaternion, &y, inputs, &mut d)
            .map_err(|e| Code::of(w.model, &e))?;
        // SAFETY: checked non-NULL above; 13 doubles.
        unsafe { write(ydot.cast(), &d) };
        Ok(0)
    }

    /// Release a workspace (NULL: nothing happens). It must not be used afterwards.
    fn maarco_workspace_free(w: *mut maarco_workspace) -> () |_here| {
        if !w.is_null() {
            // SAFETY: the caller's contract: made by maarco_workspace_new, freed once.
            drop(unsafe { Box::from_raw(w) });
        }
        Ok(())
    }
}
