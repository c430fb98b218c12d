//! What a capability map sweeps: [`SweepConfig`] (robots, controllers, cases, push directions,
//! the bisection's bracket and resolution, threads), its defaults and [`SweepConfig::validate`].

use crate::bounds;
use crate::builtin;
use crate::scenario::{ControllerKind, GaitSpec, PlantKind, Scenario};

use super::record::{CaseRecord, ConfigRecord};

/// One case of the map: a scenario whose push direction, magnitude and start are varied.
#[derive(Debug, Clone)]
pub struct Case {
    /// Short name (`standing`, `walking`), the `case` column of the CSV.
    pub name: String,
    /// The base scenario: its plant, gait, push duration and point and recovery criteria are
    /// kept; the push force and start are replaced for each run, the robot and the controller
    /// for each map.
    pub scenario: Scenario,
    /// The push start times (s), each a separate map (the `push_start_s` column): during a
    /// swing the limit depends on when the push comes. In the scenario's time: on a robot whose
    /// crawl is scaled ([`GaitSpec::time_scale`]) the plant scales the push's start with it, so
    /// one start is one moment of the swing on every robot.
    pub push_starts: Vec<f64>,
}

impl Case {
    /// The case with the scenario's own push start only.
    pub fn at_its_push(name: &str, scenario: Scenario) -> Result<Case, SweepError> {
        let push = scenario.push.as_ref().ok_or_else(|| SweepError::NoPush {
            scenario: scenario.name.clone(),
        })?;
        Ok(Case {
            name: name.to_owned(),
            push_starts: vec![push.start],
            scenario,
        })
    }

    /// The case with `count` pushes spread over the first swing of the scenario's crawl: the
    /// swing cut into `count` equal parts and one push centred in each, so that every push
    /// ends before touch-down (unless it is longer than a part); each start rounded to a
    /// control tick, where the plant applies it anyway, so the CSV shows round times.
    pub fn across_swing(name: &str, scenario: Scenario, count: usize) -> Result<Case, SweepError> {
        let push = scenario.push.as_ref().ok_or_else(|| SweepError::NoPush {
            scenario: scenario.name.clone(),
        })?;
        let GaitSpec::Crawl(crawl) = &scenario.gait else {
            return Err(SweepError::NoSwing {
                scenario: scenario.name.clone(),
            });
        };
        if count == 0 {
            return Err(SweepError::NoPushStarts {
                case: name.to_owned(),
            });
        }
        let lift_off = crawl.start + crawl.shift_duration;
        let part = crawl.swing_duration / count as f64;
        let push_starts = (0..count)
            .map(|j| {
                let centred = lift_off + (j as f64 + 0.5) * part - 0.5 * push.duration;
                // Not before lift-off, and ending by touch-down if the push fits in the swing.
                let start = centred
                    .min(lift_off + crawl.swing_duration - push.duration)
                    .max(lift_off);
                (start * scenario.control_rate).round() / scenario.control_rate
            })
            .collect();
        Ok(Case {
            name: name.to_owned(),
            scenario,
            push_starts,
        })
    }
}

/// What to sweep. `SweepConfig::new` gives the defaults.
///
/// Push forces are in weights of the robot (m g, the `force_per_weight` of a scenario file), so
/// that one setting suits every robot and their maps compare on one plot.
#[derive(Debug, Clone)]
pub struct SweepConfig {
    /// The robots ([`builtin::robot_names`]), each mapped on every case. Default: the paper's
    /// ([`builtin::DEFAULT_ROBOT`]).
    pub robots: Vec<String>,
    /// Push directions, evenly spaced in the horizontal plane from +x. Default 16.
    pub directions: usize,
    /// The controllers to map, each on every case. Default: the QP and the pseudo-inverse
    /// baseline.
    pub controllers: Vec<ControllerKind>,
    /// The scenarios whose push is varied. Default: `standing` (`standing-push`, its push at
    /// 0.5 s) and `walking` (`walking-push`, 4 pushes across the LF swing, see
    /// [`Case::across_swing`]).
    pub cases: Vec<Case>,
    /// Upper end of the bisection (robot weights). Default 3: above what any controller
    /// recovers from in 0.1 s on any of the robots.
    pub max_push: f64,
    /// Bisection stops when the bracket is this narrow (robot weights). Default 0.02, about
    /// 10 N on the paper's 50 kg robot.
    pub resolution: f64,
    /// Worker threads. Default: all cores (at most [`bounds::MAX_THREADS`]).
    pub threads: usize,
}

