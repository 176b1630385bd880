//! `maarco`, the Python package: the MAARCO rover's generated equations, simulator and
//! linearization with NumPy arrays in and out. A thin layer over the Rust crates every
//! other front door uses (`maarco_sim::vehicles` for the equations, `maarco_sim`'s
//! simulator, the command-line tool's scenario reader and linearization): the numbers are
//! `maarco eval`'s, `maarco simulate`'s and `maarco linearize`'s. Every name, unit,
//! default and domain comes from the generated metadata.
//!
//! - [`model`]: `maarco.models()`, `maarco.Model` and `Model.eval`.
//! - [`args`]: Python arguments (arrays, dicts by name) into the core's values.
//! - [`simulate`]: `maarco.simulate`, with a Python controller in the loop.
//! - [`linear`]: `maarco.linearize` and `maarco.trim`.
//! - [`scenario`]: a scenario argument (a path or TOML text), read by the CLI's reader.
//! - [`errors`]: the exceptions, and the core's errors as them.
//!
//! No panic crosses into Python: PyO3 turns one into a `pyo3_runtime.PanicException`,
//! and the code below returns errors instead of panicking on any input.

pub mod args;
pub mod errors;
pub mod linear;
pub mod model;
pub mod scenario;
pub mod simulate;

use pyo3::prelude::*;

/// The names of the vehicle models, in registry order (`maarco models` lists them).
#[pyfunction]
fn models() -> Vec<&'static str> {
    maarco_sim::vehicles::all().map(|m| m.name()).collect()
}

/// The MAARCO rover's Kane's-method equations of motion, simulator and linearization,
/// with NumPy arrays in and out (`help(maarco.Model)`, `help(maarco.simulate)`).
#[pymodule(name = "maarco")]
fn maarco_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(linear::linearize, m)?)?;
    m.add_function(wrap_pyfunction!(linear::trim, m)?)?;
    let shape = PyModule::from_code(
        py,
        pyo3::ffi::c_str!(include_str!("shape.py")),
        c"maarco/_shape.py",
        c"maarco._shape",
    )?;
    m.add("_shape", shape)?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    Ok(())
}
