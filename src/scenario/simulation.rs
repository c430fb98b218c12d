//! A scenario as a simulation you step: the controller at the scenario's rate, the plant
//! integrating with its substeps under the torques held over each tick (zero-order hold), the
//! push, the gait's reference and contact schedule. [`Simulation::step`] does one control tick
//! and returns its [`Sample`]; [`scenario::run`](super::run()) is the loop over all ticks.
//!
//! Initial state: the nominal standing configuration at rest. On the compliant plant the body
//! starts lowered by the static sink of the ground (a quarter of the weight per foot), so the
//! feet start loaded and nothing falls; the reference is that initial pose.
//!
//! The plant is the scenario's (rigid or compliant) or one of your own: anything implementing
//! [`Plant`], given with [`Simulation::with_plant`], gets the same reference and contact
//! schedule as `quadbal simulate`.
//!
//! ```
//! use quadbal::scenario::{Scenario, Simulation, Stop};
//!
//! let scenario = Scenario::resolve("standing-push")?;
//! let mut sim = Simulation::new(&scenario)?;
//! let mut worst = 0.0_f64;
//! while sim.tick() < 100 {
//!     match sim.step() {
//!         Ok(sample) => worst = worst.max((sample.q[2] - sample.q_des[2]).abs()),
//!         Err(Stop::Finished) => break,
//!         Err(failure) => return Err(failure.into()),
//!     }
//! }
//! assert_eq!(sim.time(), 100.0 * sim.control_period());
//! assert!(worst < 1e-3, "{worst}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::PathBuf;
use std::time::Instant;

use nalgebra::Vector3;

use super::file::{ControllerKind, PlantKind, Scenario, ScenarioError};
use super::gait::{Gait, GaitError, GaitSample};
use crate::controller::{
    BalanceController, Command, ControlError, FootTarget, PseudoInverseController, QpController,
    Robust, Settings, State,
};
use crate::dynamics::{Dynamics, FootPositions, VectorQ};
use crate::report::record::{RunInfo, Sample, Tick};
use crate::report::Recorder;
use crate::sim::{
    ActuationDelay, CompliantPlant, GroundParams, Plant, Push, RigidPlant, SensorNoise, SimError,
};
use crate::{ContactSet, GeneratedDynamics, Leg, Model, NumericDynamics, N_LEGS};

/// Why a simulation could not start.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The controller could not be built from the scenario's settings.
    #[error("controller: {0}")]
    Controller(#[from] ControlError),
    /// The plant could not be built (its parameters or initial state).
    #[error("plant: {0}")]
    Plant(#[from] SimError),
    /// The gait cannot be planned on the robot's feet.
    #[error("{}: {source}", path.display())]
    Gait {
        /// The scenario file (its [`Scenario::source`]).
        path: PathBuf,
        /// Why the plan cannot be made.
        #[source]
        source: GaitError,
    },
}

/// Why a simulation stopped stepping: the end of the scenario, or the first failure (the
/// simulation stops there, and [`RunInfo::failure`] records it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Stop {
    /// Every tick of the scenario is done.
    #[error("the scenario's end was reached")]
    Finished,
    /// The controller failed at the tick starting at `t` (no torques).
    #[error("controller at t = {t:.3} s: {source}")]
    Controller {
        /// Time at the start of the tick (s).
        t: f64,
        /// The controller's error.
        #[source]
        source: ControlError,
    },
    /// The plant failed at the tick starting at `t`: its stance change or its step (its state
    /// is as before the failed call).
    #[error("plant at t = {t:.3} s: {source}")]
    Plant {
        /// Time at the start of the tick (s).
        t: f64,
        /// The plant's error.
        #[source]
        source: SimError,
    },
    /// The robot had fallen at the start of the tick at `t`: its body below
    /// [`FALL_HEIGHT_FRACTION`] of its standing height, or tilted more than [`FALL_TILT`]. No
    /// balance controller recovers from there without stepping, and integrating on would only
    /// fill the record with a falling robot (and, on a compliant ground, a diverging one). The
    /// fallen state is the record's last sample ([`Simulation::stop_sample`]). The message says
    /// how fast the body was moving, and, when the tick that ended there had torques beyond the
    /// model's limits, how far beyond: a robot thrown over inside one tick by torques thousands
    /// of times its motors' is the controller's failure, not a fall a real robot would have.
    #[error(
        "the robot fell at t = {t:.3} s (body {height:.3} m above the ground, tilted {tilt:.2} rad, moving at {speed:.2} m/s){}",
        fell_cause(*torque_ratio)
    )]
    Fell {
        /// Time at the start of the tick (s).
        t: f64,
        /// The body frame's height above the ground (m).
        height: f64,
        /// The angle between the body's z axis and the world's (rad).
        tilt: f64,
        /// The body frame's speed |(v_x, v_y, v_z)| (m/s).
        speed: f64,
        /// The largest |tau| / limit (the model's torque limits) of the torques the plant was
        /// given over the tick that ended in the fallen state; `None` if it fell before any
        /// tick.
        torque_ratio: Option<f64>,
    },
}