/// Pushes across the swing of the default walking case.
pub const DEFAULT_SWING_PUSHES: usize = 4;

impl SweepConfig {
    /// The defaults, on the shipped `standing-push` and `walking-push` scenarios (their push
    /// duration; the plant forced to compliant).
    pub fn new() -> Result<Self, SweepError> {
        Ok(SweepConfig {
            robots: vec![builtin::DEFAULT_ROBOT.to_owned()],
            directions: 16,
            controllers: vec![ControllerKind::Qp, ControllerKind::PseudoInverse],
            cases: vec![
                Case::at_its_push("standing", compliant("standing-push")?)?,
                Case::across_swing("walking", compliant("walking-push")?, DEFAULT_SWING_PUSHES)?,
            ],
            max_push: 3.0,
            resolution: 0.02,
            threads: std::thread::available_parallelism()
                .map_or(1, |n| n.get())
                .min(bounds::MAX_THREADS),
        })
    }

    /// Number of points (bisections): robots x controllers x push starts x directions.
    pub fn point_count(&self) -> usize {
        let starts: usize = self.cases.iter().map(|c| c.push_starts.len()).sum();
        self.robots
            .len()
            .saturating_mul(self.controllers.len())
            .saturating_mul(starts)
            .saturating_mul(self.directions)
    }

    /// What the map's numbers depend on, as recorded beside its CSV (and compared by
    /// [`merge`](super::merge)).
    pub fn record(&self) -> ConfigRecord {
        ConfigRecord {
            robots: self.robots.clone(),
            controllers: self.controllers.clone(),
            cases: self
                .cases
                .iter()
                .map(|c| CaseRecord {
                    name: c.name.clone(),
                    scenario: c.scenario.name.clone(),
                    compliant_substep: c.scenario.physics.compliant_substep,
                    push_duration: c.scenario.push.map_or(0.0, |p| p.duration),
                    push_starts: c.push_starts.clone(),
                })
                .collect(),
            directions: self.directions,
            max_push: self.max_push,
            resolution: self.resolution,
        }
    }

    /// Checks the numbers; the error names the field and its bound.
    pub fn validate(&self) -> Result<(), SweepError> {
        if self.directions == 0 {
            return Err(SweepError::NoDirections);
        }
        if self.directions > bounds::MAX_DIRECTIONS {
            return Err(SweepError::TooManyDirections(self.directions));
        }
        if !(self.max_push.is_finite()
            && self.max_push > 0.0
            && self.max_push <= bounds::MAX_PUSH_WEIGHTS)
        {
            return Err(SweepError::MaxPush(self.max_push));
        }
        if !(self.resolution.is_finite()
            && self.resolution >= bounds::MIN_RELATIVE_RESOLUTION * self.max_push
            && self.resolution <= self.max_push)
        {
            return Err(SweepError::Resolution(self.resolution));
        }
        if self.threads == 0 || self.threads > bounds::MAX_THREADS {
            return Err(SweepError::Threads(self.threads));
        }
        if self.robots.is_empty() || self.controllers.is_empty() || self.cases.is_empty() {
            return Err(SweepError::Empty);
        }
        // Duplicates would make two rows with one key, which a merge could not tell apart.
        for (i, r) in self.robots.iter().enumerate() {
            if self.robots[..i].contains(r) {
                return Err(SweepError::Duplicate(format!("robots: `{r}`")));
            }
        }
        for (i, c) in self.controllers.iter().enumerate() {
            if self.controllers[..i].contains(c) {
                return Err(SweepError::Duplicate(format!(
                    "controllers: `{}`",
                    c.name()
                )));
            }
        }
        for (i, c) in self.cases.iter().enumerate() {
            if self.cases[..i].iter().any(|d| d.name == c.name) {
                return Err(SweepError::Duplicate(format!("cases: `{}`", c.name)));
            }
        }
        let points = self.point_count();
        if points > bounds::MAX_SWEEP_POINTS {
            return Err(SweepError::TooManyPoints(points));
        }
        for c in &self.cases {
            check_case(c)?;
            for robot in &self.robots {
                c.scenario
                    .clone()
                    .with_robot(robot)
                    .map_err(|e| SweepError::Scenario {
                        scenario: c.scenario.name.clone(),
                        reason: e.to_string(),
                    })?;
            }
        }
        Ok(())
    }
}

