//! Scenarios: the file format, the tick-by-tick simulation, the paper's scenarios' verdicts and
//! the capability sweep.
//!
//! One test binary per area (each links the library and Clarabel once); one module per
//! behaviour.

mod baseline;
mod file;
mod friction_margin;
mod perturbed_plant;
mod recovery;
mod robots;
mod robust;
mod robustness_map;
mod stance_room;
mod stepping;
mod sweep;
mod timeseries;
mod touchdown;
mod unloaded_foot;
mod verdict;
