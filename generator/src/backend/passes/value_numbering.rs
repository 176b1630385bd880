//! Value numbering over the optimizer's instruction list: an instruction that
//! recomputes a value some slot still holds, or its negation, becomes a copy
//! of that slot.
//!
//! Symbolica's common-subexpression elimination works on the expression tree,
//! before its Horner schemes and register allocation; the exported list can
//! still compute one value twice, most often up to sign (pendulum N = 2:
//! `t2 = 0.5 * t1` and later `t1 = -0.5 * t1`). The emitter propagates signs
//! (a binding may hold the negation of its value), so a copy of the negation
//! costs no operation either: it is written `Mul(o, [s, -1])`, which the
//! emitter turns into a copy with the sign flag flipped.
//!
//! The list is register-allocated, so a slot is overwritten and reused: every
//! write gives the slot a new value, and a value can be read back only from a
//! slot that still holds it.

use super::slots::{destination, first_free_temp, map_reads, reads, written, written_mut};
use std::collections::{BTreeSet, HashMap, HashSet};
use symbolica::evaluate::{Instruction, Slot};

/// The number of a value up to sign: equal numbers are equal or opposite values.
type Value = usize;

/// A value with a sign: `(v, true)` is `-v`.
type Signed = (Value, bool);

/// What a value is computed from, in value numbers, normalized so that
/// instructions computing the same value up to sign have the same key.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Key {
    /// A parameter, by index.
    Param(usize),
    /// A constant's magnitude, by its bits (two constant slots of one value
    /// are one value).
    Const(u64),
    /// A sum of the signed terms, sorted (addition commutes), the first term
    /// positive.
    Add(Vec<Signed>),
    /// A product of the factors' magnitudes, sorted (multiplication commutes),
    /// without factors of magnitude one.
    Mul(Vec<Value>),
    /// An integer power of a magnitude.
    Pow(Value, i64),
    /// A real power.
    Powf(Signed, Signed),
    /// A function call: its name, tags and arguments (in order).
    Fun(String, Vec<String>, Vec<Signed>),
}

/// The value numbers: which key has which number, and which slots hold which
/// value now.
struct Numbering<'a> {
    /// The constants the list addresses.
    constants: &'a [f64],
    /// Every key computed so far, to its value.
    values: HashMap<Key, Value>,
    /// The signed value each written slot holds now.
    held: HashMap<Slot, Signed>,
    /// The slots holding each value (either sign) now; ordered, for
    /// deterministic output.
    holders: HashMap<Value, BTreeSet<Slot>>,
    /// The next fresh value number.
    next: Value,
}

impl<'a> Numbering<'a> {
    fn new(constants: &'a [f64]) -> Self {
        Numbering {
            constants,
            values: HashMap::new(),
            held: HashMap::new(),
            holders: HashMap::new(),
            next: 0,
        }
    }

    /// A value number never used before.
    fn fresh(&mut self) -> Value {
        self.next += 1;
        self.next - 1
    }

    /// The value of `key`, numbered fresh the first time it is seen.
    fn value(&mut self, key: Key) -> Value {
        if let Some(&v) = self.values.get(&key) {
            return v;
        }
        let v = self.fresh();
        self.values.insert(key, v);
        v
    }

    /// The value of the constant one (what an empty product is).
    fn one(&mut self) -> Value {
        self.value(Key::Const(1.0f64.to_bits()))
    }

    /// The signed value `s` reads. A temporary or output read before any
    /// write (not produced by Symbolica) gets a value of its own.
    fn operand(&mut self, s: &Slot) -> Signed {
        match s {
            Slot::Param(i) => (self.value(Key::Param(*i)), false),
            Slot::Const(i) => {
                let c = self.constants[*i];
                (self.value(Key::Const(c.abs().to_bits())), c < 0.0)
            }
            Slot::Temp(_) | Slot::Out(_) => match self.held.get(s) {
                Some(&v) => v,
                None => {
                    let v = (self.fresh(), false);
                    self.write(*s, v);
                    v
                }
            },
        }
    }

