//! First derivatives of the equations of motion (docs/model.md section 12):
//! `df/dq`, `df/du`, `df/dw` for every scalar input, `df/dC` for the attitude
//! entries, `dM/dz` for the configuration inputs, `dq'/dq` and `dq'/du`.
//!
//! Forward mode through the names: the derivative of a named quantity is itself
//! named (memoized) by [`Names::d`](crate::derive::names::Names::d), so a velocity's derivative is computed once
//! and every force that uses the velocity reuses it, as the forces reuse the
//! velocity. Sines and cosines and derived angle sums are base symbols that are
//! functions of their angles ([`Names::set_partials`](crate::derive::names::Names::set_partials)).
//!
//! `df/dq` takes the attitude through `C(q)`: `sum_ij df/dC_ij dC_ij/dq` plus
//! the direct dependence (none for MAARCO), so the passes over the attitude
//! entries serve both `df/dC` and `df/dq`.

use crate::algebra::expr::{name_of, sym};
use crate::derive::configuration::of_model;
use crate::derive::kane::Equations;
use crate::derive::names::Simplify;
use crate::front::{Constant, Model};
use symbolica::prelude::*;

/// The stage the derivatives' names are filed under (`Quantity::stage`).
pub const STAGE: &str = "jacobians";

/// The derivatives, in names. Every matrix is row = output component, column =
/// variable.
pub struct Jacobians {
    /// `df_r/dq_c`.
    pub df_dq: Vec<Vec<Atom>>,
    /// `df_r/du_c`.
    pub df_du: Vec<Vec<Atom>>,
    /// `df_r/dw_c`, the scalar inputs in `ModelInfo::input_scalars` order.
    pub df_dw: Vec<Vec<Atom>>,
    /// `df_r/dC_ij`, column `3 i + j` (empty without an attitude).
    pub df_dattitude: Vec<Vec<Atom>>,
    /// `dM/dz_n`, each the upper triangle row by row.
    pub dm_dz: Vec<Vec<Atom>>,
    /// `dq'_r/dq_c`.
    pub dqdot_dq: Vec<Vec<Atom>>,
    /// `dq'_r/du_c`.
    pub dqdot_du: Vec<Vec<Atom>>,
    /// The configuration inputs `z`, by name.
    pub configuration: Vec<String>,
    /// The derivatives with respect to the parameters
    /// ([`sensitivity`](crate::derive::sensitivity)), for a vehicle.
    pub parameters: Option<crate::derive::sensitivity::Sensitivities>,
}

impl Jacobians {
    /// Every entry in the order of the generated function's outputs: `df_dq`,
    /// `df_du`, `df_dw`, `df_dattitude`, `dm_dz`, `dqdot_dq`, `dqdot_du`, each
    /// row by row.
    pub fn outputs(&self) -> Vec<Atom> {
        [
            &self.df_dq,
            &self.df_du,
            &self.df_dw,
            &self.df_dattitude,
            &self.dm_dz,
            &self.dqdot_dq,
            &self.dqdot_du,
        ]
        .iter()
        .flat_map(|m| m.iter().flatten().cloned())
        .collect()
    }
}

/// The Jacobians of a vehicle model (an attitude, six coordinates and speeds, `M`
/// on configuration inputs only), their names added to `eq`; `None` for another.
pub fn vehicle_jacobians(model: &Model, eq: &mut Equations) -> Option<Jacobians> {
    let cfg = of_model(model, eq)?;
    is_vehicle(model, eq, true).then(|| jacobians(model, eq, &cfg.inputs))
}

/// A vehicle: an attitude frame, six coordinates and speeds, and (`has_configuration`)
/// `M` on configuration inputs only. Such a model gets Jacobians and `model::Vehicle`.
pub fn is_vehicle(model: &Model, eq: &Equations, has_configuration: bool) -> bool {
    eq.attitude.is_some()
        && has_configuration
        && model.coordinates.len() == 6
        && model.speeds.len() == 6
}

