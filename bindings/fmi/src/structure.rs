//! The model structure: which knowns each unknown depends on, for `<ModelStructure>` and
//! `fmi3GetVariableDependencies`. Found by evaluating the core, not kept by hand: at two
//! generic points (moving, tilted, in a current, the arms and masses off their defaults)
//! each known is moved by a finite step and every unknown whose value changes, in any
//! bit, depends on it. A dependency can only be missed if a real change cancelled
//! exactly at both points; an extra one (a rounding change without a real dependence)
//! is harmless, the standard reading a listed known as "may depend". The tests check the
//! lists against the exact derivatives.
//!
//! Knowns after initialization (outputs, derivatives): the continuous states, the
//! inputs, the parameters. In Initialization Mode (initial unknowns): the inputs and the
//! `initial="exact"` variables: the start values of `x, y, z, u1..u6`, the parameters and
//! the initial angles. The dynamics do not depend on time.

use crate::point::Point;
use crate::variables::{NX, Role, Variables};
use maarco_sim::attitude::quaternion;
use maarco_sim::vehicles::{Given, VehicleModel, Workspace};

/// One unknown and the value references of the knowns it depends on (ascending).
pub type Dependencies = (u32, Vec<u32>);

/// The dependencies of every unknown, in the order `<ModelStructure>` lists them.
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    /// `<Output>`, in output order.
    pub outputs: Vec<Dependencies>,
    /// `<ContinuousStateDerivative>`, in state order.
    pub derivatives: Vec<Dependencies>,
    /// `<InitialUnknown>`, by value reference.
    pub initial_unknowns: Vec<Dependencies>,
}

/// A small deterministic generator (SplitMix64): the same probe points everywhere.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// A probe point: the state (after initialization) or the start values (before), the
/// inputs, and the parameters: every independent one given, the derived ones not (so a
/// move of `rho` reaches what depends on it through `m1`), a moved derived one given.
#[derive(Clone)]
struct Probe {
    y: [f64; NX],
    angles0: [f64; 3],
    inputs: Vec<f64>,
    given: Vec<Option<f64>>,
}

/// The unknowns' values at `p` with `ws` made for `p.given`: `init` evaluates the initial
/// unknowns (the quaternion from the initial angles), else the outputs and derivatives of
/// the state `p.y`.
fn values(
    ws: &mut Workspace,
    vars: &Variables,
    unknowns: &[u32],
    p: &Probe,
    init: bool,
) -> Option<Vec<f64>> {
    let mut y = p.y;
    if init {
        let (q, _) =
            quaternion::from_euler_with_derivatives(p.angles0[0], p.angles0[1], p.angles0[2]);
        y[3..7].copy_from_slice(&q);
    }
    let pt = Point::at(ws, &y, &p.inputs).ok()?;
    Some(
        unknowns
            .iter()
            .map(|&vr| match vars.get(vr).map(|v| v.role) {
                Some(Role::State(i)) => y[i],
                Some(Role::Angle(i)) => pt.angles[i],
                Some(Role::KineticEnergy) => pt.kinetic_energy,
                Some(Role::Derivative(i)) => pt.ydot[i],
                _ => f64::NAN,
            })
            .collect(),
    )
}

/// `p` with the known `vr` moved by a finite step (up: a parameter keeps its sign);
/// `resolved` are `p`'s parameter values, derived ones included.
fn moved(vars: &Variables, p: &Probe, resolved: &[f64], vr: u32) -> Probe {
    let mut q = p.clone();
    let step = |x: f64| x + 1e-3 * (1.0 + x.abs());
    match vars.get(vr).map(|v| v.role) {
        Some(Role::State(i)) => q.y[i] = step(q.y[i]),
        Some(Role::Input(k)) => q.inputs[k] = step(q.inputs[k]),
        Some(Role::Param(i)) => q.given[i] = Some(step(resolved[i])),
        Some(Role::InitialAngle(i)) => q.angles0[i] = step(q.angles0[i]),
        _ => {}
    }
    q
}

