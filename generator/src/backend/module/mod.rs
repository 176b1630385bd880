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
mod sensitivity_items;
mod sources;
mod stage;
mod types;
mod unstaged;

pub use types::doc_text;
pub use unstaged::{from_params_aliases, mass_and_forcing};

use crate::backend::emit::format_text;
use crate::backend::lines::Lines;
use crate::backend::optimize::{OpCount, Settings};
use crate::derive::jacobian::Jacobians;
use crate::derive::kane::Equations;
use crate::error::Result;
use crate::front::Model;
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

/// Emit the module of `model` (its Jacobians given for a vehicle). The text has
/// no generated-file line: `regenerate` writes it.
pub fn generate(
    model: &Model,
    eq: &Equations,
    jacobians: Option<&Jacobians>,
    settings: Settings,
) -> Result<Module> {
    let src = sources::sources(model, eq);
    let nq = model.coordinates.len();
    let mut st = Stager::new(eq, &src, model.symbol_kinds(), settings);
    let layout = MassLayout::new(model.speeds.len());
    let config = crate::derive::configuration::of_model(model, eq);
    let levels = mass_and_forcing_levels(&mut st, eq, config.as_ref(), &layout)?;
    let t_emit = Instant::now();
    let joint_fn = joint_item(&mut st, model, eq, &layout)?;
    let kin_body = st.direct("kinematics", &eq.kinematics)?;
    let forcing = forcing_items(&mut st, eq, &levels.core, config.is_some(), nq)?;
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
    let (vehicle, jacobian_fns, is_vehicle) =
        vehicle_items(&mut st, model, eq, jacobians, config.as_ref())?;
    let methods = Items::default()
        .and(levels.mass.clone_methods())
        .and(forcing.clone_methods());
    let coefficients = functions::coefficients_items(
        levels.mass_len,
        &levels.f_coefficients,
        &methods.coefficients,
        config.is_some(),
    );
    let cfg_items = match (&config, &levels.f_configured) {
        (Some(cfg), Some(f)) => functions::configuration_items(
            cfg,
            f,
            &layout,
            (levels.mass_len, f.coefficients.len),
            &methods.configuration,
        ),
        _ => TokenStream::new(),
    };
    let pieces = Pieces {
        info,
        mass_fn: levels.mass.free,
        coefficients,
        cfg_items,
        forcing_rest: forcing.free,
        joint_fn,
        kin_body,
        layout_fn,
        jacobian_fns,
        vehicle,
    };
    let file = file_tokens(model, pieces)?;
    let header = header::header(&model.doc, &st.ops);
    let text = Formatting::start(format!("{header}\n"), file, std::mem::take(&mut st.lines));
    Ok(Module {
        text,
        ops: st.ops,
        optimize: st.optimize,
        emit: t_emit.elapsed(),
        vehicle: is_vehicle,
    })
}

/// `M` per parameter set and `f` at its levels (the configuration level when
/// `M` depends on inputs only): the compiled parts the items are made of.
struct MassAndForcing {
    /// `mass_matrix`'s items.
    mass: Items,
    /// Number of `M`'s coefficients.
    mass_len: usize,
    /// `f`'s coefficient part.
    f_coefficients: stage::Part,
    /// `f` at three levels, when there is a configuration.
    f_configured: Option<stage::WithConfiguration>,
    /// How the per-call `f` is reached.
    core: functions::ForcingCore,
}

