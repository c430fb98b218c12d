//! The push-recovery capability map: for each horizontal push direction, the largest 0.1 s push
//! the robot recovers from on the compliant plant, found by bisection on the force, for each
//! controller and each case (standing, and during the LF swing of the crawl).
//!
//! Every run is a full scenario simulation judged by the scenario's own recovery criteria
//! (pose back within tolerance, no slip over the limit, no lift-off), so the map answers "which
//! pushes does this controller survive" with the same yardstick as `quadbal simulate`.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use nalgebra::Vector3;

use crate::bounds;
use crate::report::Summary;
use crate::scenario::{self, ControllerKind, PlantKind, PushForce, RunError, Scenario};

/// One case of the map: a scenario whose push direction and magnitude are varied.
#[derive(Debug, Clone)]
pub struct Case {
    /// Short name (`standing`, `walking`), the `case` column of the CSV.
    pub name: String,
    /// The base scenario: its plant, gait, push timing and duration and recovery criteria are
    /// kept; the push force is replaced for each run, the controller for each map.
    pub scenario: Scenario,
}

/// What to sweep. `SweepConfig::new` gives the defaults.
#[derive(Debug, Clone)]
pub struct SweepConfig {
    /// Push directions, evenly spaced in the horizontal plane from +x. Default 16.
    pub directions: usize,
    /// The controllers to map, each on every case. Default: the QP and the pseudo-inverse
    /// baseline.
    pub controllers: Vec<ControllerKind>,
    /// The scenarios whose push is varied. Default: `standing` and `walking`.
    pub cases: Vec<Case>,
    /// Upper end of the bisection (N). Default 2000.
    pub max_force: f64,
    /// Bisection stops when the bracket is this narrow (N). Default 10.
    pub resolution: f64,
    /// Worker threads. Default: all cores (at most [`bounds::MAX_THREADS`]).
    pub threads: usize,
}

impl SweepConfig {
    /// The defaults, on the shipped `standing-push` and `walking-push` scenarios (their push
    /// timing and duration; the plant forced to compliant).
    pub fn new() -> Result<Self, RunError> {
        let case = |name: &str, file: &str| -> Result<Case, RunError> {
            let mut scenario = Scenario::resolve(file)?;
            scenario.plant = PlantKind::Compliant;
            Ok(Case {
                name: name.to_owned(),
                scenario,
            })
        };
        Ok(SweepConfig {
            directions: 16,
            controllers: vec![ControllerKind::Qp, ControllerKind::PseudoInverse],
            cases: vec![
                case("standing", "standing-push")?,
                case("walking", "walking-push")?,
            ],
            max_force: 2000.0,
            resolution: 10.0,
            threads: std::thread::available_parallelism()
                .map_or(1, |n| n.get())
                .min(bounds::MAX_THREADS),
        })
    }

    /// Checks the numbers; the error names the field and its bound.
    pub fn validate(&self) -> Result<(), SweepError> {
        if self.directions == 0 {
            return Err(SweepError::NoDirections);
        }
        if self.directions > bounds::MAX_DIRECTIONS {
            return Err(SweepError::TooManyDirections(self.directions));
        }
        let max_push = bounds::max_push_force();
        if !(self.max_force.is_finite() && self.max_force > 0.0 && self.max_force <= max_push) {
            return Err(SweepError::MaxForce(self.max_force));
        }
        if !(self.resolution.is_finite()
            && self.resolution >= bounds::MIN_RELATIVE_RESOLUTION * self.max_force)
        {
            return Err(SweepError::Resolution(self.resolution));
        }
        if self.threads == 0 || self.threads > bounds::MAX_THREADS {
            return Err(SweepError::Threads(self.threads));
        }
        if self.controllers.is_empty() || self.cases.is_empty() {
            return Err(SweepError::Empty);
        }
        let points = self.cases.len() * self.controllers.len() * self.directions;
        if points > bounds::MAX_SWEEP_POINTS {
            return Err(SweepError::TooManyPoints(points));
        }
        for c in &self.cases {
            // The scenario file's own rule: a substep within [MIN_SUBSTEP, control period].
            crate::scenario::file::check_substep(
                c.scenario.physics.compliant_substep,
                c.scenario.control_period(),
            )
            .map_err(|reason| SweepError::Substep {
                scenario: c.scenario.name.clone(),
                substep: c.scenario.physics.compliant_substep,
                reason,
            })?;
            c.scenario.check().map_err(|e| SweepError::Scenario {
                scenario: c.scenario.name.clone(),
                reason: e.to_string(),
            })?;
        }
        if let Some(c) = self.cases.iter().find(|c| c.scenario.push.is_none()) {
            return Err(SweepError::NoPush {
                scenario: c.scenario.name.clone(),
            });
        }
        Ok(())
    }
}

