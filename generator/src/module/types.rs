//! The generated `Params` and `Inputs` structs, with their names and defaults.

use crate::emit::{formula, lit, numeric};
use crate::error::{Error, Result};
use crate::expr::name_of;
use crate::model::Model;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use symbolica::prelude::*;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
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

/// `Params`: one field per parameter, its names, derived flags and defaults.
pub fn params_tokens(model: &Model) -> Result<TokenStream> {
    let n = model.params.len();
    let names: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    let ids: Vec<Ident> = names.iter().map(|s| ident(s)).collect();
    let derived: Vec<bool> = model.params.iter().map(|p| p.derived).collect();
    let mut fields = TokenStream::new();
    let mut resolve = TokenStream::new();
    for (k, p) in model.params.iter().enumerate() {
        let id = &ids[k];
        let shown = if p.derived {
            format!("default `{}`", p.default)
        } else {
            format!("default {}", numeric(&p.default).unwrap_or(f64::NAN))
        };
        let doc = format!(" {} ({shown}).", doc_text(&p.doc));
        fields.extend(quote!(#[doc = #doc] pub #id: f64,));
        for s in crate::expr::symbols_of(&p.default) {
            let nm = name_of(s);
            if s != Symbol::PI && !names[..k].contains(&nm.as_str()) {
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
        resolve.extend(quote!(let #id = match v[#k] { Some(x) => x, None => #default };));
    }
    let idx: Vec<usize> = (0..n).collect();
    Ok(quote! {
        /// The model's parameters (all symbolic in the derivation, so changing
        /// one needs no regeneration).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params { #fields }
        impl Params {
            /// Number of parameters.
            pub const COUNT: usize = #n;
            /// Parameter names, in field order.
            pub const NAMES: [&'static str; #n] = [#(#names),*];
            /// True for a parameter whose default is a formula of earlier ones.
            pub const DERIVED: [bool; #n] = [#(#derived),*];
            /// The parameters as an array, in [`Params::NAMES`] order.
            pub fn to_array(&self) -> [f64; #n] { [#(self.#ids),*] }
            /// Parameters from an array in [`Params::NAMES`] order.
            pub fn from_array(v: &[f64; #n]) -> Params { Params { #(#ids: v[#idx]),* } }
            /// Parameters from the given values, every `None` replaced by its
            /// default; a derived default uses the parameters as resolved so far.
            pub fn from_partial(v: &[Option<f64>; #n]) -> Params {
                #resolve
                Params { #(#ids),* }
            }
        }
        impl Default for Params {
            fn default() -> Self { Params::from_partial(&[None; #n]) }
        }
    })
}

/// `Inputs`: one field per input value and derivative (a 3-vector input: one array).
pub fn inputs_tokens(model: &Model) -> Result<TokenStream> {
    let mut fields = TokenStream::new();
    let mut defaults = TokenStream::new();
    for i in &model.inputs {
        if i.vector {
            let id = ident(&i.name);
            let doc = format!(" {}.", doc_text(&i.doc));
            fields.extend(quote!(#[doc = #doc] pub #id: [f64; 3],));
            defaults.extend(quote!(#id: [0.0; 3],));
            continue;
        }
        for (k, c) in i.chain.iter().enumerate() {
            let id = ident(c);
            let doc = match k {
                0 => format!(" {}.", doc_text(&i.doc)),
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
    Ok(quote! {
        /// The prescribed inputs ("specified" quantities) at one instant.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Inputs { #fields }
        impl Default for Inputs {
            fn default() -> Self { Inputs { #defaults } }
        }
    })
}
