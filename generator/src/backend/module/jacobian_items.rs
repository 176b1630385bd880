//! The generated Jacobians' items: `Jacobians`, `JacobianCoefficients`,
//! `JacobianConfiguration` and `jacobians` at its levels (from `Params`, from
//! coefficients, from a configuration), for a vehicle model.

use super::stage::Levels;
use crate::backend::emit::outputs;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// The sizes of a model's Jacobians.
pub struct Sizes {
    /// Coordinates.
    pub nq: usize,
    /// Speeds.
    pub nu: usize,
    /// Scalar inputs.
    pub nw: usize,
    /// Configuration inputs, by name.
    pub configuration: Vec<String>,
}

/// Every item of the Jacobians of a vehicle model: the `Jacobians` struct and
/// the levels that compute it.
pub fn jacobian_items(levels: &Levels, sizes: &Sizes) -> TokenStream {
    let n_out = sizes.outputs();
    let structure = jacobians_struct(sizes, n_out);
    let levels = level_items(levels, sizes, n_out);
    quote! {
        #structure
        #levels
    }
}

impl Sizes {
    /// The number of outputs of the Jacobians' program (every entry of every
    /// matrix, `dm_dz` by upper triangles).
    fn outputs(&self) -> usize {
        let Sizes { nq, nu, nw, .. } = *self;
        let nz = self.configuration.len();
        nu * nq + nu * nu + nu * nw + nu * 9 + nz * nu * (nu + 1) / 2 + nq * nq + nq * nu
    }

