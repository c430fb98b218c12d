//! `summary.json`: the figures of merit of a run.
//!
//! - the body pose error is measured against the gait's desired pose at each tick (walking: the
//!   planned path): position error |p - p_d| (m), angle error |(yaw, pitch, roll) - desired|
//!   (rad, Euclidean norm of the wrapped Euler-angle errors); a run that stopped early is
//!   measured up to the state it stopped at (its last sample, [`Sample::at_stop`]), the one
//!   its failure describes;
//! - so is the largest torque ratio, if the plant failed to step under the stopping tick's
//!   command; every other figure is over the ticks done (the state a run stopped at had no
//!   plant step);
//! - `settle_time_s`: time from the end of the push (from 0 without one) after which both
//!   errors stay within the tolerances to the end of the run; `null` if they are outside at the
//!   end;
//! - the contact figures are over the feet the gait has on the ground at each tick, from the
//!   plant's forces (rigid plant: the forces the pinned feet need; compliant: the ground's);
//! - `recovered`: the run finished, the body settled within `window` of the push's end, no
//!   stance foot lifted off (or would have: F_z < 0), none slipped more than `max_slip`
//!   (compliant) and none needed more friction than mu (rigid: |F_t| > mu F_z would slip).

use serde::Serialize;

use super::record::{RunInfo, Sample};
use crate::controller::pd::wrap_angle;
use crate::controller::TickStatus;
use crate::Leg;

/// Median, 99th percentile and maximum of a sample, by nearest rank (the sorted element at
/// index round(p (n - 1)), no interpolation); all zero for an empty sample. In the summary the
/// values are wall times in microseconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Percentiles {
    /// The element at rank round(0.5 (n - 1)).
    pub median: f64,
    /// The element at rank round(0.99 (n - 1)): with 51 values or fewer, the maximum.
    pub p99: f64,
    /// The largest element.
    pub max: f64,
}

impl Percentiles {
    /// Of `values` (sorted in place).
    pub fn of(values: &mut [f64]) -> Self {
        if values.is_empty() {
            return Percentiles::default();
        }
        values.sort_by(f64::total_cmp);
        let at = |p: f64| values[((values.len() - 1) as f64 * p).round() as usize];
        Percentiles {
            median: at(0.5),
            p99: at(0.99),
            max: values[values.len() - 1],
        }
    }
}

/// How many ticks ended with each controller status ([`TickStatus`]); the counts add up to the
/// ticks done (`fallback_inexact` is a part of `fallback`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct StatusCounts {
    /// [`TickStatus::Solved`]: the QP's optimum, certified (also the ticks in flight).
    pub solved: usize,
    /// [`TickStatus::AlmostSolved`]: Clarabel's reduced accuracy.
    pub almost_solved: usize,
    /// [`TickStatus::SolvedRelaxed`]: the QP was infeasible and a constraint group was relaxed.
    pub solved_relaxed: usize,
    /// [`TickStatus::MaxIterations`]: Clarabel's last iterate at its iteration limit.
    pub max_iterations: usize,
    /// [`TickStatus::Inaccurate`]: Clarabel stopped early for another reason.
    pub inaccurate: usize,
    /// [`TickStatus::Unconstrained`]: ticks of the pseudo-inverse baseline (no QP).
    pub unconstrained: usize,
    /// [`TickStatus::SingularLegHold`]: a stance leg was singular and the controller held.
    pub singular_leg_hold: usize,
    /// [`TickStatus::InteriorPoint`]: Clarabel's interior point, not made exact (an active
    /// friction cone, or a polish that failed its check).
    pub interior_point: usize,
    /// [`TickStatus::Fallback`]: the active-set solver did not certify an optimum and Clarabel
    /// solved the QP.
    pub fallback: usize,
    /// Of the `fallback` ticks (counted there too, not again in the sum), those whose answer is
    /// not the exact optimum either (Clarabel's interior point).
    pub fallback_inexact: usize,
}

