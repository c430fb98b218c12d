//! Scenarios: the file format ([`file`](mod@file)), the reference generator of the gait
//! ([`gait`]) and the simulation loop ([`run`](mod@run)).

pub mod file;
pub mod gait;
pub mod run;

pub use file::{
    ControllerKind, CrawlSpec, GaitSpec, PlantKind, RecoveryCriteria, Scenario, ScenarioError,
};
pub use gait::{Gait, GaitError, GaitSample};
pub use run::{run, Run, RunError};
