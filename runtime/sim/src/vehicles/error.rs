//! What can go wrong in an evaluation, as a value: [`Error`], with a stable numeric
//! [`ErrorKind`] for the bindings (the C library's codes, the FMU's status) and a message
//! that names what is wrong and where.

use crate::mass::MassMatrixError;
use crate::params::ParamError;
use maarco_generated::model::ModelInfo;
use std::fmt;

/// The kinds of error, with numbers that never change (the C API's `MAARCO_ERR_*`).
/// Some only a binding can meet (a NULL pointer, an unknown model name).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(i32)]
pub enum ErrorKind {
    /// A required pointer is NULL (bindings only).
    NullPointer = 1,
    /// No vehicle model has this name or index (bindings only).
    UnknownModel = 2,
    /// The number of parameter values differs from the model's parameter count.
    ParamCount = 3,
    /// A given parameter is outside its domain.
    ParamDomain = 4,
    /// A derived parameter (computed from its formula) is outside its domain.
    DerivedParamDomain = 5,
    /// The number of input values differs from the model's scalar input count.
    InputCount = 6,
    /// A coordinate, speed or state entry is not a finite number.
    NonFiniteState = 7,
    /// An input is not a finite number.
    NonFiniteInput = 8,
    /// `M` is not symmetric positive definite.
    MassMatrix = 9,
    /// A result (`M`, `f`, `q'`, a derivative) is not a finite number.
    NonFiniteResult = 10,
    /// An index is out of range, or a name unknown (bindings only).
    OutOfRange = 11,
    /// A bug: the library caught a panic at its boundary (bindings only).
    Internal = 12,
    /// An array has the wrong number of entries (a state, a batch's outputs).
    Length = 13,
}

impl ErrorKind {
    /// Every kind, in number order.
    pub const ALL: [ErrorKind; 13] = [
        ErrorKind::NullPointer,
        ErrorKind::UnknownModel,
        ErrorKind::ParamCount,
        ErrorKind::ParamDomain,
        ErrorKind::DerivedParamDomain,
        ErrorKind::InputCount,
        ErrorKind::NonFiniteState,
        ErrorKind::NonFiniteInput,
        ErrorKind::MassMatrix,
        ErrorKind::NonFiniteResult,
        ErrorKind::OutOfRange,
        ErrorKind::Internal,
        ErrorKind::Length,
    ];

    /// Its number.
    pub fn number(self) -> i32 {
        self as i32
    }

    /// The name the C header gives it (`NULL_POINTER` for `MAARCO_ERR_NULL_POINTER`).
    pub fn c_name(self) -> &'static str {
        match self {
            ErrorKind::NullPointer => "NULL_POINTER",
            ErrorKind::UnknownModel => "UNKNOWN_MODEL",
            ErrorKind::ParamCount => "PARAM_COUNT",
            ErrorKind::ParamDomain => "PARAM_DOMAIN",
            ErrorKind::DerivedParamDomain => "DERIVED_PARAM_DOMAIN",
            ErrorKind::InputCount => "INPUT_COUNT",
            ErrorKind::NonFiniteState => "NON_FINITE_STATE",
            ErrorKind::NonFiniteInput => "NON_FINITE_INPUT",
            ErrorKind::MassMatrix => "MASS_MATRIX",
            ErrorKind::NonFiniteResult => "NON_FINITE_RESULT",
            ErrorKind::OutOfRange => "OUT_OF_RANGE",
            ErrorKind::Internal => "INTERNAL",
            ErrorKind::Length => "LENGTH",
        }
    }

    /// What it means, in a few words.
    pub fn describe(self) -> &'static str {
        match self {
            ErrorKind::NullPointer => "a required pointer is NULL",
            ErrorKind::UnknownModel => "no such vehicle model",
            ErrorKind::ParamCount => "wrong number of parameter values",
            ErrorKind::ParamDomain => "a parameter is outside its domain",
            ErrorKind::DerivedParamDomain => "a derived parameter is outside its domain",
            ErrorKind::InputCount => "wrong number of input values",
            ErrorKind::NonFiniteState => "a state entry is not a finite number",
            ErrorKind::NonFiniteInput => "an input is not a finite number",
            ErrorKind::MassMatrix => "the mass matrix M is not symmetric positive definite",
            ErrorKind::NonFiniteResult => "a result is not a finite number",
            ErrorKind::OutOfRange => "an index is out of range",
            ErrorKind::Internal => "internal error (a bug: please report it)",
            ErrorKind::Length => "an array has the wrong number of entries",
        }
    }

    /// The kind numbered `n`.
    pub fn from_number(n: i32) -> Option<ErrorKind> {
        ErrorKind::ALL.iter().copied().find(|k| k.number() == n)
    }
}

