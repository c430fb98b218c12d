//! Controller settings: a plain struct with documented defaults (docs/method.md section 4) and a
//! `validate()` that names the offending field.

use crate::controller::error::ControlError;
use crate::{Model, N_BASE};

/// How the no-slip condition is imposed on each stance foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionModel {
    /// The paper's inscribed pyramid (eq. 29-31): |F_x|, |F_y| <= mu_A F_z, mu_A = mu / sqrt(2),
    /// 4 linear rows per foot (plus F_z >= f_min).
    Pyramid,
    /// The exact Coulomb cone ||(F_x, F_y)|| <= mu F_z: one second-order cone per foot.
    Cone,
}

/// The QP solvers' settings that the controller exposes.
///
/// Which solver runs is decided by the friction model, not by a setting a user must choose:
/// with the pyramid (linear rows only) the primary QP is solved by quadbal-qp's dense dual
/// active-set method (Goldfarb-Idnani; exact, certified by its KKT residual, a few
/// microseconds), with Clarabel only as its fallback (`active_set`, default true, exists to
/// compare the two: false solves the pyramid's QP with Clarabel and its polish). The exact
/// cone (a second-order cone is not a linear row) and the relaxed QP of an infeasible tick are
/// always Clarabel's.
///
/// Clarabel's settings: all others are Clarabel's defaults, except presolve, zero-dropping and
/// verbosity, which are always off so the sparsity pattern stays fixed and the data can be
/// updated in place.
///
/// The defaults were chosen with `benches/clarabel_tuning.rs` (`cargo bench -p quadbal --bench
/// clarabel_tuning` prints the table) against the accuracy tests: at `tol` 1e-8 the interior-point method takes a median of
/// 9 iterations (4 feet) or 10 (3 feet) and the active-set polish succeeds on about 97% of
/// states with binding rows (100% when nothing binds), making those solutions exact; the rest
/// are accurate to about 1e-8 in the scaled units, inside the 1e-7 of the tests. 1e-7 and 1e-6
/// save at most one iteration but the polish then fails more often (90%, 73% success) and the
/// admissible == desired test fails without it; 1e-9 costs an iteration for what the polish
/// already gives. Iterative refinement costs 40-80% more per solve and changes no result at the
/// tested accuracy; Clarabel's equilibration changes neither the iterations nor the accuracy
/// (the controller scales rows and variables itself) and is off so that a fresh and an updated
/// solver compute with identical data. A larger `max_step_fraction` (0.995, 0.999) saves an
/// iteration on some three-foot problems only.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    /// Maximum interior-point iterations. The QPs converge in 8-13 iterations near the
    /// stance; 50 leaves ample room and bounds the worst-case tick.
    pub max_iter: u32,
    /// Absolute and relative duality-gap tolerance (`tol_gap_abs`, `tol_gap_rel`). Default 1e-8.
    pub tol_gap: f64,
    /// Primal and dual feasibility tolerance (`tol_feas`). Variables are scaled to O(1), so this
    /// is about the relative accuracy of the forces; the force polish makes friction exact
    /// anyway. Default 1e-8.
    pub tol_feas: f64,
    /// Clarabel's iterative refinement of each KKT solve. Default off.
    pub iterative_refinement: bool,
    /// Clarabel's own Ruiz equilibration. Default off: the controller scales rows and variables
    /// itself, and an equilibration computed once at construction would be reapplied to every
    /// later tick's data.
    pub equilibrate: bool,
    /// Largest fraction of the step to the boundary of the cone (`max_step_fraction`).
    pub max_step_fraction: f64,
    /// Active-set polish of the interior-point solution (see `QpInstance::polish`): when the
    /// rows Clarabel marks active give a feasible, dual-feasible equality-constrained solution,
    /// use it. It makes the result exact (to rounding) at a loose `tol_gap`/`tol_feas`.
    pub polish: bool,
    /// Primal and dual feasibility tolerance of the polished solution (scaled units), and the
    /// KKT residual ([`quadbal_qp::KktResidual::max`], in the same units) an active-set solve
    /// must reach to count as the QP's optimum. Default 1e-9.
    pub polish_tol: f64,
    /// Before calling Clarabel, try the active set of the previous tick of the same contact set
    /// (the empty set at first): solve the equality-constrained QP on it and, if the KKT
    /// conditions verify (every row satisfied, multipliers nonnegative; sufficient for this
    /// convex QP), take that exact solution and skip the interior-point solve. At 1 kHz the
    /// active set rarely changes between ticks. `Command::iterations` is 0 for such a tick.
    /// With the active-set solver (`active_set`): start it from the last certified active set
    /// of the same contact set; without, every solve starts cold (from the unconstrained
    /// minimiser). Default true.
    pub warm_start: bool,
    /// Solve the pyramid's primary QP with the dense active-set solver (quadbal-qp), Clarabel
    /// only when it does not certify an optimum. Default true; false is for comparisons (the
    /// QP on Clarabel and the polish). Ignored with the cone.
    pub active_set: bool,
    /// Iterations (rows added plus rows dropped) of one active-set solve before it gives up
    /// and the tick falls back to Clarabel ([`TickStatus::Fallback`]). The controller's QPs take
    /// at most about 20 from cold near the stance (`tests/controller/active_set_vs_clarabel.rs`
    /// prints the distribution); default 100 bounds the worst-case tick at a few times that.
    ///
    /// [`TickStatus::Fallback`]: crate::controller::TickStatus::Fallback
    pub active_set_max_iter: u32,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            max_iter: 50,
            tol_gap: 1e-8,
            tol_feas: 1e-8,
            iterative_refinement: false,
            equilibrate: false,
            max_step_fraction: 0.99,
            polish: true,
            polish_tol: 1e-9,
            warm_start: true,
            active_set: true,
            active_set_max_iter: 100,
        }
    }
}