/// A [`SweepConfig`] that cannot be swept, from [`SweepConfig::validate`]. Each message starts
/// with the name of the offending field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// [`SweepConfig::directions`] is 0.
    #[error("directions: must be at least 1")]
    NoDirections,
    /// [`SweepConfig::directions`] is over [`bounds::MAX_DIRECTIONS`].
    #[error("directions: {0} is more than {max}", max = bounds::MAX_DIRECTIONS)]
    TooManyDirections(
        /// The rejected count.
        usize,
    ),
    /// [`SweepConfig::max_force`] is not a positive finite force up to
    /// [`bounds::max_push_force`].
    #[error(
        "max_force: must be positive and at most {w} weights of the robot ({n:.0} N), got {0}",
        w = bounds::MAX_PUSH_WEIGHTS,
        n = bounds::max_push_force()
    )]
    MaxForce(
        /// The rejected value (N).
        f64,
    ),
    /// [`SweepConfig::resolution`] is not a finite force of at least
    /// [`bounds::MIN_RELATIVE_RESOLUTION`] times `max_force`.
    #[error(
        "resolution: must be at least {r} times max_force, got {0}",
        r = bounds::MIN_RELATIVE_RESOLUTION
    )]
    Resolution(
        /// The rejected value (N).
        f64,
    ),
    /// [`SweepConfig::threads`] is 0 or over [`bounds::MAX_THREADS`].
    #[error("threads: must be between 1 and {max}, got {0}", max = bounds::MAX_THREADS)]
    Threads(
        /// The rejected count.
        usize,
    ),
    /// [`SweepConfig::controllers`] or [`SweepConfig::cases`] is empty.
    #[error("controllers, cases: need at least one of each")]
    Empty,
    /// Cases x controllers x directions is over [`bounds::MAX_SWEEP_POINTS`].
    #[error(
        "directions: {0} points (cases x controllers x directions) are more than {max}",
        max = bounds::MAX_SWEEP_POINTS
    )]
    TooManyPoints(
        /// The rejected count.
        usize,
    ),
    /// A case's compliant-plant substep breaks the scenario file's rule
    /// ([`check_substep`](crate::scenario::file::check_substep)).
    #[error("substep: scenario `{scenario}`: compliant_substep {substep} s: {reason}")]
    Substep {
        /// The case's scenario name.
        scenario: String,
        /// Its rejected [`Physics::compliant_substep`] (s).
        ///
        /// [`Physics::compliant_substep`]: crate::scenario::file::Physics::compliant_substep
        substep: f64,
        /// The rule it breaks.
        reason: String,
    },
    /// A case's scenario fails [`Scenario::check`].
    #[error("cases: scenario `{scenario}`: {reason}")]
    Scenario {
        /// The case's scenario name.
        scenario: String,
        /// Why.
        reason: String,
    },
    /// A case's scenario has no push whose force could be varied.
    #[error("cases: scenario `{scenario}` has no push to vary")]
    NoPush {
        /// The case's scenario name.
        scenario: String,
    },
}

/// The result for one (case, controller, direction).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    /// The [`Case::name`].
    pub case: String,
    /// The controller's name ([`ControllerKind::name`]).
    pub controller: &'static str,
    /// Push direction in the horizontal plane, counter-clockwise from +x (degrees).
    pub direction_deg: f64,
    /// Largest push force recovered from (N): the lower end of the final bracket.
    pub max_force_n: f64,
    /// Smallest force found not recovered (N), or `None` if even `max_force` was.
    pub failed_at_n: Option<f64>,
    /// Simulations run for this point.
    pub runs: usize,
}

/// Whether the scenario with its push set to `force` (N) along `direction` recovers.
fn recovers(base: &Scenario, direction: f64, force: f64) -> Result<bool, RunError> {
    let mut s = base.clone();
    let push = s.push.as_mut().expect("validated: every case has a push");
    push.force = PushForce::Newtons(Vector3::new(direction.cos(), direction.sin(), 0.0) * force);
    let run = scenario::run(&s)?;
    Ok(Summary::new(&run.info, &run.samples).recovered)
}

fn bisect(
    base: &Scenario,
    direction: f64,
    max_force: f64,
    resolution: f64,
) -> Result<(f64, Option<f64>, usize), RunError> {
    let mut runs = 1;
    if recovers(base, direction, max_force)? {
        return Ok((max_force, None, runs));
    }
    let (mut lo, mut hi) = (0.0, max_force);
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

/// Runs the sweep on `config.threads` threads, calling `progress(done, total)` after each job.
pub fn sweep(
    config: &SweepConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SweepPoint>, RunError> {
    let mut jobs = Vec::new();
    for case in &config.cases {
        for &controller in &config.controllers {
            for k in 0..config.directions {
                jobs.push((case, controller, k));
            }
        }
    }
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<SweepPoint, RunError>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..config.threads.min(jobs.len()) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(case, controller, k)) = jobs.get(i) else {
                    break;
                };
                let mut base = case.scenario.clone();
                base.controller = controller;
                let direction = std::f64::consts::TAU * k as f64 / config.directions as f64;
                let point = bisect(&base, direction, config.max_force, config.resolution).map(
                    |(max_force_n, failed_at_n, runs)| SweepPoint {
                        case: case.name.clone(),
                        controller: controller.name(),
                        direction_deg: direction.to_degrees(),
                        max_force_n,
                        failed_at_n,
                        runs,
                    },
                );
                results.lock().expect("no worker panics holding the lock")[i] = Some(point);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, jobs.len());
            });
        }
    });
    results
        .into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

/// The CSV of the map: one row per (case, controller, direction).
pub fn to_csv(points: &[SweepPoint]) -> String {
    let mut out = String::from("case,controller,direction_deg,max_force_n,failed_at_n,runs\n");
    for p in points {
        out.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p.case,
            p.controller,
            p.direction_deg,
            p.max_force_n,
            p.failed_at_n.map_or(String::new(), |f| f.to_string()),
            p.runs
        ));
    }
    out
}
