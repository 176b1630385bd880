//! A scenario argument: a TOML file's path or the TOML text, read and checked by the
//! command-line tool's own scenario reader (`maarco_cli::input::scenario`), its errors as
//! [`crate::errors::InputError`]s naming the file, the line and the key.

use crate::errors::input_error;
use maarco_cli::Error as CliError;
use maarco_cli::input::scenario::parse_scenario_for;
use maarco_sim::Scenario;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The name a scenario given as text goes by in messages.
pub const TEXT: &str = "<string>";

/// True when `s` is the text of a scenario rather than a path: it has a line break or an
/// `=` (every scenario has `duration = ...`; a path rarely has either).
fn is_text(s: &str) -> bool {
    s.contains('\n') || s.contains('=')
}

/// `(file name for messages, TOML text)` of a scenario argument: a `str` (a path, or the
/// text itself) or an `os.PathLike`.
pub fn source_of(ob: &Bound<'_, PyAny>) -> PyResult<(String, String)> {
    let py = ob.py();
    if let Ok(s) = ob.extract::<String>()
        && is_text(&s)
    {
        return Ok((TEXT.to_string(), s));
    }
    let path: PathBuf = ob.extract().map_err(|_| {
        input_error(
            py,
            "scenario",
            None,
            &format!(
                "scenario: expected a TOML file's path or the TOML text, found {}",
                crate::args::type_name(ob)
            ),
        )
    })?;
    let shown = path.display().to_string();
    let text = maarco_cli::input::read_scenario(&path).map_err(|e| cli_error(py, &e))?;
    Ok((shown, text))
}

/// The scenario of `src` (from `file`), for `model` instead of its own if given.
pub fn read(py: Python<'_>, file: &str, src: &str, model: Option<&str>) -> PyResult<Scenario> {
    parse_scenario_for(file, src, model).map_err(|e| cli_error(py, &e))
}

/// The command-line tool's error as an [`crate::errors::InputError`]: its message as
/// `maarco` prints it, `key` the scenario's key (`inputs.T2`) and, for a scenario file's
/// error, `file`, `line` and `column`.
pub fn cli_error(py: Python<'_>, e: &CliError) -> PyErr {
    let key = match e {
        CliError::Scenario { key, .. } | CliError::Case { key, .. } => key.clone(),
        _ => "scenario".to_string(),
    };
    let err = input_error(py, &key, None, &e.to_string());
    if let CliError::Scenario {
        file, line, column, ..
    } = e
    {
        let v = err.value(py);
        let _ = v.setattr("file", file);
        let _ = v.setattr("line", *line);
        let _ = v.setattr("column", *column);
    }
    err
}
