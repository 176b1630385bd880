//! The passes over the optimizer's instruction list (value numbering, constant
//! folding, flattening, common factors, shared pairs): each on a small list
//! whose best form is known by hand, and all of them together on random lists,
//! evaluated before and after; and the placing of the emitted statements' text
//! into the formatted module. These touch no Symbolica state.

use maarco_generator::backend::lines::Lines;
use maarco_generator::backend::passes::improve;
use symbolica::evaluate::{Instruction, Slot};

#[test]
fn a_common_factor_leaves_a_sum() {
    let (p0, p1, p2) = (Slot::Param(0), Slot::Param(1), Slot::Param(2));
    let mut constants = vec![];
    let list = vec![
        mul(Slot::Temp(0), &[p0, p1]),
        mul(Slot::Temp(1), &[p2, p0]),
        Instruction::Add(Slot::Out(0), vec![Slot::Temp(0), Slot::Temp(1)], 2),
    ];
    let out = improve(list, &mut constants);
    // p0 p1 + p2 p0 = p0 (p1 + p2): two operations, not three.
    assert_eq!(listing(&out), ["t0 = p1+p2", "t0 = p0*t0", "o0 = t0"]);
}

#[test]
fn a_product_reads_a_part_already_computed() {
    let (p0, p1, p2) = (Slot::Param(0), Slot::Param(1), Slot::Param(2));
    let mut constants = vec![0.5, -0.5];
    let list = vec![
        mul(Slot::Temp(0), &[p0, Slot::Const(0)]),
        // p1 * (-0.5 p0) * p2 = -(t0) * p1 * p2: the sign goes to a -1 (`c2`).
        mul(Slot::Out(0), &[p1, p0, Slot::Const(1), p2]),
        mul(Slot::Out(1), &[Slot::Out(0), Slot::Temp(0)]),
    ];
    let out = improve(list, &mut constants);
    assert_eq!(
        listing(&out),
        ["t0 = p0*c0", "o0 = t0*p1*p2*c2", "o1 = t0*o0"]
    );
}

fn mul(o: Slot, a: &[Slot]) -> Instruction {
    Instruction::Mul(o, a.to_vec(), a.len())
}

/// The instructions as Symbolica prints them.
fn listing(list: &[Instruction]) -> Vec<String> {
    list.iter().map(|i| i.to_string()).collect()
}

#[test]
fn a_negated_recomputation_becomes_a_negated_copy() {
    let (p0, p1, t0) = (Slot::Param(0), Slot::Param(1), Slot::Temp(0));
    let mut constants = vec![0.5, -0.5];
    let list = vec![
        mul(t0, &[p0, p1]),
        mul(Slot::Out(0), &[Slot::Const(0), t0]),
        // -0.5 t0 = -o0: a copy with the sign flipped (`c2` is the -1 appended).
        mul(Slot::Out(1), &[t0, Slot::Const(1)]),
        // The product commutes.
        mul(Slot::Out(2), &[p1, p0]),
    ];
    let out = improve(list, &mut constants);
    assert_eq!(constants, vec![0.5, -0.5, -1.0]);
    assert_eq!(
        listing(&out),
        ["t0 = p0*p1", "o0 = c0*t0", "o1 = o0*c2", "o2 = t0"]
    );
}

#[test]
fn an_overwritten_value_is_kept_in_a_slot_of_its_own() {
    let (p0, p1, t0) = (Slot::Param(0), Slot::Param(1), Slot::Temp(0));
    let mut constants = vec![];
    let list = vec![
        mul(t0, &[p0, p1]),
        // Symbolica's register reuse overwrites `p0 p1`, then computes it again.
        Instruction::Add(t0, vec![t0, p0], 2),
        mul(Slot::Out(0), &[p0, p1]),
        // `p0 + o0` is what the second `t0` holds.
        Instruction::Add(Slot::Out(1), vec![p0, Slot::Out(0)], 2),
    ];
    let out = improve(list, &mut constants);
    assert_eq!(
        listing(&out),
        ["t0 = p0*p1", "t1 = t0+p0", "o0 = t0", "o1 = t1"]
    );
}