/// Weights of the slack variables of the relaxed QP, the fallback used when the QP is
/// infeasible (see [`TickStatus::SolvedRelaxed`](crate::controller::TickStatus)). Each group of rows
/// shares one nonnegative slack `s` that enters the (normalised) cost as `w s + s^2 / 2`, an exact
/// penalty: a group is only relaxed when the others cannot make the problem feasible, and the
/// groups with the smaller weights are relaxed first.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlackWeights {
    /// The minimum-normal-force rows (relaxed first; F_z >= 0 itself is never relaxed).
    pub normal_force: f64,
    /// The centre-of-pressure (stability margin) rows.
    pub cop: f64,
    /// The joint-torque-limit rows.
    pub torque: f64,
    /// The friction rows (relaxed last).
    pub friction: f64,
}

impl Default for SlackWeights {
    fn default() -> Self {
        SlackWeights {
            normal_force: 1e2,
            cop: 1e3,
            torque: 1e4,
            friction: 1e5,
        }
    }
}

/// The integral action on the body pose error (`controller::integral`), applied by the
/// [`Robust`](crate::controller::Robust) wrapper (`quadbal simulate` wraps every controller):
/// the integral of the error, added to the desired accelerations, removes the steady error of a
/// constant model error (a payload, a COM off the model's).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegralSettings {
    /// Integral gains K_i, x, y, z, yaw, pitch, roll (1/s^3). `Settings::default()`: all 0 (the
    /// paper's PD); [`Settings::for_model`]: 300 on z, pitch and roll (the directions gravity
    /// loads; x, y and yaw hold no steady error at rest), a slow pole near -3.9 /s beside the
    /// PD's. Each must stay below `kv_body * kp_body` (stability).
    pub gain: [f64; 6],
    /// The error integrated is clamped to +-this per coordinate (m, rad), so that a push's
    /// large transient does not wind the integral up. Default 0.02 m, 0.05 rad.
    pub band: [f64; 6],
    /// Anti-windup: the integral is clamped to +-this (m/s^2, rad/s^2). Default 3 m/s^2 (a
    /// load 30 % of the weight) and 20 rad/s^2.
    pub limit: [f64; 6],
    /// The integral integrates only while the body's linear speed (as the controller sees it)
    /// is below this (m/s): a load's error is there at rest, a push's is a transient. 0: always.
    /// Default 0.05 m/s.
    pub speed_gate: f64,
    /// Reset the integral whenever the contact set changes (it is always reset in flight).
    /// Default false: the load it estimates is the same whichever feet carry it.
    pub reset_on_contact_change: bool,
}

impl Default for IntegralSettings {
    /// Off (all gains 0), with the clamps [`Settings::for_model`] keeps.
    fn default() -> Self {
        IntegralSettings {
            gain: [0.0; 6],
            band: [0.02, 0.02, 0.02, 0.05, 0.05, 0.05],
            limit: [3.0, 3.0, 3.0, 20.0, 20.0, 20.0],
            speed_gate: 0.05,
            reset_on_contact_change: false,
        }
    }
}

