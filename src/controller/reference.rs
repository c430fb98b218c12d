//! What a control tick reads (the measured [`State`], the [`Reference`]) and what it returns
//! (the [`Command`]).

use std::time::Duration;

use nalgebra::{SVector, Vector2, Vector3};

use crate::controller::polygon::SupportPolygon;
use crate::dynamics::{FootPositions, VectorQ};
use crate::{ContactSet, Leg, N_LEGS};

/// Number of actuated joints.
pub const N_JOINTS: usize = 12;
/// Joint torques, in the order of q_L (LF, RF, LH, RH; HAA, HFE, KFE).
pub type Torques = SVector<f64, N_JOINTS>;

/// The measured state: q = [x, y, z, yaw, pitch, roll, q_L] and v = dq/dt (docs/method.md section 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Configuration: the body frame's origin (m, world frame), its Z-Y-X Euler angles yaw,
    /// pitch, roll (rad), the 12 joint angles (rad).
    pub q: VectorQ,
    /// dq/dt, in the same layout: the body's world-frame linear velocity, the Euler-angle
    /// rates (not the angular velocity), the joint rates.
    pub v: VectorQ,
}

/// A Cartesian target for a swing foot (world frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootTarget {
    /// Desired foot-tip position (m, world frame).
    pub position: Vector3<f64>,
    /// Desired foot-tip velocity (m/s, world frame).
    pub velocity: Vector3<f64>,
    /// Feed-forward foot-tip acceleration (m/s^2, world frame), added to the Cartesian PD law.
    pub acceleration: Vector3<f64>,
}

/// The desired motion, in full 18-coordinate layout; a tick reads only the independent
/// coordinates of its contact set (the body, and the joints of the swing legs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Desired q (the body pose and the swing-leg joint angles are read).
    pub q: VectorQ,
    /// Desired v.
    pub v: VectorQ,
    /// Feed-forward acceleration added to the PD law (zero by default).
    pub feedforward: VectorQ,
    /// A Cartesian target per leg, used instead of the joint-space PD when that leg swings.
    pub swing_feet: [Option<FootTarget>; N_LEGS],
}

impl Reference {
    /// Hold the configuration `q` at rest.
    pub fn at_rest(q: VectorQ) -> Self {
        Reference {
            q,
            v: VectorQ::zeros(),
            feedforward: VectorQ::zeros(),
            swing_feet: [None; N_LEGS],
        }
    }
}

/// Which constraints the relaxed fallback QP violated, by how much, measured on its solution.
/// Zero means satisfied.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Relaxation {
    /// Largest shortfall of a stance foot's normal force below `min_normal_force` (N).
    pub normal_force: f64,
    /// Distance of the COP outside the shrunk support polygon (m).
    pub cop: f64,
    /// Largest excess of a joint torque over its limit (N m).
    pub torque: f64,
    /// Largest excess of a tangential force over its friction bound (N).
    pub friction: f64,
}

/// Why the active-set solver's result was not used (see [`TickStatus::Fallback`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FallbackReason {
    /// It reached `SolverSettings::active_set_max_iter`.
    MaxIterations,
    /// It reported a solution whose KKT residual exceeded `SolverSettings::polish_tol`.
    KktCheck,
    /// The QP's Hessian was not numerically positive definite for its Cholesky factor.
    NotPositiveDefinite,
    /// The QP's data held a NaN or an infinity.
    NonFiniteInput,
    /// Its arithmetic broke down (a non-finite iterate).
    NumericalError,
}

/// What a tick whose active-set solve did not give a certified optimum returned instead.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Fallback {
    /// Why the active-set solution was not used.
    pub reason: FallbackReason,
    /// The KKT residual of what the active-set solver returned (scaled units; NaN if it
    /// returned no point).
    pub active_set_kkt: f64,
    /// Clarabel's status of the fallback solve (`Solved`, `AlmostSolved`, `MaxIterations`, ...).
    pub clarabel: &'static str,
    /// Whether the tick's solution is nevertheless the QP's optimum: Clarabel's solution
    /// polished on its active set and verified (primal and dual feasibility to
    /// `SolverSettings::polish_tol`). False: Clarabel's interior point, to its tolerances.
    pub exact: bool,
}

