//! The record written beside a map's CSV (`capability.json`, or `capability.shard-I-of-N.json`
//! beside a share's): what the map was run with, so that [`merge`](super::merge) can tell
//! whether parts belong together and where each point goes.

use serde::{Deserialize, Serialize};

use crate::scenario::ControllerKind;

/// What a map's numbers depend on: [`SweepConfig::record`](super::SweepConfig::record).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigRecord {
    /// The robots, in map order.
    pub robots: Vec<String>,
    /// The controllers, in map order.
    pub controllers: Vec<ControllerKind>,
    /// The cases, in map order.
    pub cases: Vec<CaseRecord>,
    /// Push directions.
    pub directions: usize,
    /// Upper end of the bisection (weights).
    pub max_push: f64,
    /// Final bracket width (weights).
    pub resolution: f64,
}

/// One case as recorded: its scenario by name and what the sweep changed in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseRecord {
    /// The case's name.
    pub name: String,
    /// Its scenario's name.
    pub scenario: String,
    /// The compliant plant's substep (s), which `--substep` changes.
    pub compliant_substep: f64,
    /// The push's duration (s).
    pub push_duration: f64,
    /// The push start times (s).
    pub push_starts: Vec<f64>,
}

/// The JSON file beside a map's CSV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRecord {
    /// The version of quadbal that ran the map: parts of two versions do not merge.
    pub version: String,
    /// What the map was run with.
    pub config: ConfigRecord,
    /// The share of the points this part holds; `None` for a whole map.
    pub shard: Option<Shard>,
    /// Simulations run (summed over the parts of a merged map).
    pub simulations: usize,
    /// Wall time of the run (s; summed over the parts of a merged map).
    pub wall_s: f64,
}

/// The version recorded by this build.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Shard `index` of `count` (1-based, as batch systems count array tasks from 1 or 0; write
/// `--shard $((SLURM_ARRAY_TASK_ID + 1))/N` for a 0-based one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// Which share, from 1 to `count`.
    pub index: usize,
    /// How many shares.
    pub count: usize,
}

impl Shard {
    /// Whether point `k` of the enumeration is this shard's.
    pub fn takes(&self, k: usize) -> bool {
        k % self.count == self.index - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    /// `I/N` with 1 <= I <= N.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}` is not I/N with 1 <= I <= N (e.g. 1/4)");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}
