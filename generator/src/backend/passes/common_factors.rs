//! Common factors taken out of sums: `x a b + x c` becomes `x (a b + c)`, one
//! multiplication fewer. Symbolica's Horner schemes miss these where the
//! terms come from different names, and leave like terms apart
//! (`m l^2/12 + m l^2/4`, which becomes `m l^2 (1/12 + 1/4)`, one product
//! once the constants are combined).

use super::slots::{first_free_temp, is_sign, read_counts, written};
use std::collections::HashMap;
use symbolica::evaluate::{Instruction, Slot};

/// Two terms of a sum with a factor in common, and what is left of each.
struct Factoring {
    /// The two terms (temporaries holding products).
    terms: [Slot; 2],
    /// Which of them nothing else reads, so their products go.
    dropped: [bool; 2],
    /// The common factor.
    x: Slot,
    /// The other factors of each term.
    rest: [Vec<Slot>; 2],
}

/// `instructions` (temporaries written once) with common factors taken out
/// of sums, repeatedly, so `x (a + b)` may meet `x c`. Two products each
/// read only by the sum become one; a product read elsewhere too stays, and
/// is taken into the factored term only when both terms' other factors are
/// constants (which then combine: `x/12`, read elsewhere, and `x/4` become
/// `x/3`).
pub fn factor(instructions: Vec<Instruction>, constants: &[f64]) -> Vec<Instruction> {
    let mut uses = read_counts(&instructions);
    let mut next_temp = first_free_temp(&instructions);
    let mut fresh = || {
        next_temp += 1;
        Slot::Temp(next_temp - 1)
    };
    // The emitted list; a product taken into a factored term becomes `None`.
    let mut out: Vec<Option<Instruction>> = Vec::new();
    // Where in `out` each temporary is written.
    let mut def: HashMap<Slot, usize> = HashMap::new();
    fn push(out: &mut Vec<Option<Instruction>>, def: &mut HashMap<Slot, usize>, ins: Instruction) {
        if let Some(o @ Slot::Temp(_)) = written(&ins) {
            def.insert(o, out.len());
        }
        out.push(Some(ins));
    }
    for ins in instructions {
        let Instruction::Add(o, mut terms, _) = ins else {
            push(&mut out, &mut def, ins);
            continue;
        };
        while let Some(f) = common_factor(&out, &def, &uses, &terms, constants) {
            let mut sides = Vec::new();
            for k in 0..2 {
                let t = f.terms[k];
                if f.dropped[k] {
                    out[def[&t]] = None;
                    if let Some(n) = uses.get_mut(&f.x) {
                        *n -= 1;
                    }
                } else if let Some(n) = uses.get_mut(&t) {
                    *n -= 1;
                }
                sides.push(match f.rest[k].as_slice() {
                    [one] => *one,
                    more => {
                        let side = fresh();
                        uses.insert(side, 1);
                        let ins = Instruction::Mul(side, more.to_vec(), more.len());
                        push(&mut out, &mut def, ins);
                        side
                    }
                });
            }
            // The factored term reads x.
            *uses.entry(f.x).or_default() += 1;
            let (sum, product) = (fresh(), fresh());
            uses.insert(sum, 1);
            uses.insert(product, 1);
            push(&mut out, &mut def, Instruction::Add(sum, sides, 2));
            push(
                &mut out,
                &mut def,
                Instruction::Mul(product, vec![f.x, sum], 2),
            );
            terms.retain(|t| !f.terms.contains(t));
            terms.insert(0, product);
        }
        let ins = match terms.as_slice() {
            [one] => Instruction::Assign(o, *one),
            _ => {
                let len = terms.len();
                Instruction::Add(o, terms, len)
            }
        };
        push(&mut out, &mut def, ins);
    }
    out.into_iter().flatten().collect()
}

/// Among `terms` of a sum: the first two products (each a term once) with a
/// factor in common, each with another factor that is no sign, where either
/// both are read only by this sum, or one is and both other parts are
/// constants.
fn common_factor(
    out: &[Option<Instruction>],
    def: &HashMap<Slot, usize>,
    uses: &HashMap<Slot, usize>,
    terms: &[Slot],
    constants: &[f64],
) -> Option<Factoring> {
    let sign = |s: &Slot| is_sign(s, constants);
    let products: Vec<(Slot, &Vec<Slot>, bool)> = terms
        .iter()
        .filter(|t| matches!(t, Slot::Temp(_)))
        .filter(|t| terms.iter().filter(|u| u == t).count() == 1)
        .filter_map(|t| match out[*def.get(t)?].as_ref()? {
            Instruction::Mul(_, f, _) if f.len() >= 2 => Some((*t, f, uses.get(t) == Some(&1))),
            _ => None,
        })
        .collect();
    for (n, &(tj, fj, only_j)) in products.iter().enumerate() {
        for &(tk, fk, only_k) in &products[n + 1..] {
            if !(only_j || only_k) {
                continue;
            }
            for (i, &x) in fj.iter().enumerate() {
                if fj[..i].contains(&x) {
                    continue;
                }
                let Some(at) = fk.iter().position(|s| *s == x) else {
                    continue;
                };
                let mut rj = fj.clone();
                rj.remove(i);
                let mut rk = fk.clone();
                rk.remove(at);
                if rj.iter().all(sign) || rk.iter().all(sign) {
                    continue;
                }
                let constant = |r: &[Slot]| r.iter().all(|s| matches!(s, Slot::Const(_)));
                if only_j && only_k || constant(&rj) && constant(&rk) {
                    return Some(Factoring {
                        terms: [tj, tk],
                        dropped: [only_j, only_k],
                        x,
                        rest: [rj, rk],
                    });
                }
            }
        }
    }
    None
}
