//! The FMI 3.0 C API: every function of `fmi3FunctionTypes.h`, exported under its
//! standard name (a binary FMU's functions carry no prefix). Each one checks its pointers,
//! runs its body through [`call`] (no unwinding into C, every failure logged and
//! `fmi3Error`) and hands the work to [`Instance`]. What this FMU has no use for (other
//! variable types, clocks, Scheduled Execution, configuration) is there too and says so.
//!
//! # Safety
//! Every function follows the standard's contract: an `instance` returned by one of the
//! `fmi3Instantiate` functions and not freed, used by one thread at a time; arrays of the
//! lengths given; NUL-terminated strings.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use crate::boundary::{Handle, call, catching, place, slice, slice_mut, text};
use crate::description;
use crate::instance::{Instance, Kind, Mode};
use crate::logger::{Category, Logger};
use crate::snapshot::Snapshot;
use crate::types::*;
use crate::variables::{NX, Variables};
use maarco_sim::vehicles;
use std::ffi::c_char;

// ---- inquire version numbers, logging ------------------------------------------------

/// `fmi3GetVersion`: `"3.0"`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    FMI3_VERSION.as_ptr()
}

/// `fmi3SetDebugLogging`: the categories `logEvents` and `logStatusError` on or off.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3SetDebugLogging", |i| {
            let names = slice(categories, nCategories, "categories")?
                .iter()
                .map(|&c| text(c, "a category"))
                .collect::<Result<Vec<_>, _>>()?;
            i.logger.set(loggingOn != 0, &names)
        })
    }
}

// ---- creation and destruction ------------------------------------------------------

/// An instance of the model whose token is `token` (the FMU's binary serves every
/// vehicle model; the token in the description says which), or the reason there is none.
unsafe fn instantiate(
    kind: Kind,
    instance_name: fmi3String,
    token: fmi3String,
    logger: Logger,
) -> Result<fmi3Instance, String> {
    let name = unsafe { text(instance_name, "instanceName") }?;
    if name.trim().is_empty() {
        return Err("instanceName is empty".into());
    }
    let token = unsafe { text(token, "instantiationToken") }?;
    for model in vehicles::all() {
        let vars = Variables::of(model)?;
        if description::token(model, &vars) == token {
            return Ok(Handle::into_raw(Instance::new(
                name, kind, model, vars, logger,
            )));
        }
    }
    let names: Vec<&str> = vehicles::all().map(|m| m.name()).collect();
    Err(format!(
        "instantiationToken {token} is none of this binary's models' ({}): the \
         modelDescription.xml does not belong to this binary (build the FMU again with \
         `cargo xtask fmu`)",
        names.join(", ")
    ))
}

/// Report a failed instantiation through the logger (the standard asks for it) and
/// return NULL.
fn refused(logger: &Logger, what: &str, message: &str) -> fmi3Instance {
    logger.send(FMI3_ERROR, Category::Error, &format!("{what}: {message}"));
    std::ptr::null_mut()
}

/// `fmi3InstantiateModelExchange`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let what = "fmi3InstantiateModelExchange";
    let logger = Logger::new(logMessage, instanceEnvironment, loggingOn != 0);
    match catching(|| unsafe {
        instantiate(
            Kind::ModelExchange,
            instanceName,
            instantiationToken,
            logger,
        )
    }) {
        Ok(i) => i,
        Err(m) => refused(&logger, what, &m),
    }
}

/// `fmi3InstantiateCoSimulation`: without Event Mode, early return or intermediate
/// update (the description says so; asking for them is refused).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let what = "fmi3InstantiateCoSimulation";
    let logger = Logger::new(logMessage, instanceEnvironment, loggingOn != 0);
    if eventModeUsed != 0 {
        return refused(
            &logger,
            what,
            "eventModeUsed = true, but this FMU has no Event Mode in Co-Simulation (hasEventMode = false)",
        );
    }
    if nRequiredIntermediateVariables > 0 {
        return refused(
            &logger,
            what,
            "requiredIntermediateVariables given, but this FMU provides no intermediate update",
        );
    }
    match catching(|| unsafe {
        instantiate(Kind::CoSimulation, instanceName, instantiationToken, logger)
    }) {
        Ok(i) => i,
        Err(m) => refused(&logger, what, &m),
    }
}