/// How the accelerations and forces of a tick were obtained: by the QP (solved, relaxed, by
/// a fallback, to an interior point) or without one (the pseudo-inverse baseline, a
/// singular-leg hold). Not an error: every status comes with finite torques.
///
/// Only [`TickStatus::Solved`] (and a [`TickStatus::Fallback`] with `exact`) is the QP's optimum to
/// rounding; every other status says what the tick returned instead, and `summary.json` counts
/// each.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TickStatus {
    /// The QP's optimum: the active-set solver's solution with its KKT residual within
    /// `SolverSettings::polish_tol` (1e-9 in the scaled units), or Clarabel's polished on its
    /// active set and verified the same way (the cone, or `active_set` off); in flight the
    /// unconstrained minimiser.
    Solved,
    /// Clarabel reported reduced accuracy ("almost solved"); every constraint still holds after
    /// the force polish, to the reduced tolerance for the COP rows.
    AlmostSolved,
    /// The QP was infeasible; the relaxed QP (each constraint group with a heavily weighted
    /// slack) was solved instead, violating the constraints by the amounts given.
    SolvedRelaxed(Relaxation),
    /// Clarabel stopped at its iteration limit; its last iterate was used (forces polished onto
    /// the friction set).
    MaxIterations,
    /// Clarabel stopped for another reason (numerical error, insufficient progress) with a
    /// finite iterate, which was used after the polish.
    Inaccurate,
    /// Clarabel solved the QP to its tolerances (1e-8) but its solution could not be made
    /// exact: a friction cone is active (the cone model; a cone is not a linear row), or the
    /// polish on its active set failed its KKT check. The tick used Clarabel's interior point,
    /// its forces projected onto the friction set.
    InteriorPoint,
    /// The active-set solver did not give a certified optimum and Clarabel solved the QP
    /// instead: why, and what it gave.
    Fallback(Fallback),
    /// No QP: the pseudo-inverse baseline of eq. (20-21).
    Unconstrained,
    /// A stance leg was singular, so no accelerations could be computed: the controller held,
    /// with zero accelerations under the previous tick's forces (see
    /// [`controller::hold`](crate::controller::hold)). Only without
    /// [`Settings::strict`](crate::controller::Settings::strict); with it the tick is
    /// [`ControlError::SingularLeg`](crate::controller::ControlError::SingularLeg).
    SingularLegHold(SingularHold),
}

/// Which QP solvers a tick ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum QpSolvers {
    /// None: the pseudo-inverse baseline, a singular-leg hold, or flight.
    None,
    /// The dense active-set solver only.
    ActiveSet,
    /// On Clarabel's path (the cone, or the active-set solver off): the last tick's active set
    /// verified by the KKT conditions, without any solver.
    LastActiveSet,
    /// Clarabel only (the cone, or the active-set solver off), its relaxed QP included.
    Clarabel,
    /// The active-set solver, then Clarabel (a fallback, or the relaxed QP of an infeasible
    /// tick).
    ActiveSetThenClarabel,
}

/// Which stance leg made a tick hold, and how singular it was.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SingularHold {
    /// The first stance leg below the threshold.
    #[serde(serialize_with = "leg_name")]
    pub leg: Leg,
    /// Its det J_L at the measured state (m^3).
    pub det: f64,
    /// |det J_L| over its nominal-stance value (NaN if undefined), below
    /// [`Settings::singular_leg_ratio`](crate::controller::Settings::singular_leg_ratio).
    pub ratio: f64,
}