/// The scalar input symbols in `ModelInfo::input_scalars` order.
pub fn input_scalars(model: &Model) -> Vec<Symbol> {
    model
        .inputs
        .iter()
        .flat_map(|i| i.chain.iter().map(|c| sym(c)))
        .collect()
}

/// The derivatives of `eq`, with `configuration` the inputs `M` depends on; the
/// new names go into `eq.names` under the stage "jacobians".
pub fn jacobians(model: &Model, eq: &mut Equations, configuration: &[String]) -> Jacobians {
    let upper = eq.mass_upper();
    let names = &mut eq.names;
    let prev = std::mem::replace(&mut names.stage, STAGE.into());
    for t in &eq.trig {
        names.set_partials(t.sin, vec![(t.angle, Atom::var(t.cos))]);
        names.set_partials(t.cos, vec![(t.angle, -Atom::var(t.sin))]);
        if let Some((previous, step)) = t.sum {
            names.set_partials(
                t.angle,
                vec![(previous, Atom::num(1)), (step, Atom::num(1))],
            );
        }
    }
    names.guard_roots(Constant::Tiny.symbol(), Constant::Guard.symbol());
    let q: Vec<Symbol> = model.coordinates.iter().map(|c| sym(c)).collect();
    let u: Vec<Symbol> = model.speeds.iter().map(|c| sym(c)).collect();
    let w = input_scalars(model);
    let z: Vec<Symbol> = configuration.iter().map(|c| sym(c)).collect();
    let forcing = eq.forcing.clone();
    let mut by = |vars: &[Symbol], outs: &[Atom]| -> Vec<Vec<Atom>> {
        outs.iter()
            .map(|o| vars.iter().map(|&x| names.d(o, x)).collect())
            .collect()
    };
    let df_du = by(&u, &forcing);
    let df_dw = by(&w, &forcing);
    let (df_dattitude, attitude) = match &eq.attitude {
        Some(a) => {
            let c: Vec<Symbol> = a.symbols.iter().flatten().copied().collect();
            (by(&c, &forcing), Some((c, a.dcm.clone())))
        }
        None => (Vec::new(), None),
    };
    let direct = by(&q, &forcing);
    let kinematics = eq.kinematics.clone();
    let dqdot_dq = by(&q, &kinematics);
    let dqdot_du = by(&u, &kinematics);
    let dm: Vec<Vec<Atom>> = by(&z, &upper);
    // Transposed: one upper triangle per configuration input.
    let dm_dz = (0..z.len())
        .map(|n| dm.iter().map(|row| row[n].clone()).collect())
        .collect();
    let df_dq = match attitude {
        Some((c, dcm)) => {
            // dC_ij/dq_c, in the sines and cosines of the Euler angles.
            let entries: Vec<Atom> = dcm.iter().flatten().cloned().collect();
            let dc_dq: Vec<Vec<Atom>> = entries
                .iter()
                .map(|e| q.iter().map(|&x| names.d(e, x)).collect())
                .collect();
            let named: Vec<Vec<Atom>> = df_dattitude
                .iter()
                .enumerate()
                .map(|(r, row)| {
                    row.iter()
                        .enumerate()
                        .map(|(k, e)| {
                            let n = format!("f{}_d_{}", r + 1, name_of(c[k]));
                            names.define(&n, e, Simplify::AsWritten)
                        })
                        .collect()
                })
                .collect();
            (0..forcing.len())
                .map(|r| {
                    (0..q.len())
                        .map(|col| {
                            let mut sum = direct[r][col].clone();
                            for k in 0..c.len() {
                                sum += &named[r][k] * &dc_dq[k][col];
                            }
                            sum
                        })
                        .collect()
                })
                .collect()
        }
        None => direct,
    };
    names.stage = prev;
    Jacobians {
        df_dq,
        df_du,
        df_dw,
        df_dattitude,
        dm_dz,
        dqdot_dq,
        dqdot_du,
        configuration: configuration.to_vec(),
        parameters: None,
    }
}