/// The slip reaction (`controller::slip`): a stance foot whose measured horizontal speed
/// exceeds `speed` is slipping and gets its friction bound scaled by `friction_scale` for the
/// tick, so that the QP moves tangential load onto the feet that hold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlipSettings {
    /// The speed (m/s) above which a stance foot slips. `Settings::default()`: 0, off (the
    /// paper's); [`Settings::for_model`]: 0.1 m/s, above what a holding foot on the compliant
    /// ground moves (its stiction spring's deflection).
    pub speed: f64,
    /// The factor on a slipping foot's friction bound, in (0, 1]. Default 0.5.
    pub friction_scale: f64,
}

impl Default for SlipSettings {
    /// Off, with the factor [`Settings::for_model`] keeps.
    fn default() -> Self {
        SlipSettings {
            speed: 0.0,
            friction_scale: 0.5,
        }
    }
}

/// Everything the controller can be tuned by. `Settings::for_model` gives the defaults.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Proportional gains of the body PD law (eq. 22), x, y, z, yaw, pitch, roll. The paper: 100.
    pub kp_body: [f64; 6],
    /// Derivative gains of the body PD law. The paper: 10.
    pub kv_body: [f64; 6],
    /// Proportional gain of the joint-space PD law of the swing legs' joints. Default 100.
    pub kp_swing: f64,
    /// Derivative gain of the swing legs' joint PD law. Default 10.
    pub kv_swing: f64,
    /// Proportional gain of the Cartesian swing-foot PD law, used for a swing leg whose
    /// reference has a foot target. Default 100 (1/s^2).
    pub kp_foot: f64,
    /// Derivative gain of the Cartesian swing-foot PD law. Default 20 (1/s), critically damped.
    pub kv_foot: f64,
    /// Diagonal of the cost weight W on the body accelerations. The paper: identity.
    pub weight_body: [f64; 6],
    /// Diagonal of W on each swing leg's joint accelerations (HAA, HFE, KFE). Default 1.
    pub weight_swing: [f64; 3],
    /// Force regularisation eps: the cost, normalised by its largest curvature (the largest
    /// diagonal element of its Hessian in the QP's scaled variables: forces in units of
    /// f_ref = m g / p, accelerations in units of g), gets eps ||(F - F_0) / f_ref||^2, with F_0
    /// the smallest forces producing the desired accelerations (the pseudo-inverse solution).
    /// It makes the Hessian positive definite (condition number at most 1/eps) and the force
    /// distribution unique (the internal forces closest to F_0's, i.e. zero), without biasing
    /// the accelerations whenever F_0's wrench is admissible. Default 1e-5: the interior-point
    /// solution then pins the internal forces to about tol / eps, and the polish makes them
    /// exact. The weight in physical units is [`QpController::last_force_weight`].
    ///
    /// [`QpController::last_force_weight`]: crate::controller::QpController::last_force_weight
    pub force_regularization: f64,
    /// Friction coefficient mu. Default: the model's (0.25).
    pub friction_coefficient: f64,
    /// Pyramid (the paper) or the exact cone. Default: pyramid.
    pub friction_model: FrictionModel,
    /// The fraction of the friction coefficient kept in reserve: the QP plans with
    /// mu (1 - margin), so that a lightly loaded foot planned at the limit does not slip when the
    /// real force differs a little from the planned one (an unmeasured push, a compliant ground,
    /// a friction coefficient known only roughly). `Settings::default()`: 0 (the paper plans on
    /// the limit); [`Settings::for_model`]: 0.1.
    pub friction_margin: f64,
    /// Minimum normal force per stance foot (N). `Settings::default()`: 0 (the paper's
    /// F_z >= 0); [`Settings::for_model`]: [`min_normal_force`] of the model, a tenth of a
    /// foot's share of the weight (12.3 N on the paper's robot).
    pub min_normal_force: f64,
    /// Stability margin (m) by which the support polygon is shrunk with four feet. The paper: 0.02.
    pub margin_four_feet: f64,
    /// Margin with three feet (support triangle). The paper: 0.03.
    pub margin_three_feet: f64,
    /// Margin with two feet: the COP is kept on the segment between them, this far from its
    /// ends (the COP of two point feet is always on the segment). Default 0.03.
    pub margin_two_feet: f64,
    /// Joint torque limits as linear rows of the QP, the model's `torque_limits`. `Settings::
    /// default()`: off (the paper has none); [`Settings::for_model`]: on, as on a real robot.
    pub torque_limits: bool,
    /// A stance leg with |det J_L| below this fraction of its value in the nominal stance is
    /// singular. Default 0.05.
    pub singular_leg_ratio: f64,
    /// A singular stance leg makes the tick an error ([`ControlError::SingularLeg`], no
    /// torques) instead of a hold ([`TickStatus::SingularLegHold`]: zero accelerations under the
    /// previous forces, finite torques). Default false: an external loop always has torques to
    /// send, and the status says when they are a hold.
    ///
    /// [`ControlError::SingularLeg`]: crate::controller::ControlError::SingularLeg
    /// [`TickStatus::SingularLegHold`]: crate::controller::TickStatus::SingularLegHold
    pub strict: bool,
    /// Slack weights of the relaxed fallback QP.
    pub slack_weights: SlackWeights,
    /// The integral action on the body pose error, applied by the
    /// [`Robust`](crate::controller::Robust) wrapper.
    pub integral: IntegralSettings,
    /// Cutoff (Hz) of a first-order low-pass filter on the base velocity the controller sees
    /// (applied by the [`Robust`](crate::controller::Robust) wrapper); 0: none (the default,
    /// the paper's exact state).
    pub velocity_filter: f64,
    /// The slip reaction: a stance foot that moves gets a smaller friction bound.
    pub slip: SlipSettings,
    /// The QP solvers' settings (which solver runs: see [`SolverSettings`]).
    pub solver: SolverSettings,
}