/// The result of one control tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// The 12 joint torques (N m).
    pub tau: Torques,
    /// The contact set of the tick.
    pub contacts: ContactSet,
    /// Number of independent coordinates (6 + 3 * swing legs); the first `n_ind` entries of the
    /// acceleration vectors below are meaningful, the rest are zero.
    pub n_ind: usize,
    /// The PD law's accelerations qdd_ind^d (eq. 22).
    pub qdd_ind_desired: VectorQ,
    /// The admissible accelerations qdd_ind of the QP.
    pub qdd_ind: VectorQ,
    /// The full acceleration qdd = chi qdd_ind + chidot qd_ind.
    pub qdd: VectorQ,
    /// Contact force on each foot (column per leg, world frame, the ground on the robot); zero
    /// for swing legs.
    pub forces: FootPositions,
    /// Centre of pressure (world x, y), `None` when the total normal force is zero.
    pub cop: Option<Vector2<f64>>,
    /// The support polygon and its edges shrunk by the margin.
    pub support: SupportPolygon,
    /// How the QP went.
    pub status: TickStatus,
    /// Whether the QP's solution is exact to rounding: the active-set solver's certified
    /// solution, or the active-set polish of Clarabel's.
    pub polished: bool,
    /// Whether the tick's QP started from the last tick's active set: the active-set solver's
    /// warm start (however many corrections it then took), or on Clarabel's path that set
    /// verified as optimal (Clarabel was not called).
    pub warm_started: bool,
    /// Which QP solvers ran.
    pub solvers: QpSolvers,
    /// Clarabel's iterations (both solves if the relaxed QP ran; 0 when Clarabel did not run).
    pub iterations: u32,
    /// The active-set solver's iterations, rows added plus rows dropped (0 when it did not
    /// run, or when the last tick's active set was already optimal).
    pub active_set_iterations: u32,
    /// Wall time of the QP solve(s).
    pub solve_time: Duration,
    /// Wall time of the whole tick.
    pub tick_time: Duration,
}

/// What every tick computes, with or without a QP: the torques and the motion and forces
/// behind them ([`Command::new`] adds how they were obtained).
pub(crate) struct Motion {
    pub tau: Torques,
    pub contacts: ContactSet,
    pub qdd_ind_desired: VectorQ,
    pub qdd_ind: VectorQ,
    pub qdd: VectorQ,
    pub forces: FootPositions,
    pub cop: Option<Vector2<f64>>,
    pub support: SupportPolygon,
}

/// How a tick's QP was solved; [`QpRun::NONE`] for a tick without one.
#[derive(Clone, Copy)]
pub(crate) struct QpRun {
    pub polished: bool,
    pub warm_started: bool,
    pub solvers: QpSolvers,
    pub iterations: u32,
    pub active_set_iterations: u32,
    pub solve_time: Duration,
}

impl QpRun {
    /// No QP ran (the pseudo-inverse baseline, a singular-leg hold).
    pub const NONE: QpRun = QpRun {
        polished: false,
        warm_started: false,
        solvers: QpSolvers::None,
        iterations: 0,
        active_set_iterations: 0,
        solve_time: Duration::ZERO,
    };
}

impl Command {
    /// The one place a tick's command is assembled, for every controller; `start` is when the
    /// tick began (its wall time ends here).
    pub(crate) fn new(
        motion: Motion,
        status: TickStatus,
        qp: QpRun,
        start: std::time::Instant,
    ) -> Command {
        Command {
            tau: motion.tau,
            contacts: motion.contacts,
            n_ind: motion.contacts.n_ind(),
            qdd_ind_desired: motion.qdd_ind_desired,
            qdd_ind: motion.qdd_ind,
            qdd: motion.qdd,
            forces: motion.forces,
            cop: motion.cop,
            support: motion.support,
            status,
            polished: qp.polished,
            warm_started: qp.warm_started,
            solvers: qp.solvers,
            iterations: qp.iterations,
            active_set_iterations: qp.active_set_iterations,
            solve_time: qp.solve_time,
            tick_time: start.elapsed(),
        }
    }

    /// The contact force on `leg`'s foot, `None` if it swings.
    pub fn force(&self, leg: Leg) -> Option<Vector3<f64>> {
        self.contacts
            .contains(leg)
            .then(|| self.forces.column(leg.index()).into_owned())
    }

    /// The stance forces in leg order.
    pub fn stance_forces(&self) -> impl Iterator<Item = (Leg, Vector3<f64>)> + '_ {
        self.contacts
            .stance_legs()
            .map(|leg| (leg, self.forces.column(leg.index()).into_owned()))
    }

    /// The admissible accelerations as a slice of length `n_ind`.
    pub fn qdd_ind_slice(&self) -> &[f64] {
        &self.qdd_ind.as_slice()[..self.n_ind]
    }

    /// The desired accelerations as a slice of length `n_ind`.
    pub fn qdd_ind_desired_slice(&self) -> &[f64] {
        &self.qdd_ind_desired.as_slice()[..self.n_ind]
    }
}

/// Serialises a leg by its name (`"RF"`), for the hold's status in JSON.
fn leg_name<S: serde::Serializer>(leg: &Leg, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(leg.name())
}
