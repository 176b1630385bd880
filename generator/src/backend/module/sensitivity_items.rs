//! The generated parameter sensitivities' items: `NS`, `SENSITIVITY_PARAMS`,
//! `ParamSensitivities` (partial `df/dp`, `dM/dp`), `SensitivityCoefficients`,
//! `SensitivityConfiguration` and `param_sensitivities` at its levels, and `ParamChain`,
//! the chain rule through the derived parameters' formulas that turns the partial
//! derivatives into total ones.

use super::stage::Levels;
use crate::backend::emit::{formula, outputs};
use crate::derive::sensitivity::Sensitivities;
use crate::error::Result;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// Every item of a vehicle's parameter sensitivities, `parts` compiled from
/// [`Sensitivities::outputs_of`] of each of [`Sensitivities::parts`], `configuration`
/// the inputs `M` depends on.
pub fn sensitivity_items(
    s: &Sensitivities,
    parts: &[Levels],
    nu: usize,
    configuration: &[String],
) -> Result<TokenStream> {
    let structure = struct_items(s);
    let levels = level_items(s, parts, nu, configuration);
    let chain = chain_items(s)?;
    Ok(quote! {
        #structure
        #levels
        #chain
    })
}

/// `NS`, the names, `ParamSensitivities`.
fn struct_items(s: &Sensitivities) -> TokenStream {
    let ns = s.params.len();
    let names = &s.params;
    let idx = &s.indices;
    let listed = names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    let set_doc = format!(
        " The parameters with generated sensitivities, in [`Params::NAMES`] order: {listed} (the model file's `sensitivity_parameters`)."
    );
    quote! {
        /// Number of parameters with generated sensitivities ([`SENSITIVITY_PARAMS`]).
        pub const NS: usize = #ns;
        #[doc = #set_doc]
        pub const SENSITIVITY_PARAMS: [&str; NS] = [#(#names),*];
        /// The index in [`Params::NAMES`] of each of [`SENSITIVITY_PARAMS`].
        pub const SENSITIVITY_INDEX: [usize; NS] = [#(#idx),*];
        /// Derivatives of `f` and `M` with respect to the parameters [`SENSITIVITY_PARAMS`]
        /// at one point, column `j` for parameter `SENSITIVITY_PARAMS[j]`. Exact (no step
        /// size), finite where the equations are (at rest in still water too).
        ///
        /// [`param_sensitivities`] gives the **partial** derivatives: every parameter
        /// independent, a derived one (`Params::DERIVED`) at its value.
        /// [`ParamChain::total`] turns them into the **total** derivatives, where a derived
        /// parameter that was not given follows its formula.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct ParamSensitivities {
            /// `df_r/dp_j` as `df_dp[r][j]`.
            pub df_dp: [[f64; NS]; NU],
            /// `dM/dp_j` as `dm_dp[j][r][s]`.
            pub dm_dp: [[[f64; NU]; NU]; NS],
        }
        impl crate::model::VehicleSensitivities for ParamSensitivities {
            fn df_dp(&self) -> &[f64] { self.df_dp.as_flattened() }
            fn dm_dp(&self) -> &[[[f64; 6]; 6]] { &self.dm_dp }
        }
    }
}

/// `SensitivityCoefficients`, `SensitivityConfiguration`, the per-call programs (one per
/// part) and `param_sensitivities` from `Params`.
fn level_items(
    s: &Sensitivities,
    parts: &[Levels],
    nu: usize,
    configuration: &[String],
) -> TokenStream {
    let key_ids: Vec<Ident> = configuration.iter().map(|s| ident(s)).collect();
    let n = parts.len();
    let k_ids: Vec<Ident> = (0..n).map(|g| ident(&format!("k{g}"))).collect();
    let c_ids: Vec<Ident> = (0..n).map(|g| ident(&format!("c{g}"))).collect();
    let kn: Vec<usize> = parts.iter().map(|l| l.coefficients.len).collect();
    let cn: Vec<usize> = parts.iter().map(|l| l.configuration.len).collect();
    let kstmts: Vec<&TokenStream> = parts.iter().map(|l| &l.coefficients.stmts).collect();
    let cstmts: Vec<&TokenStream> = parts.iter().map(|l| &l.configuration.stmts).collect();
    let (programs, unpack) = part_programs(s, parts, nu, &cn);
    quote! {
        /// The parameter-only work of the [`ParamSensitivities`]: build once per parameter set.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct SensitivityCoefficients {
            #(#k_ids: [f64; #kn],)*
        }
        impl SensitivityCoefficients {
            /// The coefficients of the parameters `p`.
            pub fn new(p: &Params) -> SensitivityCoefficients {
                let _ = p;
                SensitivityCoefficients { #(#k_ids: { #kstmts },)* }
            }
            /// The [`SensitivityConfiguration`] of `inputs`.
            pub fn configuration(&self, inputs: &Inputs) -> SensitivityConfiguration {
                SensitivityConfiguration::new(inputs, self)
            }
        }
        /// The configuration-only work of the [`ParamSensitivities`] (it holds `dM/dp`):
        /// build one when the configuration inputs change.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct SensitivityConfiguration {
            key: [f64; NZ],
            #(#c_ids: [f64; #cn],)*
        }
        impl SensitivityConfiguration {
            fn key(inputs: &Inputs) -> [f64; NZ] {
                [#(inputs.#key_ids),*]
            }
            /// The configuration of `inputs` (only its configuration inputs are read).
            pub fn new(inputs: &Inputs, coefficients: &SensitivityCoefficients) -> SensitivityConfiguration {
                let _ = inputs;
                SensitivityConfiguration {
                    key: SensitivityConfiguration::key(inputs),
                    #(#c_ids: {
                        let k = &coefficients.#k_ids;
                        let _ = k;
                        #cstmts
                    },)*
                }
            }
            /// True when this configuration was built for the configuration inputs of
            /// `inputs` (bitwise equal values).
            pub fn is_for(&self, inputs: &Inputs) -> bool {
                let key = SensitivityConfiguration::key(inputs);
                let mut same = true;
                for i in 0..NZ {
                    same &= key[i].to_bits() == self.key[i].to_bits();
                }
                same
            }
            /// The partial [`ParamSensitivities`] at `(q, u, inputs)`; `self` must be built
            /// for the configuration inputs of `inputs` (checked in debug builds).
            pub fn param_sensitivities(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> ParamSensitivities {
                debug_assert!(self.is_for(inputs), "configuration built for other inputs");
                let r_c_o = attitude(q);
                let mut s = ParamSensitivities {
                    df_dp: [[0.0; NS]; NU],
                    dm_dp: [[[0.0; NU]; NU]; NS],
                };
                #(#unpack)*
                s
            }
        }
        #(#programs)*
        /// The partial derivatives of `f` and `M` with respect to [`SENSITIVITY_PARAMS`] at
        /// `(q, u, inputs)` ([`ParamSensitivities`]), from the parameters
        /// ([`SensitivityConfiguration::param_sensitivities`] reuses its parts).
        pub fn param_sensitivities(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> ParamSensitivities {
            SensitivityCoefficients::new(p).configuration(inputs).param_sensitivities(q, u, inputs)
        }
    }
}

/// Each part's per-call program and the code that unpacks its outputs into
/// `ParamSensitivities` (`s`) in `SensitivityConfiguration::param_sensitivities`.
fn part_programs(
    s: &Sensitivities,
    parts: &[Levels],
    nu: usize,
    cn: &[usize],
) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let ranges = s.parts();
    let fn_ids: Vec<Ident> = (0..parts.len())
        .map(|g| ident(&format!("param_sensitivities_c{g}")))
        .collect();
    let c_ids: Vec<Ident> = (0..parts.len()).map(|g| ident(&format!("c{g}"))).collect();
    let mut programs = Vec::new();
    let mut unpack = Vec::new();
    for (g, (l, r)) in parts.iter().zip(&ranges).enumerate() {
        let n_out = nu * r.len() + r.len() * nu * (nu + 1) / 2;
        let outs = outputs(n_out);
        let (f, c, call) = (&fn_ids[g], &c_ids[g], &l.call);
        let cng = cn[g];
        programs.push(quote! {
            fn #f(q: &[f64; NQ], u: &[f64; NU], r_c_o: &[[f64; 3]; 3], inputs: &Inputs, c: &[f64; #cng]) -> [f64; #n_out] {
                let _ = (q, u, r_c_o, inputs, c);
                #call
                [#(#outs),*]
            }
        });
        let (a, b) = (r.start, r.end);
        unpack.push(quote! {
            {
                let o = #f(q, u, &r_c_o, inputs, &self.#c);
                let mut k = 0;
                for r in 0..NU {
                    for j in #a..#b {
                        s.df_dp[r][j] = o[k];
                        k += 1;
                    }
                }
                for j in #a..#b {
                    for r in 0..NU {
                        for c in r..NU {
                            s.dm_dp[j][r][c] = o[k];
                            s.dm_dp[j][c][r] = o[k];
                            k += 1;
                        }
                    }
                }
                debug_assert!(k == #n_out);
            }
        });
    }
    (programs, unpack)
}

