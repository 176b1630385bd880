#!/usr/bin/env python3
"""SymPy's operation count for the N-link pendulum, for BENCHMARKS.md's table against SymPy.

Derives the model of `generator/src/models/pendulum.rs` with
`sympy.physics.mechanics.KanesMethod`: uniform rods, link k turned by the
relative hinge angle q_k about z from link k-1, centre of mass at l_k/2 below
the hinge, I_k = m_k l_k^2 / 12 about the centre, gravity -g j_N, u_k = q_k'
and g, l_k, m_k symbolic. It takes the dynamic mass matrix and forcing
(`kane.mass_matrix`, `kane.forcing`: the `M u' = f` of the speeds, which is
what the generator's `mass_matrix` and `forcing` compute; not the `_full`
ones with the kinematic rows), applies `sympy.cse` to the upper triangle of M
and f together, and counts operations as `generator/src/cost.rs::OpCount`
does (see `count` below). With `--check` it first evaluates SymPy's M and f
against the generator's derivation of the double pendulum (the equation
snapshots in `generator/tests/snapshots/`) at one state.

Run by hand (never by the tests; N = 12 takes about a minute):

    pip install sympy
    python3 scripts/sympy_pendulum_ops.py --check 2 4 8 12
"""

import argparse
import pathlib
import re
import sys
import time

import sympy as sp
from sympy.physics import mechanics as me


def pendulum(n):
    """(M, f, q, u, params) of the n-link pendulum from KanesMethod."""
    q = me.dynamicsymbols(f"q1:{n + 1}")
    u = me.dynamicsymbols(f"u1:{n + 1}")
    g = sp.Symbol("g")
    ls = sp.symbols(f"l1:{n + 1}")
    ms = sp.symbols(f"m1:{n + 1}")
    frame_n = me.ReferenceFrame("N")
    hinge = me.Point("hinge0")
    hinge.set_vel(frame_n, 0)
    parent = frame_n
    bodies, loads = [], []
    for k in range(n):
        link = me.ReferenceFrame(f"L{k + 1}")
        link.orient_axis(parent, parent.z, q[k])
        link.set_ang_vel(parent, u[k] * parent.z)
        cm = hinge.locatenew(f"cm{k + 1}", -ls[k] / 2 * link.y)
        cm.v2pt_theory(hinge, frame_n, link)
        izz = ms[k] * ls[k] ** 2 / 12
        bodies.append(me.RigidBody(f"rod{k + 1}", cm, link, ms[k], (me.inertia(link, 0, 0, izz), cm)))
        loads.append((cm, -ms[k] * g * frame_n.y))
        nxt = cm.locatenew(f"hinge{k + 1}", -ls[k] / 2 * link.y)
        nxt.v2pt_theory(cm, frame_n, link)
        hinge, parent = nxt, link
    kd = [qk.diff(me.dynamicsymbols._t) - uk for qk, uk in zip(q, u)]
    kane = me.KanesMethod(frame_n, q_ind=q, u_ind=u, kd_eqs=kd)
    kane.kanes_equations(bodies, loads)
    return kane.mass_matrix, kane.forcing, q, u, (g, ls, ms)


def plain(exprs, q, u):
    """Dynamic symbols replaced by plain symbols q1.., u1.. (what the C code reads)."""
    sub = {x: sp.Symbol(x.name) for x in list(q) + list(u)}
    return [e.subs(sub) for e in exprs]


class Count:
    """Operations as `OpCount` counts them on the generated code.

    - an `Add` of k terms: k - 1 additions/subtractions; a term with a negative
      coefficient is a subtraction (`a + (-1)*b` is `a - b`, one operation);
    - a `Mul` of k factors: k - 1 operations; a coefficient of +1 or -1 is not
      a factor (a sign), any other number is one (`l1/2` is one multiplication);
      a factor `b**-1` makes one of them a division (`a*b/c`: 1 mul + 1 div);
    - `x**k`, integer k >= 2: k - 1 multiplications (x**2 one, x**3 two);
      `x**-k`: a division and k - 1 multiplications (alone: `1/x^k`);
      `x**(k/2)`: one sqrt plus the integer part's multiplications;
    - `sin`, `cos`, `sqrt`: one call each;
    - negations are free where a sign can be carried (into a subtraction, a
      product's sign, an even power), as the generator's emitter carries them;
      only an output that ends up negated costs one multiplication (so does a
      negated argument of sqrt/sin/cos: none occur here).
    A cse replacement is counted once; its uses are free (a variable).
    """

    def __init__(self):
        self.add = self.mul = self.div = self.sqrt = self.trig = 0

    def total(self):
        return self.add + self.mul + self.div + self.sqrt + self.trig

    def expr(self, e, neg_syms):
        """Count `e`; return True when the value computed is the negation of `e`."""
        if e.is_Symbol:
            return neg_syms.get(e, False)
        if e.is_Number:
            return False
        if e.is_Add:
            flags = [self.expr(t, neg_syms) for t in e.args]
            self.add += len(e.args) - 1
            return all(flags)
        if e.is_Mul:
            coeff, factors = e.as_coeff_mul()
            neg = coeff < 0
            k = len(factors) + (0 if abs(coeff) == 1 else 1)
            divs = 0
            for f in factors:
                if f.is_Pow and f.exp.is_Integer and f.exp < 0:
                    divs += 1
                    neg ^= self.power(f.base, -int(f.exp), neg_syms, in_product=True)
                else:
                    neg ^= self.expr(f, neg_syms)
            if k == 1 and divs == 1:
                self.div += 1  # 1/x alone
            else:
                self.div += divs
                self.mul += k - 1 - divs
            return neg
        if e.is_Pow:
            if e.exp.is_Integer:
                k = int(e.exp)
                if k > 0:
                    return self.power(e.base, k, neg_syms, in_product=False)
                self.div += 1
                return self.power(e.base, -k, neg_syms, in_product=True)
            if e.exp.is_Rational and e.exp.q == 2:
                if self.expr(e.base, neg_syms):
                    self.mul += 1
                self.sqrt += 1
                whole = abs(int(e.exp.p)) // 2
                self.mul += whole
                if e.exp < 0:
                    self.div += 1
                return False
            raise ValueError(f"unsupported power {e}")
        if isinstance(e, (sp.sin, sp.cos)):
            if self.expr(e.args[0], neg_syms):
                self.mul += 1
            self.trig += 1
            return False
        raise ValueError(f"unsupported expression {e}")

    def power(self, base, k, neg_syms, in_product):
        """`base**k` (k >= 1) as k - 1 multiplications; the division of a
        negative power is counted by the caller."""
        neg = self.expr(base, neg_syms)
        self.mul += k - 1
        return neg and k % 2 == 1


