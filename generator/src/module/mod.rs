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
mod jacobian_items;
mod sources;
mod stage;
mod types;
mod unstaged;

pub use types::doc_text;
pub use unstaged::{from_params_aliases, mass_and_forcing};

use crate::emit::{HEADER, format_text};
use crate::error::Result;
use crate::front::Model;
use crate::kane::Equations;
use crate::optimize::{OpCount, Settings};
use functions::{AttitudeBodies, Items, MassLayout};
use proc_macro2::TokenStream;
use quote::quote;
use stage::Stager;
use std::time::{Duration, Instant};
use symbolica::prelude::*;

/// A generated module and what it cost.
pub struct Module {
    /// File contents, being formatted on another thread ([`Formatting::wait`]).
    pub text: Formatting,
    /// Operation count per function and level.
    pub ops: Vec<(String, OpCount)>,
    /// Time spent in Symbolica's optimizer.
    pub optimize: Duration,
    /// Time spent emitting and formatting.
    pub emit: Duration,
    /// True when the module implements `model::Vehicle` (its `Model`).
    pub vehicle: bool,
}

/// Emit the module of `model`.
pub fn generate(model: &Model, eq: &Equations, settings: Settings) -> Result<Module> {
    let src = sources::sources(model, eq);
    let (nq, nu) = (model.coordinates.len(), model.speeds.len());
    let kinds = model.symbol_kinds();
    let is_param = |x: Symbol| kinds.is_fixed(x);
    let mut st = Stager::new(eq, &src, kinds.clone(), settings);

    // M: the upper triangle, mirrored.
    let layout = MassLayout::new(nu);
    let upper = eq.mass_upper();
    let config = crate::configuration::of_model(model, eq);
    let m = st.with_coefficients("mass_matrix", &upper)?;
    let t_emit = Instant::now();
    let mass = functions::mass_items(&m, &layout);
    let attitude = eq.attitude.is_some();

    // f at its levels; the configuration level exists when M depends on inputs only.
    let (f_coefficients, f_configured, core) = match &config {
        Some(cfg) => {
            let f = st.with_configuration("forcing", &eq.forcing, cfg, &m.hoisted)?;
            let core = functions::forcing_core_configured(&f, attitude, nu);
            (f.coefficients.clone(), Some(f), core)
        }
        None => {
            let f = st.with_coefficients("forcing", &eq.forcing)?;
            let core = functions::forcing_core_plain(&f.call, f.coefficients.len, attitude, nu);
            (f.coefficients, None, core)
        }
    };
    let joint_fn = {
        let t = Instant::now();
        let outs = mass_and_forcing(eq);
        let c = unstaged::compile_from_params(eq, &outs, &is_param, settings)?;
        st.optimize += t.elapsed();
        let emit = |c: &crate::optimize::Compiled| {
            crate::emit::body(c, &src).map_err(|e| e.in_function("mass_matrix_and_forcing"))
        };
        let (mut body, mut n) = emit(&c)?;
        // A small program is also compiled from the names as derived, and
        // kept when that is shorter (pendulum4: 226, not 232 with the
        // coefficient split). Past a few hundred operations the split always
        // won (MAARCO: 1728 against 2854), and the second compile would cost
        // regeneration tens of milliseconds.
        const TRY_AS_DERIVED: usize = 500;
        if n.total() <= TRY_AS_DERIVED {
            let t = Instant::now();
            let aliases = unstaged::from_params_aliases(eq, &outs);
            let c = crate::optimize::compile_aliased(
                "mass_matrix_and_forcing",
                &aliases,
                &outs,
                settings,
            )?;
            st.optimize += t.elapsed();
            let (b, k) = emit(&c)?;
            if k.total() < n.total() {
                (body, n) = (b, k);
            }
        }
        st.ops.push(("mass_matrix_and_forcing".into(), n));
        unstaged::item(&body, &layout)
    };
    let kin_body = st.direct("kinematics", &eq.kinematics)?;
    let forcing = match &eq.attitude {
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
    let methods = Items::default()
        .and(mass.clone_methods())
        .and(forcing.clone_methods());
    let coefficients = functions::coefficients_items(
        m.coefficients.len,
        &f_coefficients,
        &methods.coefficients,
        config.is_some(),
    );
    let cfg_items = match (&config, &f_configured) {
        (Some(cfg), Some(f)) => functions::configuration_items(
            cfg,
            f,
            &layout,
            (m.coefficients.len, f.coefficients.len),
            &methods.configuration,
        ),
        _ => TokenStream::new(),
    };
    let (mass_fn, forcing_rest) = (mass.free, forcing.free);
    let kin_fn = functions::kinematics_item(&kin_body, nq);
    let layout_fn = {
        let outs = layout_outputs(model, eq);
        let body = st.direct("layout", &outs)?;
        functions::layout_item(&body, model.bodies.len(), model.particles.len())
    };
    let config_inputs: Vec<String> = config
        .as_ref()
        .map(|c| c.inputs.clone())
        .unwrap_or_default();
    let info = types::info_tokens(model, &config_inputs)?;
    let is_vehicle = crate::jacobian::is_vehicle(model, eq, config.is_some());
    let (vehicle, jacobian_fns) = match (is_vehicle, &eq.jacobians, &config) {
        (true, Some(j), Some(cfg)) => {
            let levels = st.levels("jacobians", &j.outputs(), cfg)?;
            let sizes = jacobian_items::Sizes {
                nq,
                nu,
                nw: crate::jacobian::input_scalars(model).len(),
                configuration: j.configuration.clone(),
            };
            (
                functions::vehicle_items(model.params.len()),
                jacobian_items::jacobian_items(&levels, &sizes),
            )
        }
        (true, _, _) => {
            return Err(crate::error::Error::emit(format!(
                "model `{}`: a vehicle needs its Jacobians (derive it with `jacobian::derive_with_jacobians`)",
                model.name
            )));
        }
        _ => (TokenStream::new(), TokenStream::new()),
    };
    let params = types::params_tokens(model)?;
    let inputs = types::inputs_tokens(model)?;
    let coords = model.coordinates.join(", ");
    let speeds = model.speeds.join(", ");
    let q_doc = format!(" Number of generalized coordinates: `q = ({coords})`.");
    let u_doc = format!(" Number of generalized speeds: `u = ({speeds})`.");
    let file = quote! {
        #![allow(non_snake_case, clippy::all, clippy::pedantic, unused_parens, unused_mut, unused_assignments)]
        #[allow(unused_imports)]
        use crate::math::{sin_cos, sqrt};
        #[doc = #q_doc]
        pub const NQ: usize = #nq;
        #[doc = #u_doc]
        pub const NU: usize = #nu;
        #info
        #params
        #inputs
        #mass_fn
        #coefficients
        #cfg_items
        #forcing_rest
        #joint_fn
        #kin_fn
        #layout_fn
        #jacobian_fns
        #vehicle
    };
    let header = header::header(&model.doc, &st.ops);
    let text = Formatting::start(format!("//! {HEADER}.\n{header}\n"), file);
    Ok(Module {
        text,
        ops: st.ops,
        optimize: st.optimize,
        emit: t_emit.elapsed(),
        vehicle: is_vehicle,
    })
}

/// A module's text being formatted (syn and prettyplease) on its own thread,
/// while Symbolica, which allows one thread, goes on with the next model.
pub struct Formatting(std::thread::JoinHandle<Result<String>>);

impl Formatting {
    fn start(head: String, file: TokenStream) -> Formatting {
        // Tokens are not `Send`; their text is.
        let tokens = file.to_string();
        Formatting(std::thread::spawn(move || {
            let text = format_text(&tokens)?;
            Ok(format!("{head}{text}"))
        }))
    }

    /// The formatted file.
    pub fn wait(self) -> Result<String> {
        self.0
            .join()
            .unwrap_or_else(|_| Err(crate::error::Error::emit("the formatting thread panicked")))
    }
}

/// The outputs of `layout`: per body its position, rotation (rows) and size,
/// then every particle's position.
fn layout_outputs(model: &Model, eq: &Equations) -> Vec<Atom> {
    let mut outs = Vec::new();
    for (k, b) in model.bodies.iter().enumerate() {
        outs.extend(eq.layout.positions[k].iter().cloned());
        outs.extend(eq.layout.rotations[k].iter().flatten().cloned());
        match &b.shape {
            crate::front::Shape::Ellipsoid(axes) => outs.extend(axes.iter().cloned()),
            crate::front::Shape::Cylinder { radius, length, .. } => {
                outs.extend([radius.clone(), length.clone(), Atom::num(0)])
            }
        }
    }
    for p in &eq.layout.particles {
        outs.extend(p.iter().cloned());
    }
    outs
}
