#!/usr/bin/env python3
"""PyDy's model of MAARCO underwater, to compare with PyDy's generated C (BENCHMARKS.md).

Derives the model of docs/model.md (the `maarco` variant: point drag forces) with
`sympy.physics.mechanics.KanesMethod`, independently of the generator: frames,
points, bodies and forces written from the model statement, as in the paper.
The coordinates q = (x, y, z, phi, theta, psi), speeds u1..u6, the 33 parameters
and the 22 inputs carry the names `maarco models` prints, in its order, so that
`M`, `f` (with `M u' = f`, the generator's convention) and `q'` compare entry by
entry with `maarco eval`.

Two places where the derivation leaves plain `KanesMethod`:

- Added mass. `RigidBody` takes a scalar mass; docs/model.md (51) multiplies the
  body-fixed translational mass dyadic `Mt_k` by the inertial acceleration. So each
  rigid body enters `KanesMethod` with its own mass `m_k` (and the inertia of
  section 6, which already holds the added part), and the rest, `-(Mt_k - m_k 1) . a_k`,
  is added to `F_r*` through the partial velocities of its centre of mass. `M` and `f`
  are then read off `F_r + F_r* = 0`: `M = -d(F_r + F_r*)/du'`, `f = (F_r + F_r*)|u'=0`.
- Inputs. Prescribed inputs are dynamic symbols; their derivatives are renamed
  `x_p_d`, `x_p_dd`, ... after the derivation, as the generator names them.

`M` is symmetric in value, but the added-mass entries below its diagonal are other
expressions than those above; the C gets the upper triangle mirrored, as
KanesMethod builds its own mass matrix (`--check` evaluates the derived one too).

The drag of a link or drive is docs/model.md's formula as written,
`-1/2 rho CD sin^2(sigma) S |dv_perp| dv_perp` with `sin^2 = |dv_perp|^2 / |dv|^2`:
at zero relative velocity it is 0/0 (the generator adds the smallest f64 to |dv|^2).
Every state used here moves.

Modes (none given: all three):

    python3 scripts/pydy_maarco.py --check [--maarco PATH]  # M, f, q' against `maarco eval`
    python3 scripts/pydy_maarco.py --ops                    # PyDy's C: operation counts
    python3 scripts/pydy_maarco.py --time [--reps N]        # PyDy's C: ns per M + f + q'
    python3 scripts/pydy_maarco.py --time --ours [--rounds N]  # and ours beside it

`--time --ours` also builds the C library and the two timing programs
(`cargo build --release -p maarco-c --example timing`: `bindings/c/examples/timing.rs`,
the Rust call of the core; `bindings/c/examples/timing.c`, compiled here with gcc -O2
against `target/release/libmaarco_c.a`) and runs the three interleaved, round by round
(PyDy's C -O2, our C, our Rust) at the same state, the same loop, after checking that our
C library's M, f, q' there equal PyDy's C's; it prints each way of calling's median of
the round medians, and the ratio of `maarco_workspace_eval` to the Rust call per round.

`--check` evaluates PyDy's matrices (lambdified, and through the generated C) at the
benchmarks' moving state (every speed, input and input rate nonzero, default
parameters), then lambdified at a second state with every parameter off its default,
and prints the worst relative difference to `maarco eval`; exit code 1 above 1e-9.
PATH: the `maarco` binary, default `target/release/maarco` (`cargo build --release -p
maarco-cli --bin maarco`); `--maarco ''` runs it through `cargo run`.
`--ops` and `--time` use PyDy's C (`pydy.codegen.c_code.CMatrixGenerator`: the source
`generate_ode_function(..., generator='cython')` compiles for a system given M, f and
q' separately; arguments q, u, specifieds, constants; outputs M, f, q'; one
`sympy.cse` over all three), written into a temporary directory (`--keep DIR`: there,
kept). `--ops` counts its operations (and those of M, f, q' each alone), `--time`
compiles it with a C harness (gcc -O2 and -O3, two translation units) and prints the
median, min and max ns per evaluation over the repetitions.

Needs: Python 3, SymPy 1.14, and from PyPI `pip install numpy scipy pydy`
(PyDy's code generation imports them; Cython is not needed); gcc for `--check` and
`--time`. Run by hand, never by the tests or CI: about 10 s, `--time` 15 s more.
"""

import argparse
import json
import math
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

import sympy as sp
from sympy.physics import mechanics as me

ROOT = pathlib.Path(__file__).resolve().parent.parent
t = me.dynamicsymbols._t


def Rx(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, s], [0, -s, c]])


