//! The law a swept value follows ([`Law`]), checked against the domain of what it sets,
//! and its draws from a counter-based generator ([`Draws`]).
//!
//! Why ChaCha with a stream per draw: a sweep's run `i` must be computable alone, on any
//! machine of a job array, in any order. `rand_chacha`'s `ChaCha12Rng` (the algorithm of
//! `rand`'s `StdRng`, value-stable and the same on every platform) is counter-based: its
//! output is a function of (key, stream, position), so the draws of run `i` are those of
//! stream `draw(i)` from position 0, with nothing computed for the runs before it. Each
//! swept name has its own key (the seed and a hash of the name), so adding a name to a
//! sweep leaves the draws of the others as they were, and every grid point of one draw
//! index sees the same random values (common random numbers: the effect of a grid value
//! is not mixed with sampling noise).

use maarco_generated::model::Domain;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha12Rng;
use rand_distr::{Distribution, LogNormal, Normal};
use std::fmt;

/// How a swept value is chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum Law {
    /// Normal with this mean and standard deviation (`sd >= 0`).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
    /// Uniform on `[low, high)` (`low < high`).
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// `exp(N(mu, sigma))`: the logarithm normal with this mean and standard deviation.
    LogNormal {
        /// Mean of the logarithm.
        mu: f64,
        /// Standard deviation of the logarithm (`>= 0`).
        sigma: f64,
    },
    /// Every value of a list in turn: one axis of the sweep's full factorial grid.
    Grid(Vec<f64>),
}

/// A law that cannot be used, in words (the caller names the key).
#[derive(Clone, Debug, PartialEq)]
pub struct LawError(pub String);

impl fmt::Display for LawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LawError {}

/// The most values a grid axis may list.
pub const MAX_GRID: usize = 100_000;

/// The most draws of one value tried before a run is given up: a law is accepted only if
/// at least half of its mass lies in the domain ([`Law::check`]), so this many draws
/// outside it have a chance below `2^-1000`.
pub const MAX_REDRAWS: usize = 1000;

impl Law {
    /// The law's name as a scenario file spells it.
    pub fn kind(&self) -> &'static str {
        match self {
            Law::Normal { .. } => "normal",
            Law::Uniform { .. } => "uniform",
            Law::LogNormal { .. } => "lognormal",
            Law::Grid(_) => "grid",
        }
    }

    /// True for a random law (not a grid).
    pub fn is_random(&self) -> bool {
        !matches!(self, Law::Grid(_))
    }

    /// The law's median: for a normal its mean, for a uniform the middle, for a
    /// log-normal `exp(mu)`; `None` for a grid.
    pub fn median(&self) -> Option<f64> {
        match *self {
            Law::Normal { mean, .. } => Some(mean),
            Law::Uniform { low, high } => Some(low + 0.5 * (high - low)),
            Law::LogNormal { mu, .. } => Some(mu.exp()),
            Law::Grid(_) => None,
        }
    }

    /// Check the law's numbers, and that it fits `domain` (the domain of the parameter
    /// it sets; inputs have none): every grid value in the domain; a random law's median
    /// in the domain, so that a draw outside it (redrawn, [`Draws::value`]) is the
    /// exception and the law used is the stated one conditioned on the domain.
    pub fn check(&self, domain: Domain) -> Result<(), LawError> {
        let err = |m: String| Err(LawError(m));
        let finite = |what: &str, x: f64| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(LawError(format!("{what} must be finite, found {x:?}")))
            }
        };
        match *self {
            Law::Normal { mean, sd } => {
                finite("the mean", mean)?;
                finite("the standard deviation", sd)?;
                if sd < 0.0 {
                    return err(format!(
                        "the standard deviation must not be negative, found {sd:?}"
                    ));
                }
            }
            Law::Uniform { low, high } => {
                finite("the lower end", low)?;
                finite("the upper end", high)?;
                if low >= high {
                    return err(format!(
                        "the lower end must be below the upper end, found [{low:?}, {high:?}]"
                    ));
                }
                if !(high - low).is_finite() {
                    return err(format!(
                        "the range [{low:?}, {high:?}] is wider than f64 holds"
                    ));
                }
            }
            Law::LogNormal { mu, sigma } => {
                finite("mu (the mean of the logarithm)", mu)?;
                finite("sigma (the standard deviation of the logarithm)", sigma)?;
                if sigma < 0.0 {
                    return err(format!("sigma must not be negative, found {sigma:?}"));
                }
                if !mu.exp().is_normal() {
                    return err(format!(
                        "exp(mu) = exp({mu:?}) is not a normal f64 (overflow or underflow)"
                    ));
                }
            }
            Law::Grid(ref values) => {
                if values.is_empty() {
                    return err("the grid lists no value".into());
                }
                if values.len() > MAX_GRID {
                    return err(format!(
                        "the grid lists {} values, more than {MAX_GRID}",
                        values.len()
                    ));
                }
                for (k, &x) in values.iter().enumerate() {
                    finite(&format!("grid value {k}"), x)?;
                    if !domain.contains(x) {
                        return err(format!(
                            "grid value {k} is {x:?}, outside the parameter's domain ({})",
                            domain.describe()
                        ));
                    }
                }
                return Ok(());
            }
        }
        let m = self.median().expect("a random law");
        if !domain.contains(m) {
            return err(format!(
                "its median {m:?} is not inside the parameter's domain ({}): most draws \
                 would fall outside it (draws outside are redrawn, so the law must lie \
                 mostly inside)",
                domain.describe()
            ));
        }
        Ok(())
    }

    /// One draw from `rng` (a random law).
    fn sample(&self, rng: &mut ChaCha12Rng) -> f64 {
        match *self {
            Law::Normal { mean, sd } => Normal::new(mean, sd)
                .expect("checked: finite, sd >= 0")
                .sample(rng),
            // `random::<f64>()` is uniform on [0, 1) in steps of 2^-53.
            Law::Uniform { low, high } => low + (high - low) * rng.random::<f64>(),
            Law::LogNormal { mu, sigma } => LogNormal::new(mu, sigma)
                .expect("checked: finite, sigma >= 0")
                .sample(rng),
            Law::Grid(_) => unreachable!("a grid is not drawn"),
        }
    }
}

/// 64-bit FNV-1a: a stable hash of a swept name for its generator's key (the standard
/// library's hasher may change between releases; this one never does).
pub fn name_hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The draws of one swept name under one seed: the generator keyed by both, stream `d`
/// for draw index `d`.
#[derive(Clone, Debug)]
pub struct Draws {
    key: [u8; 32],
}

impl Draws {
    /// The draws of `name` under `seed`.
    pub fn new(seed: u64, name: &str) -> Draws {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..16].copy_from_slice(&name_hash(name).to_le_bytes());
        Draws { key }
    }

    /// The generator of draw index `draw`, at its start.
    pub fn stream(&self, draw: u64) -> ChaCha12Rng {
        let mut rng = ChaCha12Rng::from_seed(self.key);
        rng.set_stream(draw);
        rng
    }

    /// The value of draw index `draw` under `law` (a random law): drawn from the stream
    /// of `draw`, and drawn again from the same stream while it falls outside `domain`.
    /// `None` after [`MAX_REDRAWS`] draws outside it (not reached for a checked law).
    pub fn value(&self, law: &Law, domain: Domain, draw: u64) -> Option<f64> {
        let mut rng = self.stream(draw);
        (0..MAX_REDRAWS)
            .map(|_| law.sample(&mut rng))
            .find(|&x| domain.contains(x))
    }
}