#[test]
fn constants_are_combined_at_generation_time() {
    let p0 = Slot::Param(0);
    let mut constants = vec![1.0 / 12.0, 0.25];
    let list = vec![
        Instruction::Add(Slot::Temp(0), vec![Slot::Const(0), Slot::Const(1)], 2),
        mul(Slot::Out(0), &[Slot::Temp(0), p0]),
    ];
    let out = improve(list, &mut constants);
    // 1/12 + 1/4 = 1/3, appended as c2: one operation, not two.
    assert_eq!(constants[2], 1.0 / 12.0 + 0.25);
    assert_eq!(listing(&out), ["o0 = c2*p0"]);
}

#[test]
fn like_terms_combine_although_one_is_read_elsewhere() {
    let (p0, p1) = (Slot::Param(0), Slot::Param(1));
    let mut constants = vec![1.0 / 12.0, 0.25];
    let list = vec![
        mul(Slot::Temp(0), &[Slot::Const(0), p0]),
        mul(Slot::Temp(1), &[Slot::Const(1), p0]),
        // p0/12 + p0/4 = p0/3; p0/12 is also read by o1.
        Instruction::Add(Slot::Out(0), vec![Slot::Temp(0), Slot::Temp(1)], 2),
        mul(Slot::Out(1), &[Slot::Temp(0), p1]),
    ];
    let out = improve(list, &mut constants);
    assert_eq!(constants[2], 1.0 / 12.0 + 0.25);
    // Three operations, not four.
    assert_eq!(
        listing(&out),
        ["t0 = c0*p0", "t1 = p0*c2", "o0 = t1", "o1 = t0*p1"]
    );
}

#[test]
fn a_pair_two_products_share_is_computed_once() {
    let (p0, p1, p2, p3) = (
        Slot::Param(0),
        Slot::Param(1),
        Slot::Param(2),
        Slot::Param(3),
    );
    let mut constants = vec![];
    let list = vec![
        mul(Slot::Out(0), &[p0, p1, p2]),
        mul(Slot::Out(1), &[p1, p2, p3]),
    ];
    let out = improve(list, &mut constants);
    // Three operations, not four.
    assert_eq!(listing(&out), ["t0 = p1*p2", "o0 = t0*p0", "o1 = t0*p3"]);
}

#[test]
fn a_factor_common_to_longer_products_leaves_a_sum() {
    let (p0, p1, p2, p3) = (
        Slot::Param(0),
        Slot::Param(1),
        Slot::Param(2),
        Slot::Param(3),
    );
    let mut constants = vec![];
    let list = vec![
        mul(Slot::Temp(0), &[p0, p1, p2]),
        mul(Slot::Temp(1), &[p3, p0]),
        Instruction::Add(Slot::Out(0), vec![Slot::Temp(0), Slot::Temp(1)], 2),
    ];
    let out = improve(list, &mut constants);
    // p0 p1 p2 + p3 p0 = p0 (p1 p2 + p3): three operations, not four.
    assert_eq!(
        listing(&out),
        ["t0 = p1*p2", "t0 = t0+p3", "t0 = p0*t0", "o0 = t0"]
    );
}

/// A generator of pseudo-random numbers (xorshift), so the lists are the same
/// on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A straight-line list as Symbolica writes one: sums and products of
/// parameters, constants and temporaries, which are reused (overwritten),
/// and outputs that later instructions may read.
fn random_list(rng: &mut Rng, constants: &[f64]) -> Vec<Instruction> {
    let mut written: Vec<Slot> = Vec::new();
    let mut list = Vec::new();
    let outputs = 1 + rng.below(4);
    let length = 4 + rng.below(30);
    for i in 0..length {
        let operand = |rng: &mut Rng, written: &[Slot]| match rng.below(6) {
            0 => Slot::Const(rng.below(constants.len())),
            1 | 2 => Slot::Param(rng.below(5)),
            _ if !written.is_empty() => written[rng.below(written.len())],
            _ => Slot::Param(rng.below(5)),
        };
        let n = 2 + rng.below(4);
        let a: Vec<Slot> = (0..n).map(|_| operand(rng, &written)).collect();
        let left = length - i;
        let o = if left <= outputs {
            Slot::Out(outputs - left)
        } else {
            Slot::Temp(rng.below(6))
        };
        list.push(match rng.below(7) {
            0 => Instruction::Pow(o, a[0], 2, false),
            1..=3 => Instruction::Add(o, a, n),
            _ => Instruction::Mul(o, a, n),
        });
        if !written.contains(&o) {
            written.push(o);
        }
    }
    list
}

