//! Review tooling: the equations as text for review ([`snapshot`]: what `cargo xtask
//! regenerate` writes beside `generated/`, printed by [`canonical`]), and the experiments of the second binary,
//! `maarco-review` ([`measure`]: operation counts of alternative programs;
//! [`profile`]: costs by stage).

pub mod canonical;
pub mod measure;
pub mod profile;
pub mod snapshot;
