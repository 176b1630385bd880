//! Products of products and sums of sums made flat: a product read only by
//! another product (or a sum only by a sum) is written into it. This costs
//! no operation (`a (b c)` and `a b c` are two multiplications each) and lets
//! the later passes regroup the operands: reuse parts already computed, share
//! pairs, take common factors out.

use super::slots::{operation, read_counts};
use std::collections::HashMap;
use symbolica::evaluate::{Instruction, Slot};

/// The most operands a flattened product or sum gets (the search for parts
/// already computed looks at all subsets of up to eight).
const MAX_OPERANDS: usize = 8;

/// `instructions` (temporaries written once) with every temporary product
/// read only once, by a product, written into that product, and likewise for
/// sums, while the result has at most [`MAX_OPERANDS`] operands; a product of
/// a constant and one value is written into every product that reads it. An
/// inner instruction no longer read is left for the dead-code pass.
pub fn flatten(instructions: Vec<Instruction>) -> Vec<Instruction> {
    let uses = read_counts(&instructions);
    // The operands of each single-use temporary product / sum, as flattened.
    let mut products: HashMap<Slot, Vec<Slot>> = HashMap::new();
    let mut sums: HashMap<Slot, Vec<Slot>> = HashMap::new();
    instructions
        .into_iter()
        .map(|ins| {
            let (o, a, product) = match &ins {
                Instruction::Mul(o, a, _) => (*o, a, true),
                Instruction::Add(o, a, _) => (*o, a, false),
                _ => return ins,
            };
            let inner = if product { &products } else { &sums };
            let mut flat: Vec<Slot> = Vec::new();
            for (i, s) in a.iter().enumerate() {
                match inner.get(s) {
                    Some(f) if flat.len() + f.len() + (a.len() - i - 1) <= MAX_OPERANDS => {
                        flat.extend(f.iter().copied())
                    }
                    _ => flat.push(*s),
                }
            }
            // A scaled value (`-0.5 m4`) goes into every product that reads it:
            // one more multiplication each, unless the factors regroup, which
            // they mostly do (the constant meets another or a part at hand).
            let scaled =
                product && flat.len() == 2 && flat.iter().any(|s| matches!(s, Slot::Const(_)));
            if matches!(o, Slot::Temp(_)) && (uses.get(&o) == Some(&1) || scaled) {
                if product {
                    products.insert(o, flat.clone());
                } else {
                    sums.insert(o, flat.clone());
                }
            }
            operation(o, flat, product)
        })
        .collect()
}