fn mass_and_forcing_levels(
    st: &mut Stager<'_>,
    eq: &Equations,
    config: Option<&crate::derive::configuration::Configuration>,
    layout: &MassLayout,
) -> Result<MassAndForcing> {
    // M: the upper triangle, mirrored.
    let m = st.with_coefficients("mass_matrix", &eq.mass_upper())?;
    let mass = functions::mass_items(&m, layout);
    let attitude = eq.attitude.is_some();
    let nu = layout.nu;
    let (f_coefficients, f_configured, core) = match config {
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
    Ok(MassAndForcing {
        mass,
        mass_len: m.coefficients.len,
        f_coefficients,
        f_configured,
        core,
    })
}

/// `mass_matrix_and_forcing`: `M` and `f` from `Params` as one program. A small
/// program is also compiled from the names as derived and kept when that is
/// shorter (for the short pendulums it is, by a few operations); past a few
/// hundred operations the coefficient split always wins by far (MAARCO: 1728
/// against 2854), and the second compile is not tried.
fn joint_item(
    st: &mut Stager<'_>,
    model: &Model,
    eq: &Equations,
    layout: &MassLayout,
) -> Result<TokenStream> {
    const TRY_AS_DERIVED: usize = 500;
    let kinds = model.symbol_kinds();
    let is_param = |x: Symbol| kinds.is_fixed(x);
    let t = Instant::now();
    let outs = mass_and_forcing(eq);
    let c = unstaged::compile_from_params(eq, &outs, &is_param, st.settings())?;
    st.optimize += t.elapsed();
    let (mut body, mut n) = st.emit_only("mass_matrix_and_forcing", &c)?;
    if n.total() <= TRY_AS_DERIVED {
        let t = Instant::now();
        let aliases = unstaged::from_params_aliases(eq, &outs);
        let c = crate::backend::optimize::compile_aliased(
            "mass_matrix_and_forcing",
            &aliases,
            &outs,
            st.settings(),
        )?;
        st.optimize += t.elapsed();
        let (b, k) = st.emit_only("mass_matrix_and_forcing", &c)?;
        if k.total() < n.total() {
            (body, n) = (b, k);
        }
    }
    st.ops.push(("mass_matrix_and_forcing".into(), n));
    Ok(unstaged::item(&body, layout))
}

/// `forcing` and its variants: from the attitude for a model with an attitude
/// frame (with `attitude` and `attitude_and_kinematics`), else from `q`.
fn forcing_items(
    st: &mut Stager<'_>,
    eq: &Equations,
    core: &functions::ForcingCore,
    configured: bool,
    nq: usize,
) -> Result<Items> {
    let Some(att) = &eq.attitude else {
        return Ok(functions::forcing_items_plain(core, configured));
    };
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
    Ok(functions::forcing_items_at_attitude(
        core, &bodies, configured, nq,
    ))
}

/// For a vehicle: the `model::Vehicle` impl, the Jacobians' and the parameter
/// sensitivities' items, and true.
fn vehicle_items(
    st: &mut Stager<'_>,
    model: &Model,
    eq: &Equations,
    jacobians: Option<&Jacobians>,
    config: Option<&crate::derive::configuration::Configuration>,
) -> Result<(TokenStream, TokenStream, bool)> {
    let is_vehicle = crate::derive::jacobian::is_vehicle(model, eq, config.is_some());
    match (is_vehicle, jacobians, config) {
        (true, Some(j), Some(cfg)) => {
            let levels = st.levels("jacobians", &j.outputs(), cfg)?;
            let sizes = jacobian_items::Sizes {
                nq: model.coordinates.len(),
                nu: model.speeds.len(),
                nw: crate::derive::jacobian::input_scalars(model).len(),
                configuration: j.configuration.clone(),
            };
            let jacobian_fns = jacobian_items::jacobian_items(&levels, &sizes);
            let s = j.parameters.as_ref().ok_or_else(|| {
                crate::error::Error::emit(format!(
                    "model `{}`: a vehicle needs its parameter sensitivities",
                    model.name
                ))
            })?;
            let parts = sensitivity_parts(st, s, cfg)?;
            let sensitivity_fns = sensitivity_items::sensitivity_items(
                s,
                &parts,
                model.speeds.len(),
                &j.configuration,
            )?;
            Ok((
                functions::vehicle_items(model.params.len()),
                quote! { #jacobian_fns #sensitivity_fns },
                true,
            ))
        }
        (true, _, _) => Err(crate::error::Error::emit(format!(
            "model `{}`: a vehicle needs its Jacobians (`crate::backend::equations` derives them)",
            model.name
        ))),
        _ => Ok((TokenStream::new(), TokenStream::new(), false)),
    }
}

/// The parameter sensitivities compiled in parts ([`crate::derive::sensitivity::PART`]
/// parameters each, `param_sensitivities_0`, `_1`, ...), their operation counts summed
/// into one entry per level, `param_sensitivities`.
fn sensitivity_parts(
    st: &mut Stager<'_>,
    s: &crate::derive::sensitivity::Sensitivities,
    cfg: &crate::derive::configuration::Configuration,
) -> Result<Vec<stage::Levels>> {
    let first = st.ops.len();
    let mut parts = Vec::new();
    for (g, cols) in s.parts().into_iter().enumerate() {
        parts.push(st.levels(
            &format!("param_sensitivities_{g}"),
            &s.outputs_of(cols),
            cfg,
        )?);
    }
    let compiled = st.ops.split_off(first);
    for level in ["", " configuration", " coefficients"] {
        let total = compiled
            .iter()
            .filter(|(n, _)| n.split_once(' ').map_or("", |(_, l)| l) == level.trim())
            .fold(OpCount::default(), |a, (_, c)| a.plus(c));
        st.ops.push((format!("param_sensitivities{level}"), total));
    }
    Ok(parts)
}

/// The module's items, as made.
struct Pieces {
    info: TokenStream,
    mass_fn: TokenStream,
    coefficients: TokenStream,
    cfg_items: TokenStream,
    forcing_rest: TokenStream,
    joint_fn: TokenStream,
    kin_body: TokenStream,
    layout_fn: TokenStream,
    jacobian_fns: TokenStream,
    vehicle: TokenStream,
}

/// The module's items in file order.
fn file_tokens(model: &Model, p: Pieces) -> Result<TokenStream> {
    let (nq, nu) = (model.coordinates.len(), model.speeds.len());
    let params = types::params_tokens(model)?;
    let inputs = types::inputs_tokens(model)?;
    let kin_fn = functions::kinematics_item(&p.kin_body, nq);
    let coords = model.coordinates.join(", ");
    let speeds = model.speeds.join(", ");
    let q_doc = format!(" Number of generalized coordinates: `q = ({coords})`.");
    let u_doc = format!(" Number of generalized speeds: `u = ({speeds})`.");
    let Pieces {
        info,
        mass_fn,
        coefficients,
        cfg_items,
        forcing_rest,
        joint_fn,
        layout_fn,
        jacobian_fns,
        vehicle,
        ..
    } = p;
    Ok(quote! {
        #![allow(non_snake_case, clippy::all, clippy::pedantic, unused_parens, unused_mut, unused_assignments)]
        #[allow(unused_imports)]
        use crate::math::{Lanes, Real, sin_cos, sqrt};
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
    })
}

/// A module's text being formatted (syn and prettyplease) on its own thread,
/// while Symbolica, which allows one thread, goes on with the next model.
pub struct Formatting(std::thread::JoinHandle<Result<String>>);

impl Formatting {
    fn start(head: String, file: TokenStream, lines: Lines) -> Formatting {
        // Tokens are not `Send`; their text is.
        let tokens = file.to_string();
        Formatting(std::thread::spawn(move || {
            let text = lines.place(&format_text(&tokens)?)?;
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