/// `fmi3InstantiateScheduledExecution`: refused (this FMU has no Scheduled Execution).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3PreemptionCallback,
    _unlockPreemption: fmi3PreemptionCallback,
) -> fmi3Instance {
    let logger = Logger::new(logMessage, instanceEnvironment, loggingOn != 0);
    refused(
        &logger,
        "fmi3InstantiateScheduledExecution",
        "this FMU has Model Exchange and Co-Simulation, not Scheduled Execution",
    )
}

/// `fmi3FreeInstance` (NULL is ignored).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    let _ = catching(|| {
        unsafe { Handle::free(instance) };
        Ok(())
    });
}

// ---- enter and exit modes ----------------------------------------------------------

/// `fmi3EnterInitializationMode`: the tolerance (Co-Simulation's `rtol`), start and
/// stop time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3EnterInitializationMode", |i| {
            i.enter_initialization(
                (toleranceDefined != 0).then_some(tolerance),
                startTime,
                (stopTimeDefined != 0).then_some(stopTime),
            )
        })
    }
}

/// `fmi3ExitInitializationMode`: the parameters checked, the initial point evaluated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(instance, "fmi3ExitInitializationMode", |i| {
            i.exit_initialization()
        })
    }
}

/// `fmi3EnterEventMode` (Model Exchange).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    unsafe { call(instance, "fmi3EnterEventMode", |i| i.enter_event_mode()) }
}

/// `fmi3Terminate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    unsafe { call(instance, "fmi3Terminate", |i| i.terminate()) }
}

/// `fmi3Reset`: back to the state right after instantiation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(instance, "fmi3Reset", |i| {
            i.reset();
            Ok(())
        })
    }
}

// ---- getting and setting values ----------------------------------------------------

/// `fmi3GetFloat64`: every variable is a scalar `Float64`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetFloat64", |i| {
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            if nValues != nValueReferences {
                return Err(format!(
                    "nValues = {nValues}, but {nValueReferences} value references (every variable is a scalar)"
                ));
            }
            let out = slice_mut(values, nValues, "values")?;
            for (o, &vr) in out.iter_mut().zip(vrs) {
                *o = i.get(vr)?;
            }
            Ok(())
        })
    }
}

/// `fmi3SetFloat64`: parameters and start values before initialization, inputs also
/// after it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3SetFloat64", |i| {
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            if nValues != nValueReferences {
                return Err(format!(
                    "nValues = {nValues}, but {nValueReferences} value references (every variable is a scalar)"
                ));
            }
            for (&vr, &v) in vrs.iter().zip(slice(values, nValues, "values")?) {
                i.set(vr, v)?;
            }
            Ok(())
        })
    }
}

/// The error for a value reference used with a type this FMU has no variables of.
fn no_such_type(i: &Instance, type_name: &str, vrs: &[fmi3ValueReference]) -> Result<(), String> {
    match vrs.first() {
        None => Ok(()),
        Some(&vr) => Err(match i.vars.get(vr) {
            Some(v) => format!(
                "value reference {vr} is {}, a Float64 variable: this FMU has no {type_name} variables",
                v.name
            ),
            None => format!(
                "unknown value reference {vr} (and this FMU has no {type_name} variables at all)"
            ),
        }),
    }
}

/// Getters and setters of the types this FMU has no variables of: `fmi3OK` for no value
/// references, else an error naming the first. After `instance`, `valueReferences` and
/// `nValueReferences`, each takes the arguments listed (its values, and their sizes or
/// count), which are not read.
macro_rules! no_variables_of {
    ($($name:ident $type_name:literal ($($arg:ident: $t:ty),*);)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: this FMU has no ", $type_name, " variables.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            $($arg: $t),*
        ) -> fmi3Status {
            $(let _ = $arg;)*
            unsafe {
                call(instance, stringify!($name), |i| {
                    let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
                    no_such_type(i, $type_name, vrs)
                })
            }
        }
    )*};
}