    /// The key of a product and its sign: the factors' signs multiply out,
    /// factors of magnitude one drop. `None` for the key when one factor is
    /// left: the product is that factor, up to sign.
    fn product(&mut self, a: &[Slot]) -> (Result<Key, Value>, bool) {
        let one = self.one();
        let mut sign = false;
        let mut factors: Vec<Value> = Vec::new();
        for s in a {
            let (v, n) = self.operand(s);
            sign ^= n;
            if v != one {
                factors.push(v);
            }
        }
        factors.sort_unstable();
        match factors.as_slice() {
            [] => (Err(one), sign),
            [v] => (Err(*v), sign),
            _ => (Ok(Key::Mul(factors)), sign),
        }
    }

    /// The key of a sum and its sign: the terms sorted, negated together when
    /// the first is negative (`-a - b` is `-(a + b)`).
    fn sum(&mut self, a: &[Slot]) -> (Key, bool) {
        let mut terms: Vec<Signed> = a.iter().map(|s| self.operand(s)).collect();
        terms.sort_unstable();
        let sign = terms.first().is_some_and(|t| t.1);
        if sign {
            terms.iter_mut().for_each(|t| t.1 = !t.1);
        }
        (Key::Add(terms), sign)
    }

    /// The signed value a computing instruction produces, numbering its key;
    /// `None` for copies and control flow.
    fn computed(&mut self, ins: &Instruction) -> Option<(Signed, bool)> {
        // The flag: the key was computed before.
        let (key, sign) = match ins {
            Instruction::Add(_, a, _) => self.sum(a),
            Instruction::Mul(_, a, _) => match self.product(a) {
                (Ok(key), sign) => (key, sign),
                // A product of one factor is a copy of it, up to sign.
                (Err(v), sign) => return Some(((v, sign), true)),
            },
            Instruction::Pow(_, b, e, _) => {
                let (v, n) = self.operand(b);
                (Key::Pow(v, *e), n && e % 2 != 0)
            }
            Instruction::Powf(_, b, e, _) => (Key::Powf(self.operand(b), self.operand(e)), false),
            Instruction::Fun(_, f, _) => {
                let args = f.2.iter().map(|s| self.operand(s)).collect();
                (
                    Key::Fun(f.0.get_name().to_string(), f.1.clone(), args),
                    false,
                )
            }
            _ => return None,
        };
        let known = self.values.contains_key(&key);
        Some(((self.value(key), sign), known))
    }

    /// `ins`, a product or sum of three or more operands, with two or more of
    /// them replaced by a slot that holds them combined already (the largest
    /// such part, the first in order among equals); `None` when there is none.
    /// Symbolica's common pairs miss these inside longer products and sums
    /// (`c_q4 * l4 * 0.5 * t14` with `l4 * 0.5` at hand). A part of a sum is
    /// used only with its sign as held: a negated term is not free in a sum.
    fn reuse_part(&mut self, ins: &Instruction, minus_one: Slot) -> Option<Instruction> {
        let (o, a, is_mul) = match ins {
            Instruction::Mul(o, a, _) => (*o, a, true),
            Instruction::Add(o, a, _) => (*o, a, false),
            _ => return None,
        };
        let n = a.len();
        if !(3..=MAX_PART_OPERANDS).contains(&n) {
            return None;
        }
        for size in (2..n).rev() {
            for part in subsets(n, size) {
                let slots: Vec<Slot> = part.iter().map(|&i| a[i]).collect();
                let (key, sign) = if is_mul {
                    match self.product(&slots) {
                        (Ok(key), sign) => (key, sign),
                        // Magnitude-one factors only combine signs.
                        (Err(_), _) => continue,
                    }
                } else {
                    self.sum(&slots)
                };
                let Some(&v) = self.values.get(&key) else {
                    continue;
                };
                let Some(h) = self.holder(v, o).filter(|h| *h != o) else {
                    continue;
                };
                let negate = self.held[&h].1 != sign;
                if negate && !is_mul {
                    continue;
                }
                let mut rest = vec![h];
                rest.extend((0..n).filter(|i| !part.contains(i)).map(|i| a[i]));
                if negate {
                    rest.push(minus_one);
                }
                let len = rest.len();
                return Some(if is_mul {
                    Instruction::Mul(o, rest, len)
                } else {
                    Instruction::Add(o, rest, len)
                });
            }
        }
        None
    }

