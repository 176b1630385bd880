//! Values between the reference's structs and a generated model's, by name (the
//! generated metadata on one side, the reference's own name lists on the other), so a
//! renamed or reordered field shows.

use maarco_generated::model::Vehicle;
use maarco_tests::reference::inputs::{CONFIGURATION, INPUT_NAMES};
use maarco_tests::reference::{RefInputs, RefJacobians, RefParams};

/// The index in [`RefParams::NAMES`] of the generated parameter `k` of `V`.
pub fn ref_param_index<V: Vehicle>(k: usize) -> usize {
    let name = V::INFO.params[k].name;
    RefParams::NAMES
        .iter()
        .position(|n| *n == name)
        .unwrap_or_else(|| panic!("{}: {name} is not a reference parameter", V::INFO.name))
}

/// Parameters as given to `V::params` (its `INFO.params` order) from values in the
/// reference's order.
pub fn gen_given<V: Vehicle>(given: &[Option<f64>; RefParams::COUNT]) -> Vec<Option<f64>> {
    (0..V::INFO.params.len())
        .map(|k| given[ref_param_index::<V>(k)])
        .collect()
}

/// The reference's parameters as `V`'s, every one given.
pub fn gen_params<V: Vehicle>(p: &RefParams) -> V::Params {
    V::params(&gen_given::<V>(&p.to_array().map(Some)))
}

/// The reference's inputs as `V`'s, by scalar name.
pub fn gen_inputs<V: Vehicle>(i: &RefInputs) -> V::Inputs {
    let v = i.to_array();
    let mut g = V::Inputs::default();
    for (k, s) in V::INFO.input_scalars.iter().enumerate() {
        let j = INPUT_NAMES
            .iter()
            .position(|n| *n == s.name)
            .unwrap_or_else(|| panic!("{}: {} is not a reference input", V::INFO.name, s.name));
        V::set_input(&mut g, k, v[j]);
    }
    g
}

/// `V`'s Jacobians in the reference's layout: `df_dw` columns and `dm_dz` slices
/// reordered by name.
pub fn jacobians_as_reference<V: Vehicle>(j: &V::Jacobians) -> RefJacobians {
    use maarco_generated::model::VehicleJacobians;
    let info = &V::INFO;
    let ns = info.input_scalars.len();
    let mut r = RefJacobians {
        df_dq: *j.df_dq(),
        df_du: *j.df_du(),
        df_dw: [[f64::NAN; INPUT_NAMES.len()]; 6],
        dm_dz: [[[f64::NAN; 6]; 6]; 4],
        dqdot_dq: *j.dqdot_dq(),
        dqdot_du: *j.dqdot_du(),
    };
    for (k, s) in info.input_scalars.iter().enumerate() {
        let c = INPUT_NAMES
            .iter()
            .position(|n| *n == s.name)
            .unwrap_or_else(|| panic!("{}: {} is not a reference input", info.name, s.name));
        for (row, out) in r.df_dw.iter_mut().enumerate() {
            out[c] = j.df_dw()[row * ns + k];
        }
    }
    for (n, z) in info.configuration_inputs.iter().enumerate() {
        let slot = CONFIGURATION
            .iter()
            .position(|&c| INPUT_NAMES[c] == *z)
            .unwrap_or_else(|| panic!("{}: {z} is not a configuration input", info.name));
        r.dm_dz[slot] = j.dm_dz()[n];
    }
    r
}