/// Which state entry: a generalized coordinate or speed, or an entry of a simulator
/// state layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateEntry {
    /// `q[i]`.
    Q(usize),
    /// `u[i]`.
    U(usize),
    /// Entry `i` of a state vector (`y[i]`, [`super::StateLayout`]).
    Y(usize),
}

impl StateEntry {
    /// Its index among [`StateEntry::detail`]-numbered entries: `q` 0..6, `u` 6..12, `y`
    /// 12.. (for the bindings' codes).
    pub fn detail(self) -> usize {
        match self {
            StateEntry::Q(i) => i,
            StateEntry::U(i) => 6 + i,
            StateEntry::Y(i) => 12 + i,
        }
    }
}

impl fmt::Display for StateEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StateEntry::Q(i) => write!(f, "q[{i}]"),
            StateEntry::U(i) => write!(f, "u[{i}]"),
            StateEntry::Y(i) => write!(f, "y[{i}]"),
        }
    }
}

/// A result entry, row = output component, column = variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// `M[row][col]`.
    M(usize, usize),
    /// `f[i]`.
    F(usize),
    /// `q'[i]`.
    Qdot(usize),
    /// Entry `i` of a state derivative (`y'[i]`).
    Ydot(usize),
    /// `df_dq[row][col]`.
    DfDq(usize, usize),
    /// `df_du[row][col]`.
    DfDu(usize, usize),
    /// `dqdot_dq[row][col]`.
    DqdotDq(usize, usize),
    /// `dqdot_du[row][col]`.
    DqdotDu(usize, usize),
    /// `df_dinputs.NAME[row]`: row `row` of the column of scalar input `NAME`.
    DfDinput(&'static str, usize),
    /// `dM_dinputs.NAME[row][col]` for configuration input `NAME`.
    DmDinput(&'static str, usize, usize),
    /// `df_dattitude[row][col]`.
    DfDattitude(usize, usize),
}

impl fmt::Display for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Output::M(r, c) => write!(f, "M[{r}][{c}]"),
            Output::F(i) => write!(f, "f[{i}]"),
            Output::Qdot(i) => write!(f, "qdot[{i}]"),
            Output::Ydot(i) => write!(f, "ydot[{i}]"),
            Output::DfDq(r, c) => write!(f, "df_dq[{r}][{c}]"),
            Output::DfDu(r, c) => write!(f, "df_du[{r}][{c}]"),
            Output::DqdotDq(r, c) => write!(f, "dqdot_dq[{r}][{c}]"),
            Output::DqdotDu(r, c) => write!(f, "dqdot_du[{r}][{c}]"),
            Output::DfDinput(n, r) => write!(f, "df_dinputs.{n}[{r}]"),
            Output::DmDinput(n, r, c) => write!(f, "dM_dinputs.{n}[{r}][{c}]"),
            Output::DfDattitude(r, c) => write!(f, "df_dattitude[{r}][{c}]"),
        }
    }
}

