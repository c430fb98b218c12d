//! The `quadbal` command line as a library: its subcommands, and the outputs of a run
//! (`timeseries.csv`, `summary.json`, the plots), which other front ends write the same way
//! (the Python package, for a run on a plant of its own such as MuJoCo:
//! [`simulate::write_run`]).

pub mod args;
pub mod capability;
pub mod dynamics;
mod indexed_png;
pub mod plots;
mod polar;
pub mod robustness;
mod rows;
pub mod simulate;
pub mod solve;
pub mod sweep;
