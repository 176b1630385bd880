//! What an instruction of the optimizer's list reads and writes.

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