/// An evaluation that could not be done, or whose result is not a finite number.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The number of parameter values differs from the model's parameter count.
    ParamCount {
        /// The model's.
        expected: usize,
        /// The caller's.
        found: usize,
    },
    /// A parameter, given or derived, is outside its domain.
    Param(ParamError),
    /// The number of input values differs from the model's scalar input count.
    InputCount {
        /// The model's.
        expected: usize,
        /// The caller's.
        found: usize,
    },
    /// A state entry is NaN or infinite.
    NonFiniteState {
        /// Which.
        entry: StateEntry,
        /// Its name (`x`, `u4`, `qw`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A scalar input is NaN or infinite.
    NonFiniteInput {
        /// Its index in `INFO.input_scalars`.
        index: usize,
        /// Its name (`T2`, `vF_x`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// `M` is not symmetric positive definite (boxed: the rare case keeps the type small).
    MassMatrix(Box<MassMatrixError>),
    /// An array argument has the wrong number of entries.
    Length {
        /// Which argument (`y`, `out`).
        what: &'static str,
        /// The number it must have.
        expected: usize,
        /// The caller's.
        found: usize,
    },
    /// A result entry is NaN or infinite.
    NonFiniteResult {
        /// Which.
        output: Output,
        /// Its value.
        value: f64,
    },
}

impl Error {
    /// Its kind.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::ParamCount { .. } => ErrorKind::ParamCount,
            Error::Param(e) if e.derived.is_some() => ErrorKind::DerivedParamDomain,
            Error::Param(_) => ErrorKind::ParamDomain,
            Error::InputCount { .. } => ErrorKind::InputCount,
            Error::NonFiniteState { .. } => ErrorKind::NonFiniteState,
            Error::NonFiniteInput { .. } => ErrorKind::NonFiniteInput,
            Error::MassMatrix(_) => ErrorKind::MassMatrix,
            Error::NonFiniteResult { .. } => ErrorKind::NonFiniteResult,
            Error::Length { .. } => ErrorKind::Length,
        }
    }
}

impl Error {
    /// The key a user wrote that the error is about, in the bindings' and `maarco eval`'s
    /// terms: `params.rho` (for a derived parameter, the first given parameter it comes
    /// from; for an indefinite `M`, the first given parameter far from its default),
    /// `q[3]`, `inputs.T2`, `M`, `f[2]`, `df_dinputs.T2[3]`; `params`, `M` or `model`
    /// where nothing more precise is known. `given` is what the caller gave, one entry per
    /// parameter (`INFO.params` order; empty or short: the missing ones not given).
    pub fn key(&self, info: &ModelInfo, given: &[Option<f64>]) -> String {
        let was_given = |name: &str| {
            info.param_index(name)
                .and_then(|i| given.get(i).copied().flatten())
                .is_some()
        };
        match self {
            Error::Param(e) => e
                .given()
                .first()
                .map_or("params".to_string(), |g| format!("params.{g}")),
            Error::MassMatrix(e) => e
                .unusual
                .iter()
                .find(|(n, ..)| was_given(n))
                .map_or("M".to_string(), |(n, ..)| format!("params.{n}")),
            Error::NonFiniteResult { output, .. } => output.to_string(),
            Error::NonFiniteState { entry, .. } => entry.to_string(),
            Error::NonFiniteInput { name, .. } => format!("inputs.{name}"),
            Error::ParamCount { .. } => "params".to_string(),
            Error::InputCount { .. } => "inputs".to_string(),
            Error::Length { what, .. } => what.to_string(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::ParamCount { expected, found } => write!(
                f,
                "expected {expected} parameter values (the model's parameters), found {found}"
            ),
            Error::Param(e) => write!(f, "{e}"),
            Error::InputCount { expected, found } => write!(
                f,
                "expected {expected} input values (the model's scalar inputs), found {found}"
            ),
            Error::NonFiniteState { entry, name, value } => {
                write!(f, "{entry} ({name}) is {value:?}, not a finite number")
            }
            Error::NonFiniteInput { name, value, .. } => {
                write!(f, "inputs.{name} is {value:?}, not a finite number")
            }
            Error::MassMatrix(e) => write!(f, "{e}"),
            Error::Length {
                what,
                expected,
                found,
            } => write!(f, "{what}: expected {expected} entries, found {found}"),
            Error::NonFiniteResult { output, value } => write!(
                f,
                "{output}: the result is {value:?}, not a finite number: look for extreme \
                 values among q, u, inputs and params"
            ),
        }
    }
}

impl std::error::Error for Error {}

impl From<ParamError> for Error {
    fn from(e: ParamError) -> Error {
        Error::Param(e)
    }
}