/// Half the nominal distance between the left and right feet of the paper's robot (m, docs/method.md
/// section 1): the stance size the paper's COP margins are given for.
pub const PAPER_STANCE_HALF_WIDTH: f64 = 0.185;

/// Half of the smaller extent (along x or y) of the nominal stance's feet (m): the size of the
/// support polygon that a COP margin is relative to.
pub fn stance_half_width(model: &Model) -> f64 {
    let feet = model.nominal_foot_positions();
    let extent = |k: usize| {
        let (lo, hi) = feet
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[k]), hi.max(p[k]))
            });
        hi - lo
    };
    0.5 * extent(0).min(extent(1))
}

/// The fraction of a foot's share of the weight (m g / 4) that [`Settings::for_model`] asks
/// of every stance foot as its minimum normal force: a foot planned at F_z = 0 is one a small
/// model error lifts or slides (the mass x0.8 oblique push slid a hind foot 8 mm at F_z = 0).
pub const MIN_NORMAL_FORCE_SHARE: f64 = 0.1;

/// [`MIN_NORMAL_FORCE_SHARE`] of a foot's share of `model`'s weight (N), rounded to 0.1 N.
pub fn min_normal_force(model: &Model) -> f64 {
    let share = model.total_mass() * model.gravity / crate::N_LEGS as f64;
    (MIN_NORMAL_FORCE_SHARE * share * 10.0).round() / 10.0
}

impl Settings {
    /// The defaults of docs/method.md section 4 for `model`, as a user would run a real robot: mu and the
    /// torque limits from the model (the limits on), a friction margin of 0.1, the COP margins
    /// scaled from the paper's robot to this one's stance.
    ///
    /// What is robot-independent stays so: the PD gains act on accelerations (Kp 100, Kv 10
    /// bring any robot back in the same time), the cost weights and the regularisation are
    /// normalised by the robot's weight inside the QP. The margins are lengths: the paper's
    /// 0.02 m (four feet) and 0.03 m (three, two) are for the paper's stance, whose feet are
    /// [`PAPER_STANCE_HALF_WIDTH`] from its centre sideways, and scale with the stance's half
    /// width (rounded to 0.1 mm, so the paper's robot keeps them exactly).
    pub fn for_model(model: &Model) -> Self {
        let scale = stance_half_width(model) / PAPER_STANCE_HALF_WIDTH;
        let margin = |x: f64| (x * scale * 1e4).round() / 1e4;
        let d = Settings::default();
        Settings {
            friction_coefficient: model.friction_coefficient,
            margin_four_feet: margin(d.margin_four_feet),
            margin_three_feet: margin(d.margin_three_feet),
            margin_two_feet: margin(d.margin_two_feet),
            torque_limits: true,
            friction_margin: 0.1,
            integral: IntegralSettings {
                gain: [0.0, 0.0, 300.0, 0.0, 300.0, 300.0],
                ..d.integral
            },
            min_normal_force: min_normal_force(model),
            slip: SlipSettings {
                speed: 0.1,
                ..d.slip
            },
            ..d
        }
    }