/// A shipped scenario on the compliant plant (where feet slip and lift off: the map's plant).
fn compliant(name: &str) -> Result<Scenario, SweepError> {
    let mut scenario = Scenario::resolve(name).map_err(|e| SweepError::Scenario {
        scenario: name.to_owned(),
        reason: e.to_string(),
    })?;
    scenario.plant = PlantKind::Compliant;
    Ok(scenario)
}

/// The checks of one case that do not depend on the robot.
fn check_case(c: &Case) -> Result<(), SweepError> {
    let s = &c.scenario;
    // The scenario file's own rule: a substep within [MIN_SUBSTEP, control period].
    crate::scenario::file::check_substep(s.physics.compliant_substep, s.control_period()).map_err(
        |reason| SweepError::Substep {
            scenario: s.name.clone(),
            substep: s.physics.compliant_substep,
            reason,
        },
    )?;
    s.check().map_err(|e| SweepError::Scenario {
        scenario: s.name.clone(),
        reason: e.to_string(),
    })?;
    let push = s.push.as_ref().ok_or_else(|| SweepError::NoPush {
        scenario: s.name.clone(),
    })?;
    if c.push_starts.is_empty() {
        return Err(SweepError::NoPushStarts {
            case: c.name.clone(),
        });
    }
    // The scenario file's rule for push.start: the whole push within the simulated time.
    let latest = s.duration - push.duration;
    if let Some(&start) = c
        .push_starts
        .iter()
        .find(|t| !(t.is_finite() && **t >= 0.0 && **t <= latest * (1.0 + 1e-12)))
    {
        return Err(SweepError::PushStart {
            case: c.name.clone(),
            start,
            latest,
        });
    }
    Ok(())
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
    /// [`SweepConfig::max_push`] is not a positive finite number of weights up to
    /// [`bounds::MAX_PUSH_WEIGHTS`].
    #[error(
        "max_push: must be positive and at most {w} weights of the robot, got {0}",
        w = bounds::MAX_PUSH_WEIGHTS
    )]
    MaxPush(
        /// The rejected value (weights).
        f64,
    ),
    /// [`SweepConfig::resolution`] is not between [`bounds::MIN_RELATIVE_RESOLUTION`] times
    /// `max_push` and `max_push`.
    #[error(
        "resolution: must be between {r} times max_push and max_push (weights), got {0}",
        r = bounds::MIN_RELATIVE_RESOLUTION
    )]
    Resolution(
        /// The rejected value (weights).
        f64,
    ),
    /// [`SweepConfig::threads`] is 0 or over [`bounds::MAX_THREADS`].
    #[error("threads: must be between 1 and {max}, got {0}", max = bounds::MAX_THREADS)]
    Threads(
        /// The rejected count.
        usize,
    ),
    /// [`SweepConfig::robots`], [`SweepConfig::controllers`] or [`SweepConfig::cases`] is
    /// empty.
    #[error("robots, controllers, cases: need at least one of each")]
    Empty,
    /// A robot, controller or case is listed twice.
    #[error("{0} is listed twice")]
    Duplicate(
        /// The field and the name.
        String,
    ),
    /// Robots x controllers x push starts x directions is over [`bounds::MAX_SWEEP_POINTS`].
    #[error(
        "directions: {0} points (robots x controllers x push starts x directions) are more than {max}",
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
    /// A case's scenario cannot be read, fails [`Scenario::check`] or cannot run on one of the
    /// robots ([`Scenario::with_robot`]).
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
    /// [`Case::across_swing`] on a scenario without a crawl.
    #[error("cases: scenario `{scenario}` has no swing to push across (its gait is not a crawl)")]
    NoSwing {
        /// The scenario's name.
        scenario: String,
    },
    /// A case has no push start.
    #[error("push_starts: case `{case}` has none")]
    NoPushStarts {
        /// The case's name.
        case: String,
    },
    /// A push start puts the push outside the simulated time.
    #[error("push_starts: case `{case}`: {start} s is not between 0 and {latest} s (the push must end within the simulated time)")]
    PushStart {
        /// The case's name.
        case: String,
        /// The rejected start (s).
        start: f64,
        /// The latest start the scenario allows (s).
        latest: f64,
    },
}