no_variables_of! {
    fmi3GetFloat32 "Float32" (values: *mut fmi3Float32, nValues: usize);
    fmi3SetFloat32 "Float32" (values: *const fmi3Float32, nValues: usize);
    fmi3GetInt8 "Int8" (values: *mut fmi3Int8, nValues: usize);
    fmi3SetInt8 "Int8" (values: *const fmi3Int8, nValues: usize);
    fmi3GetUInt8 "UInt8" (values: *mut fmi3UInt8, nValues: usize);
    fmi3SetUInt8 "UInt8" (values: *const fmi3UInt8, nValues: usize);
    fmi3GetInt16 "Int16" (values: *mut fmi3Int16, nValues: usize);
    fmi3SetInt16 "Int16" (values: *const fmi3Int16, nValues: usize);
    fmi3GetUInt16 "UInt16" (values: *mut fmi3UInt16, nValues: usize);
    fmi3SetUInt16 "UInt16" (values: *const fmi3UInt16, nValues: usize);
    fmi3GetInt32 "Int32" (values: *mut fmi3Int32, nValues: usize);
    fmi3SetInt32 "Int32" (values: *const fmi3Int32, nValues: usize);
    fmi3GetUInt32 "UInt32" (values: *mut fmi3UInt32, nValues: usize);
    fmi3SetUInt32 "UInt32" (values: *const fmi3UInt32, nValues: usize);
    fmi3GetInt64 "Int64" (values: *mut fmi3Int64, nValues: usize);
    fmi3SetInt64 "Int64" (values: *const fmi3Int64, nValues: usize);
    fmi3GetUInt64 "UInt64" (values: *mut fmi3UInt64, nValues: usize);
    fmi3SetUInt64 "UInt64" (values: *const fmi3UInt64, nValues: usize);
    fmi3GetBoolean "Boolean" (values: *mut fmi3Boolean, nValues: usize);
    fmi3SetBoolean "Boolean" (values: *const fmi3Boolean, nValues: usize);
    fmi3GetString "String" (values: *mut fmi3String, nValues: usize);
    fmi3SetString "String" (values: *const fmi3String, nValues: usize);
    fmi3GetBinary "Binary" (valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize);
    fmi3SetBinary "Binary" (valueSizes: *const usize, values: *const fmi3Binary, nValues: usize);
    fmi3GetClock "Clock" (values: *mut fmi3Clock);
    fmi3SetClock "Clock" (values: *const fmi3Clock);
}

// ---- variable dependencies ---------------------------------------------------------

/// `fmi3GetNumberOfVariableDependencies`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetNumberOfVariableDependencies", |i| {
            let out = place(nDependencies, "nDependencies")?;
            *out = i.dependencies(valueReference)?.len();
            Ok(())
        })
    }
}

/// `fmi3GetVariableDependencies`: every variable is a scalar (element index 0), every
/// dependency of the kind `fmi3Dependent`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut usize,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut usize,
    dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetVariableDependencies", |i| {
            let deps = i.dependencies(dependent)?;
            if deps.len() != nDependencies {
                return Err(format!(
                    "nDependencies = {nDependencies}, but the variable has {} (fmi3GetNumberOfVariableDependencies)",
                    deps.len()
                ));
            }
            let n = deps.len();
            let e = slice_mut(elementIndicesOfDependent, n, "elementIndicesOfDependent")?;
            let ind = slice_mut(independents, n, "independents")?;
            let ei = slice_mut(
                elementIndicesOfIndependents,
                n,
                "elementIndicesOfIndependents",
            )?;
            let kinds = slice_mut(dependencyKinds, n, "dependencyKinds")?;
            for k in 0..n {
                e[k] = 0;
                ind[k] = deps[k];
                ei[k] = 0;
                kinds[k] = FMI3_DEPENDENT;
            }
            Ok(())
        })
    }
}

