//! What a simulation records: one [`Sample`] per control tick, made from the raw [`Tick`] by
//! [`Sample::from_tick`], handed to a [`Recorder`] (a `Vec<Sample>` keeps them all), and the
//! facts about the run ([`RunInfo`]) that the time series, the summary and the plots need.
//!
//! A run that stops early ends its record with one more sample, [`Sample::at_stop`]: the state
//! it stopped at (the one the robot fell in, the controller failed on, or the plant could not
//! step from), with no plant step, and with the command only when the plant's step is what
//! failed (otherwise its [`status`](Sample::status) is `None`). So the fall that stops a run is
//! in its record, the summary's pose errors include it, and so does its torque figure the
//! torques a plant could not integrate.

use std::convert::Infallible;

use nalgebra::{Vector2, Vector3};

use crate::controller::{Command, Reference, State, SupportPolygon, TickStatus, Torques};
use crate::dynamics::{Dynamics, FootJacobians, FootPositions, FootVector, VectorQ};
use crate::sim::{FootReport, StepReport};
use crate::{ContactSet, Leg, N_BASE, N_LEGS};

/// One control tick: the state at its start, the command computed from it, and what the plant
/// did over the tick. `f64::NAN` marks a value that does not exist at this tick (an
/// acceleration of a stance leg's joint, a swing target of a stance foot, an undefined COP).
///
/// Or, as the last sample of a run that stopped early ([`Sample::at_stop`],
/// [`stop`](Self::stop)), the state it stopped at, from which no tick was done: what a plant
/// step would have given (the plant's forces, ratios, slips, its COP) is NaN and the flags are
/// false; so is what a command would have given (torques, the controller's forces and COP,
/// accelerations, timings; status `None`) unless the controller had computed it and the plant's
/// step failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time at the start of the tick (s).
    pub t: f64,
    /// Measured configuration.
    pub q: VectorQ,
    /// Measured velocity.
    pub v: VectorQ,
    /// The desired configuration (body rows; the swing legs follow `swing_target`).
    pub q_des: VectorQ,
    /// The desired velocity (body rows).
    pub v_des: VectorQ,
    /// The joint torques applied over the tick.
    pub tau: Torques,
    /// The gait's stance set (what the controller was told).
    pub contacts: ContactSet,
    /// The feet the plant had on the ground at the end of the tick.
    pub plant_contacts: ContactSet,
    /// Foot positions at the start of the tick (world).
    pub feet: FootPositions,
    /// The plant's contact forces over the tick (world, ground on robot; column per leg).
    pub force: FootPositions,
    /// The controller's contact forces (QP or pseudo-inverse).
    pub force_cmd: FootPositions,
    /// |F_t| / F_z of each foot's plant force (NaN for a swing foot).
    pub friction_ratio: [f64; N_LEGS],
    /// Horizontal slip of each foot from its touch-down point (compliant plant).
    pub slip: [f64; N_LEGS],
    /// The plant reported a (would-be) slip of this foot.
    pub slipping: [bool; N_LEGS],
    /// The plant reported a (would-be) lift-off of this foot.
    pub lift_off: [bool; N_LEGS],
    /// Centre of pressure of the plant's forces (world x, y).
    pub cop: Vector2<f64>,
    /// Centre of pressure of the controller's forces.
    pub cop_cmd: Vector2<f64>,
    /// Signed distance of `cop` inside the (unshrunk) support polygon of `contacts` (m).
    pub cop_margin: f64,
    /// The support polygon of `contacts` at the controller's foot positions, shrunk by the
    /// controller's margin.
    pub support: SupportPolygon,
    /// Desired (PD law) accelerations, in the full 18-coordinate layout: the body rows, and
    /// the joint rows of the swing legs; NaN on the stance legs' joints.
    pub qdd_des: VectorQ,
    /// Admissible (QP) accelerations, in the layout of `qdd_des`.
    pub qdd_adm: VectorQ,
    /// The swing foot's target position (NaN for a stance foot).
    pub swing_target: [Vector3<f64>; N_LEGS],
    /// Desired foot accelerations of the swing feet (NaN for a stance foot).
    pub tip_acc_des: [Vector3<f64>; N_LEGS],
    /// Admissible foot accelerations of the swing feet (NaN for a stance foot).
    pub tip_acc_adm: [Vector3<f64>; N_LEGS],
    /// How the controller's tick went; `None` for the state a run stopped at
    /// ([`stop`](Self::stop)) when no command was computed from it.
    pub status: Option<TickStatus>,
    /// The QP solvers' iterations: the active-set solver's and Clarabel's (0 for the
    /// pseudo-inverse controller, and for a tick whose last active set was optimal).
    pub iterations: u32,
    /// QP solve time (us; the whole tick for the pseudo-inverse controller, which solves no
    /// QP: status [`TickStatus::Unconstrained`]).
    pub solve_us: f64,
    /// Wall time of the controller's tick (us).
    pub tick_us: f64,
    /// The state the run stopped at ([`Sample::at_stop`]): no plant step was done from it.
    pub stop: bool,
}