    /// The stability margin for `n_stance` feet.
    pub fn margin(&self, n_stance: usize) -> f64 {
        match n_stance {
            0 | 1 => 0.0,
            2 => self.margin_two_feet,
            3 => self.margin_three_feet,
            _ => self.margin_four_feet,
        }
    }

    /// The bound the QP puts on each tangential force component, per unit normal force, with
    /// mu' = mu (1 - [`friction_margin`](Self::friction_margin)): mu_A = mu' / sqrt(2) for the
    /// pyramid (its corners on the cone of mu'), mu' for the cone.
    pub fn friction_bound(&self) -> f64 {
        let mu = self.friction_coefficient * (1.0 - self.friction_margin);
        match self.friction_model {
            FrictionModel::Pyramid => mu / std::f64::consts::SQRT_2,
            FrictionModel::Cone => mu,
        }
    }

    /// Checks every field against its bound (the physical ones are the constants of
    /// [`crate::bounds`]); the error names the first invalid one, with the index of an array
    /// element (`kp_body[2]`, `integral.gain[4]`, `solver.tol_gap`).
    pub fn validate(&self) -> Result<(), ControlError> {
        use crate::bounds;
        let c = Check;
        let (kp, kv) = (bounds::MAX_STIFFNESS_GAIN, bounds::MAX_DAMPING_GAIN);
        c.each("kp_body", &self.kp_body, 0.0, kp)?;
        c.each("kv_body", &self.kv_body, 0.0, kv)?;
        c.each_positive("weight_body", &self.weight_body)?;
        c.each_positive("weight_swing", &self.weight_swing)?;
        c.within("kp_swing", self.kp_swing, 0.0, kp)?;
        c.within("kv_swing", self.kv_swing, 0.0, kv)?;
        c.within("kp_foot", self.kp_foot, 0.0, kp)?;
        c.within("kv_foot", self.kv_foot, 0.0, kv)?;
        c.positive("force_regularization", self.force_regularization)?;
        // Larger, it biases the accelerations.
        c.within("force_regularization", self.force_regularization, 0.0, 1e-2)?;
        c.positive("friction_coefficient", self.friction_coefficient)?;
        c.within(
            "friction_coefficient",
            self.friction_coefficient,
            0.0,
            bounds::MAX_FRICTION_COEFFICIENT,
        )?;
        c.below("friction_margin", self.friction_margin, 0.0, 1.0)?;
        c.within(
            "min_normal_force",
            self.min_normal_force,
            0.0,
            bounds::max_push_force(),
        )?;
        c.within(
            "margin_four_feet",
            self.margin_four_feet,
            0.0,
            bounds::MAX_MARGIN,
        )?;
        c.within(
            "margin_three_feet",
            self.margin_three_feet,
            0.0,
            bounds::MAX_MARGIN,
        )?;
        c.within(
            "margin_two_feet",
            self.margin_two_feet,
            0.0,
            bounds::MAX_MARGIN,
        )?;
        c.open("singular_leg_ratio", self.singular_leg_ratio, 0.0, 1.0)?;
        let w = &self.slack_weights;
        c.positive("slack_weights.normal_force", w.normal_force)?;
        c.positive("slack_weights.cop", w.cop)?;
        c.positive("slack_weights.torque", w.torque)?;
        c.positive("slack_weights.friction", w.friction)?;
        let i = &self.integral;
        c.each("integral.gain", &i.gain, 0.0, kp * kv)?;
        for k in 0..N_BASE {
            // s^3 + k_v s^2 + k_p s + k_i is stable only for k_i < k_v k_p (Routh-Hurwitz).
            if i.gain[k] > 0.0 && i.gain[k] >= self.kv_body[k] * self.kp_body[k] {
                return Err(c.bad(
                    format!("integral.gain[{k}]"),
                    "must be below kv_body * kp_body (else the loop is unstable)".into(),
                ));
            }
        }
        c.each("integral.band", &i.band, 0.0, bounds::MAX_MARGIN)?;
        c.each("integral.limit", &i.limit, 0.0, bounds::MAX_INTEGRAL)?;
        c.within(
            "integral.speed_gate",
            i.speed_gate,
            0.0,
            bounds::MAX_LINEAR_VELOCITY,
        )?;
        c.within(
            "velocity_filter",
            self.velocity_filter,
            0.0,
            bounds::MAX_CONTROL_RATE,
        )?;
        c.within(
            "slip.speed",
            self.slip.speed,
            0.0,
            bounds::MAX_LINEAR_VELOCITY,
        )?;
        c.open_closed("slip.friction_scale", self.slip.friction_scale, 0.0, 1.0)?;
        let o = &self.solver;
        if o.max_iter == 0 {
            return Err(c.bad("solver.max_iter".into(), "must be >= 1".into()));
        }
        if o.active_set_max_iter == 0 {
            return Err(c.bad("solver.active_set_max_iter".into(), "must be >= 1".into()));
        }
        // A looser tolerance is not a solution.
        c.open("solver.tol_gap", o.tol_gap, 0.0, 1e-2)?;
        c.open("solver.tol_feas", o.tol_feas, 0.0, 1e-2)?;
        c.open("solver.max_step_fraction", o.max_step_fraction, 0.0, 1.0)?;
        c.positive("solver.polish_tol", o.polish_tol)?;
        Ok(())
    }
}

