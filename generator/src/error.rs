//! The generator's one error type: every failure names the model element, the
//! function or the file at fault.

use std::path::PathBuf;

/// A regeneration failure.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The model description is inconsistent: a typo, an undeclared symbol, a
    /// missing input derivative, a frame or point defined out of order.
    #[error("model `{model}`: {message}")]
    Model {
        /// The model's name.
        model: String,
        /// What is wrong, naming the element.
        message: String,
    },
    /// Symbolica's optimizer refused a function.
    #[error("{function}: {message}")]
    Optimize {
        /// The generated function.
        function: String,
        /// The optimizer's message.
        message: String,
    },
    /// The emitter met something it cannot write as Rust.
    #[error("{0}")]
    Emit(String),
    /// rustfmt could not be run, or rejected the emitted code.
    #[error("rustfmt: {0}")]
    Rustfmt(String),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A hand-written file's generated region cannot be found.
    #[error("{}: {message}", path.display())]
    Region {
        /// The file.
        path: PathBuf,
        /// What is wrong with its markers.
        message: String,
    },
    /// A file the generator would write exists and was not written by it.
    #[error("{}: exists and is not a generated file (its first line is not the generated-file line); not overwriting it", .0.display())]
    NotGenerated(PathBuf),
}

impl Error {
    /// An [`Error::Emit`] with `message`.
    pub fn emit(message: impl Into<String>) -> Error {
        Error::Emit(message.into())
    }

    /// The same error, with the function it happened in named in front.
    pub fn in_function(self, function: &str) -> Error {
        match self {
            Error::Emit(m) => Error::Emit(format!("{function}: {m}")),
            other => other,
        }
    }
}

/// The generator's result type.
pub type Result<T> = std::result::Result<T, Error>;
