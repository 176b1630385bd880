//! The generated `Params` and `Inputs` structs, with their names and defaults.

use crate::algebra::expr::name_of;
use crate::backend::emit::{formula, lit, numeric};
use crate::error::{Error, Result};
use crate::front::Model;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use symbolica::prelude::*;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// `description [unit]`, as the generated docs show a quantity.
fn with_unit(doc: &str, unit: &str) -> String {
    format!("{doc} [{unit}]")
}

/// A model's description text for a doc comment: unit brackets such as `[m]` escaped, so
/// rustdoc does not take them for links (links in backticks, `` [`x`] ``, stay links).
pub fn doc_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut in_link = 0usize;
    let chars: Vec<char> = s.chars().collect();
    for (k, &c) in chars.iter().enumerate() {
        match c {
            '[' if chars.get(k + 1) == Some(&'`') => {
                in_link += 1;
                out.push(c);
            }
            ']' if in_link > 0 => {
                in_link -= 1;
                out.push(c);
            }
            '[' | ']' => {
                out.push('\\');
                out.push(c);
            }
            _ => out.push(c),
        }
    }
    out
}

/// For each parameter, the derived parameters whose default formula uses it,
/// directly or through other derived ones, in declaration order.
fn dependents(model: &Model) -> Vec<Vec<usize>> {
    let n = model.params.len();
    let uses: Vec<Vec<usize>> = model
        .params
        .iter()
        .map(|p| {
            let names: Vec<String> = crate::algebra::expr::symbols_of(&p.default)
                .into_iter()
                .map(name_of)
                .collect();
            (0..n)
                .filter(|&j| names.contains(&model.params[j].name))
                .collect()
        })
        .collect();
    (0..n)
        .map(|k| {
            let mut reach = vec![false; n];
            reach[k] = true;
            // Formulas use earlier parameters only: one pass in order suffices.
            for j in 0..n {
                if uses[j].iter().any(|&i| reach[i]) {
                    reach[j] = true;
                }
            }
            (0..n).filter(|&j| j != k && reach[j]).collect()
        })
        .collect()
}

/// The doc line of a `Params` field: what it is, its default, and what a
/// plain write of it does to the parameters derived from it.
fn param_doc(model: &Model, k: usize, dependents: &[usize]) -> String {
    let p = &model.params[k];
    let shown = if p.derived {
        format!("default `{}`", p.default)
    } else {
        format!("default {}", numeric(&p.default).unwrap_or(f64::NAN))
    };
    let mut doc = format!(" {} ({shown}).", doc_text(&with_unit(&p.doc, &p.unit)));
    if !dependents.is_empty() {
        let names: Vec<String> = dependents
            .iter()
            .map(|&j| format!("`{}`", model.params[j].name))
            .collect();
        doc.push_str(&format!(
            " Derived from it unless given: {}; writing this field leaves them as they are (set it with [`Params::builder`] to have them follow).",
            names.join(", ")
        ));
    }
    doc
}

