//! Scenarios: the file format ([`file`](mod@file)), the reference generator of the gait
//! ([`gait`]), the simulation stepped one control tick at a time ([`simulation`]) and the
//! whole run over it ([`run`](mod@run)).

pub mod file;
pub mod gait;
pub mod perturbation;
pub mod run;
pub mod simulation;

pub use file::{
    ControllerKind, CrawlSpec, GaitSpec, PlantKind, PushForce, PushSpec, RecoveryCriteria,
    Scenario, ScenarioError,
};
pub use gait::{Gait, GaitError, GaitSample};
pub use perturbation::{Perturbation, Sensors};
pub use run::{run, Run};
pub use simulation::{RunError, Simulation, Stop};