/// How far past the model's torque limit (a fraction of it) a commanded torque may be and still
/// count as within it: the QP's torque rows hold to its feasibility tolerance, not exactly.
pub const TORQUE_LIMIT_TOLERANCE: f64 = 1e-6;

/// The contents of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The scenario's name ([`Scenario::name`](crate::scenario::Scenario::name)).
    pub scenario: String,
    /// The robot's name ([`Scenario::robot`](crate::scenario::Scenario::robot)).
    pub robot: String,
    /// `rigid` or `compliant` ([`PlantKind::name`](crate::scenario::PlantKind::name)).
    pub plant: String,
    /// `qp` or `pseudo-inverse`
    /// ([`ControllerKind::name`](crate::scenario::ControllerKind::name)).
    pub controller: String,
    /// Simulated time (s): the ticks done times the control period, shorter than the
    /// scenario's duration when the run stopped early.
    pub duration_s: f64,
    /// Control ticks done (one sample each; a run that stopped early has one sample more, the
    /// state it stopped at).
    pub ticks: usize,
    /// Start of the push window (s); `null` without a push.
    pub push_start_s: Option<f64>,
    /// End of the push window (s), exclusive; `null` without a push.
    pub push_end_s: Option<f64>,
    /// Whether every recovery criterion holds (see the module documentation); exactly when
    /// `not_recovered_because` is empty.
    pub recovered: bool,
    /// Why `recovered` is false, one sentence per failed criterion (empty when it is true).
    pub not_recovered_because: Vec<String>,
    /// Time from the end of the push (from 0 without one; 0 if the errors were back before it
    /// ended) after which both pose errors stay within the tolerances to the end (s). `null`
    /// if they are outside at the end or the run stopped early.
    pub settle_time_s: Option<f64>,
    /// Largest body position error |p - p_d| over the run (m, world frame), the state it
    /// stopped at included.
    pub max_position_error_m: f64,
    /// Largest body angle error over the run: the Euclidean norm of the wrapped yaw, pitch and
    /// roll errors (rad), the state it stopped at included.
    pub max_angle_error_rad: f64,
    /// Body position error at the last sample (m): the start of the last tick done, or the
    /// state the run stopped at.
    pub final_position_error_m: f64,
    /// Body angle error at the last sample (rad), as `final_position_error_m`.
    pub final_angle_error_rad: f64,
    /// Largest |F_t| / F_z of the plant's force on a stance foot over the run; `null` (infinite)
    /// when a stance foot had a tangential force with F_z <= 0.
    pub max_friction_ratio: f64,
    /// Largest |tau| / limit of any joint over the run (the model's torque limits), the command
    /// of a tick whose plant step failed included: above 1, the controller asked for a torque
    /// the robot does not have.
    pub max_torque_ratio: f64,
    /// The slip limit mu: the model's on the rigid plant, the ground's on the compliant one.
    pub friction_coefficient: f64,
    /// The controller's friction bound: its assumed mu with the cone; with the pyramid
    /// mu / sqrt 2, the bound on each of |F_x| / F_z and |F_y| / F_z.
    pub controller_friction_bound: f64,
    /// Smallest plant normal force F_z on a stance foot over the run (N); negative when the
    /// rigid plant's pinned foot would have had to pull; 0 without any stance foot.
    pub min_normal_force_n: f64,
    /// Smallest signed distance of the plant forces' centre of pressure inside the unshrunk
    /// support polygon of the stance feet (m, negative outside); ticks without a COP or a
    /// polygon are skipped; 0 if there was none.
    pub min_cop_margin_m: f64,
    /// Largest horizontal slip of a stance foot from its touch-down point (m); 0 on the rigid
    /// plant, whose feet cannot slide.
    pub max_foot_slip_m: f64,
    /// Whether a stance foot lifted off (or, on the rigid plant, would have) in any tick.
    pub lift_off: bool,
    /// Ticks in which the plant reported a (would-be) slip of a stance foot.
    pub slip_ticks: usize,
    /// Ticks in which the plant reported a (would-be) lift-off of a stance foot.
    pub lift_off_ticks: usize,
    /// Wall time of the QP solve(s) per tick (us); for the pseudo-inverse controller, its whole
    /// tick.
    pub qp_solve_us: Percentiles,
    /// Wall time of the controller's whole tick (us).
    pub controller_tick_us: Percentiles,
    /// How many ticks ended with each controller status.
    pub qp_status: StatusCounts,
    /// Simulated seconds per wall-clock second of the loop (0 if no wall time was measured).
    pub realtime_factor: f64,
    /// Wall-clock time of the simulation loop (s), controller and plant together.
    pub wall_time_s: f64,
    /// Why the run stopped early: the controller's or plant's error and when; `null` when it
    /// ran to the end.
    pub failure: Option<String>,
    /// When the run stopped early: the start of the failing tick (s), the time a plot marks;
    /// `null` when it ran to the end.
    pub stopped_at_s: Option<f64>,
    /// The plot files written (names in the output directory); empty until the caller that
    /// writes them fills it in.
    pub plots: Vec<String>,
    /// The 3-D replay written (`replay.html`, [`super::replay`]), if any; `None` until the
    /// caller that writes it fills it in.
    pub replay: Option<String>,
    /// How the plant differed from the controller's model (`[perturbation]`); absent when it
    /// did not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub perturbation: Option<crate::scenario::Perturbation>,
    /// The sensors' noise and the actuation delay (`[sensors]`); absent when exact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensors: Option<crate::scenario::Sensors>,
}