    /// The configuration inputs in backticks, for docs.
    fn listed(&self) -> String {
        self.configuration
            .iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `NW`, `NZ`, `Jacobians` with its unpacking of the flat outputs, and its
/// `model::VehicleJacobians` impl.
fn jacobians_struct(sizes: &Sizes, n_out: usize) -> TokenStream {
    let Sizes { nw, .. } = *sizes;
    let nz = sizes.configuration.len();
    let listed = sizes.listed();
    let dm_doc = format!(
        " `dM/dz_n` as `dm_dz[n][r][s]` for the configuration inputs `z` = {listed} (every other input leaves `M` unchanged)."
    );
    quote! {
        /// Number of scalar inputs `w` (the columns of `df_dw`, in [`INFO`]`.input_scalars` order).
        pub const NW: usize = #nw;
        /// Number of configuration inputs `z` (the inputs `M` depends on).
        pub const NZ: usize = #nz;
        /// First derivatives of the equations of motion at one point (docs/model.md
        /// section 12). Every matrix is row = output component, column = variable.
        /// Exact (no step size); finite wherever the equations are: at zero relative
        /// velocity the drag terms contribute their limit, zero.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Jacobians {
            /// `df_r/dq_c`, the attitude entering through the Euler angles.
            pub df_dq: [[f64; NQ]; NU],
            /// `df_r/du_c`.
            pub df_du: [[f64; NU]; NU],
            /// `df_r/dw_c`, one column per scalar input.
            pub df_dw: [[f64; NW]; NU],
            /// `df_r/dC_ij` for the attitude `C` that [`forcing_at_attitude`] takes,
            /// column `3 i + j`.
            pub df_dattitude: [[f64; 9]; NU],
            #[doc = #dm_doc]
            pub dm_dz: [[[f64; NU]; NU]; NZ],
            /// `dq'_r/dq_c`.
            pub dqdot_dq: [[f64; NQ]; NQ],
            /// `dq'_r/du_c`.
            pub dqdot_du: [[f64; NU]; NQ],
        }
        impl Jacobians {
            /// Unpack the flat outputs (in field order, rows first, `dm_dz` by upper triangles).
            fn from_outputs(o: &[f64; #n_out]) -> Jacobians {
                let mut j = Jacobians {
                    df_dq: [[0.0; NQ]; NU],
                    df_du: [[0.0; NU]; NU],
                    df_dw: [[0.0; NW]; NU],
                    df_dattitude: [[0.0; 9]; NU],
                    dm_dz: [[[0.0; NU]; NU]; NZ],
                    dqdot_dq: [[0.0; NQ]; NQ],
                    dqdot_du: [[0.0; NU]; NQ],
                };
                let mut k = 0;
                for row in j.df_dq.iter_mut() { for x in row.iter_mut() { *x = o[k]; k += 1; } }
                for row in j.df_du.iter_mut() { for x in row.iter_mut() { *x = o[k]; k += 1; } }
                for row in j.df_dw.iter_mut() { for x in row.iter_mut() { *x = o[k]; k += 1; } }
                for row in j.df_dattitude.iter_mut() { for x in row.iter_mut() { *x = o[k]; k += 1; } }
                for m in j.dm_dz.iter_mut() {
                    for r in 0..NU {
                        for s in r..NU {
                            m[r][s] = o[k];
                            m[s][r] = o[k];
                            k += 1;
                        }
                    }
                }
                for row in j.dqdot_dq.iter_mut() { for x in row.iter_mut() { *x = o[k]; k += 1; } }
                for row in j.dqdot_du.iter_mut() { for x in row.iter_mut() { *x = o[k]; k += 1; } }
                debug_assert!(k == #n_out);
                j
            }
        }
        impl crate::model::VehicleJacobians for Jacobians {
            fn df_dq(&self) -> &[[f64; 6]; 6] { &self.df_dq }
            fn df_du(&self) -> &[[f64; 6]; 6] { &self.df_du }
            fn df_dw(&self) -> &[f64] { self.df_dw.as_flattened() }
            fn df_dattitude(&self) -> &[[f64; 9]; 6] { &self.df_dattitude }
            fn dm_dz(&self) -> &[[[f64; 6]; 6]] { &self.dm_dz }
            fn dqdot_dq(&self) -> &[[f64; 6]; 6] { &self.dqdot_dq }
            fn dqdot_du(&self) -> &[[f64; 6]; 6] { &self.dqdot_du }
        }
    }
}

/// `JacobianCoefficients`, `JacobianConfiguration`, the per-call program and
/// `jacobians` from `Params`.
fn level_items(levels: &Levels, sizes: &Sizes, n_out: usize) -> TokenStream {
    let key_ids: Vec<Ident> = sizes.configuration.iter().map(|s| ident(s)).collect();
    let (kn, cn) = (levels.coefficients.len, levels.configuration.len);
    let (kstmts, cstmts, call) = (
        &levels.coefficients.stmts,
        &levels.configuration.stmts,
        &levels.call,
    );
    let outs = outputs(n_out);
    let cfg_doc = format!(
        " The configuration-only work of the [`Jacobians`] for the inputs {}: build one when they change. Separate from [`Configuration`], so a simulator that never linearizes pays nothing for it.",
        sizes.listed()
    );
    quote! {
        /// The parameter-only work of the Jacobians: build once per parameter set.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct JacobianCoefficients {
            k: [f64; #kn],
        }
        impl JacobianCoefficients {
            /// The coefficients of the parameters `p`.
            pub fn new(p: &Params) -> JacobianCoefficients {
                let _ = p;
                JacobianCoefficients { k: { #kstmts } }
            }
            /// The [`JacobianConfiguration`] of `inputs`: `JacobianConfiguration::new(inputs, self)`.
            pub fn configuration(&self, inputs: &Inputs) -> JacobianConfiguration {
                JacobianConfiguration::new(inputs, self)
            }
            /// [`jacobians`] with the parameter-only work already done.
            pub fn jacobians(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> Jacobians {
                self.configuration(inputs).jacobians(q, u, inputs)
            }
        }
        #[doc = #cfg_doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct JacobianConfiguration {
            key: [f64; NZ],
            c: [f64; #cn],
        }
        impl JacobianConfiguration {
            /// The values of the configuration inputs in `inputs`.
            fn key(inputs: &Inputs) -> [f64; NZ] {
                [#(inputs.#key_ids),*]
            }
            /// The configuration of `inputs` (only its configuration inputs are read).
            pub fn new(inputs: &Inputs, k: &JacobianCoefficients) -> JacobianConfiguration {
                let k = &k.k;
                let _ = (inputs, k);
                let c = { #cstmts };
                JacobianConfiguration { key: JacobianConfiguration::key(inputs), c }
            }
            /// True when this configuration was built for the configuration inputs of
            /// `inputs` (bitwise equal values).
            pub fn is_for(&self, inputs: &Inputs) -> bool {
                let key = JacobianConfiguration::key(inputs);
                let mut same = true;
                for i in 0..NZ {
                    same &= key[i].to_bits() == self.key[i].to_bits();
                }
                same
            }
            /// The [`Jacobians`] at `(q, u, inputs)` with the configuration-only work
            /// already done; `self` must be built for the configuration inputs of
            /// `inputs` ([`JacobianConfiguration::is_for`], checked in debug builds).
            pub fn jacobians(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> Jacobians {
                debug_assert!(self.is_for(inputs), "configuration built for other inputs");
                Jacobians::from_outputs(&jacobians_c(q, u, &attitude(q), inputs, &self.c))
            }
        }
        fn jacobians_c(q: &[f64; NQ], u: &[f64; NU], r_c_o: &[[f64; 3]; 3], inputs: &Inputs, c: &[f64; #cn]) -> [f64; #n_out] {
            let _ = (q, u, r_c_o, inputs, c);
            #call
            [#(#outs),*]
        }
        /// The first derivatives of `M`, `f` and `q'` at `(q, u, inputs)` ([`Jacobians`]),
        /// from the parameters ([`JacobianCoefficients::jacobians`] and
        /// [`JacobianConfiguration::jacobians`] reuse their parts).
        pub fn jacobians(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> Jacobians {
            JacobianCoefficients::new(p).jacobians(q, u, inputs)
        }
    }
}