/// The facts of a run the outputs need besides the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// The scenario's name.
    pub scenario: String,
    /// The robot's name (the model's).
    pub robot: String,
    /// The model's joint torque limits (N m), legs in order, HAA, HFE, KFE.
    pub torque_limits: [f64; 12],
    /// The scenario's description.
    pub description: String,
    /// The plant's name (`rigid`, `compliant`).
    pub plant: &'static str,
    /// The controller's name (`qp`, `pseudo-inverse`).
    pub controller: &'static str,
    /// Simulated duration (s): the number of ticks times the control period.
    pub duration: f64,
    /// Control period (s).
    pub control_period: f64,
    /// The plant's integration step (s).
    pub substep: f64,
    /// Friction coefficient of the feet (the slip limit).
    pub mu: f64,
    /// The inscribed pyramid's mu / sqrt(2) when the controller uses it, else mu.
    pub mu_controller: f64,
    /// The push window (start, end), if there is a push.
    pub push: Option<(f64, f64)>,
    /// The push's force (world, N; zero without a push).
    pub push_force: Vector3<f64>,
    /// Recovery criterion: the time after the push ends within which the body must be back (s).
    pub window: f64,
    /// Recovery criterion: the body position error that counts as settled (m).
    pub position_tolerance: f64,
    /// Recovery criterion: the body angle error that counts as settled (rad).
    pub angle_tolerance: f64,
    /// Recovery criterion: the largest foot slip allowed on the compliant plant (m).
    pub max_slip: f64,
    /// Whether any leg swings (walking plots).
    pub walking: bool,
    /// Wall time of the simulation's ticks (s): the controller, the plant and the recording
    /// of each tick, summed (not the construction).
    pub wall_time: f64,
    /// Why the run stopped early, if it did (the first failure; the run stops there).
    pub failure: Option<String>,
    /// When it stopped early: the start of the failing tick (s), which was not done; the
    /// samples end with the state at this time ([`Sample::at_stop`]). `None` when it ran to
    /// the end.
    pub stopped_at: Option<f64>,
    /// How the plant differs from the controller's model (`[perturbation]`; `None`: it does
    /// not).
    pub perturbation: Option<crate::scenario::Perturbation>,
    /// The noise and delay of the sensors and actuators (`[sensors]`; `None`: exact).
    pub sensors: Option<crate::scenario::Sensors>,
}

/// One control tick as the simulation did it, before recording: what the controller was given
/// (the gait's contact set and reference, the measured state), what it returned, and what the
/// plant did under its torques over the control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// Time at the start of the tick (s).
    pub t: f64,
    /// The contact set the controller was told (the gait's, after any late touch-down).
    pub contacts: ContactSet,
    /// The reference the controller tracked.
    pub reference: Reference,
    /// The plant's state at the start of the tick (after its stance change, if any): the true
    /// state, which the controller saw with the sensors' noise if the scenario has any.
    pub state: State,
    /// The controller's command.
    pub command: Command,
    /// What the plant did over the tick.
    pub report: StepReport,
}