/// The end of a [`Stop::Fell`] message: the torques of the tick before when they were beyond
/// the model's limits.
fn fell_cause(torque_ratio: Option<f64>) -> String {
    match torque_ratio {
        Some(r) if r > 1.0 + crate::report::summary::TORQUE_LIMIT_TOLERANCE => format!(
            ", in one tick under torques up to {} times the model's limits",
            crate::report::summary::fixed(r, if r < 10.0 { 2 } else { 0 })
        ),
        _ => String::new(),
    }
}

/// A body lower than this fraction of its standing height above the ground has fallen
/// ([`Stop::Fell`]).
pub const FALL_HEIGHT_FRACTION: f64 = 0.5;
/// A body tilted more than this (rad, 60 degrees) has fallen ([`Stop::Fell`]).
pub const FALL_TILT: f64 = std::f64::consts::FRAC_PI_3;

impl Stop {
    /// Whether the simulation stopped early (not [`Stop::Finished`]).
    pub fn is_failure(&self) -> bool {
        !matches!(self, Stop::Finished)
    }

    /// The start of the failing tick (s); `None` for [`Stop::Finished`].
    pub fn time(&self) -> Option<f64> {
        match self {
            Stop::Finished => None,
            Stop::Controller { t, .. } | Stop::Plant { t, .. } | Stop::Fell { t, .. } => Some(*t),
        }
    }
}

/// The controller settings of `scenario` for `model`.
pub fn settings(scenario: &Scenario, model: &Model) -> Settings {
    scenario
        .controller_settings
        .apply(&Settings::for_model(model))
}

/// The compliant ground of `scenario` for `model`.
pub fn ground(scenario: &Scenario, model: &Model) -> GroundParams {
    scenario.ground.apply(GroundParams::for_model(model))
}

/// The initial configuration of `scenario` for `model`: the nominal stance, lowered on the
/// compliant plant by the ground's static sink under a quarter of the weight.
pub fn initial_configuration(scenario: &Scenario, model: &Model) -> VectorQ {
    let mut q0 = model.nominal_configuration();
    if scenario.plant == PlantKind::Compliant {
        let ground = ground(scenario, model);
        q0[2] -= ground.static_sink(model.total_mass() * model.gravity / N_LEGS as f64);
    }
    q0
}

