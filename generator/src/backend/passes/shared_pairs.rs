//! Pairs of operands that several long products (or sums) have in common,
//! computed once: `s4 * k * w` and `c4 * k * w` become `kw = k * w`,
//! `s4 * kw`, `c4 * kw`, one operation fewer. Symbolica's common
//! subexpressions are whole subtrees, so a pair inside two flattened products
//! is computed twice.

use super::slots::{first_free_temp, is_sign, operation};
use std::collections::{BTreeMap, HashMap};
use symbolica::evaluate::{Instruction, Slot};

/// Sums and products, the two operations a pair is shared in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Op {
    Add,
    Mul,
}

/// An operation of at least two operands (copies resolved), by the index of
/// its instruction.
struct Candidate {
    at: usize,
    op: Op,
    /// The operands that can pair, sorted; for products, the constants of
    /// magnitude one (free signs to the emitter) left out.
    operands: Vec<Slot>,
}

/// `instructions` (temporaries written once) with every pair of operands
/// that two or more sums or products share computed once, greedily, the
/// most shared pair first. A sum or product of exactly that pair becomes a
/// copy of it. Each pair taken saves (the operations sharing it - 1).
pub fn share_pairs(instructions: Vec<Instruction>, constants: &[f64]) -> Vec<Instruction> {
    let mut next_temp = first_free_temp(&instructions);
    let mut root: HashMap<Slot, Slot> = HashMap::new();
    for ins in &instructions {
        if let Instruction::Assign(o, s) = ins {
            let r = root.get(s).copied().unwrap_or(*s);
            root.insert(*o, r);
        }
    }
    let resolve = |s: &Slot| root.get(s).copied().unwrap_or(*s);
    let mut candidates: Vec<Candidate> = instructions
        .iter()
        .enumerate()
        .filter_map(|(at, ins)| {
            let (op, a) = match ins {
                Instruction::Add(_, a, _) => (Op::Add, a),
                Instruction::Mul(_, a, _) => (Op::Mul, a),
                _ => return None,
            };
            let mut operands: Vec<Slot> = a
                .iter()
                .filter(|s| op == Op::Add || !is_sign(s, constants))
                .map(resolve)
                .collect();
            operands.sort_unstable();
            (operands.len() >= 2).then_some(Candidate { at, op, operands })
        })
        .collect();
    let mut instructions: Vec<Instruction> = instructions;
    // The new instructions, by the index of the one they go before.
    let mut before: BTreeMap<usize, Vec<Instruction>> = BTreeMap::new();
    while let Some(((op, a, b), sharing)) = most_shared(&candidates) {
        let pair = Slot::Temp(next_temp);
        next_temp += 1;
        let first = candidates[sharing[0]].at;
        before
            .entry(first)
            .or_default()
            .push(operation(pair, vec![a, b], op == Op::Mul));
        for &k in &sharing {
            let c = &mut candidates[k];
            take(&mut c.operands, a);
            take(&mut c.operands, b);
            c.operands.push(pair);
            c.operands.sort_unstable();
            rewrite(&mut instructions[c.at], &root, a, b, pair);
        }
    }
    let mut out = Vec::with_capacity(instructions.len() + before.len());
    for (i, ins) in instructions.into_iter().enumerate() {
        out.extend(before.remove(&i).unwrap_or_default());
        out.push(ins);
    }
    out
}

/// The pair of operands (sorted) of one kind of operation that the most
/// candidates have, with those candidates (in order), when at least two have
/// it and one of them is longer than the pair (two exact pairs are one value,
/// which the value numbering already shares). Ties: the first pair in order.
fn most_shared(candidates: &[Candidate]) -> Option<((Op, Slot, Slot), Vec<usize>)> {
    let mut pairs: BTreeMap<(Op, Slot, Slot), Vec<usize>> = BTreeMap::new();
    for (k, c) in candidates.iter().enumerate() {
        if c.operands.len() < 2 {
            continue;
        }
        let mut seen: Vec<(Slot, Slot)> = Vec::new();
        for i in 0..c.operands.len() {
            for j in i + 1..c.operands.len() {
                let p = (c.operands[i], c.operands[j]);
                if !seen.contains(&p) {
                    seen.push(p);
                    pairs.entry((c.op, p.0, p.1)).or_default().push(k);
                }
            }
        }
    }
    let mut best: Option<((Op, Slot, Slot), Vec<usize>)> = None;
    for (key, sharing) in pairs {
        let longer = sharing.iter().any(|&k| candidates[k].operands.len() > 2);
        if sharing.len() >= 2 && longer && best.as_ref().is_none_or(|b| sharing.len() > b.1.len()) {
            best = Some((key, sharing));
        }
    }
    best
}

/// Remove one `s` from the sorted `operands`.
fn take(operands: &mut Vec<Slot>, s: Slot) {
    if let Some(i) = operands.iter().position(|o| *o == s) {
        operands.remove(i);
    }
}

/// `ins` (a sum or product with operands `a` and `b`, up to copies) reading
/// `pair` in their place; a copy of `pair` when nothing else is left but
/// signs.
fn rewrite(ins: &mut Instruction, root: &HashMap<Slot, Slot>, a: Slot, b: Slot, pair: Slot) {
    let (o, operands, product) = match ins {
        Instruction::Add(o, v, _) => (*o, v, false),
        Instruction::Mul(o, v, _) => (*o, v, true),
        _ => return,
    };
    let resolve = |s: &Slot| root.get(s).copied().unwrap_or(*s);
    let mut rest = operands.clone();
    for x in [a, b] {
        if let Some(i) = rest.iter().position(|s| resolve(s) == x) {
            rest.remove(i);
        }
    }
    rest.insert(0, pair);
    *ins = match rest.len() {
        1 => Instruction::Assign(o, pair),
        _ => operation(o, rest, product),
    };
}