impl Default for Settings {
    /// The paper's QP (docs/method.md section 4) with mu = 0.25 (prefer [`Settings::for_model`], which takes mu from the
    /// model).
    fn default() -> Self {
        Settings {
            kp_body: [100.0; 6],
            kv_body: [10.0; 6],
            kp_swing: 100.0,
            kv_swing: 10.0,
            kp_foot: 100.0,
            kv_foot: 20.0,
            weight_body: [1.0; 6],
            weight_swing: [1.0; 3],
            force_regularization: 1e-5,
            friction_coefficient: 0.25,
            friction_model: FrictionModel::Pyramid,
            friction_margin: 0.0,
            min_normal_force: 0.0,
            margin_four_feet: 0.02,
            margin_three_feet: 0.03,
            margin_two_feet: 0.03,
            torque_limits: false,
            singular_leg_ratio: 0.05,
            strict: false,
            slack_weights: SlackWeights::default(),
            integral: IntegralSettings::default(),
            velocity_filter: 0.0,
            slip: SlipSettings::default(),
            solver: SolverSettings::default(),
        }
    }
}

/// The bound checks of [`Settings::validate`], each an error naming the field.
struct Check;

impl Check {
    fn bad(&self, field: String, reason: String) -> ControlError {
        ControlError::InvalidSettings { field, reason }
    }

    /// lo <= x <= hi.
    fn within(&self, field: &str, x: f64, lo: f64, hi: f64) -> Result<(), ControlError> {
        if x.is_finite() && (lo..=hi).contains(&x) {
            return Ok(());
        }
        Err(self.bad(field.into(), format!("must be in [{lo}, {hi}] (is {x})")))
    }

    /// lo <= x < hi.
    fn below(&self, field: &str, x: f64, lo: f64, hi: f64) -> Result<(), ControlError> {
        if x.is_finite() && x >= lo && x < hi {
            return Ok(());
        }
        Err(self.bad(field.into(), format!("must be in [{lo}, {hi}) (is {x})")))
    }

    /// lo < x < hi.
    fn open(&self, field: &str, x: f64, lo: f64, hi: f64) -> Result<(), ControlError> {
        if x.is_finite() && x > lo && x < hi {
            return Ok(());
        }
        Err(self.bad(field.into(), format!("must be in ({lo}, {hi}) (is {x})")))
    }

    /// lo < x <= hi.
    fn open_closed(&self, field: &str, x: f64, lo: f64, hi: f64) -> Result<(), ControlError> {
        if x.is_finite() && x > lo && x <= hi {
            return Ok(());
        }
        Err(self.bad(field.into(), format!("must be in ({lo}, {hi}] (is {x})")))
    }

    /// 0 < x < infinity.
    fn positive(&self, field: &str, x: f64) -> Result<(), ControlError> {
        if x.is_finite() && x > 0.0 {
            return Ok(());
        }
        Err(self.bad(field.into(), format!("must be finite and > 0 (is {x})")))
    }

    /// Every element within [lo, hi].
    fn each(&self, field: &str, xs: &[f64], lo: f64, hi: f64) -> Result<(), ControlError> {
        for (i, &x) in xs.iter().enumerate() {
            self.within(&format!("{field}[{i}]"), x, lo, hi)?;
        }
        Ok(())
    }

    /// Every element finite and > 0.
    fn each_positive(&self, field: &str, xs: &[f64]) -> Result<(), ControlError> {
        for (i, &x) in xs.iter().enumerate() {
            self.positive(&format!("{field}[{i}]"), x)?;
        }
        Ok(())
    }
}