/// Parameter `k`'s field of `Params`, its line of `from_partial` (given, or its
/// default) and its setter of `ParamsBuilder`.
fn param_items(
    model: &Model,
    k: usize,
    dependents: &[usize],
) -> Result<(TokenStream, TokenStream, TokenStream)> {
    let p = &model.params[k];
    let id = ident(&p.name);
    if BUILDER_METHODS.contains(&p.name.as_str()) {
        return Err(Error::emit(format!(
            "parameter `{}`: the name is taken by a method of the generated `ParamsBuilder`",
            p.name
        )));
    }
    let doc = param_doc(model, k, dependents);
    let field = quote!(#[doc = #doc] pub #id: f64,);
    let set_doc = if p.derived {
        format!(
            " Set `{}` to `value` instead of deriving it from `{}`.",
            p.name, p.default
        )
    } else if dependents.is_empty() {
        format!(" Set `{}` to `value`.", p.name)
    } else {
        format!(
            " Set `{}` to `value`; the parameters derived from it follow unless set too.",
            p.name
        )
    };
    let setter = quote! {
        #[doc = #set_doc]
        pub fn #id(mut self, value: f64) -> ParamsBuilder {
            self.given[#k] = Some(value);
            self
        }
    };
    for s in crate::algebra::expr::symbols_of(&p.default) {
        let nm = name_of(s);
        if s != Symbol::PI && !model.params[..k].iter().any(|q| q.name == nm) {
            return Err(Error::emit(format!(
                "parameter `{}`: its default uses `{nm}`, which is not an earlier parameter",
                p.name
            )));
        }
    }
    let default = if p.derived {
        formula(&p.default, &|s| {
            let i = ident(s);
            quote!(#i)
        })?
    } else {
        lit(numeric(&p.default).ok_or_else(|| {
            Error::emit(format!("parameter `{}`: default is not a number", p.name))
        })?)
    };
    let resolve = quote!(let #id = match v[#k] { Some(x) => x, None => #default };);
    Ok((field, resolve, setter))
}

/// Names a parameter may not have: the methods of the generated `ParamsBuilder`.
const BUILDER_METHODS: [&str; 2] = ["new", "build"];

/// `Params`: one field per parameter, its names, derived flags and defaults,
/// and `ParamsBuilder`, the by-name way to set some and derive the rest.
pub fn params_tokens(model: &Model) -> Result<TokenStream> {
    let n = model.params.len();
    let names: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    let ids: Vec<Ident> = names.iter().map(|s| ident(s)).collect();
    let derived: Vec<bool> = model.params.iter().map(|p| p.derived).collect();
    let dependents = dependents(model);
    let mut fields = TokenStream::new();
    let mut resolve = TokenStream::new();
    let mut setters = TokenStream::new();
    for (k, dependents) in dependents.iter().enumerate() {
        let (field, default, setter) = param_items(model, k, dependents)?;
        fields.extend(field);
        resolve.extend(default);
        setters.extend(setter);
    }
    let idx: Vec<usize> = (0..n).collect();
    let first = names.first().copied().unwrap_or("NAME");
    let struct_doc = if derived.iter().any(|&d| d) {
        format!(
            " Some defaults are formulas of other parameters ([`Params::DERIVED`]). [`Params::builder`] sets parameters by name and derives the others from them; a plain field write (`p.{first} = value`) changes that field alone and leaves the parameters derived from it at their old values."
        )
    } else {
        " Every default is a number: no parameter is derived from others.".to_string()
    };
    let builder_doc = format!(
        " Parameters set by name, every other one its default, the derived ones computed from those given: `Params::builder().{first}(value).build()`."
    );
    Ok(quote! {
        /// The model's parameters (all symbolic in the derivation, so changing
        /// one needs no regeneration).
        ///
        #[doc = #struct_doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params { #fields }
        impl Params {
            /// Number of parameters.
            pub const COUNT: usize = #n;
            /// Parameter names, in field order.
            pub const NAMES: [&'static str; #n] = [#(#names),*];
            /// True for a parameter whose default is a formula of earlier ones.
            pub const DERIVED: [bool; #n] = [#(#derived),*];
            #[doc = #builder_doc]
            pub fn builder() -> ParamsBuilder {
                ParamsBuilder::new()
            }
            /// The parameters as an array, in [`Params::NAMES`] order.
            pub fn to_array(&self) -> [f64; #n] { [#(self.#ids),*] }
            /// Parameters from an array in [`Params::NAMES`] order, used as they are
            /// (nothing derived).
            pub fn from_array(v: &[f64; #n]) -> Params { Params { #(#ids: v[#idx]),* } }
            /// Parameters from the given values in [`Params::NAMES`] order, every `None`
            /// replaced by its default; a derived default uses the parameters as
            /// resolved so far ([`Params::builder`] is the same by name).
            pub fn from_partial(v: &[Option<f64>; #n]) -> Params {
                #resolve
                Params { #(#ids),* }
            }
        }
        impl Default for Params {
            fn default() -> Self { Params::from_partial(&[None; #n]) }
        }
        /// Parameters given by name ([`Params::builder`]): [`ParamsBuilder::build`]
        /// fills in the others, the derived ones from their formulas of the
        /// parameters as given.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct ParamsBuilder {
            given: [Option<f64>; #n],
        }
        impl Default for ParamsBuilder {
            fn default() -> Self { ParamsBuilder::new() }
        }
        impl ParamsBuilder {
            /// Nothing given yet: every parameter at its default.
            pub fn new() -> ParamsBuilder {
                ParamsBuilder { given: [None; #n] }
            }
            #setters
            /// The parameters: those given, the others from their defaults (the derived
            /// ones from the parameters as given).
            pub fn build(&self) -> Params {
                Params::from_partial(&self.given)
            }
        }
    })
}

/// `Inputs`: one field per input value and derivative (a 3-vector input: one array).
pub fn inputs_tokens(model: &Model) -> Result<TokenStream> {
    let mut fields = TokenStream::new();
    let mut defaults = TokenStream::new();
    for i in &model.inputs {
        if i.is_vector() {
            let id = ident(&i.name);
            let doc = format!(" {}.", doc_text(&with_unit(&i.doc, &i.unit)));
            fields.extend(quote!(#[doc = #doc] pub #id: [f64; 3],));
            defaults.extend(quote!(#id: [0.0; 3],));
            continue;
        }
        for (k, c) in i.chain.iter().enumerate() {
            let id = ident(c);
            let doc = match k {
                0 => format!(" {}.", doc_text(&with_unit(&i.doc, &i.unit))),
                1 => format!(" First time derivative of `{}`.", i.name),
                _ => format!(" Second time derivative of `{}`.", i.name),
            };
            let d = if k == 0 {
                lit(numeric(&i.default).ok_or_else(|| {
                    Error::emit(format!("input `{}`: default is not a number", i.name))
                })?)
            } else {
                lit(0.0)
            };
            fields.extend(quote!(#[doc = #doc] pub #id: f64,));
            defaults.extend(quote!(#id: #d,));
        }
    }
    let places = scalar_places(model);
    let n = places.len();
    let idx: Vec<usize> = (0..n).collect();
    Ok(quote! {
        /// The prescribed inputs ("specified" quantities) at one instant.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Inputs { #fields }
        impl Default for Inputs {
            fn default() -> Self { Inputs { #defaults } }
        }
        impl Inputs {
            /// Number of scalar inputs (`INFO.input_scalars`).
            pub const SCALARS: usize = #n;
            /// The scalar input `k` of `INFO.input_scalars` (0 when out of range).
            pub fn get(&self, k: usize) -> f64 {
                match k {
                    #(#idx => self.#places,)*
                    _ => 0.0,
                }
            }
            /// Set the scalar input `k` of `INFO.input_scalars` (ignored when out of range).
            pub fn set(&mut self, k: usize, value: f64) {
                let _ = value;
                match k {
                    #(#idx => self.#places = value,)*
                    _ => {}
                }
            }
        }
    })
}

/// The field of `Inputs` holding each scalar input, in `INFO.input_scalars` order.
fn scalar_places(model: &Model) -> Vec<TokenStream> {
    let mut out = Vec::new();
    for i in &model.inputs {
        if i.is_vector() {
            let id = ident(&i.name);
            for k in 0..3usize {
                out.push(quote!(#id[#k]));
            }
        } else {
            for c in &i.chain {
                let id = ident(c);
                out.push(quote!(#id));
            }
        }
    }
    out
}

/// A unit divided by seconds to the `k`th power: the unit of a `k`th derivative.
fn rate_unit(unit: &str, k: usize) -> String {
    match k {
        0 => unit.to_string(),
        1 => format!("{unit}/s"),
        _ => format!("{unit}/s^{k}"),
    }
}

/// `INFO`: the model's metadata (`crate::model::ModelInfo`).
pub fn info_tokens(model: &Model, configuration_inputs: &[String]) -> Result<TokenStream> {
    let params = param_infos(model)?;
    let (inputs, scalars) = input_infos(model)?;
    let states = |names: &[String], units: &[String]| -> Vec<TokenStream> {
        names
            .iter()
            .zip(units)
            .map(|(n, u)| quote!(crate::model::StateInfo { name: #n, unit: #u }))
            .collect()
    };
    let coordinates = states(&model.coordinates, &model.coordinate_units);
    let speeds = states(&model.speeds, &model.speed_units);
    let bodies = body_infos(model);
    let particles: Vec<&str> = model.particles.iter().map(|p| p.name.as_str()).collect();
    let flow_velocity = match &model.flow_velocity {
        None => quote!(None),
        Some(flow) => {
            let i = model
                .inputs
                .iter()
                .position(|i| &i.name == flow && i.is_vector())
                .ok_or_else(|| {
                    Error::emit(format!(
                        "model `{}`: the flow velocity `{flow}` is not a vector input",
                        model.name
                    ))
                })?;
            quote!(Some(#i))
        }
    };
    let (name, title) = (&model.name, &model.doc);
    Ok(quote! {
        /// The model's metadata: names, units, defaults and domains of its
        /// parameters and inputs, its state, its bodies.
        pub const INFO: crate::model::ModelInfo = crate::model::ModelInfo {
            name: #name,
            title: #title,
            params: &[#(#params),*],
            inputs: &[#(#inputs),*],
            input_scalars: &[#(#scalars),*],
            configuration_inputs: &[#(#configuration_inputs),*],
            coordinates: &[#(#coordinates),*],
            speeds: &[#(#speeds),*],
            bodies: &[#(#bodies),*],
            particles: &[#(#particles),*],
            flow_velocity: #flow_velocity,
        };
    })
}

/// `INFO.params`: each parameter's `ParamInfo`.
fn param_infos(model: &Model) -> Result<Vec<TokenStream>> {
    model
        .params
        .iter()
        .map(|p| {
            let (name, unit, doc, derived) = (&p.name, &p.unit, &p.doc, p.derived);
            let default = if p.derived {
                let f = p.default.to_string().replace('𝜋', "pi");
                quote!(crate::model::DefaultValue::Formula(#f))
            } else {
                let v = lit(numeric(&p.default).ok_or_else(|| {
                    Error::emit(format!("parameter `{}`: default is not a number", p.name))
                })?);
                quote!(crate::model::DefaultValue::Number(#v))
            };
            let domain = match p.domain {
                crate::front::Domain::Positive => quote!(Positive),
                crate::front::Domain::NonNegative => quote!(NonNegative),
                crate::front::Domain::Any => quote!(Any),
            };
            Ok(quote! {
                crate::model::ParamInfo {
                    name: #name,
                    unit: #unit,
                    description: #doc,
                    default: #default,
                    derived: #derived,
                    domain: crate::model::Domain::#domain,
                }
            })
        })
        .collect()
}

/// `INFO.inputs` and `INFO.input_scalars`: each input's `InputInfo`, and each
/// of its scalars' `ScalarInfo`.
fn input_infos(model: &Model) -> Result<(Vec<TokenStream>, Vec<TokenStream>)> {
    let mut inputs = Vec::new();
    let mut scalars = Vec::new();
    for (n, i) in model.inputs.iter().enumerate() {
        let default = numeric(&i.default)
            .ok_or_else(|| Error::emit(format!("input `{}`: default is not a number", i.name)))?;
        let first = scalars.len();
        let kind = match i.kind {
            crate::front::InputKind::Applied => quote!(crate::model::InputKind::Applied),
            crate::front::InputKind::Prescribed(d) => {
                quote!(crate::model::InputKind::Prescribed { derivatives: #d })
            }
            crate::front::InputKind::Vector => quote!(crate::model::InputKind::Vector),
        };
        if i.is_vector() {
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                let name = format!("{}_{axis}", i.name);
                let unit = &i.unit;
                scalars.push(quote! {
                    crate::model::ScalarInfo { name: #name, unit: #unit, input: #n, index: #k, default: 0.0 }
                });
            }
        } else {
            for (k, c) in i.chain.iter().enumerate() {
                let unit = rate_unit(&i.unit, k);
                let d = lit(if k == 0 { default } else { 0.0 });
                scalars.push(quote! {
                    crate::model::ScalarInfo { name: #c, unit: #unit, input: #n, index: #k, default: #d }
                });
            }
        }
        let count = scalars.len() - first;
        let (name, unit, doc, d) = (&i.name, &i.unit, &i.doc, lit(default));
        inputs.push(quote! {
            crate::model::InputInfo {
                name: #name,
                unit: #unit,
                description: #doc,
                kind: #kind,
                default: #d,
                first_scalar: #first,
                scalar_count: #count,
            }
        });
    }
    Ok((inputs, scalars))
}

/// `INFO.bodies`: each body's `BodyInfo`.
fn body_infos(model: &Model) -> Vec<TokenStream> {
    model
        .bodies
        .iter()
        .map(|b| {
            let (name, kind) = (&b.name, b.kind.as_str());
            let shape = match &b.shape {
                crate::front::Shape::Ellipsoid(_) => quote!(crate::model::ShapeKind::Ellipsoid),
                crate::front::Shape::Cylinder { axis, .. } => {
                    quote!(crate::model::ShapeKind::Cylinder { axis: #axis })
                }
            };
            quote!(crate::model::BodyInfo { name: #name, kind: #kind, shape: #shape })
        })
        .collect()
}
