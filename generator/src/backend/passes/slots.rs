//! What an instruction of the optimizer's list reads and writes.

use std::collections::HashMap;
use symbolica::evaluate::{Instruction, Slot};

/// Apply `f` to every slot an instruction reads.
pub(crate) fn map_reads(ins: &mut Instruction, mut f: impl FnMut(&mut Slot)) {
    match ins {
        Instruction::Add(_, a, _) | Instruction::Mul(_, a, _) => a.iter_mut().for_each(f),
        Instruction::Pow(_, b, _, _) | Instruction::Assign(_, b) => f(b),
        Instruction::Powf(_, b, e, _) => {
            f(b);
            f(e);
        }
        Instruction::Fun(_, call, _) => call.2.iter_mut().for_each(f),
        _ => {}
    }
}

/// The slots an instruction reads.
pub(crate) fn reads(ins: &Instruction) -> Vec<Slot> {
    match ins {
        Instruction::Add(_, a, _) | Instruction::Mul(_, a, _) => a.clone(),
        Instruction::Pow(_, b, _, _) | Instruction::Assign(_, b) => vec![*b],
        Instruction::Powf(_, b, e, _) => vec![*b, *e],
        Instruction::Fun(_, f, _) => f.2.clone(),
        _ => Vec::new(),
    }
}

/// The slot an instruction writes, copies included.
pub(crate) fn written(ins: &Instruction) -> Option<Slot> {
    match ins {
        Instruction::Assign(o, _) => Some(*o),
        other => destination(other),
    }
}

/// The slot an instruction writes, to rename it.
pub(crate) fn written_mut(ins: &mut Instruction) -> Option<&mut Slot> {
    match ins {
        Instruction::Add(o, ..)
        | Instruction::Mul(o, ..)
        | Instruction::Pow(o, ..)
        | Instruction::Powf(o, ..)
        | Instruction::Fun(o, ..)
        | Instruction::Assign(o, _) => Some(o),
        _ => None,
    }
}

/// The slot a computing instruction writes (`None`: a copy or control flow).
pub(crate) fn destination(ins: &Instruction) -> Option<Slot> {
    match ins {
        Instruction::Add(o, ..)
        | Instruction::Mul(o, ..)
        | Instruction::Pow(o, ..)
        | Instruction::Powf(o, ..)
        | Instruction::Fun(o, ..) => Some(*o),
        _ => None,
    }
}

/// How many times each slot is read in `instructions`.
pub(crate) fn read_counts(instructions: &[Instruction]) -> HashMap<Slot, usize> {
    let mut uses = HashMap::new();
    for s in instructions.iter().flat_map(reads) {
        *uses.entry(s).or_default() += 1;
    }
    uses
}

/// The first temporary index no instruction of `instructions` reads or writes.
pub(crate) fn first_free_temp(instructions: &[Instruction]) -> usize {
    instructions
        .iter()
        .flat_map(|ins| reads(ins).into_iter().chain(written(ins)))
        .filter_map(|s| match s {
            Slot::Temp(t) => Some(t + 1),
            _ => None,
        })
        .max()
        .unwrap_or(0)
}

/// True for a constant of magnitude one: in a product, only a sign (which
/// the emitter propagates for free).
pub(crate) fn is_sign(s: &Slot, constants: &[f64]) -> bool {
    matches!(s, Slot::Const(i) if constants[*i].abs() == 1.0)
}

/// True for a constant other than a sign: a factor that costs a multiplication.
pub(crate) fn is_scale(s: &Slot, constants: &[f64]) -> bool {
    matches!(s, Slot::Const(i) if constants[*i].abs() != 1.0)
}

/// The product (`product` true) or sum of `operands`, written to `o`.
pub(crate) fn operation(o: Slot, operands: Vec<Slot>, product: bool) -> Instruction {
    let n = operands.len();
    if product {
        Instruction::Mul(o, operands, n)
    } else {
        Instruction::Add(o, operands, n)
    }
}
