//! What identifies a sweep's files: the fingerprint of the scenario file and of the
//! binary that ran it ([`Fingerprint`]), and the metadata every table of the sweep
//! carries in its footer ([`SweepMeta`], one JSON document under the key [`KEY`]), by
//! which a restart knows its own chunks and `maarco sweep merge` its shards.

use crate::output::{WRITTEN_BY, signature};
use maarco_sim::sweep::{Law, Plan, Shard};
use serde_json::{Value, json};
use std::hash::Hasher;
use std::io::Read;
use std::ops::Range;
use std::sync::OnceLock;
use twox_hash::XxHash64;

/// The footer key of the sweep's metadata.
pub const KEY: &str = "maarco.sweep";

/// The metadata's format version.
const FORMAT: u64 = 1;

/// XXH64 of `bytes`, as 16 hex digits.
pub fn hash_hex(bytes: &[u8]) -> String {
    let mut h = XxHash64::with_seed(0);
    h.write(bytes);
    format!("{:016x}", h.finish())
}

/// XXH64 of the running executable's bytes (once per process), or of the version when it
/// cannot be read (then only the version tells binaries apart).
pub fn binary_hash() -> &'static str {
    static HASH: OnceLock<String> = OnceLock::new();
    HASH.get_or_init(|| {
        let read = || -> std::io::Result<String> {
            let mut f = std::fs::File::open(std::env::current_exe()?)?;
            let mut h = XxHash64::with_seed(0);
            let mut buf = vec![0u8; 1 << 20];
            loop {
                let n = f.read(&mut buf)?;
                if n == 0 {
                    break;
                }
                h.write(&buf[..n]);
            }
            Ok(format!("{:016x}", h.finish()))
        };
        read().unwrap_or_else(|_| format!("version-{}", env!("CARGO_PKG_VERSION")))
    })
}

/// The scenario file's and the binary's hashes: two shards, or a chunk and a restart,
/// belong to the same sweep only if both agree.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fingerprint {
    /// XXH64 of the scenario file's bytes.
    pub scenario: String,
    /// XXH64 of the executable.
    pub binary: String,
}

impl Fingerprint {
    /// Of the scenario text `src` run by this binary.
    pub fn of(src: &str) -> Fingerprint {
        Fingerprint {
            scenario: hash_hex(src.as_bytes()),
            binary: binary_hash().to_string(),
        }
    }
}

/// What a sweep's table says about itself.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepMeta {
    /// The scenario file as given on the command line.
    pub scenario: String,
    /// The fingerprint.
    pub fingerprint: Fingerprint,
    /// The model.
    pub model: String,
    /// The sweep's runs in all.
    pub total: u64,
    /// The shard the file is of.
    pub shard: Shard,
    /// The runs the file holds (a chunk's, or the shard's).
    pub runs: Range<u64>,
    /// Whether the sweep keeps trajectories.
    pub trajectories: bool,
    /// The rest, written only: the plan, the columns' units.
    pub extra: Value,
}

impl SweepMeta {
    /// The JSON document.
    pub fn to_json(&self) -> String {
        let mut doc = json!({
            WRITTEN_BY: signature("sweep"),
            "format": FORMAT,
            "scenario": self.scenario,
            "scenario_xxh64": self.fingerprint.scenario,
            "binary_xxh64": self.fingerprint.binary,
            "model": self.model,
            "total_runs": self.total,
            "shard": {"index": self.shard.index, "count": self.shard.count},
            "runs": [self.runs.start, self.runs.end],
            "trajectories": self.trajectories,
        });
        if let (Value::Object(d), Value::Object(e)) = (&mut doc, &self.extra) {
            for (k, v) in e {
                d.insert(k.clone(), v.clone());
            }
        }
        serde_json::to_string(&doc).expect("JSON of numbers and names")
    }

    /// Read back from [`SweepMeta::to_json`]'s text; `None` if it is not one.
    pub fn from_json(text: &str) -> Option<SweepMeta> {
        let v: Value = serde_json::from_str(text).ok()?;
        let s = |k: &str| v.get(k)?.as_str().map(str::to_string);
        let n = |v: &Value| v.as_u64();
        if v.get("format").and_then(Value::as_u64) != Some(FORMAT) {
            return None;
        }
        let shard = v.get("shard")?;
        let runs = v.get("runs")?.as_array()?;
        let (a, b) = (n(runs.first()?)?, n(runs.get(1)?)?);
        let mut extra = v.clone();
        if let Value::Object(m) = &mut extra {
            for k in [
                WRITTEN_BY,
                "format",
                "scenario",
                "scenario_xxh64",
                "binary_xxh64",
                "model",
                "total_runs",
                "shard",
                "runs",
                "trajectories",
            ] {
                m.remove(k);
            }
        }
        Some(SweepMeta {
            scenario: s("scenario")?,
            fingerprint: Fingerprint {
                scenario: s("scenario_xxh64")?,
                binary: s("binary_xxh64")?,
            },
            model: s("model")?,
            total: n(v.get("total_runs")?)?,
            shard: Shard::new(n(shard.get("index")?)?, n(shard.get("count")?)?)?,
            runs: a..b,
            trajectories: v.get("trajectories")?.as_bool()?,
            extra,
        })
    }

    /// True when `other` is of the same sweep, shard and kind (its runs may differ).
    pub fn same_sweep(&self, other: &SweepMeta) -> bool {
        self.fingerprint == other.fingerprint
            && self.model == other.model
            && self.total == other.total
            && self.shard == other.shard
            && self.trajectories == other.trajectories
    }
}

/// The plan and the columns' units, for [`SweepMeta::extra`].
pub fn extra(plan: &Plan, columns: &[(crate::output::parquet::Column, &str)]) -> Value {
    let swept: Vec<Value> = plan
        .swept()
        .iter()
        .map(|s| {
            let law = match &s.law {
                Law::Normal { mean, sd } => json!({"normal": [mean, sd]}),
                Law::Uniform { low, high } => json!({"uniform": [low, high]}),
                Law::LogNormal { mu, sigma } => json!({"lognormal": [mu, sigma]}),
                Law::Grid(v) => json!({"grid": v}),
            };
            json!({"name": s.name, "law": law, "domain": s.domain.describe()})
        })
        .collect();
    let columns: Vec<Value> = columns
        .iter()
        .map(|(c, unit)| json!({"name": c.name, "unit": unit}))
        .collect();
    json!({
        "seed": plan.seed(),
        "runs_per_point": plan.draws(),
        "grid_points": plan.points(),
        "swept": swept,
        "columns": columns,
    })
}
