//! The generated functions' items: `mass_matrix` at its levels, `Coefficients`,
//! `Configuration`, `forcing` at its levels (from `q` or from an attitude),
//! `attitude`, `kinematics`.

use super::stage::{Part, WithCoefficients, WithConfiguration};
use crate::backend::emit::outputs;
use crate::derive::configuration::Configuration;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// The upper triangle of `M` as a flat list, and where each entry of the full
/// matrix is in it.
pub struct MassLayout {
    /// Number of speeds.
    pub nu: usize,
    /// `slot[r][s]`: index of `M[r][s]` (= `M[s][r]`) in the flat list.
    pub slot: Vec<Vec<usize>>,
    /// Number of entries of the upper triangle.
    pub len: usize,
}

impl MassLayout {
    /// The layout of an `nu` x `nu` symmetric matrix.
    #[allow(clippy::needless_range_loop)] // (r, s) and (i, j) are matrix positions
    pub fn new(nu: usize) -> MassLayout {
        let mut slot = vec![vec![0usize; nu]; nu];
        let mut len = 0;
        for r in 0..nu {
            for s in r..nu {
                slot[r][s] = len;
                slot[s][r] = len;
                len += 1;
            }
        }
        MassLayout { nu, slot, len }
    }

    /// `[[o.., ..], ..]`: the rows of the full matrix from the outputs `o0..`.
    fn rows(&self, entry: impl Fn(usize) -> TokenStream) -> Vec<TokenStream> {
        (0..self.nu)
            .map(|r| {
                let row: Vec<TokenStream> = (0..self.nu).map(|s| entry(self.slot[r][s])).collect();
                quote!([#(#row),*])
            })
            .collect()
    }
}

/// A private coefficient function `fn name(p: &Params) -> [f64; n]`.
pub fn coefficient_fn(name: &str, part: &Part) -> TokenStream {
    let (id, n, stmts) = (ident(name), part.len, &part.stmts);
    quote! {
        fn #id(p: &Params) -> [f64; #n] {
            let _ = p;
            #stmts
        }
    }
}

/// `mass_matrix` from `Params`, and its method of `Coefficients`.
pub fn mass_items(m: &WithCoefficients, layout: &MassLayout) -> Items {
    let coeff_fn = coefficient_fn("mass_coefficients", &m.coefficients);
    let m_n = m.coefficients.len;
    let body = &m.call;
    let outs = outputs(layout.len);
    let rows = layout.rows(|k| outs[k].clone());
    Items {
        free: quote! {
            #coeff_fn
            fn mass_matrix_k(q: &[f64; NQ], inputs: &Inputs, k: &[f64; #m_n]) -> [[f64; NU]; NU] {
                let _ = (q, inputs, k);
                #body
                [#(#rows),*]
            }
            /// The mass matrix `M` of `M u' = f` (symmetric, positive definite), from the
            /// parameters ([`Coefficients::mass_matrix`] reuses their part).
            pub fn mass_matrix(q: &[f64; NQ], inputs: &Inputs, p: &Params) -> [[f64; NU]; NU] {
                mass_matrix_k(q, inputs, &mass_coefficients(p))
            }
        },
        coefficients: quote! {
            /// [`mass_matrix`] with the parameter-only work already done.
            pub fn mass_matrix(&self, q: &[f64; NQ], inputs: &Inputs) -> [[f64; NU]; NU] {
                mass_matrix_k(q, inputs, &self.mass)
            }
        },
        configuration: TokenStream::new(),
    }
}

/// Generated items by where they go: free items of the module, methods of
/// `Coefficients`, methods of `Configuration`.
#[derive(Default)]
pub struct Items {
    /// Free functions and private helpers.
    pub free: TokenStream,
    /// Methods in `impl Coefficients`.
    pub coefficients: TokenStream,
    /// Methods in `impl Configuration`.
    pub configuration: TokenStream,
}

impl Items {
    /// The methods alone (the free items left out).
    pub fn clone_methods(&self) -> Items {
        Items {
            free: TokenStream::new(),
            coefficients: self.coefficients.clone(),
            configuration: self.configuration.clone(),
        }
    }

    /// Both sets of items, `self`'s first.
    pub fn and(mut self, other: Items) -> Items {
        self.free.extend(other.free);
        self.coefficients.extend(other.coefficients);
        self.configuration.extend(other.configuration);
        self
    }
}

/// `Coefficients` (both functions' parameter-only work) with its methods
/// (`methods`, and `configuration` for a model with one), and `forcing`'s
/// coefficient function.
pub fn coefficients_items(
    m_n: usize,
    forcing: &Part,
    methods: &TokenStream,
    configured: bool,
) -> TokenStream {
    let f_coeff_fn = coefficient_fn("forcing_coefficients", forcing);
    let f_n = forcing.len;
    let configuration = if configured {
        quote! {
            /// The [`Configuration`] of `inputs` (only its [`Configuration::INPUTS`] are
            /// read): `Configuration::new(inputs, self)`.
            pub fn configuration(&self, inputs: &Inputs) -> Configuration {
                Configuration::new(inputs, self)
            }
        }
    } else {
        TokenStream::new()
    };
    quote! {
        /// The parameter-only quantities of [`mass_matrix`] and [`forcing`], computed
        /// once per parameter set: its methods then do only the work that depends on
        /// the state and the inputs.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Coefficients {
            mass: [f64; #m_n],
            forcing: [f64; #f_n],
        }
        impl Coefficients {
            /// The coefficients of the parameters `p`.
            pub fn new(p: &Params) -> Coefficients {
                Coefficients { mass: mass_coefficients(p), forcing: forcing_coefficients(p) }
            }
            #methods
            #configuration
        }
        #f_coeff_fn
    }
}

/// `Configuration` with its key, `M` and `forcing`'s configuration part.
pub fn configuration_items(
    cfg: &Configuration,
    f: &WithConfiguration,
    layout: &MassLayout,
    (m_n, f_n): (usize, usize),
    methods: &TokenStream,
) -> TokenStream {
    let nk = cfg.inputs.len();
    let nm = layout.len;
    let cn = f.configuration.len;
    let key_names: Vec<&str> = cfg.inputs.iter().map(String::as_str).collect();
    let key_ids: Vec<Ident> = key_names.iter().map(|s| ident(s)).collect();
    let listed = cfg
        .inputs
        .iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ");
    let cfg_doc = format!(
        " The quantities that change only with the configuration inputs {listed} (all that `M` depends on) and the parameters: `M` itself and the configuration-only part of `f`. Build one when those inputs change (a simulator refactors `M` then anyway) and call its methods."
    );
    let jo = outputs(f.joint.len);
    let (jm, jf) = jo.split_at(nm);
    let mi: Vec<usize> = (0..jm.len()).collect();
    let fi: Vec<usize> = (0..jf.len()).collect();
    let mrows = layout.rows(|k| quote!(m[#k]));
    let jstmts = &f.joint.stmts;
    let cstmts = &f.configuration.stmts;
    quote! {
        #[doc = #cfg_doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Configuration {
            key: [f64; #nk],
            mass: [f64; #nm],
            forcing: [f64; #cn],
        }
        impl Configuration {
            /// The inputs a configuration is built for, in [`Configuration::key`] order.
            pub const INPUTS: [&'static str; #nk] = [#(#key_names),*];
            /// The values of the [`Configuration::INPUTS`] in `inputs`.
            pub fn key(inputs: &Inputs) -> [f64; #nk] {
                [#(inputs.#key_ids),*]
            }
            /// The configuration of `inputs` (only its [`Configuration::INPUTS`] are read).
            pub fn new(inputs: &Inputs, k: &Coefficients) -> Configuration {
                let mut c = Configuration { key: [0.0; #nk], mass: [0.0; #nm], forcing: [0.0; #cn] };
                c.update(inputs, k);
                c
            }
            /// Rebuild this configuration for `inputs` in place (no copy of the struct).
            pub fn update(&mut self, inputs: &Inputs, k: &Coefficients) {
                self.key = Configuration::key(inputs);
                configuration_k(inputs, &k.mass, &k.forcing, self);
            }
            /// True when this configuration was built for the configuration inputs of
            /// `inputs` (bitwise equal values).
            pub fn is_for(&self, inputs: &Inputs) -> bool {
                let key = Configuration::key(inputs);
                let mut same = true;
                for i in 0..#nk {
                    same &= key[i].to_bits() == self.key[i].to_bits();
                }
                same
            }
            /// The mass matrix `M` of this configuration (equal to [`mass_matrix`]).
            pub fn mass_matrix(&self) -> [[f64; NU]; NU] {
                let m = &self.mass;
                [#(#mrows),*]
            }
            #methods
        }
        fn configuration_k(inputs: &Inputs, km: &[f64; #m_n], kf: &[f64; #f_n], out: &mut Configuration) {
            let _ = (inputs, km, kf);
            let [#(#jo),*] = { #jstmts };
            // Element by element: assigning whole arrays went through a copy.
            #(out.mass[#mi] = #jm;)*
            #(out.forcing[#fi] = #jf;)*
        }
        fn forcing_configuration_k(inputs: &Inputs, k: &[f64; #f_n]) -> [f64; #cn] {
            let _ = (inputs, k);
            #cstmts
        }
    }
}

/// How the per-call forcing is reached: its core function, the call from a
/// method of `Coefficients` (`self`) and the call from `Params` (`p`).
pub struct ForcingCore {
    /// The private core function.
    pub core: TokenStream,
    /// Its call in a method of `Coefficients`.
    pub from_k: TokenStream,
    /// Its call with `p: &Params` in scope.
    pub from_p: TokenStream,
}

/// The first argument of the per-call forcing: the attitude, or the coordinates, of
/// the number type `r` (`f64`, or the generic one).
fn first_argument(attitude: bool, r: TokenStream) -> (TokenStream, TokenStream) {
    if attitude {
        (quote!(r_c_o), quote!(&[[#r; 3]; 3]))
    } else {
        (quote!(q), quote!(&[#r; NQ]))
    }
}

/// The bound a body generic over `R: Real` needs besides `R: Real`: `f64` (inputs,
/// coefficients, literals) combined with `R`, and `f64`'s own operations, which the
/// clause would otherwise hide from the `f64`-only work.
fn f64_with_real() -> TokenStream {
    quote! {
        f64: core::ops::Add<R, Output = R> + core::ops::Sub<R, Output = R>
            + core::ops::Mul<R, Output = R> + core::ops::Div<R, Output = R>
            + core::ops::Add<Output = f64> + core::ops::Sub<Output = f64>
            + core::ops::Mul<Output = f64> + core::ops::Div<Output = f64>,
    }
}

/// The per-call forcing reading the configuration part (`c`): one body, generic over
/// the number type `R` of the state (`f64`, or `Lanes` of several states; the inputs
/// and the configuration stay `f64`), so the lanes cost no second copy of the body.
/// Each `let` takes its type from its operands: the work on inputs and coefficients
/// alone stays `f64`, done once for every lane. Inlined always: the batch compiles
/// the lanes into a function built for the CPU's vector registers, which only an
/// inlined body takes on.
pub fn forcing_core_configured(f: &WithConfiguration, attitude: bool, nu: usize) -> ForcingCore {
    let (first, first_ty) = first_argument(attitude, quote!(R));
    let f64_with_r = f64_with_real();
    let cn = f.configuration.len;
    let body = &f.call;
    let outs = outputs(nu);
    let core = quote! {
        #[inline(always)]
        fn forcing_c<R: Real>(#first: #first_ty, u: &[R; NU], inputs: &Inputs, c: &[f64; #cn]) -> [R; NU]
        where
            #f64_with_r
        {
            let _ = (#first, u, inputs, c);
            #body
            [#(#outs.into()),*]
        }
    };
    let from =
        |k: TokenStream| quote!(forcing_c(#first, u, inputs, &forcing_configuration_k(inputs, #k)));
    ForcingCore {
        core,
        from_k: from(quote!(&self.forcing)),
        from_p: from(quote!(&forcing_coefficients(p))),
    }
}

/// The per-call forcing reading the coefficients (`k`) only.
pub fn forcing_core_plain(
    call: &TokenStream,
    f_n: usize,
    attitude: bool,
    nu: usize,
) -> ForcingCore {
    let (first, first_ty) = first_argument(attitude, quote!(f64));
    let outs = outputs(nu);
    let core = quote! {
        fn forcing_k(#first: #first_ty, u: &[f64; NU], inputs: &Inputs, k: &[f64; #f_n]) -> [f64; NU] {
            let _ = (#first, u, inputs, k);
            #call
            [#(#outs),*]
        }
    };
    ForcingCore {
        core,
        from_k: quote!(forcing_k(#first, u, inputs, &self.forcing)),
        from_p: quote!(forcing_k(#first, u, inputs, &forcing_coefficients(p))),
    }
}

/// The attitude function and the per-call bodies that share its trigonometry.
pub struct AttitudeBodies {
    /// `R[C]O` from `q` (9 outputs).
    pub attitude: TokenStream,
    /// `R[C]O` and `q'` together (9 + NQ outputs).
    pub attitude_and_kinematics: TokenStream,
    /// Frame names `(frame, parent)`.
    pub frames: (String, String),
}

/// `forcing` and its variants for a model with an attitude frame: from
/// `Params`, as methods of `Coefficients` and (`configured`) of `Configuration`.
pub fn forcing_items_at_attitude(
    core: &ForcingCore,
    att: &AttitudeBodies,
    configured: bool,
    nq: usize,
) -> Items {
    let a = outputs(9);
    let [a0, a1, a2, a3, a4, a5, a6, a7, a8] = [
        &a[0], &a[1], &a[2], &a[3], &a[4], &a[5], &a[6], &a[7], &a[8],
    ];
    let (fr, pa) = (&att.frames.0, &att.frames.1);
    let att_doc = format!(
        " The attitude `{fr}[C]{pa}` (rows: `{fr}`'s unit vectors in `{pa}`; `{{v}}_{fr} = C {{v}}_{pa}`) from the coordinates."
    );
    let fa_doc = format!(
        " The forcing vector `f` with the attitude `{fr}[C]{pa}` given instead of read from `q`: `forcing(q, ..) == forcing_at_attitude(&attitude(q), ..)`. Use it to integrate the attitude as a quaternion."
    );
    let ak = outputs(9 + nq);
    let (ak_a, ak_k) = ak.split_at(9);
    let ak_rows: Vec<TokenStream> = (0..3)
        .map(|r| {
            let row = &ak_a[3 * r..3 * r + 3];
            quote!([#(#row),*])
        })
        .collect();
    let (a_body, ak_body) = (&att.attitude, &att.attitude_and_kinematics);
    let (forcing_core, from_p, from_k) = (&core.core, &core.from_p, &core.from_k);
    let f64_with_r = f64_with_real();
    let mut items = Items {
        free: quote! {
            #[doc = #att_doc]
            pub fn attitude(q: &[f64; NQ]) -> [[f64; 3]; 3] {
                let _ = q;
                #a_body
                [[#a0, #a1, #a2], [#a3, #a4, #a5], [#a6, #a7, #a8]]
            }
            #forcing_core
            #[doc = #fa_doc]
            pub fn forcing_at_attitude(r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                #from_p
            }
            /// The forcing vector `f` of `M u' = f`, from the parameters
            /// ([`Coefficients::forcing`] and [`Configuration::forcing`] reuse their parts).
            pub fn forcing(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                forcing_at_attitude(&attitude(q), u, inputs, p)
            }
        },
        coefficients: quote! {
            /// [`forcing_at_attitude`] with the parameter-only work already done.
            pub fn forcing_at_attitude(&self, r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs) -> [f64; NU] {
                #from_k
            }
            /// [`forcing`] with the parameter-only work already done.
            pub fn forcing(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> [f64; NU] {
                self.forcing_at_attitude(&attitude(q), u, inputs)
            }
        },
        configuration: TokenStream::new(),
    };
    if configured {
        items.free.extend(quote! {
            /// [`attitude`] and [`kinematics`] together, sharing their sines and cosines.
            pub fn attitude_and_kinematics(q: &[f64; NQ], u: &[f64; NU]) -> ([[f64; 3]; 3], [f64; NQ]) {
                let _ = (q, u);
                #ak_body
                ([#(#ak_rows),*], [#(#ak_k),*])
            }
        });
        items.configuration = quote! {
            /// [`forcing_at_attitude`] with the configuration-only work already done;
            /// `self` must be built for the configuration inputs of `inputs`
            /// ([`Configuration::is_for`], checked in debug builds).
            pub fn forcing_at_attitude(&self, r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs) -> [f64; NU] {
                self.forcing_at_attitude_lanes(r_c_o, u, inputs)
            }
            /// [`Configuration::forcing_at_attitude`] in the number type `R`: with `f64`
            /// the same function, with [`Lanes`] (or a vector-register type) several
            /// states at once, lane `i` of every argument and of the result state `i`'s,
            /// bit for bit its `f64` result (the inputs and this configuration shared).
            #[inline(always)]
            pub fn forcing_at_attitude_lanes<R: Real>(&self, r_c_o: &[[R; 3]; 3], u: &[R; NU], inputs: &Inputs) -> [R; NU]
            where
                #f64_with_r
            {
                debug_assert!(self.is_for(inputs), "configuration built for other inputs");
                forcing_c(r_c_o, u, inputs, &self.forcing)
            }
            /// [`forcing`] with the configuration-only work already done (see
            /// [`Configuration::forcing_at_attitude`]).
            pub fn forcing(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> [f64; NU] {
                self.forcing_at_attitude(&attitude(q), u, inputs)
            }
            /// [`Configuration::forcing`] and [`kinematics`] together: the Euler-angle
            /// state derivative's two generated parts, with the attitude's sines and
            /// cosines computed once.
            pub fn forcing_and_kinematics(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> ([f64; NU], [f64; NQ]) {
                let (r_c_o, qd) = attitude_and_kinematics(q, u);
                (self.forcing_at_attitude(&r_c_o, u, inputs), qd)
            }
        };
    }
    items
}

/// `forcing` and its variants for a model without an attitude frame.
pub fn forcing_items_plain(core: &ForcingCore, configured: bool) -> Items {
    let configuration = if configured {
        quote! {
            /// [`forcing`] with the configuration-only work already done; `self` must be
            /// built for the configuration inputs of `inputs` ([`Configuration::is_for`],
            /// checked in debug builds).
            pub fn forcing(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> [f64; NU] {
                debug_assert!(self.is_for(inputs), "configuration built for other inputs");
                forcing_c(q, u, inputs, &self.forcing)
            }
        }
    } else {
        TokenStream::new()
    };
    let (forcing_core, from_p, from_k) = (&core.core, &core.from_p, &core.from_k);
    Items {
        free: quote! {
            #forcing_core
            /// The forcing vector `f` of `M u' = f`, from the parameters
            /// ([`Coefficients::forcing`] reuses their part).
            pub fn forcing(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                #from_p
            }
        },
        coefficients: quote! {
            /// [`forcing`] with the parameter-only work already done.
            pub fn forcing(&self, q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs) -> [f64; NU] {
                #from_k
            }
        },
        configuration,
    }
}

/// `kinematics`.
pub fn kinematics_item(body: &TokenStream, nq: usize) -> TokenStream {
    let outs = outputs(nq);
    quote! {
        /// The kinematic differential equations `q' = W(q) u`.
        pub fn kinematics(q: &[f64; NQ], u: &[f64; NU]) -> [f64; NQ] {
            let _ = (q, u);
            #body
            [#(#outs),*]
        }
    }
}

/// `layout`: every body's pose and size and every particle's position, from
/// `body` (the statements of `nb * 15 + np * 3` outputs: per body its position,
/// rotation rows and size; then the particles).
pub fn layout_item(body: &TokenStream, nb: usize, np: usize) -> TokenStream {
    let o = outputs(nb * 15 + np * 3);
    let poses: Vec<TokenStream> = (0..nb)
        .map(|b| {
            let e = &o[15 * b..15 * b + 15];
            let (p, r, s) = (&e[0..3], &e[3..12], &e[12..15]);
            let (r0, r1, r2) = (&r[0..3], &r[3..6], &r[6..9]);
            quote!(crate::model::BodyPose {
                position: [#(#p),*],
                rotation: [[#(#r0),*], [#(#r1),*], [#(#r2),*]],
                size: [#(#s),*],
            })
        })
        .collect();
    let points: Vec<TokenStream> = (0..np)
        .map(|k| {
            let e = &o[15 * nb + 3 * k..15 * nb + 3 * k + 3];
            quote!([#(#e),*])
        })
        .collect();
    quote! {
        /// Where every body and particle is, for drawing: each body's centre of mass
        /// from its root point and `B[C]W` (working-frame components), with its size
        /// ([`INFO`]`.bodies`), and each particle's position; for a vehicle the root
        /// point is the chassis centre and `W` the chassis frame.
        pub fn layout(q: &[f64; NQ], inputs: &Inputs, p: &Params) -> ([crate::model::BodyPose; #nb], [[f64; 3]; #np]) {
            let _ = (q, inputs, p);
            #body
            ([#(#poses),*], [#(#points),*])
        }
    }
}

/// `Model`, the zero-sized handle that implements `crate::model::Vehicle` with
/// this module's functions.
pub fn vehicle_items(n_params: usize) -> TokenStream {
    let f64_with_r = f64_with_real();
    quote! {
        /// This model as a [`crate::model::Vehicle`]: for code generic over models.
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct Model;
        impl crate::model::Vehicle for Model {
            const INFO: crate::model::ModelInfo = INFO;
            type Params = Params;
            type Inputs = Inputs;
            type Coefficients = Coefficients;
            type Configuration = Configuration;
            type Jacobians = Jacobians;
            type SensitivityCoefficients = SensitivityCoefficients;
            type SensitivityConfiguration = SensitivityConfiguration;
            type Sensitivities = ParamSensitivities;
            type ParamChain = ParamChain;
            const SENSITIVITY_PARAMS: &'static [usize] = &SENSITIVITY_INDEX;
            fn params(values: &[Option<f64>]) -> Params {
                let mut v = [None; #n_params];
                for (slot, x) in v.iter_mut().zip(values) {
                    *slot = *x;
                }
                Params::from_partial(&v)
            }
            fn param_values(p: &Params, out: &mut [f64]) {
                for (slot, x) in out.iter_mut().zip(p.to_array()) {
                    *slot = x;
                }
            }
            fn input(inputs: &Inputs, k: usize) -> f64 {
                inputs.get(k)
            }
            fn set_input(inputs: &mut Inputs, k: usize, value: f64) {
                inputs.set(k, value)
            }
            fn coefficients(p: &Params) -> Coefficients {
                Coefficients::new(p)
            }
            fn configuration(inputs: &Inputs, k: &Coefficients) -> Configuration {
                Configuration::new(inputs, k)
            }
            fn update_configuration(c: &mut Configuration, inputs: &Inputs, k: &Coefficients) {
                c.update(inputs, k)
            }
            fn is_for(c: &Configuration, inputs: &Inputs) -> bool {
                c.is_for(inputs)
            }
            fn mass_matrix(c: &Configuration) -> [[f64; 6]; 6] {
                c.mass_matrix()
            }
            fn forcing_at_attitude(r_c_o: &[[f64; 3]; 3], u: &[f64; 6], inputs: &Inputs, c: &Configuration) -> [f64; 6] {
                c.forcing_at_attitude(r_c_o, u, inputs)
            }
            fn forcing_and_kinematics(q: &[f64; 6], u: &[f64; 6], inputs: &Inputs, c: &Configuration) -> ([f64; 6], [f64; 6]) {
                c.forcing_and_kinematics(q, u, inputs)
            }
            #[inline(always)]
            fn forcing_at_attitude_lanes<R: Real>(r_c_o: &[[R; 3]; 3], u: &[R; 6], inputs: &Inputs, c: &Configuration) -> [R; 6]
            where
                #f64_with_r
            {
                c.forcing_at_attitude_lanes(r_c_o, u, inputs)
            }
            fn attitude_and_kinematics(q: &[f64; 6], u: &[f64; 6]) -> ([[f64; 3]; 3], [f64; 6]) {
                attitude_and_kinematics(q, u)
            }
            fn kinematics(q: &[f64; 6], u: &[f64; 6]) -> [f64; 6] {
                kinematics(q, u)
            }
            fn attitude(q: &[f64; 6]) -> [[f64; 3]; 3] {
                attitude(q)
            }
            fn layout(inputs: &Inputs, p: &Params, bodies: &mut [crate::model::BodyPose], particles: &mut [[f64; 3]]) {
                let (b, pt) = layout(&[0.0; 6], inputs, p);
                for (slot, x) in bodies.iter_mut().zip(b) {
                    *slot = x;
                }
                for (slot, x) in particles.iter_mut().zip(pt) {
                    *slot = x;
                }
            }
            fn jacobians(q: &[f64; 6], u: &[f64; 6], inputs: &Inputs, p: &Params) -> Jacobians {
                jacobians(q, u, inputs, p)
            }
            fn sensitivity_coefficients(p: &Params) -> SensitivityCoefficients {
                SensitivityCoefficients::new(p)
            }
            fn sensitivity_configuration(inputs: &Inputs, k: &SensitivityCoefficients) -> SensitivityConfiguration {
                SensitivityConfiguration::new(inputs, k)
            }
            fn sensitivity_is_for(c: &SensitivityConfiguration, inputs: &Inputs) -> bool {
                c.is_for(inputs)
            }
            fn param_sensitivities_in(c: &SensitivityConfiguration, q: &[f64; 6], u: &[f64; 6], inputs: &Inputs) -> ParamSensitivities {
                c.param_sensitivities(q, u, inputs)
            }
            fn param_chain(given: &[bool], p: &Params) -> ParamChain {
                let mut g = [false; #n_params];
                for (slot, x) in g.iter_mut().zip(given) {
                    *slot = *x;
                }
                ParamChain::new(&g, p)
            }
            fn total_sensitivities(chain: &ParamChain, s: &ParamSensitivities) -> ParamSensitivities {
                chain.total(s)
            }
        }
    }
}
