//! Every input surface against absurd and mutated input (issue 15): the bounds of the scenario
//! and model files as regression cases, and seeded proptest mutations of the shipped files
//! through the parsers, the simulation set-up and a few ticks, and the dynamics. The command
//! line's fuzz runs the real binary (`cli/tests/fuzz_cli.rs`).

mod input_bounds;
mod model;
mod mutate;
mod scenario;