/// A scenario being simulated, one control tick per [`step`](Self::step): the controller,
/// the plant `P` (by default the scenario's, boxed), the gait and the tick counter.
///
/// Each tick, in order: the gait's contact set and reference at the tick's start (a foot due
/// down that is not on the ground yet keeps moving down, see
/// [`tick_inputs`](Self::tick_inputs) and [`feet_down`](Self::feet_down)); the plant told the
/// new stance if it changed ([`Plant::set_stance`]); the controller on the plant's state; the
/// plant stepped by the control period under the torques and the push.
pub struct Simulation<P: Plant = Box<dyn Plant>> {
    /// The scenario's robot's dynamics: the controller's, and the recording's.
    dynamics: GeneratedDynamics,
    controller: Box<dyn BalanceController>,
    /// The controller's settings (the scenario's, validated).
    settings: Settings,
    /// The body frame's height above the ground in the nominal stance (m), the reference of
    /// the fall test.
    standing_height: f64,
    plant: P,
    gait: Gait,
    push: Push,
    dt: f64,
    ticks: usize,
    /// Ticks done (the index of the next one).
    tick: usize,
    /// The contact set last given to the plant.
    stance: ContactSet,
    /// Touch-downs wait for the plant to feel the ground (compliant scenarios); otherwise for
    /// the foot to come within [`TOUCHDOWN_TOLERANCE`] of `ground_height` (rigid).
    waits_for_ground: bool,
    /// The ground plane's height (m): the compliant ground's, or on a rigid scenario the initial
    /// feet's contact points' (sphere bottoms').
    ground_height: f64,
    info: RunInfo,
    stopped: Option<Stop>,
    /// The sensors' noise (`[sensors]`); `None`: the controller sees the plant's state.
    noise: Option<SensorNoise>,
    /// The actuation delay (`[sensors] actuation_delay`; zero ticks: none).
    delay: ActuationDelay,
    /// The largest |tau| / limit of the torques given to the plant in the last tick done.
    last_torque_ratio: Option<f64>,
    /// Once stopped early: the record of the state it stopped at.
    stop_sample: Option<Sample>,
}

impl Simulation {
    /// The simulation of `scenario` on its own plant (rigid or compliant), at its first tick.
    /// A scenario changed in code after it was read is checked again here (its tick count, its
    /// substeps, its push), before anything is allocated for it.
    pub fn new(scenario: &Scenario) -> Result<Self, RunError> {
        scenario.check()?;
        let dynamics = crate::builtin::robot(&scenario.robot).map_err(|e| {
            RunError::Scenario(ScenarioError::Invalid {
                path: scenario.source.clone(),
                field: "robot".to_owned(),
                message: e.to_string(),
            })
        })?;
        let model = dynamics.model().clone();
        let settings = settings(scenario, &model);
        let ground = ground(scenario, &model);
        let q0 = initial_configuration(scenario, &model);
        let mut feet0 = FootPositions::zeros();
        dynamics.foot_positions(&q0, &mut feet0);
        // The body reference is the body's centre of mass (docs/robots.md: the body frame is the URDF's base link), not the base link's
        // origin; on the paper's robot the two are the same point.
        let com = model.body.inertial.com;
        let gait =
            Gait::new(&scenario.gait.on(&model), &q0, &feet0, com.xy()).map_err(|source| {
                RunError::Gait {
                    path: scenario.source.clone(),
                    source,
                }
            })?;
        let first = gait.sample(0.0);
        let ground_height = match scenario.plant {
            PlantKind::Rigid => {
                (0..N_LEGS)
                    .map(|j| feet0[(2, j)] - model.legs[j].foot_radius)
                    .sum::<f64>()
                    / N_LEGS as f64
            }
            PlantKind::Compliant => ground.height,
        };

        let controller: Box<dyn BalanceController> = match scenario.controller {
            ControllerKind::Qp => Box::new(QpController::new(dynamics.clone(), settings.clone())?),
            ControllerKind::PseudoInverse => Box::new(PseudoInverseController::new(
                dynamics.clone(),
                settings.clone(),
            )?),
        };
        // The integral action and the velocity filter of the settings, around either.
        let controller: Box<dyn BalanceController> = Box::new(Robust::new(
            controller,
            &settings,
            scenario.control_period(),
        ));
        // The plant: the controller's own dynamics unless `[perturbation]` changes the robot,
        // then the numeric dynamics of the changed model (the generated code is bound to the
        // unchanged one).
        let perturbation = &scenario.perturbation;
        let mut plant_ground = ground;
        plant_ground.friction_coefficient *= perturbation.ground_friction_scale;
        let start = (q0, first.contacts, ground_height, plant_ground);
        let plant: Box<dyn Plant> = if perturbation.is_none() {
            scenario_plant(scenario, dynamics.clone(), start)?
        } else {
            let perturbed = NumericDynamics::new(perturbation.apply(&model));
            scenario_plant(scenario, perturbed, start)?
        };
        let sensors = &scenario.sensors;
        let noise =
            (!sensors.noise.is_zero()).then(|| SensorNoise::new(sensors.noise, sensors.seed));
        let delay = ActuationDelay::new(sensors.delay_ticks);

        let push = scenario.push_on(&model);
        let dt = scenario.control_period();
        let ticks = scenario.ticks();
        let mu_controller = settings.friction_bound();
        let info = RunInfo {
            scenario: scenario.name.clone(),
            robot: model.name.clone(),
            torque_limits: std::array::from_fn(|i| model.legs[i / 3].torque_limits[i % 3]),
            description: scenario.description.clone(),
            plant: scenario.plant.name(),
            controller: scenario.controller.name(),
            duration: ticks as f64 * dt,
            control_period: dt,
            substep: scenario.substep(),
            mu: perturbation.ground_friction_scale
                * match scenario.plant {
                    PlantKind::Rigid => model.friction_coefficient,
                    PlantKind::Compliant => ground.friction_coefficient,
                },
            mu_controller,
            push: scenario.push.map(|_| (push.start, push.end())),
            push_force: push.force,
            window: scenario.recovery.window,
            position_tolerance: scenario.recovery.position_tolerance,
            angle_tolerance: scenario.recovery.angle_tolerance,
            max_slip: scenario.recovery.max_slip,
            walking: gait.has_swing(),
            wall_time: 0.0,
            failure: None,
            stopped_at: None,
            perturbation: (!perturbation.is_none()).then_some(*perturbation),
            sensors: (!sensors.is_exact()).then_some(*sensors),
        };
        let standing_height = model.nominal.base_height;
        Ok(Simulation {
            dynamics,
            controller,
            settings,
            standing_height,
            plant,
            gait,
            push,
            dt,
            ticks,
            tick: 0,
            stance: first.contacts,
            waits_for_ground: scenario.plant == PlantKind::Compliant,
            ground_height,
            info,
            stopped: None,
            noise,
            delay,
            last_torque_ratio: None,
            stop_sample: None,
        })
    }
}

