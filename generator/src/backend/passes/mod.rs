//! The passes over the optimizer's instruction list, in order. Symbolica's
//! common-subexpression elimination and Horner schemes work on the expression
//! tree; what they leave in the exported list (values computed twice, constants
//! combined at run time, factors and pairs shared by terms of different names)
//! these passes remove. Each keeps the list's values (up to rounding:
//! reassociation), which `generator/tests/instructions.rs` checks on random
//! lists.

mod common_factors;
mod constant_folding;
mod flatten;
mod shared_pairs;
pub(crate) mod slots;
mod value_numbering;

use common_factors::factor;
use constant_folding::fold_constants;
use flatten::flatten;
use shared_pairs::share_pairs;
use symbolica::evaluate::Instruction;
use value_numbering::{deduplicate, drop_dead, reallocate, rename};

/// `instructions` with fewer operations, the same outputs. New constants are
/// appended to `constants`. A list with control flow is returned unchanged:
/// the passes assume straight-line code.
pub fn improve(instructions: Vec<Instruction>, constants: &mut Vec<f64>) -> Vec<Instruction> {
    let straight = instructions.iter().all(|i| {
        !matches!(
            i,
            Instruction::IfElse(..)
                | Instruction::Goto(..)
                | Instruction::Label(..)
                | Instruction::Join(..)
        )
    });
    if !straight {
        return instructions;
    }
    // Every write a slot of its own: Symbolica reuses slots, which loses values.
    let list = rename(instructions);
    let list = fold_constants(list, constants);
    // Flat products and sums, so the numbering can regroup their operands.
    let list = flatten(list);
    let list = deduplicate(list, constants);
    let list = factor(list, constants);
    // The factoring can leave constants to combine (`x/12 + x/4`).
    let list = fold_constants(list, constants);
    let list = share_pairs(list, constants);
    // Factoring and pair sharing make values equal that were not (`d4 + d6`
    // twice in the strip model): numbered once more. Repeating the three while
    // they remove operations gained only once-per-parameter-set ones (up to 11
    // of 575) for 4% more regeneration time.
    let list = deduplicate(list, constants);
    // Temporaries reused once dead (long bodies declare them once), then the
    // copies nothing reads dropped.
    drop_dead(reallocate(list))
}