def count(replacements, outputs):
    c = Count()
    neg_syms = {}
    for sym, e in replacements:
        neg_syms[sym] = c.expr(e, neg_syms)
    for e in outputs:
        if c.expr(e, neg_syms):
            c.mul += 1
    return c


def upper(m):
    n = m.shape[0]
    return [m[r, s] for r in range(n) for s in range(r, n)]


def snapshot_equations(root, function):
    """The named quantities (in order) and outputs of a generator snapshot."""
    text = (root / "generator/tests/snapshots" / f"equations__pendulum2_{function}.snap").read_text()
    names, outs = [], {}
    for line in text.splitlines():
        m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*|[Mf]\[[0-9\]\[]+\]) = (.+)", line.strip())
        if not m:
            continue
        lhs, rhs = m.groups()
        rhs = sp.sympify(rhs.replace("^", "**"))
        if lhs[0] in "Mf" and "[" in lhs:
            outs[lhs] = rhs
        else:
            names.append((sp.Symbol(lhs), rhs))
    return names, outs


def check_against_generator(root):
    """SymPy's double pendulum against the generator's derivation, at one state."""
    mm, ff, q, u, (g, ls, ms) = pendulum(2)
    m_sym = plain(upper(mm), q, u)
    f_sym = plain(list(ff), q, u)
    point = {
        sp.Symbol("q1"): sp.Rational(3, 10), sp.Symbol("q2"): sp.Rational(-7, 10),
        sp.Symbol("u1"): sp.Rational(11, 10), sp.Symbol("u2"): sp.Rational(-13, 20),
        g: sp.Rational(981, 100), ls[0]: sp.Rational(6, 5), ls[1]: sp.Rational(7, 10),
        ms[0]: sp.Rational(3, 2), ms[1]: sp.Rational(4, 5),
    }
    worst = 0.0
    for function, ours_keys, theirs in (
        ("mass_matrix", ["M[1][1]", "M[1][2]", "M[2][2]"], m_sym),
        ("forcing", ["f[1]", "f[2]"], f_sym),
    ):
        names, outs = snapshot_equations(root, function)
        env = dict(point)
        # s_q1, c_q1: sine and cosine of a coordinate; s_th_q1_q2: of the sum q1 + q2.
        for x in set().union(*(d.free_symbols for _, d in names), *(o.free_symbols for o in outs.values())):
            m = re.fullmatch(r"([sc])_(?:th_)?(q\d+(?:_q\d+)*)", x.name)
            if m:
                a = sum(point[sp.Symbol(q)] for q in m.group(2).split("_"))
                env[x] = sp.sin(a) if m.group(1) == "s" else sp.cos(a)
        for s, d in names:
            env[s] = sp.N(d.subs(env), 30)
        for key, t in zip(ours_keys, theirs):
            a = sp.N(outs[key].subs(env), 30)
            b = sp.N(t.subs(point), 30)
            err = abs(a - b) / max(1, abs(b))
            worst = max(worst, float(err))
            print(f"  {key:<8} generator {float(a): .15e}  sympy {float(b): .15e}  rel. diff {float(err):.1e}")
    if worst > 1e-12:
        sys.exit(f"the SymPy pendulum is not the generator's (worst relative difference {worst:.1e})")
    print(f"  same equations: worst relative difference {worst:.1e}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sizes", nargs="*", type=int, default=[2, 4, 8, 12])
    ap.add_argument("--check", action="store_true", help="first compare N = 2 with the generator's snapshot")
    args = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    if args.check:
        print("N = 2 against generator/tests/snapshots (q1=0.3, q2=-0.7, u1=1.1, u2=-0.65, g=9.81, l=1.2,0.7, m=1.5,0.8):")
        check_against_generator(root)
    print("| N | SymPy ops M+f (cse) | add/sub | mul | div | trig | ops M | ops f | derive [s] | cse [s] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in args.sizes:
        t0 = time.perf_counter()
        mm, ff, q, u, _ = pendulum(n)
        t1 = time.perf_counter()
        m_up = plain(upper(mm), q, u)
        f_l = plain(list(ff), q, u)
        reps, outs = sp.cse(m_up + f_l)
        t2 = time.perf_counter()
        c = count(reps, outs)
        alone = []
        for part in (m_up, f_l):
            r, o = sp.cse(part)
            alone.append(count(r, o).total())
        print(
            f"| {n} | {c.total()} | {c.add} | {c.mul} | {c.div} | {c.trig} | {alone[0]} | {alone[1]} "
            f"| {t1 - t0:.2f} | {t2 - t1:.2f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