impl<P: Plant> Simulation<P> {
    /// The same simulation on `plant` instead: the schedule, the controller and the tick
    /// counter carry on, the state is `plant`'s from now on (the old plant is dropped). Start
    /// it where the scenario starts, at [`state`](Self::state), with the feet of
    /// [`stance`](Self::stance) on the ground, and it reproduces the scenario's own plant if it
    /// integrates the same way.
    ///
    /// How touch-downs are detected stays the scenario's choice (see
    /// [`feet_down`](Self::feet_down)): set the scenario's `plant` to the kind yours behaves
    /// like. A rigid plant of your own puts a foot down where it is unless you give it the
    /// ground ([`RigidPlant::with_ground`] at [`ground_height`](Self::ground_height)).
    ///
    /// ```
    /// use quadbal::scenario::{Scenario, Simulation};
    /// use quadbal::sim::{Plant, RigidPlant};
    ///
    /// let scenario = Scenario::resolve("standing-push")?;
    /// let sim = Simulation::new(&scenario)?;
    /// // A rigid plant of your own, with a finer substep than the scenario's.
    /// let start = sim.state();
    /// let mine = RigidPlant::new(quadbal::builtin::dynamics(), start.q, start.v, sim.stance())?
    ///     .with_substep(0.25e-3)?
    ///     .with_ground(sim.ground_height())?;
    /// let mut sim = sim.with_plant(mine);
    /// for _ in 0..50 {
    ///     let sample = sim.step()?;
    ///     assert!(sample.plant_contacts == sample.contacts);
    /// }
    /// assert!((sim.plant().time() - sim.time()).abs() < 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_plant<Q: Plant>(self, plant: Q) -> Simulation<Q> {
        let mut info = self.info;
        info.plant = plant.name();
        if let Some(mu) = plant.friction_coefficient() {
            info.mu = mu;
        }
        Simulation {
            dynamics: self.dynamics,
            controller: self.controller,
            settings: self.settings,
            standing_height: self.standing_height,
            plant,
            gait: self.gait,
            push: self.push,
            dt: self.dt,
            ticks: self.ticks,
            tick: self.tick,
            stance: self.stance,
            waits_for_ground: self.waits_for_ground,
            ground_height: self.ground_height,
            info,
            stopped: self.stopped,
            noise: self.noise,
            delay: self.delay,
            last_torque_ratio: self.last_torque_ratio,
            stop_sample: self.stop_sample,
        }
    }

    /// One control tick (the controller, then the plant over one control period) and its
    /// record. `Err` when there is none: the scenario's end ([`Stop::Finished`]) or a failure
    /// of this tick, after which the simulation stays stopped (every later call returns the
    /// same [`Stop`]). Does not allocate when the controller and the plant do not (the
    /// built-in ones do not, after the controller's first solve of each contact set).
    pub fn step(&mut self) -> Result<Sample, Stop> {
        self.running()?;
        let started = Instant::now();
        let sample = self
            .tick_unrecorded()
            .map(|tick| Sample::from_tick(&tick, &self.dynamics));
        self.info.wall_time += started.elapsed().as_secs_f64();
        sample
    }

    /// [`step`](Self::step) without the recording: the raw [`Tick`] (the controller's whole
    /// [`Command`], the plant's
    /// [`StepReport`](crate::sim::StepReport)); [`Sample::from_tick`] makes its sample.
    pub fn advance(&mut self) -> Result<Tick, Stop> {
        self.running()?;
        let started = Instant::now();
        let tick = self.tick_unrecorded();
        self.info.wall_time += started.elapsed().as_secs_f64();
        tick
    }

    /// Steps to the end (or the first failure), handing each sample to `recorder`, and on a
    /// failure of this call's ticks the state it stopped at last
    /// ([`stop_sample`](Self::stop_sample)); returns how it stopped, or the recorder's first
    /// error (the simulation can carry on from the tick after the one that could not be
    /// recorded).
    pub fn run_to_end<R: Recorder + ?Sized>(&mut self, recorder: &mut R) -> Result<Stop, R::Error> {
        loop {
            let running = self.stopped.is_none();
            match self.step() {
                Ok(sample) => recorder.record(&sample)?,
                Err(stop) => {
                    if let (true, Some(sample)) = (running, &self.stop_sample) {
                        recorder.record(sample)?;
                    }
                    return Ok(stop);
                }
            }
        }
    }

    /// The contact set and reference the controller gets at the next tick if the feet of
    /// `plant_contacts` are then on the ground (what [`feet_down`](Self::feet_down) says):
    /// the gait's at [`time`](Self::time), except for a foot the gait puts down that was not
    /// in [`stance`](Self::stance) and is not in `plant_contacts`: it keeps swinging, its
    /// target moving down from its planned touch-down point at [`TOUCHDOWN_SEARCH_SPEED`],
    /// for as long as it takes to reach the ground. A foot is never put down in the air.
    pub fn tick_inputs(&self, plant_contacts: ContactSet) -> GaitSample {
        let t = self.time();
        let mut g = self.gait.sample(t);
        late_touchdown(&self.gait, &mut g, self.stance, plant_contacts, t);
        g
    }

    /// The feet on the ground now, as the next tick sees them: on a compliant scenario the
    /// plant's ([`Plant::contacts`]); on a rigid one the [`stance`](Self::stance) and every
    /// other foot within [`TOUCHDOWN_TOLERANCE`] above [`ground_height`](Self::ground_height)
    /// (or anywhere below it), which the rigid plant then puts exactly on the ground.
    pub fn feet_down(&self) -> ContactSet {
        if self.waits_for_ground {
            return self.plant.contacts();
        }
        let mut feet = FootPositions::zeros();
        self.dynamics.foot_positions(self.plant.q(), &mut feet);
        Leg::ALL
            .into_iter()
            .filter(|&leg| {
                let radius = self.dynamics.model().legs[leg.index()].foot_radius;
                self.stance.contains(leg)
                    || feet[(2, leg.index())] - radius <= self.ground_height + TOUCHDOWN_TOLERANCE
            })
            .fold(ContactSet::NONE, |s, leg| s.with(leg))
    }

    /// The ground plane's height (m, world z): the compliant ground's, or on a rigid scenario
    /// the mean height of the initial feet's contact points (the bottoms of their spheres).
    pub fn ground_height(&self) -> f64 {
        self.ground_height
    }

    /// Time at the start of the next tick (s): the ticks done times the control period (the
    /// scenario's clock, which the plant's [`Plant::time`] follows to rounding).
    pub fn time(&self) -> f64 {
        self.tick as f64 * self.dt
    }

    /// The number of ticks done (the index of the next one).
    pub fn tick(&self) -> usize {
        self.tick
    }

    /// The scenario's number of ticks.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// The control period (s).
    pub fn control_period(&self) -> f64 {
        self.dt
    }

    /// The facts of the run so far: the scenario's, the wall time of the ticks done, and the
    /// failure if the simulation stopped on one.
    pub fn info(&self) -> &RunInfo {
        &self.info
    }

    /// The run's facts, consuming the simulation.
    pub fn into_info(self) -> RunInfo {
        self.info
    }

    /// The plant's state: measured q and v at the start of the next tick.
    pub fn state(&self) -> State {
        State {
            q: *self.plant.q(),
            v: *self.plant.v(),
        }
    }

    /// The contact set last given to the plant (at the start, the gait's first).
    pub fn stance(&self) -> ContactSet {
        self.stance
    }

    /// Why the simulation stopped, if it did.
    pub fn stopped(&self) -> Option<&Stop> {
        self.stopped.as_ref()
    }

    /// Once stopped early (not at the scenario's end): the record of the state it stopped at,
    /// [`Sample::at_stop`] at [`RunInfo::stopped_at`], the state the [`Stop`] describes (the
    /// fallen robot; the state the controller failed on; the plant's, as before its failed
    /// call, with the command it failed to step under). [`run_to_end`](Self::run_to_end)
    /// records it after the last tick; a loop of
    /// [`step`](Self::step) calls finds it here.
    pub fn stop_sample(&self) -> Option<&Sample> {
        self.stop_sample.as_ref()
    }

    /// The robot's model.
    pub fn model(&self) -> &Model {
        self.dynamics.model()
    }

    /// The controller's settings: the robot's defaults with the scenario's
    /// `[controller_settings]`.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The plant, to change it between ticks (a disturbance, a reset).
    pub fn plant_mut(&mut self) -> &mut P {
        &mut self.plant
    }

    /// The plant, consuming the simulation.
    pub fn into_plant(self) -> P {
        self.plant
    }

    /// The gait: the planned reference and contact schedule.
    pub fn gait(&self) -> &Gait {
        &self.gait
    }

    /// The scenario's push (none: [`Push::NONE`]).
    pub fn push(&self) -> &Push {
        &self.push
    }

    /// `Err` once stopped; at the end, stops with [`Stop::Finished`].
    fn running(&mut self) -> Result<(), Stop> {
        if self.stopped.is_none() && self.tick >= self.ticks {
            self.stopped = Some(Stop::Finished);
        }
        match &self.stopped {
            Some(stop) => Err(stop.clone()),
            None => Ok(()),
        }
    }

    /// Stops on `stop` at the start of the tick whose gait inputs are `g`, recording it in the
    /// run's facts and the state it stopped at as the stop sample, with the `command` the plant
    /// failed to step under if that is what failed.
    fn fail(&mut self, stop: Stop, g: &GaitSample, command: Option<&Command>) -> Stop {
        self.info.failure = Some(stop.to_string());
        self.info.stopped_at = stop.time();
        self.stop_sample = Some(Sample::at_stop(
            self.time(),
            &self.state(),
            g.contacts,
            &g.reference,
            self.plant.contacts(),
            self.settings.margin(g.contacts.n_stance()),
            &self.dynamics,
            command,
        ));
        self.stopped = Some(stop.clone());
        stop
    }

    /// The tick itself: gait, stance, controller, plant.
    fn tick_unrecorded(&mut self) -> Result<Tick, Stop> {
        let t = self.time();
        let g = self.tick_inputs(self.feet_down());
        if g.contacts != self.stance {
            if let Err(source) = self.plant.set_stance(g.contacts) {
                return Err(self.fail(Stop::Plant { t, source }, &g, None));
            }
            self.stance = g.contacts;
        }
        let state = self.state();
        let height = state.q[2] - self.ground_height;
        // The body's z axis in the world is (.., .., cos(pitch) cos(roll)) for Z-Y-X angles.
        let tilt = (state.q[4].cos() * state.q[5].cos())
            .clamp(-1.0, 1.0)
            .acos();
        if height < FALL_HEIGHT_FRACTION * self.standing_height || tilt > FALL_TILT || tilt.is_nan()
        {
            let stop = Stop::Fell {
                t,
                height,
                tilt,
                speed: state.v.fixed_rows::<3>(0).norm(),
                torque_ratio: self.last_torque_ratio,
            };
            return Err(self.fail(stop, &g, None));
        }
        let measured = match &mut self.noise {
            Some(noise) => noise.measure(&state),
            None => state,
        };
        let command = match self.controller.step(&measured, &g.reference, g.contacts) {
            Ok(c) => c,
            Err(source) => return Err(self.fail(Stop::Controller { t, source }, &g, None)),
        };
        let tau = self.delay.push(&command.tau);
        let report = match self.plant.step(&tau, &self.push, self.dt) {
            Ok(r) => r,
            Err(source) => return Err(self.fail(Stop::Plant { t, source }, &g, Some(&command))),
        };
        let limits = &self.info.torque_limits;
        self.last_torque_ratio = Some(
            tau.iter()
                .zip(limits)
                .fold(0.0, |r: f64, (x, limit)| r.max(x.abs() / limit)),
        );
        self.tick += 1;
        Ok(Tick {
            t,
            contacts: g.contacts,
            reference: g.reference,
            state,
            command,
            report,
        })
    }
}