/// The outputs of `list` at `params`.
fn evaluate(list: &[Instruction], constants: &[f64], params: &[f64]) -> Vec<f64> {
    let mut slots: std::collections::HashMap<Slot, f64> = std::collections::HashMap::new();
    let value = |s: &Slot, slots: &std::collections::HashMap<Slot, f64>| match s {
        Slot::Param(i) => params[*i],
        Slot::Const(i) => constants[*i],
        other => slots[other],
    };
    let mut outputs = 0;
    for ins in list {
        let (o, v) = match ins {
            Instruction::Add(o, a, _) => (o, a.iter().map(|s| value(s, &slots)).sum()),
            Instruction::Mul(o, a, _) => (o, a.iter().map(|s| value(s, &slots)).product()),
            Instruction::Pow(o, b, e, _) => (o, value(b, &slots).powi(*e as i32)),
            Instruction::Assign(o, s) => (o, value(s, &slots)),
            other => panic!("not in these lists: {other}"),
        };
        if let Slot::Out(k) = o {
            outputs = outputs.max(k + 1);
        }
        slots.insert(*o, v);
    }
    (0..outputs).map(|k| slots[&Slot::Out(k)]).collect()
}

#[test]
fn the_passes_keep_the_values_of_random_lists() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for case in 0..2000 {
        let constants = vec![0.5, -1.0, 2.0, 0.25, -0.5, 1.0 / 12.0];
        let list = random_list(&mut rng, &constants);
        let mut after_constants = constants.clone();
        let after = improve(list.clone(), &mut after_constants);
        for _ in 0..3 {
            let params: Vec<f64> = (0..5)
                .map(|_| (0.5 + rng.unit()) * if rng.below(2) == 0 { 1.0 } else { -1.0 })
                .collect();
            let want = evaluate(&list, &constants, &params);
            let got = evaluate(&after, &after_constants, &params);
            assert_eq!(want.len(), got.len(), "case {case}: outputs");
            for (k, (w, g)) in want.iter().zip(&got).enumerate() {
                // Reassociation rounds differently; the scale is the terms' size.
                let scale = 1.0 + w.abs().max(g.abs());
                assert!(
                    (w - g).abs() <= 1e-9 * scale,
                    "case {case}, output {k}: {w} before, {g} after\n{:?}\n{:?}",
                    listing(&list),
                    listing(&after)
                );
            }
        }
    }
}

/// The statements a placeholder holds take its place, at its indentation.
#[test]
fn placeholders_become_their_statements() {
    let mut lines = Lines::default();
    let a = lines.hold(vec!["let t0 = a * b;".into(), "let o0 = t0 + c;".into()]);
    let file = quote::quote!(fn f(a: f64, b: f64, c: f64) -> f64 { #a o0 });
    let formatted = prettyplease::unparse(&syn::parse2(file).unwrap());
    let placed = lines.place(&formatted).unwrap();
    assert_eq!(
        placed,
        "fn f(a: f64, b: f64, c: f64) -> f64 {\n    let t0 = a * b;\n    let o0 = t0 + c;\n    o0\n}\n"
    );
}

/// A statement too long for its line is broken exactly as prettyplease breaks it
/// in place, at every indentation the modules use.
#[test]
fn a_long_statement_is_broken_as_prettyplease_breaks_it() {
    let terms: Vec<String> = (100..130).map(|i| format!("t{i}")).collect();
    let stmt = format!("t1 = {};", terms.join(" + "));
    for depth in 0..4 {
        let (open, close) = ("{ ".repeat(depth), " }".repeat(depth));
        let whole: syn::File =
            syn::parse_str(&format!("fn f() {{ {open}{stmt}{close} }}")).unwrap();
        let expected = prettyplease::unparse(&whole);
        let mut lines = Lines::default();
        let p = lines.hold(vec![stmt.clone()]);
        let text = format!("fn f() {{ {open}{p}{close} }}");
        let formatted = prettyplease::unparse(&syn::parse_str(&text).unwrap());
        assert_eq!(lines.place(&formatted).unwrap(), expected);
        assert!(expected.lines().count() > 2 * depth + 3, "{expected}");
    }
}

/// A placeholder without its statements is an error, not a line left behind.
#[test]
fn an_unknown_placeholder_is_an_error() {
    let lines = Lines::default();
    let err = lines
        .place("fn f() {\n    __maarco_lines!(3);\n}\n")
        .unwrap_err();
    assert!(err.to_string().contains("placeholder"), "{err}");
}