def Ry(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def Rz(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def assert_dcm(child, parent, expected):
    """docs/model.md's X[C]Y (rows: X's unit vectors in Y) is SymPy's X.dcm(Y)."""
    diff = sp.simplify(child.dcm(parent) - expected)
    assert diff == sp.zeros(3, 3), (child, parent, diff)


# ---- Names, in the order `maarco models` prints them. ----
PARAM_NAMES = (
    ["rho", "g"]
    + [f"d{k}" for k in range(1, 7)]
    + [f"l{k}" for k in range(1, 7)]
    + ["b", "a"]
    + [f"m{k}" for k in range(1, 7)]
    + ["m_rov", "m_px", "m_py", "CD_basic", "CA0", "Cdn", "cm_x", "cm_y", "cm_z", "cI", "k_add"]
)
# docs/model.md section 12's input vector.
INPUT_NAMES = [
    "T2", "T5", "B2", "B5",
    "x_p", "x_p_d", "x_p_dd", "y_p", "y_p_d", "y_p_dd",
    "theta_A", "theta_A_d", "theta_A_dd", "theta_C", "theta_C_d", "theta_C_dd",
    "vF_x", "vF_y", "vF_z", "aF_x", "aF_y", "aF_z",
]  # fmt: skip


def derive():
    """(M, f, qdot, q, u, inputs, params, M as derived): plain SymPy matrices of
    docs/model.md, M with its upper triangle mirrored."""
    P = {n: sp.Symbol(n) for n in PARAM_NAMES}
    rho, g, b, a = P["rho"], P["g"], P["b"], P["a"]
    d = [P[f"d{k}"] for k in range(1, 7)]
    l = [P[f"l{k}"] for k in range(1, 7)]
    m = [P[f"m{k}"] for k in range(1, 7)]
    m_rov, m_px, m_py = P["m_rov"], P["m_px"], P["m_py"]

    # Inputs (section 4): dynamic symbols, the prescribed ones differentiated by SymPy.
    T2, T5, B2, B5 = me.dynamicsymbols("T2 T5 B2 B5")
    x_p, y_p, theta_A, theta_C = me.dynamicsymbols("x_p y_p theta_A theta_C")
    vF = me.dynamicsymbols("vF_x vF_y vF_z")
    aF = me.dynamicsymbols("aF_x aF_y aF_z")

    # Coordinates and speeds (section 2).
    q = me.dynamicsymbols("x y z phi theta psi")
    u = me.dynamicsymbols("u1:7")
    phi, theta, psi = q[3:]

    # ---- Frames (section 1). ----
    O = me.ReferenceFrame("O")  # k_O up
    R = me.ReferenceFrame("R")
    R.orient_body_fixed(O, (psi, theta, phi), "ZYX")  # R[C]O = Rx(phi) Ry(theta) Rz(psi) (11)
    assert_dcm(R, O, Rx(phi) * Ry(theta) * Rz(psi))
    R.set_ang_vel(O, u[3] * R.x + u[4] * R.y + u[5] * R.z)  # u4..u6: R-components of w^R
    A = me.ReferenceFrame("A")  # hinge frames A (= B) and C (= D)
    A.orient_axis(R, R.x, sp.pi / 2)
    assert_dcm(A, R, Rx(sp.pi / 2))
    C = me.ReferenceFrame("C")
    C.orient_body_fixed(R, (sp.pi, sp.pi / 2, 0), "ZXZ")  # Rz(pi) then Rx(pi/2)
    assert_dcm(C, R, Rx(sp.pi / 2) * Rz(sp.pi))
    # A-B side: L1[C]A = Rx(theta_A), L2 = L3 = L1 (identity DCMs: one frame for the three).
    L1 = me.ReferenceFrame("L1")
    L1.orient_axis(A, A.x, theta_A)
    assert_dcm(L1, A, Rx(theta_A))
    L2 = L3 = L1
    # C-D side: L4[C]C = Rx(theta_C), L5 = L6 = L4.
    L4 = me.ReferenceFrame("L4")
    L4.orient_axis(C, C.x, theta_C)
    L5 = L6 = L4
    # The model statement's check at theta_A = theta_C = pi/2.
    at_half = {theta_A: sp.pi / 2, theta_C: sp.pi / 2}
    assert sp.simplify(L1.dcm(R).subs(at_half) - sp.diag(1, -1, -1)) == sp.zeros(3, 3)
    assert sp.simplify(L4.dcm(R).subs(at_half) - sp.diag(-1, 1, -1)) == sp.zeros(3, 3)

    # ---- Points (section 3, Appendix B). ----
    Ro = me.Point("R_cm")
    Ro.set_vel(O, u[0] * R.x + u[1] * R.y + u[2] * R.z)  # u1..u3: R-components of v^R
    hinge_A = Ro.locatenew("A", -b * R.x)  # r_A/R = r_C/R = -b i_R
    hinge_A.v2pt_theory(Ro, O, R)
    hinge_D = Ro.locatenew("D", b * R.x)  # r_B/R = r_D/R = +b i_R
    hinge_D.v2pt_theory(Ro, O, R)
    cm1 = hinge_A.locatenew("cm1", -l[0] / 2 * L1.y)
    cm1.v2pt_theory(hinge_A, O, L1)  # the hinge is fixed in L1 as in R
    cm2 = cm1.locatenew("cm2", (d[0] / 2 + l[1] / 2) * L2.x - l[0] / 2 * L2.y)
    cm2.v2pt_theory(cm1, O, L2)
    cm3 = cm2.locatenew("cm3", (d[2] / 2 + l[1] / 2) * L3.x + l[2] / 2 * L3.y)
    cm3.v2pt_theory(cm2, O, L3)
    cm6 = hinge_D.locatenew("cm6", -l[5] / 2 * L6.y)
    cm6.v2pt_theory(hinge_D, O, L6)
    cm5 = cm6.locatenew("cm5", (d[5] / 2 + l[4] / 2) * L5.x - l[5] / 2 * L5.y)
    cm5.v2pt_theory(cm6, O, L5)
    cm4 = cm5.locatenew("cm4", (d[3] / 2 + l[4] / 2) * L4.x + l[3] / 2 * L4.y)
    cm4.v2pt_theory(cm5, O, L4)
    p_x = Ro.locatenew("px", x_p * R.x)  # (20)
    p_x.set_vel(R, x_p.diff(t) * R.x)
    p_x.v1pt_theory(Ro, O, R)
    p_y = Ro.locatenew("py", y_p * R.y)  # (21)
    p_y.set_vel(R, y_p.diff(t) * R.y)
    p_y.v1pt_theory(Ro, O, R)

    # ---- Bodies and mass properties (section 6). ----
    # (name, frame, centre of mass, k): links have long axis j, drives i.
    links = [("L1", L1, cm1, 0), ("L3", L3, cm3, 2), ("L4", L4, cm4, 3), ("L6", L6, cm6, 5)]
    drives = [("L2", L2, cm2, 1), ("L5", L5, cm5, 4)]
    LINK_NAMES = {name for name, *_ in links}
    bodies = []
    rigid = []  # (body, volume, added translational mass dyadic Mt_k - m_k 1)
    for name, frame, cm, k in links + drives:
        volume = sp.pi * (d[k] / 2) ** 2 * l[k]
        M_k = m[k] + P["k_add"] * rho * volume  # (45, 46)
        I_t = M_k * l[k] ** 2 / 12
        if name in LINK_NAMES:
            inertia = me.inertia(frame, I_t, 0, I_t)
            added = (M_k - m[k]) * (me.outer(frame.x, frame.x) + me.outer(frame.z, frame.z))
        else:
            inertia = me.inertia(frame, 0, I_t, I_t)
            added = (M_k - m[k]) * (me.outer(frame.y, frame.y) + me.outer(frame.z, frame.z))
        body = me.RigidBody(name, cm, frame, m[k], (inertia, cm))
        bodies.append(body)
        rigid.append((body, volume, added))
    V_rov = sp.Rational(4, 3) * sp.pi * a**2 * b
    I_yz = (m_rov + rho * V_rov * P["cI"]) * (a**2 + b**2) / 5  # (50)
    chassis = me.RigidBody(
        "R", Ro, R, m_rov, (me.inertia(R, m_rov * 2 * a**2 / 5, I_yz, I_yz), Ro)
    )
    bodies.append(chassis)
    added_rov = rho * V_rov * (
        P["cm_x"] * me.outer(R.x, R.x) + P["cm_y"] * me.outer(R.y, R.y) + P["cm_z"] * me.outer(R.z, R.z)
    )  # (48)
    rigid.append((chassis, V_rov, added_rov))
    bodies.append(me.Particle("px", p_x, m_px))
    bodies.append(me.Particle("py", p_y, m_py))

    # ---- Forces (section 7). ----
    flow_v = vF[0] * O.x + vF[1] * O.y + vF[2] * O.z
    flow_a = aF[0] * O.x + aF[1] * O.y + aF[2] * O.z
    loads = []
    for body, volume, _ in rigid:
        # gravity (24, 35), buoyancy (25, 36), flow acceleration (29, 42)
        weight_buoyancy = (rho * volume - body.mass) * g * O.z
        loads.append((body.masscenter, weight_buoyancy + rho * volume * flow_a))
    for name, frame, cm, k in links + drives:
        # cross-flow drag at the centre of mass (27, 28), against the relative velocity
        dv = cm.vel(O) - flow_v
        normal = [frame.x, frame.z] if name in LINK_NAMES else [frame.y, frame.z]
        axial = frame.y if name in LINK_NAMES else frame.x
        dv_n = [dv.dot(e) for e in normal]
        perp2 = dv_n[0] ** 2 + dv_n[1] ** 2
        speed2 = perp2 + dv.dot(axial) ** 2
        sin2_sigma = perp2 / speed2
        S_k = d[k] / 2 * l[k]
        coef = -sp.Rational(1, 2) * rho * P["CD_basic"] * sin2_sigma * S_k * sp.sqrt(perp2)
        loads.append((cm, coef * (dv_n[0] * normal[0] + dv_n[1] * normal[1])))
    # chassis drag (37-40), the direction-cosine reading of section 9.7
    dv = Ro.vel(O) - flow_v
    dvx, dvy, dvz = (dv.dot(e) for e in (R.x, R.y, R.z))
    S_r, S_p = sp.pi * a**2, sp.pi * a * b
    speed = sp.sqrt(dvx**2 + dvy**2 + dvz**2)
    loads.append(
        (Ro, -rho / 2 * speed * (P["CA0"] * S_r * dvx * R.x + P["Cdn"] * S_p * (dvy * R.y + dvz * R.z)))
    )
    # thrust along +i_R and ballast buoyancy along +k_O of drives 2 and 5 (23)
    loads.append((cm2, T2 * R.x + B2 * O.z))
    loads.append((cm5, T5 * R.x + B5 * O.z))
    # sliding masses: gravity only (30-33)
    loads.append((p_x, -m_px * g * O.z))
    loads.append((p_y, -m_py * g * O.z))

    # ---- Kinematic differential equations (section 2). ----
    qd = [qi.diff(t) for qi in q]
    xyz_dot = R.dcm(O).T * sp.Matrix(u[:3])
    p = u[4] * sp.sin(phi) + u[5] * sp.cos(phi)
    W_u = list(xyz_dot) + [
        u[3] + p * sp.tan(theta),
        u[4] * sp.cos(phi) - u[5] * sp.sin(phi),
        p / sp.cos(theta),
    ]
    kd = [qdi - wi for qdi, wi in zip(qd, W_u)]

    # ---- Kane's equations (section 8). ----
    kane = me.KanesMethod(O, q_ind=q, u_ind=u, kd_eqs=kd)
    fr, frstar = kane.kanes_equations(bodies, loads)
    # The added mass of (51): -(Mt_k - m_k 1) . a_k . v_k,r, added to F_r*.
    qdot_u = kane.kindiffdict()
    frstar_added = sp.zeros(6, 1)
    for body, _, added in rigid:
        acc = body.masscenter.acc(O)
        partials = me.partial_velocity([body.masscenter.vel(O)], u, O)[0]
        inertia_force = -added.dot(acc)
        for r in range(6):
            frstar_added[r] += inertia_force.dot(partials[r])
    udot = [ui.diff(t) for ui in u]
    total = (fr + frstar + frstar_added).applyfunc(lambda e: me.msubs(e, qdot_u))
    Mmat = -total.jacobian(udot)
    fvec = total.xreplace({ud: 0 for ud in udot})
    qdot = sp.Matrix([qdot_u[qdi] for qdi in qd])

    # Plain symbols for everything (what the C reads); input rates named as ours.
    plain = {}
    for s, n in ((x_p, "x_p"), (y_p, "y_p"), (theta_A, "theta_A"), (theta_C, "theta_C")):
        plain[s.diff(t, 2)] = sp.Symbol(n + "_dd")
        plain[s.diff(t)] = sp.Symbol(n + "_d")
        plain[s] = sp.Symbol(n)
    for s in [T2, T5, B2, B5] + list(vF) + list(aF) + list(q) + list(u):
        plain[s] = sp.Symbol(s.name)
    Mmat, fvec, qdot = (x.xreplace(plain) for x in (Mmat, fvec, qdot))
    q_s = [sp.Symbol(s.name) for s in q]
    u_s = [sp.Symbol(s.name) for s in u]
    r_s = [sp.Symbol(n) for n in INPUT_NAMES]
    p_s = [P[n] for n in PARAM_NAMES]
    left = set().union(*(x.free_symbols for x in (Mmat, fvec, qdot))) - set(q_s + u_s + r_s + p_s)
    assert not left, left
    assert not any(x.atoms(sp.Derivative) for x in (Mmat, fvec, qdot))
    # M is symmetric in value, but the added-mass part's entries below the diagonal are
    # not the same expressions as those above it, (Mt . v_s) . v_r against (Mt . v_r) . v_s,
    # and the C would compute both. KanesMethod's own mass matrix mirrors, so does this:
    # the upper triangle, copied below (`--check` evaluates the symmetry of the derived one).
    M_derived = Mmat
    Mmat = sp.Matrix(6, 6, lambda i, j: M_derived[min(i, j), max(i, j)])
    return Mmat, fvec, qdot, q_s, u_s, r_s, p_s, M_derived


# ---- The state of the comparison: every speed, input and input rate nonzero. ----
# (The criterion benchmarks' state, tests/benches/common/mod.rs.)
STATE_Q = [0.3, -0.2, 0.5, 0.1, -0.15, 0.4]
STATE_U = [0.4, 0.05, -0.03, 0.02, -0.04, 0.08]
STATE_INPUTS = {
    "T2": 10.0, "T5": 8.0, "B2": 5.2, "B5": 4.6,
    "x_p": 0.02, "x_p_d": 0.01, "x_p_dd": -0.005,
    "y_p": 0.03, "y_p_d": -0.02, "y_p_dd": 0.004,
    "theta_A": 1.4, "theta_A_d": 0.05, "theta_A_dd": 0.01,
    "theta_C": 1.7, "theta_C_d": -0.04, "theta_C_dd": 0.02,
    "vF_x": 0.2, "vF_y": -0.1, "vF_z": 0.05,
    "aF_x": 0.01, "aF_y": 0.02, "aF_z": -0.01,
}  # fmt: skip


def default_params():
    """docs/model.md section 5, the derived ones from their formulas."""
    p = {"rho": 998.2, "g": 9.81, "m_px": 0.5, "m_py": 0.5, "CD_basic": 1.1, "CA0": 0.25,
         "Cdn": 1.2, "cm_x": 0.225, "cm_y": 0.7, "cm_z": 0.7, "cI": 0.225, "k_add": 0.25}  # fmt: skip
    for k in range(1, 7):
        p[f"d{k}"] = 0.0635 if k in (2, 5) else 0.0127
        p[f"l{k}"] = 0.3175 if k in (2, 5) else 0.254
    p["b"] = (p["d1"] / 2 + p["l2"] + p["d3"] / 2) / 2
    p["a"] = p["b"] / 2
    for k in range(1, 7):
        p[f"m{k}"] = p["rho"] * math.pi * (p[f"d{k}"] / 2) ** 2 * p[f"l{k}"]
    p["m_rov"] = p["rho"] * 4 / 3 * math.pi * p["a"] ** 2 * p["b"]
    return p


def state_vectors(params):
    r = [STATE_INPUTS[n] for n in INPUT_NAMES]
    p = [params[n] for n in PARAM_NAMES]
    return STATE_Q, STATE_U, r, p


def ours(maarco, params, q, u, inputs):
    """`maarco eval` at one state: (M 6x6 flattened, f, qdot). The params are all
    given, so the derived ones are the same numbers on both sides."""
    given = {k: v for k, v in inputs.items() if not k.startswith(("vF", "aF"))}
    given["vF"] = [inputs[f"vF_{c}"] for c in "xyz"]
    given["aF"] = [inputs[f"aF_{c}"] for c in "xyz"]
    case = {"model": "maarco", "params": params, "q": q, "u": u, "inputs": given}
    if maarco:
        if not pathlib.Path(maarco).is_file():
            sys.exit(f"{maarco}: no such file; cargo build --release -p maarco-cli --bin maarco, or --maarco ''")
        cmd = [maarco, "eval"]
    else:
        cmd = ["cargo", "run", "-q", "--release", "-p", "maarco-cli", "--bin", "maarco", "--", "eval"]
    run = subprocess.run(cmd, input=json.dumps(case), capture_output=True, text=True, cwd=ROOT)
    if run.returncode != 0:
        sys.exit(f"maarco eval failed (exit {run.returncode}): {run.stderr.strip()}")
    out = run.stdout
    res = json.loads(out)
    if isinstance(res, list):
        res = res[0]
    return [x for row in res["M"] for x in row], res["f"], res["qdot"]


def other_case():
    """A second state: every parameter moved off its default (the derived ones too, so
    they are independent), arms away from pi/2, another flow."""
    params = default_params()
    params = {
        n: v * (1 + 0.37 * math.sin(3.1 * i + 1)) for i, (n, v) in enumerate(sorted(params.items()))
    }
    q = [-1.2, 0.7, -2.0, -0.6, 0.45, 2.2]
    u = [-0.3, 0.6, 0.25, -0.5, 0.35, -0.2]
    inputs = {n: 0.3 * math.cos(1.7 * i + 0.4) for i, n in enumerate(INPUT_NAMES)}
    inputs.update({"T2": 3.0, "T5": -2.0, "theta_A": 0.35, "theta_C": 2.6})
    return params, q, u, inputs


def worst(name, mine, theirs):
    """Worst difference relative to the largest entry, and worst per entry."""
    scale = max(abs(x) for x in theirs)
    norm = max(abs(a - b) for a, b in zip(mine, theirs)) / scale
    rel = [abs(a - b) / abs(b) for a, b in zip(mine, theirs) if abs(b) > 1e-12 * scale]
    per = max(rel, default=0.0)
    print(f"  {name:5} worst |diff| / max|entry| {norm:.2e}, worst per-entry relative {per:.2e}")
    return max(norm, per)


# ---- PyDy's C. ----
def pydy_c(Mmat, fvec, qdot, args, outdir, prefix="maarco_pydy"):
    """Write PyDy's C for (M, f, q') and return the source."""
    from pydy.codegen.c_code import CMatrixGenerator

    gen = CMatrixGenerator(list(args), [Mmat, fvec, qdot], cse=True)
    gen.write(prefix, path=str(outdir))
    return (pathlib.Path(outdir) / f"{prefix}.c").read_text()


LITERAL_RATIO = re.compile(r"\(-?\d+\.\d*/\d+\.\d*\)|-?\b\d+\.\d*/\d+\.\d*")
CALL = re.compile(r"\b(pow|sqrt|sin|cos|tan|exp|log|fabs)\s*\(")


def count_ops(src):
    """Operations in the body of `evaluate`: binary + - * / (a unary minus apart),
    calls by name, and pow's exponents."""
    body = src[src.index("{", src.index("evaluate(")) + 1 : src.rindex("}")]
    ops = {"+": 0, "-": 0, "*": 0, "/": 0, "neg": 0}
    calls = {}
    pow_exps = {}
    literal_ratios = 0
    for stmt in body.split(";"):
        stmt = " ".join(stmt.split())
        if "=" not in stmt:
            continue
        rhs = stmt.split("=", 1)[1]
        # A rational coefficient is printed as a literal quotient, (1.0/4.0), (-1.0/2.0), or
        # pow(x, 3.0/2.0): folded by the compiler, so not counted (`literal_ratios`).
        literal_ratios += len(LITERAL_RATIO.findall(rhs))
        rhs_nolit = LITERAL_RATIO.sub("1", rhs)
        rhs_nolit = re.sub(r"\d+\.\d*(e[-+]?\d+)?|\d+", "1", rhs_nolit)
        prev = "("
        for ch in re.findall(r"[A-Za-z_][A-Za-z_0-9\[\]]*|[-+*/(),]|\S", rhs_nolit):
            if ch in "+-*/":
                if ch == "-" and prev in ("(", ",", "+", "-", "*", "/", "="):
                    ops["neg"] += 1
                elif ch == "+" and prev in ("(", ","):
                    pass
                else:
                    ops[ch] += 1
            prev = ch
        for mcall in CALL.finditer(rhs):
            calls[mcall.group(1)] = calls.get(mcall.group(1), 0) + 1
        for mpow in re.finditer(r"pow\(", rhs):
            # the exponent: text after the last top-level comma of this call
            depth, i, comma = 0, mpow.end(), None
            while True:
                c = rhs[i]
                if c == "(":
                    depth += 1
                elif c == ")":
                    if depth == 0:
                        break
                    depth -= 1
                elif c == "," and depth == 0:
                    comma = i
                i += 1
            e = rhs[comma + 1 : i].strip()
            pow_exps[e] = pow_exps.get(e, 0) + 1
    ops["literal_ratios"] = literal_ratios
    # products of two constants, e.g. (1.0/4.0)*M_PI, which the compiler folds too
    ops["const_products"] = len(re.findall(r"(\(-?\d+\.\d*/\d+\.\d*\)|\b\d+(\.\d*)?)\s*\*\s*M_PI", body))
    return ops, calls, pow_exps


def report_ops(label, src):
    ops, calls, pow_exps = count_ops(src)
    binary = ops["+"] + ops["-"] + ops["*"] + ops["/"]
    ncalls = sum(calls.values())
    trig = sum(calls.get(n, 0) for n in ("sin", "cos", "tan"))
    print(f"{label}:")
    print(f"  binary + - * /: {binary} (+ {ops['+']}, - {ops['-']}, * {ops['*']}, / {ops['/']}); unary minus {ops['neg']}; "
          f"literal rational coefficients (folded by the compiler, not counted) {ops['literal_ratios']}; "
          f"of the * counted, {ops['const_products']} are a literal times M_PI (folded too)")
    print(f"  calls: {ncalls} {dict(sorted(calls.items()))}; trig {trig}")
    print(f"  pow exponents: {dict(sorted(pow_exps.items(), key=lambda kv: -kv[1]))}")
    # pow(x, 2) as one multiplication, pow(x, 3) as two, pow(x, k/2) as a sqrt and the rest.
    extra = 0
    sqrt_from_pow = 0
    pows_left = 0
    for e, n in pow_exps.items():
        try:
            v = float(sp.sympify(e))
        except (sp.SympifyError, TypeError):
            pows_left += n
            continue
        if v == int(v) and v >= 2:
            extra += n * (int(v) - 1)
        elif v == int(v) and v <= -1:
            extra += n * (1 + (-int(v) - 1))  # one division and the multiplications
        elif 2 * v == int(2 * v):
            k = abs(int(v - 0.5)) if v > 0 else abs(int(v + 0.5))
            sqrt_from_pow += n
            extra += n * (k + (1 if v < 0 else 0))
        else:
            pows_left += n
    non_pow_calls = ncalls - calls.get("pow", 0)
    like_ours = binary + extra + non_pow_calls + sqrt_from_pow + pows_left
    print(f"  each binary op and each call one: {binary + ncalls}")
    print(f"  pow(x, 2) as one multiplication (pow(x, k) as k - 1, pow(x, k/2) as a sqrt and the rest): {like_ours}")
    return binary, ncalls, like_ours


HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "maarco_pydy.h"
#define NR @NR@
#define NP @NP@

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e9 + ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    double q0[6] = {@Q@}, u0[6] = {@U@}, r0[NR] = {@R@}, p0[NP] = {@P@};
    double q[6], u[6], r[NR], p[NP], M[36], f[6], qd[6];
    long iters = argc > 1 ? atol(argv[1]) : 200000;
    int reps = argc > 2 ? atoi(argv[2]) : 7;
    for (int i = 0; i < 6; i++) { q[i] = q0[i]; u[i] = u0[i]; }
    for (int i = 0; i < NR; i++) r[i] = r0[i];
    for (int i = 0; i < NP; i++) p[i] = p0[i];
    evaluate(q, u, r, p, M, f, qd);
    printf("values");
    for (int i = 0; i < 36; i++) printf(" %.17g", M[i]);
    for (int i = 0; i < 6; i++) printf(" %.17g", f[i]);
    for (int i = 0; i < 6; i++) printf(" %.17g", qd[i]);
    printf("\n");
    volatile double sink = 0.0;
    double *times = malloc(sizeof(double) * reps);
    for (int k = 0; k < reps; k++) {
        double t0 = now();
        for (long it = 0; it < iters; it++) {
            /* vary the state and the parameters slightly: nothing can be hoisted */
            double e = (double)(it & 15) * 1e-9;
            q[3] = q0[3] + e; u[0] = u0[0] + e; r[10] = r0[10] + e; p[0] = p0[0] + e;
            evaluate(q, u, r, p, M, f, qd);
            sink += M[0] + f[5] + qd[5];
        }
        times[k] = (now() - t0) / iters;
    }
    qsort(times, reps, sizeof(double), cmp);
    printf("ns per evaluation (M, f, q'): median %.1f, min %.1f, max %.1f over %d x %ld\n",
           times[reps / 2], times[0], times[reps - 1], reps, iters);
    return sink == 12345.678;
}
"""


def build_harness(outdir, opt):
    params = default_params()
    qv, uv, rv, pv = state_vectors(params)
    fmt = lambda xs: ", ".join(repr(float(x)) for x in xs)
    src = HARNESS
    for key, values in (("Q", qv), ("U", uv), ("R", rv), ("P", pv)):
        src = src.replace(f"@{key}@", fmt(values))
    src = src.replace("@NR@", str(len(rv))).replace("@NP@", str(len(pv)))
    (outdir / "harness.c").write_text(src)
    exe = outdir / f"harness{opt}"
    # Two translation units: the compiler sees nothing of the harness inside evaluate.
    subprocess.run(["gcc", opt, "-c", "maarco_pydy.c", "-o", f"pydy{opt}.o"], cwd=outdir, check=True)
    subprocess.run(["gcc", opt, "-c", "harness.c", "-o", f"harness{opt}.o"], cwd=outdir, check=True)
    link = ["gcc", f"pydy{opt}.o", f"harness{opt}.o", "-lm", "-o", str(exe)]
    subprocess.run(link, cwd=outdir, check=True)
    return exe


def instructions_per_call(runs):
    """Instructions per call of each way of calling, counted by callgrind: the difference
    between runs of 20 000 and 10 000 calls, over 10 000 (setup cancels). Independent of
    the machine's load, unlike the times."""
    modes = {
        "PyDy's C (gcc -O2), from parameters": [None],
        "ours, C library": ["workspace", "workspace_moving_M", "eval"],
        "ours, Rust": ["workspace", "workspace_moving_M", "eval", "generated"],
    }
    print("instructions per call (callgrind, 20 000 calls minus 10 000, over 10 000):")
    for who, cmd, stdin in runs:
        for mode in modes[who]:
            counts = []
            for n in (10000, 20000):
                extra = [mode] if mode else []
                run = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null"]
                                     + cmd + [str(n), "1"] + extra, input=stdin, capture_output=True,
                                     text=True, check=True)  # fmt: skip
                counts.append(int(re.search(r"refs:\s+([\d,]+)", run.stderr).group(1).replace(",", "")))
            print(f"  {who:38} {mode or 'eval':20} {(counts[1] - counts[0]) / 10000:8.0f}", flush=True)