// ---- FMU states --------------------------------------------------------------------

/// The live snapshot of `i`'s model behind `state`.
unsafe fn snapshot<'a>(i: &Instance, state: fmi3FMUState) -> Result<&'a mut Snapshot, String> {
    let p = state.cast::<Snapshot>();
    if p.is_null() {
        return Err("FMUState is NULL".into());
    }
    // SAFETY: the importer's contract: a state this FMU returned and did not free.
    let s = unsafe { &mut *p };
    if !s.is_of(i.model.name()) {
        return Err(format!(
            "FMUState is no live state of a {} instance (freed, or another FMU's)",
            i.model.name()
        ));
    }
    Ok(s)
}

/// `fmi3GetFMUState`: a copy of everything the results depend on (a new one, or into
/// the state `*FMUState` already holds).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetFMUState", |i| {
            let out = place(FMUState, "FMUState")?;
            let now = Snapshot::new(i.model.name(), &i.values);
            if out.is_null() {
                *out = Box::into_raw(Box::new(now)).cast();
            } else {
                *snapshot(i, *out)? = now;
            }
            Ok(())
        })
    }
}

/// `fmi3SetFMUState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3SetFMUState", |i| {
            let values = snapshot(i, FMUState)?.values.clone();
            i.restore(&values)
        })
    }
}

/// `fmi3FreeFMUState` (`*FMUState` becomes NULL; NULL is ignored).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3FreeFMUState", |i| {
            let p = place(FMUState, "FMUState")?;
            let raw = *p;
            if raw.is_null() {
                return Ok(());
            }
            snapshot(i, raw)?.kill();
            // SAFETY: made by `Box::into_raw` in fmi3GetFMUState or fmi3DeserializeFMUState,
            // live (checked), freed once (the marker is gone).
            drop(Box::from_raw(raw.cast::<Snapshot>()));
            *p = std::ptr::null_mut();
            Ok(())
        })
    }
}

/// `fmi3SerializedFMUStateSize`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3SerializedFMUStateSize", |i| {
            let out = place(size, "size")?;
            *out = snapshot(i, FMUState)?.to_bytes().len();
            Ok(())
        })
    }
}

/// `fmi3SerializeFMUState`: `size` must be what `fmi3SerializedFMUStateSize` said.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3SerializeFMUState", |i| {
            let bytes = snapshot(i, FMUState)?.to_bytes();
            if bytes.len() != size {
                return Err(format!(
                    "size = {size}, but the state takes {} bytes (fmi3SerializedFMUStateSize)",
                    bytes.len()
                ));
            }
            slice_mut(serializedState, size, "serializedState")?.copy_from_slice(&bytes);
            Ok(())
        })
    }
}

/// `fmi3DeserializeFMUState`: a new state from the bytes; anything that is not a state
/// of this model and version is refused.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3DeserializeFMUState", |i| {
            let out = place(FMUState, "FMUState")?;
            let bytes = slice(serializedState, size, "serializedState")?;
            let s = Snapshot::from_bytes(
                bytes,
                i.model.name(),
                i.values.inputs.len(),
                i.values.given.len(),
            )?;
            *out = Box::into_raw(Box::new(s)).cast();
            Ok(())
        })
    }
}

// ---- partial derivatives -----------------------------------------------------------

/// The body of both derivative functions.
#[allow(clippy::too_many_arguments)] // the standard's arguments
unsafe fn derivative(
    instance: fmi3Instance,
    what: &str,
    adjoint: bool,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    unsafe {
        call(instance, what, |i| {
            let u = slice(unknowns, nUnknowns, "unknowns")?;
            let k = slice(knowns, nKnowns, "knowns")?;
            let s = slice(seed, nSeed, "seed")?;
            let expected = if adjoint { nKnowns } else { nUnknowns };
            if nSensitivity != expected {
                return Err(format!(
                    "nSensitivity = {nSensitivity}: it must be the number of {} ({expected})",
                    if adjoint { "knowns" } else { "unknowns" }
                ));
            }
            let out = slice_mut(sensitivity, nSensitivity, "sensitivity")?;
            out.copy_from_slice(&i.sensitivity(what, u, k, s, adjoint)?);
            Ok(())
        })
    }
}

