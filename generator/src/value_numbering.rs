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

use std::collections::{BTreeSet, HashMap};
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

/// `instructions` with every recomputation of a value (or its negation) still
/// held in a slot replaced by a copy of that slot: `Assign(o, s)`, or
/// `Mul(o, [s, -1])` for the negation (both no operation for the emitter,
/// which propagates signs; a copy of a slot to itself is no statement).
/// `-1` is appended to `constants` when missing. A list with control flow is
/// returned unchanged: the numbering assumes straight-line code.
pub fn deduplicate(instructions: Vec<Instruction>, constants: &mut Vec<f64>) -> Vec<Instruction> {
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
    let minus_one = constants.iter().position(|c| *c == -1.0);
    let minus_one = Slot::Const(minus_one.unwrap_or(constants.len()));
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
            numbering.write(o, v);
            match copy {
                Some((s, false)) => Instruction::Assign(o, s),
                Some((s, true)) => {
                    negation_used = true;
                    Instruction::Mul(o, vec![s, minus_one], 2)
                }
                None => ins,
            }
        })
        .collect();
    if negation_used && minus_one == Slot::Const(constants.len()) {
        constants.push(-1.0);
    }
    out
}

/// The slot a computing instruction writes (`None`: a copy or control flow).
fn destination(ins: &Instruction) -> Option<Slot> {
    match ins {
        Instruction::Add(o, ..)
        | Instruction::Mul(o, ..)
        | Instruction::Pow(o, ..)
        | Instruction::Powf(o, ..)
        | Instruction::Fun(o, ..) => Some(*o),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mul(o: Slot, a: &[Slot]) -> Instruction {
        Instruction::Mul(o, a.to_vec(), a.len())
    }

    #[test]
    fn a_negated_recomputation_becomes_a_negated_copy() {
        let (p0, p1, t0) = (Slot::Param(0), Slot::Param(1), Slot::Temp(0));
        let mut constants = vec![0.5, -0.5];
        let list = vec![
            mul(t0, &[p0, p1]),
            mul(Slot::Out(0), &[Slot::Const(0), t0]),
            mul(Slot::Out(1), &[t0, Slot::Const(1)]),
            mul(Slot::Out(2), &[p1, p0]),
        ];
        let out = deduplicate(list, &mut constants);
        assert_eq!(constants, vec![0.5, -0.5, -1.0]);
        let text: Vec<String> = out.iter().map(|i| i.to_string()).collect();
        assert_eq!(text, ["t0 = p0*p1", "o0 = c0*t0", "o1 = o0*c2", "o2 = t0"]);
    }

    #[test]
    fn an_overwritten_value_is_computed_again() {
        let (p0, p1, t0) = (Slot::Param(0), Slot::Param(1), Slot::Temp(0));
        let mut constants = vec![];
        let list = vec![
            mul(t0, &[p0, p1]),
            Instruction::Add(t0, vec![t0, p0], 2),
            mul(Slot::Out(0), &[p0, p1]),
            // The sum `t0` holds, of `o0`'s value (what `t0` held before).
            Instruction::Add(Slot::Out(1), vec![p0, Slot::Out(0)], 2),
        ];
        let out = deduplicate(list, &mut constants);
        let text: Vec<String> = out.iter().map(|i| i.to_string()).collect();
        assert_eq!(text, ["t0 = p0*p1", "t0 = t0+p0", "o0 = p0*p1", "o1 = t0"]);
    }
}