/// The scenario's plant kind on `dynamics`, started at `(q0, stance, rigid ground height,
/// compliant ground)` at rest.
fn scenario_plant<D: Dynamics + 'static>(
    scenario: &Scenario,
    dynamics: D,
    (q0, stance, ground_height, ground): (VectorQ, ContactSet, f64, GroundParams),
) -> Result<Box<dyn Plant>, SimError> {
    Ok(match scenario.plant {
        PlantKind::Rigid => Box::new(
            RigidPlant::new(dynamics, q0, VectorQ::zeros(), stance)?
                .with_substep(scenario.physics.rigid_substep)?
                .with_ground(ground_height)?,
        ),
        PlantKind::Compliant => Box::new(
            CompliantPlant::new(dynamics, q0, VectorQ::zeros(), ground)?
                .with_substep(scenario.physics.compliant_substep)?,
        ),
    })
}

/// Speed (m/s) at which a swing foot that has not reached the ground at its planned
/// touch-down time keeps moving down.
pub const TOUCHDOWN_SEARCH_SPEED: f64 = 0.02;
/// On a rigid scenario, a swinging foot this close above the ground (m) or below it is on
/// the ground: it is put down, projected onto the ground exactly.
pub const TOUCHDOWN_TOLERANCE: f64 = 1e-4;

/// Late touch-down: a foot that the gait puts down at `t` but that is not on the ground yet
/// (not in `down`; it was swinging in the previous tick, `previous`) keeps swinging, its
/// target moving down from the planned touch-down point at [`TOUCHDOWN_SEARCH_SPEED`], until
/// it is on the ground.
fn late_touchdown(gait: &Gait, g: &mut GaitSample, previous: ContactSet, down: ContactSet, t: f64) {
    for leg in Leg::ALL {
        if !g.contacts.contains(leg) || previous.contains(leg) || down.contains(leg) {
            continue;
        }
        let Some((point, at)) = gait.last_touchdown(leg, t) else {
            continue;
        };
        let waited = t - at;
        g.contacts = g.contacts.without(leg);
        let target = FootTarget {
            position: point - Vector3::z() * (TOUCHDOWN_SEARCH_SPEED * waited),
            velocity: -Vector3::z() * TOUCHDOWN_SEARCH_SPEED,
            acceleration: Vector3::zeros(),
        };
        g.reference.swing_feet[leg.index()] = Some(target);
        if g.swing.is_none() {
            g.swing = Some((leg, target));
        }
    }
}