/// `fmi3GetDirectionalDerivative`: `J seed`, exact, from the generated Jacobians.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    unsafe {
        derivative(
            instance,
            "fmi3GetDirectionalDerivative",
            false,
            unknowns,
            nUnknowns,
            knowns,
            nKnowns,
            seed,
            nSeed,
            sensitivity,
            nSensitivity,
        )
    }
}

/// `fmi3GetAdjointDerivative`: `seed^T J`, exact.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    unsafe {
        derivative(
            instance,
            "fmi3GetAdjointDerivative",
            true,
            unknowns,
            nUnknowns,
            knowns,
            nKnowns,
            seed,
            nSeed,
            sensitivity,
            nSensitivity,
        )
    }
}

// ---- what this FMU does not have ----------------------------------------------------

/// An error for a feature this FMU does not have (the function is there, as the standard
/// requires of a binary).
unsafe fn not_here(instance: fmi3Instance, what: &str, why: &'static str) -> fmi3Status {
    unsafe { call(instance, what, |_| Err(why.to_string())) }
}

/// `fmi3EnterConfigurationMode`: this FMU has no structural parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        not_here(
            instance,
            "fmi3EnterConfigurationMode",
            "this FMU has no structural parameters",
        )
    }
}

/// `fmi3ExitConfigurationMode`: this FMU has no structural parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        not_here(
            instance,
            "fmi3ExitConfigurationMode",
            "this FMU has no structural parameters",
        )
    }
}

/// The clock functions, all refused: this FMU has no clocks.
macro_rules! no_clocks {
    ($($name:ident($($arg:ident: $t:ty),*);)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: this FMU has no clocks.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            $(let _ = $arg;)*
            unsafe { not_here(instance, stringify!($name), "this FMU has no clocks") }
        }
    )*};
}

no_clocks! {
    fmi3GetIntervalDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        shifts: *mut fmi3Float64);
    fmi3GetShiftFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64);
    fmi3SetIntervalDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        intervals: *const fmi3Float64);
    fmi3SetIntervalFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
    fmi3SetShiftDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        shifts: *const fmi3Float64);
    fmi3SetShiftFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
}

/// `fmi3EvaluateDiscreteStates`: not provided (`providesEvaluateDiscreteStates` is false).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        not_here(
            instance,
            "fmi3EvaluateDiscreteStates",
            "this FMU has no discrete states (providesEvaluateDiscreteStates is false)",
        )
    }
}

/// `fmi3UpdateDiscreteStates` (Event Mode): nothing to update, no events.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3UpdateDiscreteStates", |i| {
            i.allow("fmi3UpdateDiscreteStates", &[Mode::Event])?;
            for (p, what) in [
                (discreteStatesNeedUpdate, "discreteStatesNeedUpdate"),
                (terminateSimulation, "terminateSimulation"),
                (
                    nominalsOfContinuousStatesChanged,
                    "nominalsOfContinuousStatesChanged",
                ),
                (
                    valuesOfContinuousStatesChanged,
                    "valuesOfContinuousStatesChanged",
                ),
                (nextEventTimeDefined, "nextEventTimeDefined"),
            ] {
                *place(p, what)? = 0;
            }
            *place(nextEventTime, "nextEventTime")? = 0.0;
            Ok(())
        })
    }
}

// ---- Model Exchange ----------------------------------------------------------------

/// `fmi3EnterContinuousTimeMode`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(instance, "fmi3EnterContinuousTimeMode", |i| {
            i.enter_continuous_time_mode()
        })
    }
}

/// `fmi3CompletedIntegratorStep`: no step events, never terminates.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3CompletedIntegratorStep", |i| {
            i.model_exchange("fmi3CompletedIntegratorStep")?;
            i.allow("fmi3CompletedIntegratorStep", &[Mode::ContinuousTime])?;
            *place(enterEventMode, "enterEventMode")? = 0;
            *place(terminateSimulation, "terminateSimulation")? = 0;
            Ok(())
        })
    }
}

