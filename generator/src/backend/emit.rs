//! Rust emission: the optimizer's instruction lists become straight-line `f64`
//! code: the bindings of a body's symbols with `quote` (checked by `syn` and
//! formatted by `prettyplease` with the module), its assignments as text, put in
//! place after the formatting ([`Lines`]).

use crate::algebra::expr::name_of;
use crate::backend::lines::Lines;
use crate::backend::optimize::{Compiled, OpCount};
use crate::backend::passes::slots::{is_scale, is_sign, reads};
use crate::error::{Error, Result};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use std::collections::{HashMap, HashSet};
use symbolica::coefficient::CoefficientView;
use symbolica::evaluate::{Instruction, Slot};
use symbolica::prelude::*;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// An `f64` literal token, parenthesized when negative.
pub fn lit(v: f64) -> TokenStream {
    let l = Literal::f64_unsuffixed(v.abs());
    if v.is_sign_negative() {
        quote!((-#l))
    } else {
        quote!(#l)
    }
}

/// [`lit`] as text, as prettyplease prints it.
fn lit_text(v: f64) -> String {
    let l = Literal::f64_unsuffixed(v.abs()).to_string();
    if v.is_sign_negative() {
        format!("(-{l})")
    } else {
        l
    }
}

/// Where each base symbol of a function comes from.
#[derive(Clone)]
pub struct Sources {
    /// Symbol name to the Rust expression that reads it.
    pub map: HashMap<String, TokenStream>,
    /// Sine/cosine symbol name to (angle source, is_sin).
    pub trig: HashMap<String, (String, bool)>,
    /// Derived angle name to `(previous, step)`: it is bound as
    /// `previous + step`, one addition, once `previous` is.
    pub sums: HashMap<String, (String, String)>,
}

/// The tokens of the angle `angle`, binding it first (and the derived angles
/// it is summed from) when it is a derived angle; counts the additions.
fn angle_tokens(
    angle: &str,
    src: &Sources,
    bound: &mut Vec<String>,
    stmts: &mut TokenStream,
    n: &mut OpCount,
) -> Result<TokenStream> {
    let Some((prev, step)) = src.sums.get(angle) else {
        return src
            .map
            .get(angle)
            .cloned()
            .ok_or_else(|| Error::emit(format!("no source for angle `{angle}`")));
    };
    let id = ident(angle);
    if !bound.iter().any(|b| b == angle) {
        let p = angle_tokens(prev, src, bound, stmts, n)?;
        let s = angle_tokens(step, src, bound, stmts, n)?;
        n.add += 1;
        stmts.extend(quote!(let #id = #p + #s;));
        bound.push(angle.to_string());
    }
    Ok(quote!(#id))
}

/// The text that reads slot `s`.
fn slot_text(s: &Slot, c: &Compiled) -> String {
    match s {
        Slot::Param(i) => name_of(c.params[*i]),
        Slot::Const(i) => lit_text(c.constants[*i]),
        Slot::Temp(i) => format!("t{i}"),
        Slot::Out(i) => format!("o{i}"),
    }
}

/// The name a statement assigns slot `s` to.
fn lhs(s: &Slot) -> Result<String> {
    match s {
        Slot::Temp(i) => Ok(format!("t{i}")),
        Slot::Out(i) => Ok(format!("o{i}")),
        other => Err(Error::emit(format!("cannot assign to {other}"))),
    }
}

/// The statements of a compiled body, binding its base symbols first; its
/// assignments are held in `lines` (the tokens stand for them).
pub fn body(c: &Compiled, src: &Sources, lines: &mut Lines) -> Result<(TokenStream, OpCount)> {
    let mut stmts = TokenStream::new();
    let mut n = OpCount::default();
    let mut trig_done: Vec<String> = Vec::new();
    let mut bound: Vec<String> = Vec::new();
    for p in &c.params {
        let n_ = name_of(*p);
        let id = ident(&n_);
        if let Some((angle, _)) = src.trig.get(&n_) {
            if trig_done.contains(angle) {
                continue;
            }
            trig_done.push(angle.clone());
            let a = angle_tokens(angle, src, &mut bound, &mut stmts, &mut n)?;
            let s = ident(&format!("s_{angle}"));
            let co = ident(&format!("c_{angle}"));
            let both = c.params.iter().any(|q| name_of(*q) == format!("s_{angle}"))
                && c.params.iter().any(|q| name_of(*q) == format!("c_{angle}"));
            if both {
                n.trig += 2;
                stmts.extend(quote!(let (#s, #co) = sin_cos(#a);));
            } else if n_.starts_with("s_") {
                n.trig += 1;
                stmts.extend(quote!(let #s = sin_cos(#a).0;));
            } else {
                n.trig += 1;
                stmts.extend(quote!(let #co = sin_cos(#a).1;));
            }
            continue;
        }
        let e = src
            .map
            .get(&n_)
            .ok_or_else(|| Error::emit(format!("no source for symbol `{n_}`")))?;
        stmts.extend(quote!(let #id = #e;));
    }
    let plain = instructions(c, &HashSet::new())?;
    // An output left negated costs a negation; a product with a constant
    // factor can hold either sign for free, so flipping one such product
    // under each negated output (directly, or one term of a sum of negated
    // terms) removes it. Kept only if the whole program is shorter.
    let flips = flips(c, &plain);
    let pass = if flips.is_empty() {
        plain
    } else {
        let flipped = instructions(c, &flips)?;
        if flipped.ops.total() < plain.ops.total() {
            flipped
        } else {
            plain
        }
    };
    let total = n.plus(&pass.ops);
    let assignments = pass.assignments;
    let mut text = Vec::new();
    if assignments.len() <= MAX_LETS {
        for (id, st) in assignments {
            text.push(format!("let {id} = {st};"));
        }
    } else {
        // Each `let` opens a scope, and rustc's debug info nests them: tens of
        // thousands crash it (SIGSEGV). Declared once, assigned after.
        let mut seen = std::collections::HashSet::new();
        for (id, _) in &assignments {
            if seen.insert(id.clone()) {
                text.push(format!("let mut {id}: f64;"));
            }
        }
        for (id, st) in assignments {
            text.push(format!("{id} = {st};"));
        }
    }
    if !text.is_empty() {
        stmts.extend(lines.hold(text));
    }
    Ok((stmts, total))
}

/// One emission of an instruction list.
struct Pass {
    /// The statements, in order: the name assigned and the expression's text.
    assignments: Vec<(String, String)>,
    /// Their operations (without the parameters' sines and cosines).
    ops: OpCount,
    /// Per instruction, the instruction whose value each operand read (as
    /// [`reads`] lists them; `None`: a parameter or constant).
    sources: Vec<Vec<Option<usize>>>,
    /// The instructions whose values the outputs left negated hold.
    negated: Vec<usize>,
}

/// Products to emit with their constant carrying the sign, one under each
/// negated output of `pass`: the output's own product, a product among the
/// factors of its product (the sign passes through), or one among the terms
/// of its sum (whose terms are then no longer all negated).
fn flips(c: &Compiled, pass: &Pass) -> HashSet<usize> {
    /// How many products and sums down a flip is looked for.
    const DEPTH: usize = 4;
    fn find(c: &Compiled, pass: &Pass, i: usize, depth: usize) -> Option<usize> {
        let under = |i: usize| {
            pass.sources[i]
                .iter()
                .flatten()
                .find_map(|&j| find(c, pass, j, depth - 1))
        };
        match &c.instructions[i] {
            Instruction::Mul(_, a, _) if a.iter().any(|s| is_scale(s, &c.constants)) => Some(i),
            Instruction::Mul(..) | Instruction::Add(..) if depth > 0 => under(i),
            _ => None,
        }
    }
    pass.negated
        .iter()
        .filter_map(|&i| find(c, pass, i, DEPTH))
        .collect()
}

/// Sign propagation: a binding may hold the negation of its true value, so a
/// negation is never an instruction of its own: it turns `+` into `-` where the
/// value is summed and flips the sign of products. Only an output left negated
/// at the end costs a negation.
struct Signs<'c> {
    c: &'c Compiled,
    /// Per written slot: true when its binding holds the negated value.
    negated: HashMap<Slot, bool>,
}

impl Signs<'_> {
    /// The text that reads `s` and whether it holds its negation.
    fn operand(&self, s: &Slot) -> (String, bool) {
        let c = self.c;
        match s {
            Slot::Const(i) => (lit_text(c.constants[*i].abs()), c.constants[*i] < 0.0),
            Slot::Param(_) => (slot_text(s, c), false),
            _ => (
                slot_text(s, c),
                self.negated.get(s).copied().unwrap_or(false),
            ),
        }
    }

    /// A sum, positive terms first so that no term needs a unary minus; negated
    /// when every term is.
    fn sum(&self, a: &[Slot], n: &mut OpCount) -> (String, bool) {
        let ops: Vec<(String, bool)> = a.iter().map(|s| self.operand(s)).collect();
        n.add += ops.len().saturating_sub(1);
        let all_neg = ops.iter().all(|(_, f)| *f);
        let mut e = String::new();
        for (t, f) in ops
            .iter()
            .filter(|(_, f)| !*f || all_neg)
            .chain(ops.iter().filter(|(_, f)| *f && !all_neg))
        {
            if !e.is_empty() {
                e.push_str(if *f && !all_neg { " - " } else { " + " });
            }
            e.push_str(t);
        }
        (e, all_neg)
    }

    /// A product; with `flip`, a constant factor carries the sign, so that the
    /// binding holds the true value.
    fn product(&self, a: &[Slot], flip: bool, n: &mut OpCount) -> (String, bool) {
        let c = self.c;
        let mut parity = false;
        let mut f: Vec<String> = Vec::new();
        for s in a {
            if is_sign(s, &c.constants) {
                parity ^= matches!(s, Slot::Const(i) if c.constants[*i] < 0.0);
                continue;
            }
            let (t, fl) = self.operand(s);
            parity ^= fl;
            f.push(t);
        }
        n.mul += f.len().saturating_sub(1);
        let constant = a.iter().find(|s| is_scale(s, &c.constants));
        if let (true, true, Some(Slot::Const(i))) = (parity, flip, constant) {
            let k = lit_text(c.constants[*i].abs());
            if let Some(at) = f.iter().position(|t| *t == k) {
                f[at] = format!("(-{k})");
                parity = false;
            }
        }
        let prod = if f.is_empty() {
            "1.0".to_string()
        } else {
            f.join(" * ")
        };
        (prod, parity)
    }

    /// `b^e` for an integer `e`, as a product (a quotient for `e < 0`).
    fn power(&self, b: &Slot, e: i64, n: &mut OpCount) -> (String, bool) {
        let (b, fl) = self.operand(b);
        let k = e.unsigned_abs() as usize;
        let prod = vec![b; k.max(1)].join(" * ");
        n.mul += k.saturating_sub(1);
        let odd = fl && k % 2 == 1;
        if e < 0 {
            n.div += 1;
            (format!("1.0 / ({prod})"), odd)
        } else if e == 0 {
            ("1.0".to_string(), false)
        } else {
            (prod, odd)
        }
    }

    /// `b^(k/2)` for odd `k`: `sqrt(b)` times an integer power of `b`.
    fn half_power(&self, b: &Slot, e: &Slot, n: &mut OpCount) -> Result<(String, bool)> {
        let k = half_integer_power(e, self.c)?;
        let b = self.true_value(b, n);
        n.sqrt += 1;
        let whole = (k - 1) / 2;
        let f = vec![b.clone(); whole.unsigned_abs() as usize];
        let e = if whole > 0 {
            n.mul += f.len();
            format!("sqrt({b}) * {}", f.join(" * "))
        } else if whole < 0 {
            n.div += 1;
            n.mul += f.len() - 1;
            format!("sqrt({b}) / ({})", f.join(" * "))
        } else {
            format!("sqrt({b})")
        };
        Ok((e, false))
    }

    /// The operand `s` with its true sign (a negation where its binding holds
    /// the negated value).
    fn true_value(&self, s: &Slot, n: &mut OpCount) -> String {
        let (b, fl) = self.operand(s);
        if fl {
            n.mul += 1;
            format!("(-{b})")
        } else {
            b
        }
    }
}

/// The statements of `c`'s instructions, with sign propagation ([`Signs`]); the
/// products in `flip` hold their true sign.
fn instructions(c: &Compiled, flip: &HashSet<usize>) -> Result<Pass> {
    let mut signs = Signs {
        c,
        negated: HashMap::new(),
    };
    let mut total = OpCount::default();
    let mut producer: HashMap<Slot, usize> = HashMap::new();
    let mut sources: Vec<Vec<Option<usize>>> = Vec::new();
    let mut assignments: Vec<(String, String)> = Vec::new();
    for (index, ins) in c.instructions.iter().enumerate() {
        let mut n = OpCount::default();
        sources.push(
            reads(ins)
                .iter()
                .map(|s| producer.get(s).copied())
                .collect(),
        );
        let (o, (st, negated)) = match ins {
            Instruction::Add(o, a, _) => (o, signs.sum(a, &mut n)),
            Instruction::Mul(o, a, _) => (o, signs.product(a, flip.contains(&index), &mut n)),
            Instruction::Pow(o, b, e, _) => (o, signs.power(b, *e, &mut n)),
            Instruction::Powf(o, b, e, _) => (o, signs.half_power(b, e, &mut n)?),
            Instruction::Fun(o, f, _) => {
                let name = f.0.get_stripped_name().to_string();
                if !(name.contains("sqrt") && f.2.len() == 1) {
                    return Err(Error::emit(format!("unsupported function `{name}`")));
                }
                let b = signs.true_value(&f.2[0], &mut n);
                n.sqrt += 1;
                (o, (format!("sqrt({b})"), false))
            }
            Instruction::Assign(o, v) => (o, signs.operand(v)),
            other => return Err(Error::emit(format!("unsupported instruction `{other}`"))),
        };
        let id = lhs(o)?;
        signs.negated.insert(*o, negated);
        producer.insert(*o, index);
        total = total.plus(&n);
        // A copy of a slot to itself (the optimizer's register reuse) is no statement.
        if id != st {
            assignments.push((id, st));
        }
    }
    let mut negated = Vec::new();
    for k in 0..c.outputs {
        let o = Slot::Out(k);
        if signs.negated.get(&o).copied().unwrap_or(false) {
            let id = lhs(&o)?;
            total.mul += 1;
            assignments.push((id.clone(), format!("-{id}")));
            negated.extend(producer.get(&o).copied());
        }
    }
    Ok(Pass {
        assignments,
        ops: total,
        sources,
        negated,
    })
}

/// The most `let` statements a body is written with; a longer one declares its
/// temporaries once and assigns them.
const MAX_LETS: usize = 4000;

/// The exponent of a real power as `k` in `k/2` (odd `k`): the only real powers
/// the models produce are square roots of squared speeds.
pub fn half_integer_power(e: &Slot, c: &Compiled) -> Result<i64> {
    let v = match e {
        Slot::Const(i) => c.constants[*i],
        _ => return Err(Error::emit("a real power with a variable exponent")),
    };
    let k = (2.0 * v).round();
    if (2.0 * v - k).abs() > 0.0 || (k as i64) % 2 == 0 {
        return Err(Error::emit(format!(
            "unsupported real power {v} (only half-integer powers)"
        )));
    }
    Ok(k as i64)
}

/// `a * b * ...` (quote has no `*` separator for repetitions).
pub fn product(f: &[TokenStream]) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, t) in f.iter().enumerate() {
        if i > 0 {
            out.extend(quote!(*));
        }
        out.extend(t.clone());
    }
    out
}

/// The outputs `o0..o{n-1}` as tokens.
pub fn outputs(n: usize) -> Vec<TokenStream> {
    (0..n)
        .map(|i| {
            let id = ident(&format!("o{i}"));
            quote!(#id)
        })
        .collect()
}

/// Evaluate a symbol-free expression (defaults) to `f64`.
pub fn numeric(e: &Atom) -> Option<f64> {
    let consts: std::collections::HashMap<Atom, f64> = std::collections::HashMap::new();
    e.evaluate(&consts).ok()
}

/// A small recursive printer for parameter-default formulas.
pub fn formula(e: &Atom, names: &dyn Fn(&str) -> TokenStream) -> Result<TokenStream> {
    Ok(match e.as_view() {
        AtomView::Num(n) => match n.get_coeff_view() {
            CoefficientView::Natural(a, b, 0, _) => lit(a as f64 / b as f64),
            _ => return Err(Error::emit(format!("unsupported number {e}"))),
        },
        AtomView::Var(v) => {
            if v.get_symbol() == Symbol::PI {
                quote!(core::f64::consts::PI)
            } else {
                names(&name_of(v.get_symbol()))
            }
        }
        AtomView::Add(a) => {
            let t: Result<Vec<_>> = a.iter().map(|x| formula(&x.to_owned(), names)).collect();
            let t = t?;
            quote!((#(#t)+*))
        }
        AtomView::Mul(m) => {
            let t: Result<Vec<_>> = m.iter().map(|x| formula(&x.to_owned(), names)).collect();
            let t = t?;
            {
                let pr = product(&t);
                quote!((#pr))
            }
        }
        AtomView::Pow(p) => {
            let (b, x) = p.get_base_exp();
            let b = formula(&b.to_owned(), names)?;
            match x {
                AtomView::Num(n) => match n.get_coeff_view() {
                    CoefficientView::Natural(k, 1, 0, _) if k > 0 => {
                        let f: Vec<TokenStream> = (0..k).map(|_| b.clone()).collect();
                        {
                            let pr = product(&f);
                            quote!((#pr))
                        }
                    }
                    CoefficientView::Natural(k, 1, 0, _) if k < 0 => {
                        let f: Vec<TokenStream> = (0..-k).map(|_| b.clone()).collect();
                        {
                            let pr = product(&f);
                            quote!((1.0 / (#pr)))
                        }
                    }
                    CoefficientView::Natural(1, 2, 0, _) => quote!(sqrt(#b)),
                    _ => return Err(Error::emit(format!("unsupported power {e}"))),
                },
                _ => return Err(Error::emit(format!("unsupported power {e}"))),
            }
        }
        AtomView::Fun(_) => return Err(Error::emit(format!("unsupported function in {e}"))),
    })
}

/// Format a token stream as a Rust file, validated by `syn`.
pub fn format_file(tokens: TokenStream) -> Result<String> {
    format_text(&tokens.to_string())
}

/// [`format_file`] from the tokens' text.
pub fn format_text(text: &str) -> Result<String> {
    let file: syn::File = syn::parse_str(text).map_err(|e| {
        let at = e.span().start();
        let line = text.lines().nth(at.line.saturating_sub(1)).unwrap_or("");
        let from = at.column.saturating_sub(80);
        let snippet: String = line.chars().skip(from).take(160).collect();
        Error::emit(format!("emitted code does not parse: {e} near `{snippet}`"))
    })?;
    Ok(prettyplease::unparse(&file))
}
