//! Constants combined at generation time: the optimizer's list can add or
//! multiply two constants at run time (pendulum N = 4: `1/12 + 1/4`, where the
//! Horner scheme of `m1 l1^2/12 + m1 l1^2/4` leaves the coefficients apart).

use super::slots::{map_reads, operation, written};
use std::collections::HashMap;
use symbolica::evaluate::{Instruction, Slot};

/// `instructions` (temporaries written once) with the constant operands of
/// each sum and product combined into one, a sum or product of constants
/// alone replaced by its value, and every later read of that value reading the
/// constant. New constants are appended to `constants`.
pub fn fold_constants(
    instructions: Vec<Instruction>,
    constants: &mut Vec<f64>,
) -> Vec<Instruction> {
    // Slots now known to hold a constant, to the constant's slot.
    let mut known: HashMap<Slot, Slot> = HashMap::new();
    instructions
        .into_iter()
        .map(|mut ins| {
            map_reads(&mut ins, |s| *s = known.get(s).copied().unwrap_or(*s));
            let folded = match &ins {
                Instruction::Add(o, a, _) => fold(*o, a, constants, false),
                Instruction::Mul(o, a, _) => fold(*o, a, constants, true),
                _ => None,
            };
            let ins = folded.unwrap_or(ins);
            if let Instruction::Assign(o, c @ Slot::Const(_)) = ins {
                known.insert(o, c);
            } else if let Some(o) = written(&ins) {
                // A slot written again no longer holds its constant.
                known.remove(&o);
            }
            ins
        })
        .collect()
}

/// The sum (`product` false) or product of `a` written to `o` with its two or
/// more constants combined; `None` when there is nothing to combine.
fn fold(o: Slot, a: &[Slot], constants: &mut Vec<f64>, product: bool) -> Option<Instruction> {
    let values = |s: &Slot| match s {
        Slot::Const(i) => Some(constants[*i]),
        _ => None,
    };
    let folded: Vec<f64> = a.iter().filter_map(values).collect();
    if folded.len() < 2 {
        return None;
    }
    let value = if product {
        folded.iter().product::<f64>()
    } else {
        folded.iter().sum::<f64>()
    };
    let rest: Vec<Slot> = a.iter().filter(|s| values(s).is_none()).copied().collect();
    // A neutral constant drops, unless nothing else is left.
    let neutral = if product { 1.0 } else { 0.0 };
    let mut operands = rest;
    if value != neutral || operands.is_empty() {
        operands.push(constant(value, constants));
    }
    Some(match operands.as_slice() {
        [one] => Instruction::Assign(o, *one),
        _ => operation(o, operands, product),
    })
}

/// The slot of constant `value`, appended when missing.
fn constant(value: f64, constants: &mut Vec<f64>) -> Slot {
    let i = constants
        .iter()
        .position(|c| c.to_bits() == value.to_bits())
        .unwrap_or_else(|| {
            constants.push(value);
            constants.len() - 1
        });
    Slot::Const(i)
}
