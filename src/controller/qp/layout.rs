//! Which variables and constraint rows the QP of a contact set has, and in which order (the
//! [`Layout`], fixed at construction by the contact set and the settings), and the units of the
//! variables (the [`Scaling`]).

use clarabel::solver::SupportedConeT;

use crate::controller::polygon::cop_rows;
use crate::controller::settings::{FrictionModel, Settings};
use crate::{ContactSet, N_LEGS};

/// QP variables besides the slacks: 3 per leg.
pub const NX: usize = 3 * N_LEGS;
/// Number of joint-torque rows when torque limits are on (both signs of 12 joints).
pub const TORQUE_ROWS: usize = 2 * NX;
/// Most rows of a primary QP in Clarabel's form: F_z rows, COP rows, torque rows, pyramid rows.
pub const MAX_ROWS: usize = N_LEGS + N_LEGS + TORQUE_ROWS + 4 * N_LEGS;

/// Columns of the slack variables of the relaxed QP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(super) struct Slacks {
    pub(super) normal_force: Option<usize>,
    pub(super) cop: Option<usize>,
    pub(super) torque: Option<usize>,
    pub(super) friction: Option<usize>,
}

impl Slacks {
    pub(super) fn iter(&self) -> impl Iterator<Item = usize> {
        [self.normal_force, self.cop, self.torque, self.friction]
            .into_iter()
            .flatten()
    }
}

/// The QP's variable scaling, for one contact set: x = D z.
#[derive(Debug, Clone, Copy)]
pub(in crate::controller) struct Scaling {
    /// Swing accelerations in units of g.
    pub(in crate::controller) accel: f64,
    /// Forces in units of the nominal load per foot, m g / p.
    pub(in crate::controller) force: f64,
}

impl Scaling {
    /// The scaling of `contacts` for a robot of `total_mass` under `gravity`.
    pub(in crate::controller) fn new(contacts: ContactSet, total_mass: f64, gravity: f64) -> Self {
        // Flight has no forces to scale; p = 1 keeps the unit finite.
        let p = contacts.n_stance().max(1) as f64;
        Scaling {
            accel: gravity,
            force: total_mass * gravity / p,
        }
    }
}

/// Where everything is in the QP of one contact set.
///
/// Variables (scaled): z = [qdd_swing / g (3s); F / f_ref (3p)], 12 for every contact set of
/// this robot (3 per leg, either its swing accelerations or its foot force), f_ref = m g / p
/// the nominal load per foot; the relaxed variant appends one slack per relaxable row group.
/// Rows, in Clarabel's form A z + s = b, s in K, in this order:
///
/// | rows | cone | meaning |
/// |---|---|---|
/// | p if f_min > 0 | nonneg | F_z,i >= f_min (`-F_z,i <= -f_min`); F_z >= 0 is implied by the friction rows |
/// | n_cop | nonneg | COP rows: sum_i c_ki F_z,i <= 0, each divided by max_i abs(c_ki) |
/// | 24 (optional) | nonneg | +-tau_j(z) <= tau_max,j, each divided by tau_max,j |
/// | 4p (pyramid) | nonneg | +-F_x - mu_A F_z <= 0, +-F_y - mu_A F_z <= 0 |
/// | slacks (relaxed) | nonneg | s_k >= 0, and s_fz <= f_min |
/// | 3p (cone) | SOC(3) each | (mu F_z, F_x, F_y) in the Lorentz cone |
///
/// The relaxed variant subtracts its group's slack from every row of the group.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// The contact set whose QP this is.
    pub contacts: ContactSet,
    /// Stance feet p.
    pub p: usize,
    /// Swing legs s.
    pub s: usize,
    /// Rows F_z,i >= f_min: p if f_min > 0, else none.
    pub n_fz: usize,
    /// COP rows, fixed per contact set (see [`cop_rows`]).
    pub n_cop: usize,
    /// Torque rows: [`TORQUE_ROWS`] with torque limits, else none.
    pub n_tau: usize,
    /// Friction rows: 4 pyramid rows or one second-order cone per stance foot.
    pub friction: FrictionModel,
    /// The relaxed QP, with one slack variable per relaxable row group.
    pub relaxed: bool,
    /// Variables: [`NX`], and the slacks of the relaxed QP.
    pub n: usize,
    /// Rows.
    pub m: usize,
    pub(super) slacks: Slacks,
    pub(super) row_fz: usize,
    pub(super) row_cop: usize,
    pub(super) row_tau: usize,
    pub(super) row_tan: usize,
    pub(super) row_slack: usize,
    pub(super) n_nonneg: usize,
    pub(super) row_soc: usize,
}

impl Layout {
    /// The layout of the primary (`relaxed == false`) or relaxed QP of `contacts` under
    /// `settings`.
    pub fn new(contacts: ContactSet, settings: &Settings, relaxed: bool) -> Self {
        let p = contacts.n_stance();
        let s = contacts.n_swing();
        let n_cop = cop_rows(contacts);
        let n_tau = if settings.torque_limits {
            TORQUE_ROWS
        } else {
            0
        };
        let pyramid = settings.friction_model == FrictionModel::Pyramid;
        let mut slacks = Slacks::default();
        let mut n = NX;
        if relaxed {
            let mut next = || {
                n += 1;
                Some(n - 1)
            };
            if settings.min_normal_force > 0.0 {
                slacks.normal_force = next();
            }
            if n_cop > 0 {
                slacks.cop = next();
            }
            if n_tau > 0 {
                slacks.torque = next();
            }
            slacks.friction = next();
        }
        // F_z >= 0 is implied by the pyramid rows (|F_x| <= mu_A F_z) and by the cone: the
        // F_z rows are only there for a positive minimum normal force.
        let n_fz = if settings.min_normal_force > 0.0 {
            p
        } else {
            0
        };
        let row_fz = 0;
        let row_cop = row_fz + n_fz;
        let row_tau = row_cop + n_cop;
        let row_tan = row_tau + n_tau;
        let row_slack = row_tan + if pyramid { 4 * p } else { 0 };
        let n_slack_rows = slacks.iter().count() + usize::from(slacks.normal_force.is_some());
        let n_nonneg = row_slack + n_slack_rows;
        let row_soc = n_nonneg;
        let m = row_soc + if pyramid { 0 } else { 3 * p };
        Layout {
            contacts,
            p,
            s,
            n_fz,
            n_cop,
            n_tau,
            friction: settings.friction_model,
            relaxed,
            n,
            m,
            slacks,
            row_fz,
            row_cop,
            row_tau,
            row_tan,
            row_slack,
            n_nonneg,
            row_soc,
        }
    }

    /// Column of the swing acceleration `k` (0..3s).
    pub fn swing_col(&self, k: usize) -> usize {
        k
    }

    /// Column of component `c` (x, y, z) of stance foot `i` (0..p, leg order).
    pub fn force_col(&self, i: usize, c: usize) -> usize {
        3 * self.s + 3 * i + c
    }

    pub(super) fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = vec![SupportedConeT::NonnegativeConeT(self.n_nonneg)];
        if self.friction == FrictionModel::Cone {
            cones.extend((0..self.p).map(|_| SupportedConeT::SecondOrderConeT(3)));
        }
        cones
    }
}
