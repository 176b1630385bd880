//! The frame chain: elementary rotations, the sines and cosines the equations
//! use, the rates of the base symbols, each frame's DCM to its parent and its
//! angular velocity (docs/model.md sections 1 and 2).

use super::{Attitude, Trig};
use crate::algebra::expr::{name_of, sym, symbols_of, var, zero};
use crate::algebra::vector::{
    M3, V3, add, cross, m_identity, map_m, map_v, mul_m, mul_v, scale, unit, v_zero,
};
use crate::derive::names::Names;
use crate::derive::simplify::TrigPairs;
use crate::front::frames::{angle_cs, dcm_of, elementary, trig_names};
use crate::front::{Angle, AngularVelocity, Model};
use symbolica::prelude::*;

/// The sine/cosine pairs the equations need: every time-varying angle of the
/// frames, and every angle whose sine or cosine the kinematic equations use.
pub fn trig_table(model: &Model) -> (Vec<Trig>, TrigPairs) {
    let mut angles: Vec<String> = Vec::new();
    for f in &model.frames {
        for r in &f.rotations {
            if let Angle::Var(n) = &r.angle
                && !angles.contains(n)
            {
                angles.push(n.clone());
            }
        }
    }
    let declared = model.declared_symbols();
    for k in &model.kinematics {
        for s in symbols_of(k) {
            let n = name_of(s);
            if let Some(a) = n.strip_prefix("s_").or_else(|| n.strip_prefix("c_"))
                && declared.iter().any(|d| d == a)
                && !angles.iter().any(|x| x == a)
            {
                angles.push(a.to_string());
            }
        }
    }
    let mut pairs = TrigPairs::default();
    let mut trig = Vec::new();
    for a in &angles {
        let (s, c) = trig_names(a);
        pairs.add(sym(&s), sym(&c));
        trig.push(Trig {
            angle: sym(a),
            sin: sym(&s),
            cos: sym(&c),
            sum: None,
        });
    }
    (trig, pairs)
}

/// The time derivatives of the base symbols: `q' = W(q) u`, `u' = 0` (the `u'`
/// terms of Kane's equations are the partial velocities, handled apart), each
/// input's chain of derivatives; the last of a chain and vector inputs have none.
pub fn declare_rates(model: &Model, names: &mut Names) {
    for (q, k) in model.coordinates.iter().zip(&model.kinematics) {
        names.set_rate(sym(q), k.clone());
    }
    for u in &model.speeds {
        names.set_rate(sym(u), zero());
    }
    for i in &model.inputs {
        if i.is_vector() {
            for c in &i.chain {
                names.set_no_rate(
                    sym(c),
                    &format!(
                        "input `{}` has no time derivative, but the equations need one",
                        i.name
                    ),
                );
            }
            continue;
        }
        for w in i.chain.windows(2) {
            names.set_rate(sym(&w[0]), var(&w[1]));
        }
        let last = i.chain.last().expect("non-empty chain");
        names.set_no_rate(
            sym(last),
            &format!("the equations need the time derivative of `{last}`: declare input `{}` with a higher derivative order", i.name),
        );
    }
}

/// Each frame's DCM to its parent and angular velocity, and the attitude.
pub struct FrameKinematics {
    /// `F[C]parent` as used in the equations (an attitude frame: nine symbols).
    pub to_parent: Vec<M3>,
    /// `w_F/root` in F-components.
    pub omega: Vec<V3>,
    /// The attitude, when the model has an attitude frame.
    pub attitude: Option<Attitude>,
}

/// The frame stage: DCMs to parent, the rates of the sines and cosines, angular
/// velocities through the chain, and the rates of the attitude symbols.
pub fn frame_kinematics(model: &Model, names: &mut Names, trig: &[Trig]) -> FrameKinematics {
    let mut to_parent = Vec::new();
    let mut attitude = None;
    for f in &model.frames {
        let explicit = map_m(&dcm_of(&f.rotations), |e| names.trig.simplify(e));
        if f.attitude {
            let parent = &model.frames[f.parent.expect("validated").0].name;
            let symbols: [[Symbol; 3]; 3] = std::array::from_fn(|i| {
                std::array::from_fn(|j| sym(&format!("C_{}_{}_{}{}", f.name, parent, i + 1, j + 1)))
            });
            to_parent.push(std::array::from_fn(|i| {
                std::array::from_fn(|j| Atom::var(symbols[i][j]))
            }));
            attitude = Some(Attitude {
                symbols,
                dcm: explicit,
                frames: (f.name.clone(), parent.clone()),
            });
        } else {
            to_parent.push(explicit);
        }
    }
    for t in trig {
        let rate = names.dt(&Atom::var(t.angle));
        names.set_rate(t.sin, Atom::var(t.cos) * rate.clone());
        names.set_rate(t.cos, -(Atom::var(t.sin) * rate));
    }
    let mut omega: Vec<V3> = Vec::new();
    for (i, f) in model.frames.iter().enumerate() {
        let w = match (&f.angular_velocity, f.parent) {
            (_, None) => v_zero(),
            (AngularVelocity::Speeds(w), Some(_)) => w.clone(),
            (AngularVelocity::FromRotations, Some(p)) => {
                // w_F/P = sum_j a_j' (R1 ... R_{j-1}) e_axis(j), in F.
                let mut rel = v_zero();
                let mut m = m_identity();
                for r in &f.rotations {
                    if let Angle::Var(n) = &r.angle {
                        let rate = names.dt(&var(n));
                        rel = add(&rel, &scale(&rate, &mul_v(&m, &unit(r.axis))));
                    }
                    let (c, s) = angle_cs(&r.angle);
                    m = mul_m(&m, &elementary(r.axis, &c, &s));
                }
                let carried = mul_v(&to_parent[i], &omega[p.0]);
                map_v(&add(&carried, &rel), |e| names.trig.simplify(e))
            }
        };
        omega.push(w);
    }
    // Attitude symbols rotate with the frame: C' = -[w x] C, w = w_F/parent in F.
    if let Some(att) = &attitude {
        let fi = model
            .frames
            .iter()
            .position(|f| f.attitude)
            .expect("exists");
        let w = omega[fi].clone();
        for j in 0..3 {
            let col: V3 = std::array::from_fn(|i| Atom::var(att.symbols[i][j]));
            let rate = cross(&col, &w); // -(w x col)
            for (i, r) in rate.iter().enumerate() {
                names.set_rate(att.symbols[i][j], r.clone());
            }
        }
    }
    FrameKinematics {
        to_parent,
        omega,
        attitude,
    }
}