def time_ours(outdir, a, state):
    """`--time --ours`: PyDy's C, our C library and our Rust call, interleaved."""
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "maarco-c", "--example", "timing"],
                   cwd=ROOT, check=True)  # fmt: skip
    lib = ROOT / "target" / "release" / "libmaarco_c.a"
    ours_c = outdir / "timing_c"
    subprocess.run(["gcc", "-O2", "-std=c99", "-I", str(ROOT / "bindings/c/include"),
                    str(ROOT / "bindings/c/examples/timing.c"), str(lib), "-lm", "-lpthread", "-ldl",
                    "-o", str(ours_c)], check=True)  # fmt: skip
    ours_rust = ROOT / "target" / "release" / "examples" / "timing"
    pydy_exe = build_harness(outdir, "-O2")
    text = " ".join(repr(float(x)) for x in state) + "\n"
    # The same numbers at the same state first.
    theirs = subprocess.run([str(pydy_exe), "1", "1"], capture_output=True, text=True, check=True)
    mine = subprocess.run([str(ours_c), "1", "1"], input=text, capture_output=True, text=True, check=True)
    tv = [float(x) for x in theirs.stdout.split("\n")[0].split()[1:]]
    mv = [float(x) for x in mine.stdout.split("\n")[0].split()[1:]]
    agree = max(worst("M", mv[:36], tv[:36]), worst("f", mv[36:42], tv[36:42]), worst("q'", mv[42:48], tv[42:48]))
    print(f" our C library against PyDy's C at the timing state: {agree:.1e}")
    runs = [
        ("PyDy's C (gcc -O2), from parameters", [str(pydy_exe)], None),
        ("ours, C library", [str(ours_c)], text),
        ("ours, Rust", [str(ours_rust)], text),
    ]
    if a.instructions:
        instructions_per_call(runs)
    medians = {}
    for r in range(a.rounds):
        for who, cmd, stdin in runs:
            out = subprocess.run(cmd + [str(a.iters), str(a.reps)], input=stdin, capture_output=True,
                                 text=True, check=True).stdout  # fmt: skip
            for line in out.splitlines():
                m = re.match(r"(?:ns per evaluation \(M, f, q'\)|(\w+)): median ([\d.]+)", line)
                if m:
                    medians.setdefault((who, m.group(1) or "eval"), []).append(float(m.group(2)))
        print(f"round {r + 1} of {a.rounds} done", flush=True)
    print(f"ns per call, median of {a.rounds} round medians (range), {a.reps} x {a.iters} calls a round:")
    for (who, mode), xs in medians.items():
        xs_s = sorted(xs)
        print(f"  {who:38} {mode:20} {xs_s[len(xs) // 2]:8.1f}  ({xs_s[0]:.1f}-{xs_s[-1]:.1f})")
    c_ws = medians[("ours, C library", "workspace")]
    r_ws = medians[("ours, Rust", "workspace")]
    ratios = sorted(c / r for c, r in zip(c_ws, r_ws))
    print(f"maarco_workspace_eval / Workspace::eval per round: median {ratios[len(ratios) // 2]:.2f} "
          f"({ratios[0]:.2f}-{ratios[-1]:.2f})")  # fmt: skip
    c_ev = medians[("ours, C library", "eval")]
    p_ev = medians[("PyDy's C (gcc -O2), from parameters", "eval")]
    ratios = sorted(c / p for c, p in zip(c_ws, p_ev))
    print(f"maarco_workspace_eval / PyDy's C per round: median {ratios[len(ratios) // 2]:.2f} "
          f"({ratios[0]:.2f}-{ratios[-1]:.2f})")  # fmt: skip
    ratios = sorted(c / p for c, p in zip(c_ev, p_ev))
    print(f"maarco_eval (from parameters) / PyDy's C per round: median {ratios[len(ratios) // 2]:.2f} "
          f"({ratios[0]:.2f}-{ratios[-1]:.2f})")  # fmt: skip


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="compare M, f, q' with `maarco eval`")
    ap.add_argument("--maarco", default=str(ROOT / "target" / "release" / "maarco"),
                    help="the maarco binary ('' to use cargo run)")  # fmt: skip
    ap.add_argument("--ops", action="store_true", help="count the operations of PyDy's C")
    ap.add_argument("--time", action="store_true", help="time PyDy's C (gcc -O2, -O3)")
    ap.add_argument("--iters", type=int, default=100000, help="evaluations per repetition")
    ap.add_argument("--reps", type=int, default=31, help="repetitions (median, min, max printed)")
    ap.add_argument("--keep", help="write the C into this directory and keep it")
    ap.add_argument("--ours", action="store_true",
                    help="with --time: our C library and Rust call beside PyDy's C, interleaved")  # fmt: skip
    ap.add_argument("--rounds", type=int, default=5, help="rounds of --time --ours")
    ap.add_argument("--instructions", action="store_true",
                    help="with --time --ours: instructions per call under valgrind (callgrind) too")  # fmt: skip
    a = ap.parse_args()
    if not (a.check or a.ops or a.time):
        a.check = a.ops = a.time = True
    agree = True
    if a.check and a.maarco and not pathlib.Path(a.maarco).is_file():
        sys.exit(f"{a.maarco}: no such file; cargo build --release -p maarco-cli --bin maarco, or --maarco ''")

    t0 = time.perf_counter()
    Mmat, fvec, qdot, q_s, u_s, r_s, p_s, M_derived = derive()
    print(f"KanesMethod derivation: {time.perf_counter() - t0:.1f} s", flush=True)
    args = (q_s, u_s, r_s, p_s)
    if a.keep:
        outdir = pathlib.Path(a.keep).resolve()
    else:
        outdir = pathlib.Path(tempfile.mkdtemp(prefix="pydy_maarco_"))
    outdir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    src = pydy_c(Mmat, fvec, qdot, args, outdir)
    print(f"PyDy C generation (cse over M, f, q'): {time.perf_counter() - t0:.1f} s, {outdir}", flush=True)
    params = default_params()
    qv, uv, rv, pv = state_vectors(params)

    if a.check:
        print("check against `maarco eval` (default parameters, moving state):")
        everything = q_s + u_s + r_s + p_s
        lam = sp.lambdify([everything], list(Mmat) + list(fvec) + list(qdot), modules="math")
        lam_d = sp.lambdify([everything], list(M_derived), modules="math")
        M_o, f_o, qd_o = ours(a.maarco or None, params, STATE_Q, STATE_U, STATE_INPUTS)
        vals = [float(x) for x in lam(qv + uv + rv + pv)]
        print(" SymPy (lambdify) against ours:")
        w = [worst("M", vals[:36], M_o), worst("f", vals[36:42], f_o), worst("q'", vals[42:48], qd_o)]
        exe = build_harness(outdir, "-O2")
        run = subprocess.run([str(exe), "1", "1"], capture_output=True, text=True, check=True)
        vals = [float(x) for x in run.stdout.split("\n")[0].split()[1:]]
        print(" PyDy's C (gcc -O2) against ours:")
        w += [worst("M", vals[:36], M_o), worst("f", vals[36:42], f_o), worst("q'", vals[42:48], qd_o)]
        print(f"  f = {vals[36:42]}")
        M_d = [float(x) for x in lam_d(qv + uv + rv + pv)]
        sym = max(abs(M_d[6 * i + j] - M_d[6 * j + i]) for i in range(6) for j in range(6))
        print(f"  the derived M (both triangles) symmetric to {sym:.1e} (largest entry {max(map(abs, M_d)):.2f})")
        w += [worst("M der", M_d, M_o)]
        print(" a second state, every parameter off its default (SymPy against ours):")
        p2, q2, u2, i2 = other_case()
        M_o, f_o, qd_o = ours(a.maarco or None, p2, q2, u2, i2)
        r2, p2v = [i2[n] for n in INPUT_NAMES], [p2[n] for n in PARAM_NAMES]
        vals = [float(x) for x in lam(q2 + u2 + r2 + p2v)]
        w += [worst("M", vals[:36], M_o), worst("f", vals[36:42], f_o), worst("q'", vals[42:48], qd_o)]
        agree = max(w) < 1e-9
        print(f" worst relative difference: {max(w):.2e} ({'agree' if agree else 'DISAGREE'} at 1e-9)")

    if a.ops:
        report_ops("PyDy's C, M + f + q' (one cse)", src)
        from pydy.codegen.c_code import CMatrixGenerator

        for label, mats in (("M + f", [Mmat, fvec]), ("M", [Mmat]), ("f", [fvec]), ("q'", [qdot])):
            part = outdir / "parts"
            part.mkdir(exist_ok=True)
            CMatrixGenerator(list(args), mats, cse=True).write("part", path=str(part))
            report_ops(f"PyDy's C, {label} alone", (part / "part.c").read_text())

    if a.time and a.ours:
        time_ours(outdir, a, qv + uv + rv + pv)
    elif a.time:
        for opt in ("-O2", "-O3"):
            exe = build_harness(outdir, opt)
            cmd = [str(exe), str(a.iters), str(a.reps)]
            out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
            print(f"gcc {opt}: {out.splitlines()[1]}", flush=True)
    if not a.keep:
        shutil.rmtree(outdir)
    return 0 if not a.check or agree else 1


if __name__ == "__main__":
    sys.exit(main())