/// `ParamChain`: `D = d(resolved)/d(given)` within the set, from the derived
/// parameters' formulas.
fn chain_items(s: &Sensitivities) -> Result<TokenStream> {
    let mut rows = Vec::new();
    for c in &s.chain {
        let (j, k) = (c.param, c.index);
        let mut terms = Vec::new();
        for (i, d) in &c.partials {
            let e = formula(d, &|n| {
                let id = ident(n);
                quote!(p.#id)
            })?;
            terms.push(quote!(#e * d[#i][t]));
        }
        rows.push(quote! {
            if !given[#k] {
                for t in 0..NS {
                    if t != #j {
                        d[#j][t] = 0.0 #(+ #terms)*;
                    }
                }
            }
        });
    }
    Ok(quote! {
        /// `D[i][j] = d p_i / d p_j` for `p_i`, `p_j` in [`SENSITIVITY_PARAMS`]: how the
        /// resolved parameters move with the given ones ([`Params::from_partial`]). Column
        /// `j` is a step in parameter `j` set to its value, every derived parameter that
        /// was not given following its formula (a step in `rho` moves `m1..m6`, `m_rov`);
        /// for a derived parameter `j` that was not given, the step sets it free.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct ParamChain {
            d: [[f64; NS]; NS],
        }
        impl ParamChain {
            /// The chain of the parameters `p`, resolved from those with `given[i]` true
            /// (in [`Params::NAMES`] order; a derived parameter given is independent).
            pub fn new(given: &[bool; Params::COUNT], p: &Params) -> ParamChain {
                let _ = (given, p);
                let mut d = [[0.0; NS]; NS];
                for t in 0..NS {
                    d[t][t] = 1.0;
                }
                #(#rows)*
                ParamChain { d }
            }
            /// `D` as `d[i][j]`.
            pub fn matrix(&self) -> &[[f64; NS]; NS] {
                &self.d
            }
            /// The total derivatives from the partial ones: `df/dp . D`, `dM/dp . D`.
            pub fn total(&self, s: &ParamSensitivities) -> ParamSensitivities {
                let mut out = ParamSensitivities {
                    df_dp: [[0.0; NS]; NU],
                    dm_dp: [[[0.0; NU]; NU]; NS],
                };
                for t in 0..NS {
                    for i in 0..NS {
                        let w = self.d[i][t];
                        if w == 0.0 {
                            continue;
                        }
                        for r in 0..NU {
                            out.df_dp[r][t] += s.df_dp[r][i] * w;
                            for c in 0..NU {
                                out.dm_dp[t][r][c] += s.dm_dp[i][r][c] * w;
                            }
                        }
                    }
                }
                out
            }
        }
    })
}
