//! The models this generator ships, in one list ([`SHIPPED`]): what
//! `cargo xtask regenerate` writes to `generated/` (in this order), what the
//! binaries list (`maarco-generate models`), and, through that listing, what the
//! xtask's model-change check knows of them. Adding a model is one entry here.

pub mod maarco;
pub mod pendulum;

use crate::front::{AddedMassLaw, Model};

/// A shipped model: the function that builds it, and its model file.
#[derive(Clone, Copy)]
pub struct Shipped {
    /// Builds the model. Building creates its symbols, and Symbolica orders terms
    /// by when their symbols were created: `regenerate` builds and derives each
    /// model on a fresh symbol table ([`crate::algebra::expr::with_fresh_symbols`]),
    /// so its files do not depend on the models before it.
    pub build: fn() -> Model,
    /// Its model file, relative to the workspace root.
    pub file: &'static str,
}

const MAARCO: &str = "generator/src/models/maarco.rs";
const PENDULUM: &str = "generator/src/models/pendulum.rs";

/// Every shipped model, in the order of `generated/`.
pub const SHIPPED: &[Shipped] = &[
    Shipped {
        build: || {
            maarco::model(maarco::Options {
                drag: maarco::DragLaw::Point,
                added_mass: AddedMassLaw::Inertial,
            })
        },
        file: MAARCO,
    },
    Shipped {
        build: || {
            maarco::model(maarco::Options {
                drag: maarco::DragLaw::Strip,
                added_mass: AddedMassLaw::Inertial,
            })
        },
        file: MAARCO,
    },
    Shipped {
        build: || pendulum::model(2),
        file: PENDULUM,
    },
    Shipped {
        build: || pendulum::model(4),
        file: PENDULUM,
    },
    Shipped {
        build: || {
            maarco::model(maarco::Options {
                drag: maarco::DragLaw::Point,
                added_mass: AddedMassLaw::Kirchhoff,
            })
        },
        file: MAARCO,
    },
];
