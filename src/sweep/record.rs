//! The record written beside a map's CSV (`capability.json`, or `capability.shard-I-of-N.json`
//! beside a share's): what the map was run with, so that [`merge`](super::merge) can tell
//! whether parts belong together and where each point goes.

use serde::{Deserialize, Serialize};

use crate::scenario::ControllerKind;

use super::shard::Shard;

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