/// `fmi3SetTime`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    unsafe { call(instance, "fmi3SetTime", |i| i.set_time(time)) }
}

/// `fmi3SetContinuousStates`: `[x, y, z, qw, qx, qy, qz, u1..u6]`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3SetContinuousStates", |i| {
            i.set_continuous_states(slice(
                continuousStates,
                nContinuousStates,
                "continuousStates",
            )?)
        })
    }
}

/// `fmi3GetContinuousStateDerivatives`: the simulator's right-hand side.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetContinuousStateDerivatives", |i| {
            let d = i.derivatives(nContinuousStates)?;
            slice_mut(derivatives, nContinuousStates, "derivatives")?.copy_from_slice(&d);
            Ok(())
        })
    }
}

/// `fmi3GetEventIndicators`: this FMU has none.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    _eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetEventIndicators", |i| {
            i.model_exchange("fmi3GetEventIndicators")?;
            if nEventIndicators != 0 {
                return Err(format!(
                    "nEventIndicators = {nEventIndicators}: this FMU has no event indicators"
                ));
            }
            Ok(())
        })
    }
}

/// `fmi3GetContinuousStates`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetContinuousStates", |i| {
            let x = i.continuous_states("fmi3GetContinuousStates", nContinuousStates)?;
            slice_mut(continuousStates, nContinuousStates, "continuousStates")?.copy_from_slice(&x);
            Ok(())
        })
    }
}

/// `fmi3GetNominalsOfContinuousStates`: 1 for every state (metres, unit quaternion,
/// speeds of order one).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetNominalsOfContinuousStates", |i| {
            i.continuous_states("fmi3GetNominalsOfContinuousStates", nContinuousStates)?;
            slice_mut(nominals, nContinuousStates, "nominals")?.fill(1.0);
            Ok(())
        })
    }
}

/// `fmi3GetNumberOfEventIndicators`: 0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetNumberOfEventIndicators", |_| {
            *place(nEventIndicators, "nEventIndicators")? = 0;
            Ok(())
        })
    }
}

/// `fmi3GetNumberOfContinuousStates`: 13.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3GetNumberOfContinuousStates", |_| {
            *place(nContinuousStates, "nContinuousStates")? = NX;
            Ok(())
        })
    }
}

// ---- Co-Simulation -------------------------------------------------------------------

/// `fmi3EnterStepMode`: from Event Mode, which this FMU's Co-Simulation never enters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(instance, "fmi3EnterStepMode", |i| {
            i.co_simulation("fmi3EnterStepMode")?;
            i.allow("fmi3EnterStepMode", &[Mode::Event])
        })
    }
}

/// `fmi3GetOutputDerivatives`: not provided (`maxOutputDerivativeOrder` is 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        not_here(
            instance,
            "fmi3GetOutputDerivatives",
            "this FMU provides no output derivatives (maxOutputDerivativeOrder = 0)",
        )
    }
}

/// `fmi3DoStep`: integrate from `currentCommunicationPoint` by `communicationStepSize`
/// with the inputs held, by the runtime's integrator at the importer's tolerance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        call(instance, "fmi3DoStep", |i| {
            let event = place(eventHandlingNeeded, "eventHandlingNeeded")?;
            let terminate = place(terminateSimulation, "terminateSimulation")?;
            let early = place(earlyReturn, "earlyReturn")?;
            let last = place(lastSuccessfulTime, "lastSuccessfulTime")?;
            *event = 0;
            *terminate = 0;
            *early = 0;
            let r = i.do_step(currentCommunicationPoint, communicationStepSize);
            *last = i.values.time;
            r
        })
    }
}

/// `fmi3ActivateModelPartition`: no Scheduled Execution.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    unsafe {
        not_here(
            instance,
            "fmi3ActivateModelPartition",
            "this FMU has no Scheduled Execution",
        )
    }
}