    /// A slot that holds `v` (either sign) now, preferring `o` itself.
    fn holder(&self, v: Value, o: Slot) -> Option<Slot> {
        let slots = self.holders.get(&v)?;
        if slots.contains(&o) {
            Some(o)
        } else {
            slots.iter().next().copied()
        }
    }

    /// Record that `o` now holds `v` (and no longer its previous value).
    fn write(&mut self, o: Slot, v: Signed) {
        if let Some(old) = self.held.insert(o, v)
            && let Some(slots) = self.holders.get_mut(&old.0)
        {
            slots.remove(&o);
        }
        self.holders.entry(v.0).or_default().insert(o);
    }
}

/// `instructions` (temporaries written once, straight-line: see
/// [`crate::backend::passes`]) with every recomputation of a value (or its negation)
/// still held in a slot replaced by a copy of that slot: `Assign(o, s)`, or
/// `Mul(o, [s, -1])` for the negation (both no operation for the emitter,
/// which propagates signs; a copy of a slot to itself is no statement), and
/// parts of long products and sums already at hand reused. `-1` is appended
/// to `constants` when missing.
pub fn deduplicate(instructions: Vec<Instruction>, constants: &mut Vec<f64>) -> Vec<Instruction> {
    // A -1 for the negated copies, appended while numbering (the numbering
    // reads what it writes) and dropped again when no copy needed it.
    let appended = !constants.contains(&-1.0);
    if appended {
        constants.push(-1.0);
    }
    let minus_one = constants.iter().position(|c| *c == -1.0);
    let minus_one = Slot::Const(minus_one.unwrap_or_default());
    let mut numbering = Numbering::new(constants);
    let mut negation_used = false;
    let out: Vec<Instruction> = instructions
        .into_iter()
        .map(|ins| {
            // Operands are numbered before the destination is overwritten
            // (`t1 = 0.5 * t1` reads the old `t1`).
            if let Instruction::Assign(o, s) = ins {
                let v = numbering.operand(&s);
                numbering.write(o, v);
                return ins;
            }
            let (Some(o), Some((v, known))) = (destination(&ins), numbering.computed(&ins)) else {
                return ins;
            };
            let copy = known
                .then(|| numbering.holder(v.0, o))
                .flatten()
                .map(|s| (s, numbering.held[&s].1 != v.1));
            let out = match copy {
                Some((s, false)) => Instruction::Assign(o, s),
                Some((s, true)) => {
                    negation_used = true;
                    Instruction::Mul(o, vec![s, minus_one], 2)
                }
                None => {
                    let mut ins = ins;
                    while let Some(shorter) = numbering.reuse_part(&ins, minus_one) {
                        negation_used |= reads(&shorter).contains(&minus_one);
                        ins = shorter;
                    }
                    ins
                }
            };
            // Written last: the parts above are looked up among the values
            // held before this instruction.
            numbering.write(o, v);
            out
        })
        .collect();
    if appended && !negation_used {
        constants.pop();
    }
    out
}

/// `instructions` without the writes nothing reads (copies the numbering and the
/// factoring leave behind; the emitted `let` would be an unused variable), found
/// backwards from the outputs, which are live at the end. Slots are reused, so
/// a write kills its slot's liveness above it.
pub(crate) fn drop_dead(instructions: Vec<Instruction>) -> Vec<Instruction> {
    let mut live: HashSet<Slot> = instructions
        .iter()
        .filter_map(written)
        .filter(|s| matches!(s, Slot::Out(_)))
        .collect();
    let mut keep = vec![true; instructions.len()];
    for (i, ins) in instructions.iter().enumerate().rev() {
        let Some(o) = written(ins) else {
            continue;
        };
        if live.remove(&o) {
            live.extend(reads(ins));
        } else {
            keep[i] = false;
        }
    }
    instructions
        .into_iter()
        .zip(keep)
        .filter_map(|(ins, k)| k.then_some(ins))
        .collect()
}

