//! The push-recovery capability map: for each robot, controller, case (standing, and at
//! several times during the LF swing of the crawl) and horizontal push direction, the largest
//! 0.1 s push the robot recovers from on the compliant plant, found by bisection on the force.
//!
//! Forces are in weights of the robot (m g), so that robots of 12 and 50 kg compare on one
//! plot; the CSV has newtons too. Every run is a full scenario simulation judged by the
//! scenario's own recovery criteria (pose back within tolerance, no slip over the limit, no
//! lift-off), so the map answers "which pushes does this controller survive" with the same
//! yardstick as `quadbal simulate`.
//!
//! - [`config`]: what is swept, its defaults and bounds;
//! - [`points`]: the points in their one fixed order, and the result at each;
//! - [`csv`]: the CSV, written and read back;
//! - [`record`]: the JSON beside the CSV (what the map was run with);
//! - [`shard`]: shares of the points for separate processes, and their merge.

pub mod config;
pub mod csv;
pub mod parallel;
pub mod points;
pub mod record;
pub mod shard;

use nalgebra::Vector3;

use crate::report::Summary;
use crate::scenario::{self, PushForce, RunError, Scenario};

pub use config::{Case, SweepConfig, SweepError, DEFAULT_SWING_PUSHES};
pub use csv::{from_csv, to_csv, CsvError, HEADER};
pub use points::{Point, SweepPoint};
pub use record::{CaseRecord, ConfigRecord, Shard, SweepRecord, VERSION};
pub use shard::{merge, MergeError, Part};

/// Whether the scenario with its push set to `push` weights along `direction` (rad) recovers.
fn recovers(base: &Scenario, direction: f64, push: f64) -> Result<bool, RunError> {
    let mut s = base.clone();
    let spec = s.push.as_mut().expect("validated: every case has a push");
    spec.force = PushForce::PerWeight(Vector3::new(direction.cos(), direction.sin(), 0.0) * push);
    let run = scenario::run(&s)?;
    Ok(Summary::new(&run.info, &run.samples).recovered)
}

/// The final bracket (largest recovered, smallest failed if any) and the runs it took.
fn bisect(
    base: &Scenario,
    direction: f64,
    max_push: f64,
    resolution: f64,
) -> Result<(f64, Option<f64>, usize), RunError> {
    let mut runs = 1;
    if recovers(base, direction, max_push)? {
        return Ok((max_push, None, runs));
    }
    let (mut lo, mut hi) = (0.0, max_push);
    while hi - lo > resolution {
        let mid = 0.5 * (lo + hi);
        runs += 1;
        if recovers(base, direction, mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, Some(hi), runs))
}

/// Runs the map, or only `shard`'s share of its points, on `config.threads` threads, calling
/// `progress(done, total)` after each point. The points come in the map's order
/// ([`ConfigRecord::points`]); each is found independently of the others, so a shard's are
/// the same as in a whole run.
pub fn sweep(
    config: &SweepConfig,
    shard: Option<Shard>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SweepPoint>, RunError> {
    // Each case on each robot once, with the robot's weight for the newton columns.
    let mut bases = Vec::new();
    for robot in &config.robots {
        for case in &config.cases {
            let on_robot = case.scenario.clone().with_robot(robot)?;
            let model = crate::builtin::robot_model(robot).expect("with_robot checked the name");
            bases.push((on_robot, model.total_mass() * model.gravity));
        }
    }
    let jobs: Vec<Point> = config
        .record()
        .points()
        .into_iter()
        .enumerate()
        .filter(|(k, _)| shard.map_or(true, |s| s.takes(*k)))
        .map(|(_, p)| p)
        .collect();
    let run = |point: &Point| -> Result<SweepPoint, RunError> {
        let robot = config.robots.iter().position(|r| *r == point.robot);
        let case = config.cases.iter().position(|c| c.name == point.case);
        let (base, weight) = &bases[robot.expect("a robot of the config") * config.cases.len()
            + case.expect("a case of the config")];
        let mut base = base.clone();
        base.controller = point.controller;
        if let Some(push) = base.push.as_mut() {
            push.start = point.push_start;
        }
        let direction = point.direction_deg.to_radians();
        let (max_push, failed_at, runs) =
            bisect(&base, direction, config.max_push, config.resolution)?;
        Ok(SweepPoint {
            point: point.clone(),
            weight_n: *weight,
            max_push,
            failed_at,
            runs,
        })
    };
    parallel::map_jobs(&jobs, config.threads, progress, run)
        .into_iter()
        .collect()
}