impl Sample {
    /// The record of `tick`: its inputs and outputs, with the foot positions, the COP, the
    /// support margin and the swing feet's accelerations worked out with `dynamics` (the
    /// controller's model). Does not allocate.
    pub fn from_tick(tick: &Tick, dynamics: &impl Dynamics) -> Sample {
        let Tick {
            t,
            contacts,
            reference,
            state,
            command: cmd,
            report,
        } = tick;
        let model = dynamics.model();
        let mut feet = FootPositions::zeros();
        dynamics.foot_positions(&state.q, &mut feet);
        let mut force = FootPositions::zeros();
        let mut friction_ratio = [f64::NAN; N_LEGS];
        let mut slip = [0.0; N_LEGS];
        let mut slipping = [false; N_LEGS];
        let mut lift_off = [false; N_LEGS];
        for leg in Leg::ALL {
            let j = leg.index();
            let f = report.feet[j];
            force.set_column(j, &f.force);
            if contacts.contains(leg) {
                friction_ratio[j] = f.friction_ratio;
            }
            slip[j] = f.slip;
            slipping[j] = f.slipping;
            lift_off[j] = f.lift_off;
        }
        let polygon = SupportPolygon::new(*contacts, &feet, 0.0);
        let cop = cop_of(&feet, &force, model.total_mass() * model.gravity * 1e-6);
        let cop_margin = match cop {
            Some(_) if polygon.edges().is_empty() => f64::NAN,
            Some(c) => -polygon.violation(&c),
            None => f64::NAN,
        };
        let nan2 = Vector2::repeat(f64::NAN);
        let nan3 = Vector3::repeat(f64::NAN);
        let mut qdd_des = VectorQ::repeat(f64::NAN);
        let mut qdd_adm = VectorQ::repeat(f64::NAN);
        for i in 0..N_BASE {
            qdd_des[i] = cmd.qdd_ind_desired[i];
            qdd_adm[i] = cmd.qdd_ind[i];
        }
        let mut swing_target = [nan3; N_LEGS];
        let mut tip_acc_des = [nan3; N_LEGS];
        let mut tip_acc_adm = [nan3; N_LEGS];
        let mut jac = FootJacobians::zeros();
        let mut jdv = FootVector::zeros();
        if contacts.n_swing() > 0 {
            dynamics.foot_jacobians(&state.q, &mut jac);
            dynamics.foot_jdot_v(&state.q, &state.v, &mut jdv);
        }
        for leg in contacts.swing_legs() {
            let j = leg.index();
            let Some(col) = contacts.independent_index(leg) else {
                continue;
            };
            let first = leg.first_coordinate();
            for c in 0..3 {
                qdd_des[first + c] = cmd.qdd_ind_desired[col + c];
                qdd_adm[first + c] = cmd.qdd_ind[col + c];
            }
            if let Some(target) = &reference.swing_feet[j] {
                swing_target[j] = target.position;
            }
            let jb = jac.fixed_view::<3, N_BASE>(3 * j, 0);
            let jl = jac.fixed_view::<3, 3>(3 * j, first);
            let bias: Vector3<f64> = jdv.fixed_rows::<3>(3 * j).into_owned();
            tip_acc_des[j] = jb * cmd.qdd_ind_desired.fixed_rows::<N_BASE>(0)
                + jl * cmd.qdd_ind_desired.fixed_rows::<3>(col)
                + bias;
            tip_acc_adm[j] = jb * cmd.qdd_ind.fixed_rows::<N_BASE>(0)
                + jl * cmd.qdd_ind.fixed_rows::<3>(col)
                + bias;
        }
        let solve_time = match cmd.status {
            TickStatus::Unconstrained => cmd.tick_time,
            _ => cmd.solve_time,
        };
        Sample {
            t: *t,
            q: state.q,
            v: state.v,
            q_des: reference.q,
            v_des: reference.v,
            tau: cmd.tau,
            contacts: *contacts,
            plant_contacts: report.contacts(),
            feet,
            force,
            force_cmd: cmd.forces,
            friction_ratio,
            slip,
            slipping,
            lift_off,
            cop: cop.unwrap_or(nan2),
            cop_cmd: cmd.cop.unwrap_or(nan2),
            cop_margin,
            support: cmd.support,
            qdd_des,
            qdd_adm,
            swing_target,
            tip_acc_des,
            tip_acc_adm,
            status: Some(cmd.status),
            iterations: cmd.iterations + cmd.active_set_iterations,
            solve_us: solve_time.as_secs_f64() * 1e6,
            tick_us: cmd.tick_time.as_secs_f64() * 1e6,
            stop: false,
        }
    }
}