/// `instructions` with every write to a slot of its own (static single
/// assignment), except the last write of each output: Symbolica reuses slots,
/// which loses values it later computes again. The emitter binds each write
/// with its own `let`, so the extra names cost nothing.
pub(crate) fn rename(instructions: Vec<Instruction>) -> Vec<Instruction> {
    let mut last_write: HashMap<Slot, usize> = HashMap::new();
    let mut next_temp = first_free_temp(&instructions);
    for (i, ins) in instructions.iter().enumerate() {
        if let Some(o @ Slot::Out(_)) = written(ins) {
            last_write.insert(o, i);
        }
    }
    let mut current: HashMap<Slot, Slot> = HashMap::new();
    instructions
        .into_iter()
        .enumerate()
        .map(|(i, mut ins)| {
            map_reads(&mut ins, |s| *s = current.get(s).copied().unwrap_or(*s));
            if let Some(o) = written_mut(&mut ins) {
                let new = if last_write.get(o) == Some(&i) {
                    *o
                } else {
                    next_temp += 1;
                    Slot::Temp(next_temp - 1)
                };
                current.insert(*o, new);
                *o = new;
            }
            ins
        })
        .collect()
}

/// The most operands of a product or sum searched for parts already computed
/// (all subsets: 2^n keys).
const MAX_PART_OPERANDS: usize = 8;

/// The subsets of `0..n` with `size` elements, in lexicographic order.
fn subsets(n: usize, size: usize) -> Vec<Vec<usize>> {
    fn extend(
        from: usize,
        n: usize,
        size: usize,
        part: &mut Vec<usize>,
        all: &mut Vec<Vec<usize>>,
    ) {
        if part.len() == size {
            all.push(part.clone());
            return;
        }
        for i in from..n {
            part.push(i);
            extend(i + 1, n, size, part, all);
            part.pop();
        }
    }
    let mut all = Vec::new();
    extend(0, n, size, &mut Vec::new(), &mut all);
    all
}

/// `instructions` (temporaries written once, after [`rename`]) with their
/// temporaries reused again once dead: a long body is emitted with its names
/// declared once each, and tens of thousands of them crash rustc.
pub(crate) fn reallocate(instructions: Vec<Instruction>) -> Vec<Instruction> {
    let mut last_read: HashMap<Slot, usize> = HashMap::new();
    for (i, ins) in instructions.iter().enumerate() {
        for s in reads(ins) {
            last_read.insert(s, i);
        }
    }
    let mut register: HashMap<Slot, Slot> = HashMap::new();
    let mut free: BTreeSet<usize> = BTreeSet::new();
    let mut next = 0;
    instructions
        .into_iter()
        .enumerate()
        .map(|(i, mut ins)| {
            let operands = reads(&ins);
            map_reads(&mut ins, |s| *s = register.get(s).copied().unwrap_or(*s));
            // Operands read here for the last time free their registers, which
            // the destination may take (`t1 = 0.5 * t1`: the right side is read first).
            for s in operands {
                if last_read.get(&s) == Some(&i)
                    && let Some(Slot::Temp(r)) = register.get(&s)
                {
                    free.insert(*r);
                }
            }
            if let Some(o) = written_mut(&mut ins)
                && let Slot::Temp(_) = *o
            {
                let r = free.pop_first().unwrap_or_else(|| {
                    next += 1;
                    next - 1
                });
                register.insert(*o, Slot::Temp(r));
                if !last_read.contains_key(o) {
                    // Never read: free again at once.
                    free.insert(r);
                }
                *o = Slot::Temp(r);
            }
            ins
        })
        .collect()
}
