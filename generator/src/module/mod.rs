//! One generated module per model: `Params`, `Inputs`, and the functions
//! `mass_matrix`, `forcing` (and `attitude`, `forcing_at_attitude` for a model
//! with an attitude frame) and `kinematics`, each at its levels (per parameter
//! set, per configuration, per call).
//!
//! [`generate`] runs the stages: `sources` (where each symbol is read from),
//! `stage` (hoisting and Symbolica's optimizer, per level), then the items
//! (`types`, `functions`) and the `header` with the operation counts.

mod functions;
mod header;
mod sources;
mod stage;
mod types;

pub use types::doc_text;

use crate::configuration::configuration;
use crate::emit::{HEADER, format_file};
use crate::error::Result;
use crate::expr::name_of;
use crate::kane::Equations;
use crate::model::Model;
use crate::optimize::{OpCount, Settings};
use functions::{AttitudeBodies, MassLayout};
use proc_macro2::TokenStream;
use quote::quote;
use stage::Stager;
use std::time::{Duration, Instant};
use symbolica::prelude::*;

/// A generated module and what it cost.
pub struct Module {
    /// File contents.
    pub text: String,
    /// Operation count per function and level.
    pub ops: Vec<(String, OpCount)>,
    /// Time spent in Symbolica's optimizer.
    pub optimize: Duration,
    /// Time spent emitting and formatting.
    pub emit: Duration,
}

/// Emit the module of `model`.
pub fn generate(model: &Model, eq: &Equations, settings: Settings) -> Result<Module> {
    let src = sources::sources(model, eq);
    let (nq, nu) = (model.coordinates.len(), model.speeds.len());
    let is_param = |x: Symbol| src.params.contains(&name_of(x));
    let mut st = Stager::new(eq, &src, settings);

    // M: the upper triangle, mirrored.
    let layout = MassLayout::new(nu);
    let upper: Vec<Atom> = (0..nu)
        .flat_map(|r| (r..nu).map(move |s| (r, s)))
        .map(|(r, s)| eq.mass_matrix[r][s].clone())
        .collect();
    let config = configuration(model, eq, &upper, &is_param);
    let m = st.with_coefficients("mass_matrix", &upper)?;
    let t_emit = Instant::now();
    let mass_fn = functions::mass_items(&m, &layout);
    let attitude = eq.attitude.is_some();

    // f at its levels; the configuration level exists when M depends on inputs only.
    let (f_coefficients, cfg_items, core) = match &config {
        Some(cfg) => {
            let f = st.with_configuration("forcing", &eq.forcing, cfg, &m.hoisted)?;
            let items = functions::configuration_items(
                cfg,
                &f,
                &layout,
                m.coefficients.len,
                f.coefficients.len,
            );
            let core = functions::forcing_core_configured(&f, attitude, nu);
            (f.coefficients, items, core)
        }
        None => {
            let f = st.with_coefficients("forcing", &eq.forcing)?;
            let core = functions::forcing_core_plain(&f.call, f.coefficients.len, attitude, nu);
            (f.coefficients, TokenStream::new(), core)
        }
    };
    let kin_body = st.direct("kinematics", &eq.kinematics)?;
    let coefficients = functions::coefficients_items(m.coefficients.len, &f_coefficients);
    let forcing_rest = match &eq.attitude {
        Some(att) => {
            let entries: Vec<Atom> = att.dcm.iter().flatten().cloned().collect();
            let a_body = st.direct("attitude", &entries)?;
            // The Euler-angle state derivative needs both the attitude and q' = W(q) u:
            // one body computes them with their sines and cosines shared.
            let mut both = entries.clone();
            both.extend(eq.kinematics.iter().cloned());
            let ak_body = st.direct("attitude_and_kinematics", &both)?;
            let bodies = AttitudeBodies {
                attitude: a_body,
                attitude_and_kinematics: ak_body,
                frames: att.frames.clone(),
            };
            functions::forcing_items_at_attitude(&core, &bodies, config.is_some(), nq)
        }
        None => functions::forcing_items_plain(&core, config.is_some()),
    };
    let kin_fn = functions::kinematics_item(&kin_body, nq);
    let params = types::params_tokens(model)?;
    let inputs = types::inputs_tokens(model)?;
    let coords = model.coordinates.join(", ");
    let speeds = model.speeds.join(", ");
    let q_doc = format!(" Number of generalized coordinates: `q = ({coords})`.");
    let u_doc = format!(" Number of generalized speeds: `u = ({speeds})`.");
    let file = quote! {
        #![allow(non_snake_case, clippy::all, clippy::pedantic, unused_parens)]
        #[allow(unused_imports)]
        use crate::math::{sin_cos, sqrt};
        #[doc = #q_doc]
        pub const NQ: usize = #nq;
        #[doc = #u_doc]
        pub const NU: usize = #nu;
        #params
        #inputs
        #mass_fn
        #coefficients
        #cfg_items
        #forcing_rest
        #kin_fn
    };
    let text = format_file(file)?;
    let header = header::header(&model.doc, &st.ops);
    Ok(Module {
        text: format!("//! {HEADER}.\n{header}\n{text}"),
        ops: st.ops,
        optimize: st.optimize,
        emit: t_emit.elapsed(),
    })
}