impl Sample {
    /// The record of the state a run stopped at (its last sample): `state` at `t`, the start of
    /// the tick that failed, with the gait's contact set `contacts` and `reference` for that
    /// tick, the feet `plant_contacts` the plant has on the ground, the foot positions worked
    /// out with `dynamics`, and the support polygon of `contacts` shrunk by `margin` (the
    /// controller's for that stance). No plant step was done from it: everything of one is
    /// NaN, the flags false. `command`: the controller's, when the plant's step is what failed
    /// (recorded as [`from_tick`](Self::from_tick) records it); `None`: none was computed,
    /// everything of a command is NaN too and the status `None`.
    #[allow(clippy::too_many_arguments)]
    pub fn at_stop(
        t: f64,
        state: &State,
        contacts: ContactSet,
        reference: &Reference,
        plant_contacts: ContactSet,
        margin: f64,
        dynamics: &impl Dynamics,
        command: Option<&Command>,
    ) -> Sample {
        if let Some(command) = command {
            let mut report = StepReport::default();
            for leg in Leg::ALL {
                report.feet[leg.index()] = FootReport {
                    contact: plant_contacts.contains(leg),
                    force: Vector3::repeat(f64::NAN),
                    friction_ratio: f64::NAN,
                    slipping: false,
                    lift_off: false,
                    slip: f64::NAN,
                };
            }
            let tick = Tick {
                t,
                contacts,
                reference: *reference,
                state: *state,
                command: *command,
                report,
            };
            return Sample {
                stop: true,
                ..Sample::from_tick(&tick, dynamics)
            };
        }
        let mut feet = FootPositions::zeros();
        dynamics.foot_positions(&state.q, &mut feet);
        let nan2 = Vector2::repeat(f64::NAN);
        let nan3 = Vector3::repeat(f64::NAN);
        let mut swing_target = [nan3; N_LEGS];
        for leg in contacts.swing_legs() {
            if let Some(target) = &reference.swing_feet[leg.index()] {
                swing_target[leg.index()] = target.position;
            }
        }
        Sample {
            t,
            q: state.q,
            v: state.v,
            q_des: reference.q,
            v_des: reference.v,
            tau: Torques::repeat(f64::NAN),
            contacts,
            plant_contacts,
            feet,
            force: FootPositions::repeat(f64::NAN),
            force_cmd: FootPositions::repeat(f64::NAN),
            friction_ratio: [f64::NAN; N_LEGS],
            slip: [f64::NAN; N_LEGS],
            slipping: [false; N_LEGS],
            lift_off: [false; N_LEGS],
            cop: nan2,
            cop_cmd: nan2,
            cop_margin: f64::NAN,
            support: SupportPolygon::new(contacts, &feet, margin),
            qdd_des: VectorQ::repeat(f64::NAN),
            qdd_adm: VectorQ::repeat(f64::NAN),
            swing_target,
            tip_acc_des: [nan3; N_LEGS],
            tip_acc_adm: [nan3; N_LEGS],
            status: None,
            iterations: 0,
            solve_us: f64::NAN,
            tick_us: f64::NAN,
            stop: true,
        }
    }

    /// Whether this is the state a run stopped at ([`at_stop`](Self::at_stop)), not a tick.
    pub fn is_stop(&self) -> bool {
        self.stop
    }
}

/// The centre of pressure of all feet pressing on the ground, `None` below `min_total` (N).
fn cop_of(feet: &FootPositions, force: &FootPositions, min_total: f64) -> Option<Vector2<f64>> {
    let mut sum = 0.0;
    let mut moment = Vector2::zeros();
    for j in 0..N_LEGS {
        let fz = force[(2, j)].max(0.0);
        sum += fz;
        moment += Vector2::new(feet[(0, j)], feet[(1, j)]) * fz;
    }
    (sum > min_total).then(|| moment / sum)
}

/// Where the samples of a run go, one per tick in order, as the simulation makes them. A
/// `Vec<Sample>` keeps them all (what [`Summary`](super::Summary) and the plots read); a
/// recorder that writes each row out as it comes (a streamed `timeseries.csv`) needs none
/// kept.
pub trait Recorder {
    /// Why a sample could not be recorded ([`Infallible`] in memory; an I/O error for a
    /// writer).
    type Error;
    /// Takes the sample of the next tick.
    fn record(&mut self, sample: &Sample) -> Result<(), Self::Error>;
}

impl Recorder for Vec<Sample> {
    type Error = Infallible;

    fn record(&mut self, sample: &Sample) -> Result<(), Infallible> {
        self.push(*sample);
        Ok(())
    }
}
