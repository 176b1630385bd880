//! Common-subexpression elimination and Horner schemes by Symbolica's
//! `ExpressionEvaluator`, whose instruction list we export for the emitter.
//!
//! The named quantities are handed to the optimizer as aliases: it sees the
//! staged structure as a tree of shared subexpressions rather than one flat
//! polynomial per output, which is what keeps the operation count low.

use crate::algebra::expr::{name_of, symbols_of};
pub use crate::cost::OpCount;
use crate::derive::names::Names;
use crate::error::{Error, Result};
use symbolica::evaluate::Instruction;
use symbolica::prelude::*;

/// One straight-line function body from the optimizer.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// Base symbols read, in parameter-slot order.
    pub params: Vec<Symbol>,
    /// The instruction list.
    pub instructions: Vec<Instruction>,
    /// Constants addressed by `Slot::Const`.
    pub constants: Vec<f64>,
    /// Number of outputs.
    pub outputs: usize,
}

/// Optimizer settings we use (single core: Symbolica's licence restriction).
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Horner iterations.
    pub horner_iterations: usize,
    /// Common-pair elimination iterations (`None`: Symbolica's default).
    pub cpe_iterations: Option<usize>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            horner_iterations: 10,
            cpe_iterations: None,
        }
    }
}

/// Compile `outputs` (in names) into one instruction list.
pub fn compile(
    function: &str,
    names: &Names,
    outputs: &[Atom],
    settings: Settings,
) -> Result<Compiled> {
    let aliases: Vec<(Symbol, Atom)> = names
        .closure(outputs)
        .into_iter()
        .map(|i| (names.list[i].sym, names.list[i].def.clone()))
        .collect();
    compile_aliased(function, &aliases, outputs, settings)
}

/// Compile `outputs` with the given named quantities as aliases; every other
/// symbol is a parameter of the instruction list.
pub fn compile_aliased(
    function: &str,
    aliases: &[(Symbol, Atom)],
    outputs: &[Atom],
    settings: Settings,
) -> Result<Compiled> {
    let named: Vec<Symbol> = aliases.iter().map(|(s, _)| *s).collect();
    let mut params: Vec<Symbol> = Vec::new();
    for e in outputs.iter().chain(aliases.iter().map(|(_, d)| d)) {
        for s in symbols_of(e) {
            if !named.contains(&s) && s != Symbol::PI && !params.contains(&s) {
                params.push(s);
            }
        }
    }
    params.sort_by_key(|s| name_of(*s));
    let param_atoms: Vec<Atom> = params.iter().map(|s| Atom::var(*s)).collect();
    let ev = Atom::evaluator_multiple(outputs, &param_atoms)
        .add_aliases(
            aliases
                .iter()
                .map(|(s, d)| (Atom::var(*s), d.clone()))
                .collect::<Vec<_>>(),
        )
        .map_err(|e| refused(function, format!("{e:?}")))?
        .optimization_settings(
            OptimizationSettings::default()
                .horner_iterations(settings.horner_iterations)
                .cpe_iterations(settings.cpe_iterations)
                .cores(1),
        )
        .build()
        .map_err(|e| refused(function, format!("{e:?}")))?;
    let ev = ev.map_coeff(&|c| c.re.to_f64());
    let ex = ev.export_instructions();
    if !ex.sub_evaluators.is_empty() {
        return Err(refused(function, "unexpected sub-evaluators".into()));
    }
    // Symbolica's list can still compute a value twice, among other things.
    let mut constants = ex.constants;
    let instructions = crate::backend::passes::improve(ex.instructions, &mut constants);
    Ok(Compiled {
        params,
        instructions,
        constants,
        outputs: ex.output_count,
    })
}

fn refused(function: &str, message: String) -> Error {
    Error::Optimize {
        function: function.to_string(),
        message,
    }
}
