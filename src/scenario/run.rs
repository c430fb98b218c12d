//! A whole run: a [`Simulation`] stepped from its first tick to its end (or its first
//! failure), every sample kept in memory (after a failure, last, the state it stopped at).

use super::file::Scenario;
use super::simulation::Simulation;
use crate::report::record::{RunInfo, Sample};

pub use super::simulation::{
    ground, settings, RunError, TOUCHDOWN_SEARCH_SPEED, TOUCHDOWN_TOLERANCE,
};

/// A finished run: the facts, the samples (one per tick done).
#[derive(Debug, Clone)]
pub struct Run {
    /// The facts of the run, with why it stopped early if it did.
    pub info: RunInfo,
    /// One sample per tick done, in order; when the run stopped early, then the state it
    /// stopped at ([`Sample::at_stop`]).
    pub samples: Vec<Sample>,
}

/// Runs `scenario` to its end (or to the first controller or plant failure, which is recorded
/// in [`RunInfo::failure`]).
pub fn run(scenario: &Scenario) -> Result<Run, RunError> {
    let mut sim = Simulation::new(scenario)?;
    let mut samples = Vec::with_capacity(sim.ticks() + 1);
    match sim.run_to_end(&mut samples) {
        Ok(_) => {}
        Err(never) => match never {},
    }
    Ok(Run {
        info: sim.into_info(),
        samples,
    })
}
