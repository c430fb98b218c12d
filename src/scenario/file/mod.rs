//! The scenario file: its TOML format, a strict parser and the validation of every value.
//!
//! ```toml
//! name = "standing-push"              # optional, default: the file's stem
//! description = "..."                 # optional
//! duration = 3.0                      # simulated time (s)
//! control_rate = 1000.0               # controller ticks per second (Hz)
//! controller = "qp"                   # qp | pseudo-inverse
//! plant = "rigid"                     # rigid | compliant
//!
//! [physics]                           # optional
//! rigid_substep = 0.001               # integration step of the rigid plant (s)
//! compliant_substep = 0.0005          # integration step of the compliant plant (s)
//!
//! [push]                              # optional: no push without it
//! force = [200.0, 0.0, 0.0]           # N, world frame
//! point = [0.0, 0.0, 0.0]             # application point in the body frame (m)
//! start = 0.5                         # s
//! duration = 0.1                      # s
//!
//! [gait]
//! kind = "stand"                      # stand | crawl (see `GaitSpec`)
//! ```
//!
//! Optional tables `[recovery]` (the criteria of `recovered`), `[controller_settings]` (gains,
//! margins, the friction coefficient the controller assumes) and `[ground]` (the compliant
//! ground) override the documented defaults; `[perturbation]` and `[sensors]` make the plant
//! differ from the controller's model and the measurements from the plant's state
//! ([`perturbation`](super::perturbation)). Unknown keys, values of the wrong type, and values
//! out of range are errors naming the field; the physical bounds of every value (the longest
//! run, the shortest substep, the largest push, ...) are the constants of [`crate::bounds`].

mod checks;
mod error;
mod read;
mod scenario;
mod spec;

pub use checks::{check_push_force, check_push_point, check_substep, check_ticks};
pub use error::ScenarioError;
pub use read::BUILTIN;
pub use scenario::Scenario;
pub use spec::*;