/// Two probe points of `model`, each valid (`M` positive definite, results finite).
fn probes(model: &dyn VehicleModel, vars: &Variables) -> Result<Vec<Probe>, String> {
    let info = model.info();
    let mut defaults = vec![0.0; info.params.len()];
    model
        .resolve_params(Given::Defaults, &mut defaults)
        .map_err(|e| e.to_string())?;
    let mut rng = Rng(0x6d61_6172_636f_666d);
    let mut found = Vec::new();
    for _attempt in 0..64 {
        let mut y = [0.0; NX];
        for (i, v) in y.iter_mut().enumerate() {
            *v = match i {
                0..3 => 2.0 * rng.uniform(),
                3..7 => rng.uniform(),
                _ => 0.5 * rng.uniform(),
            };
        }
        let n = quaternion::norm(&[y[3], y[4], y[5], y[6]]);
        for v in &mut y[3..7] {
            *v /= n;
        }
        let inputs: Vec<f64> = info
            .input_scalars
            .iter()
            .map(|s| s.default + 0.1 * (1.0 + s.default.abs()) * rng.uniform())
            .collect();
        // Independent parameters near their defaults (a zero one made positive), derived
        // ones from their formulas.
        let given: Vec<Option<f64>> = defaults
            .iter()
            .zip(info.params)
            .map(|(&d, p)| {
                let near = d * (1.0 + 0.05 * rng.uniform());
                (!p.derived).then_some(if d == 0.0 {
                    0.01 * rng.uniform().abs()
                } else {
                    near
                })
            })
            .collect();
        let angles0 = [rng.uniform(), 1.4 * rng.uniform(), 3.0 * rng.uniform()];
        let p = Probe {
            y,
            angles0,
            inputs,
            given,
        };
        let all: Vec<u32> = (0..vars.all().len() as u32).collect();
        let Ok(mut ws) = model.workspace(Given::Values(&p.given)) else {
            continue;
        };
        if values(&mut ws, vars, &all, &p, false).is_some()
            && values(&mut ws, vars, &all, &p, true).is_some()
        {
            found.push(p);
            if found.len() == 2 {
                return Ok(found);
            }
        }
    }
    Err(format!(
        "model {}: no valid point near the defaults to probe the model structure at",
        info.name
    ))
}

/// For each unknown, the knowns whose move changes it at some probe point.
fn depend(
    model: &dyn VehicleModel,
    vars: &Variables,
    probes: &[Probe],
    unknowns: &[u32],
    knowns: &[u32],
    init: bool,
) -> Vec<Dependencies> {
    let mut deps: Vec<Vec<u32>> = vec![Vec::new(); unknowns.len()];
    for p in probes {
        let Ok(mut ws) = model.workspace(Given::Values(&p.given)) else {
            continue;
        };
        let base = values(&mut ws, vars, unknowns, p, init);
        let resolved = ws.params();
        for &k in knowns {
            let q = moved(vars, p, &resolved, k);
            let after = match vars.get(k).map(|v| v.role) {
                // A parameter: a workspace of its own.
                Some(Role::Param(_)) => model
                    .workspace(Given::Values(&q.given))
                    .ok()
                    .and_then(|mut w| values(&mut w, vars, unknowns, &q, init)),
                _ => values(&mut ws, vars, unknowns, &q, init),
            };
            for (i, d) in deps.iter_mut().enumerate() {
                let changed = match (&base, &after) {
                    (Some(b), Some(a)) => b[i].to_bits() != a[i].to_bits(),
                    // A move that makes the point invalid: counted as a dependence.
                    _ => true,
                };
                if changed && !d.contains(&k) {
                    d.push(k);
                }
            }
        }
    }
    unknowns
        .iter()
        .zip(deps)
        .map(|(&u, mut d)| {
            d.sort_unstable();
            (u, d)
        })
        .collect()
}

impl Structure {
    /// The structure of `model`'s FMU with the variables `vars`.
    pub fn of(model: &dyn VehicleModel, vars: &Variables) -> Result<Structure, String> {
        let probes = probes(model, vars)?;
        let with_role = |f: &dyn Fn(Role) -> bool| -> Vec<u32> {
            vars.all()
                .iter()
                .filter(|v| f(v.role))
                .map(|v| v.vr)
                .collect()
        };
        // After initialization.
        let mut knowns: Vec<u32> = vars.state.to_vec();
        knowns.extend(&vars.inputs);
        knowns.extend(&vars.params);
        let mut unknowns = vars.outputs.clone();
        unknowns.extend(&vars.derivative);
        let mut outputs = depend(model, vars, &probes, &unknowns, &knowns, false);
        let derivatives = outputs.split_off(vars.outputs.len());
        // Initialization Mode.
        let init_knowns = with_role(&|r| {
            matches!(r, Role::State(i) if !(3..7).contains(&i))
                || matches!(r, Role::Input(_) | Role::Param(_) | Role::InitialAngle(_))
        });
        let init_unknowns = with_role(&|r| {
            matches!(r, Role::State(i) if (3..7).contains(&i))
                || matches!(
                    r,
                    Role::Angle(_) | Role::KineticEnergy | Role::Derivative(_)
                )
        });
        let initial_unknowns = depend(model, vars, &probes, &init_unknowns, &init_knowns, true);
        Ok(Structure {
            outputs,
            derivatives,
            initial_unknowns,
        })
    }

    /// The dependencies of the unknown `vr`: in Initialization Mode (`init`) those of the
    /// initial unknowns, else of the outputs and derivatives; `None` if it is no unknown
    /// there.
    pub fn of_unknown(&self, vr: u32, init: bool) -> Option<&[u32]> {
        let lists: &[&Vec<Dependencies>] = if init {
            &[&self.initial_unknowns]
        } else {
            &[&self.outputs, &self.derivatives]
        };
        lists
            .iter()
            .flat_map(|l| l.iter())
            .find(|(u, _)| *u == vr)
            .map(|(_, d)| d.as_slice())
    }
}