/// Position and angle errors of the body at `s` against its desired pose.
pub fn pose_errors(s: &Sample) -> (f64, f64) {
    let dp = (0..3)
        .map(|i| (s.q[i] - s.q_des[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let da = (3..6)
        .map(|i| wrap_angle(s.q[i] - s.q_des[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    (dp, da)
}

impl Summary {
    /// The summary of a run.
    pub fn new(info: &RunInfo, samples: &[Sample]) -> Self {
        let push_end = info.push.map(|(_, e)| e).unwrap_or(0.0);
        let mut max_p: f64 = 0.0;
        let mut max_a: f64 = 0.0;
        let mut last_bad: Option<f64> = None;
        let mut max_ratio: f64 = 0.0;
        let mut min_fz = f64::INFINITY;
        let mut min_margin = f64::INFINITY;
        let mut max_slip: f64 = 0.0;
        let mut max_torque_ratio: f64 = 0.0;
        let (mut slip_ticks, mut lift_ticks) = (0, 0);
        let mut status = StatusCounts::default();
        let dt = info.control_period;
        for s in samples {
            let (dp, da) = pose_errors(s);
            max_p = max_p.max(dp);
            max_a = max_a.max(da);
            if dp > info.position_tolerance || da > info.angle_tolerance {
                last_bad = Some(s.t);
            }
            // The state a run stopped at has its pose, and the command a plant could not step
            // under if that is what stopped it; nothing else of a tick.
            if s.status.is_some() {
                for (tau, limit) in s.tau.iter().zip(&info.torque_limits) {
                    max_torque_ratio = max_torque_ratio.max(tau.abs() / limit);
                }
            }
            let (Some(tick_status), false) = (s.status, s.stop) else {
                continue;
            };
            let mut slipped = false;
            let mut lifted = false;
            for leg in s.contacts.stance_legs() {
                let j = leg.index();
                let r = s.friction_ratio[j];
                if r.is_nan() || r > max_ratio {
                    max_ratio = if r.is_nan() { f64::INFINITY } else { r };
                }
                min_fz = min_fz.min(s.force[(2, j)]);
                max_slip = max_slip.max(s.slip[j]);
                slipped |= s.slipping[j];
                lifted |= s.lift_off[j];
            }
            slip_ticks += slipped as usize;
            lift_ticks += lifted as usize;
            if s.cop_margin.is_finite() {
                min_margin = min_margin.min(s.cop_margin);
            }
            match tick_status {
                TickStatus::Solved => status.solved += 1,
                TickStatus::AlmostSolved => status.almost_solved += 1,
                TickStatus::SolvedRelaxed(_) => status.solved_relaxed += 1,
                TickStatus::MaxIterations => status.max_iterations += 1,
                TickStatus::Inaccurate => status.inaccurate += 1,
                TickStatus::Unconstrained => status.unconstrained += 1,
                TickStatus::SingularLegHold(_) => status.singular_leg_hold += 1,
                TickStatus::InteriorPoint => status.interior_point += 1,
                TickStatus::Fallback(f) => {
                    status.fallback += 1;
                    status.fallback_inexact += usize::from(!f.exact);
                }
            }
        }
        let finished = info.failure.is_none();
        let end = samples.last().map(|s| s.t).unwrap_or(0.0);
        let settle_time = match last_bad {
            _ if !finished => None,
            None => Some(0.0),
            Some(t) if finished && t + dt <= end => Some((t + dt - push_end).max(0.0)),
            Some(_) => None,
        };
        let (fp, fa) = samples.last().map(pose_errors).unwrap_or((0.0, 0.0));
        let rigid = info.plant == "rigid";
        let lift_off = lift_ticks > 0 || min_fz < 0.0;
        let mut why = Vec::new();
        if let Some(f) = &info.failure {
            why.push(format!("the run stopped: {f}"));
        }
        match settle_time {
            Some(t) if t <= info.window => {}
            Some(t) => why.push(format!(
                "the body settled {t:.3} s after the push, later than {} s",
                info.window
            )),
            None => why.push(format!(
                "the body is not back within {} m and {} rad at the end",
                info.position_tolerance, info.angle_tolerance
            )),
        }
        if lift_off {
            why.push("a stance foot lifted off (or would have)".to_owned());
        }
        if rigid && max_ratio > info.mu * (1.0 + 1e-6) {
            why.push(format!(
                "a stance foot needed a friction ratio of {max_ratio:.3} > mu = {}",
                info.mu
            ));
        }
        // A recovery that needs torques the robot does not have is none: with the model's
        // limits as QP rows this can only come from a relaxed solve, without them (the paper's
        // QP) from any tick.
        if max_torque_ratio > 1.0 + TORQUE_LIMIT_TOLERANCE {
            why.push(format!(
                "a commanded torque was {max_torque_ratio:.3} times the model's limit"
            ));
        }
        if !rigid && max_slip > info.max_slip {
            why.push(format!(
                "a stance foot slipped {:.2} mm > {:.2} mm",
                max_slip * 1e3,
                info.max_slip * 1e3
            ));
        }
        let ticks: Vec<&Sample> = samples.iter().filter(|s| !s.is_stop()).collect();
        let mut solve: Vec<f64> = ticks.iter().map(|s| s.solve_us).collect();
        let mut tick: Vec<f64> = ticks.iter().map(|s| s.tick_us).collect();
        let simulated = ticks.len() as f64 * dt;
        Summary {
            scenario: info.scenario.clone(),
            robot: info.robot.clone(),
            plant: info.plant.to_owned(),
            controller: info.controller.to_owned(),
            duration_s: simulated,
            ticks: ticks.len(),
            push_start_s: info.push.map(|p| p.0),
            push_end_s: info.push.map(|p| p.1),
            recovered: why.is_empty(),
            not_recovered_because: why,
            settle_time_s: settle_time,
            max_position_error_m: max_p,
            max_angle_error_rad: max_a,
            final_position_error_m: fp,
            final_angle_error_rad: fa,
            max_friction_ratio: max_ratio,
            max_torque_ratio,
            friction_coefficient: info.mu,
            controller_friction_bound: info.mu_controller,
            min_normal_force_n: if min_fz.is_finite() { min_fz } else { 0.0 },
            min_cop_margin_m: if min_margin.is_finite() {
                min_margin
            } else {
                0.0
            },
            max_foot_slip_m: max_slip,
            lift_off,
            slip_ticks,
            lift_off_ticks: lift_ticks,
            qp_solve_us: Percentiles::of(&mut solve),
            controller_tick_us: Percentiles::of(&mut tick),
            qp_status: status,
            realtime_factor: if info.wall_time > 0.0 {
                simulated / info.wall_time
            } else {
                0.0
            },
            wall_time_s: info.wall_time,
            failure: info.failure.clone(),
            stopped_at_s: info.stopped_at,
            plots: Vec::new(),
            replay: None,
            perturbation: info.perturbation,
            sensors: info.sensors,
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary serializes")
    }

    /// A one-line verdict for the terminal: recovered or not, and if the run stopped early
    /// when and why ([`failure`](Self::failure)); then the figures of merit. The timing is the
    /// QP's median solve for the QP controller, the controller's median tick for the
    /// pseudo-inverse one (which solves no QP). No figure prints as "-0.0".
    pub fn verdict(&self) -> String {
        let outcome = match (&self.failure, self.recovered) {
            (Some(why), _) => format!("NOT recovered, the run stopped early ({why})"),
            (None, true) => "recovered".to_owned(),
            (None, false) => "NOT recovered".to_owned(),
        };
        // Ticks the controller could only hold are rare and matter: say so when there are any.
        let outcome = match self.qp_status.singular_leg_hold {
            0 => outcome,
            n => format!(
                "{outcome}, {n} singular-leg hold tick{}",
                if n == 1 { "" } else { "s" }
            ),
        };
        let timing = if self.qp_status.unconstrained == self.ticks && self.ticks > 0
            || self.controller == "pseudo-inverse"
        {
            format!(
                "controller tick median {} us",
                fixed(self.controller_tick_us.median, 0)
            )
        } else {
            format!("QP median {} us", fixed(self.qp_solve_us.median, 0))
        };
        format!(
            "{} ({}) on {} with {}: {} (settle {}, max error {} mm / {} rad, friction ratio {} (mu {}), min Fz {} N, min COP margin {} mm, slip {} mm, lift-off {}, {}, {}x real time)",
            self.scenario,
            self.robot,
            self.plant,
            self.controller,
            outcome,
            self.settle_time_s
                .map(|t| format!("{} s", fixed(t, 3)))
                .unwrap_or_else(|| "never".to_owned()),
            fixed(self.max_position_error_m * 1e3, 1),
            fixed(self.max_angle_error_rad, 4),
            fixed(self.max_friction_ratio, 3),
            self.friction_coefficient,
            fixed(self.min_normal_force_n, 1),
            fixed(self.min_cop_margin_m * 1e3, 1),
            fixed(self.max_foot_slip_m * 1e3, 2),
            if self.lift_off { "yes" } else { "no" },
            timing,
            fixed(self.realtime_factor, 0),
        )
    }
}

/// `x` with `digits` decimals, without the sign of a value that rounds to zero ("0.0", never
/// "-0.0").
pub fn fixed(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_owned(),
        _ => s,
    }
}

/// The legs, for column names.
pub fn leg_names() -> [&'static str; 4] {
    Leg::ALL.map(|l| l.name())
}

#[cfg(test)]
mod tests {
    use super::fixed;

    #[test]
    fn no_negative_zero() {
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-0.04, 1), "0.0");
        assert_eq!(fixed(-1e-14, 1), "0.0");
        assert_eq!(fixed(-0.05001, 1), "-0.1");
        assert_eq!(fixed(2.5, 0), "2");
        assert_eq!(fixed(f64::INFINITY, 3), "inf");
    }
}
