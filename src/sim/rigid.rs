//! The paper's plant: the stance feet are pinned where they stand and the reduced dynamics (18)
//! are integrated in the independent coordinates q_ind = [x_b; q_sl].
//!
//! One substep of length h (semi-implicit Euler):
//!
//! 1. M_ind = chi^T M chi, b = chi^T ([0; tau] + J_push^T F_push - h - M chidot qd_ind), and
//!    qdd_ind = M_ind^-1 b by Cholesky;
//! 2. the contact forces from the actuated rows of the full equations (4) of each stance leg,
//!    J_L,j^T F_j = (M qdd + h - [0; tau])_j with qdd = chi qdd_ind + chidot qd_ind (the
//!    unactuated rows then hold too, because chi^T eliminates exactly these forces);
//! 3. qd_ind += h qdd_ind, q += h chi(q) qd_ind;
//! 4. the stance feet are put back on their anchors by Newton steps on their legs' joints
//!    (the body coordinates and the swing legs are untouched), and v = chi(q) qd_ind, so the
//!    feet neither drift nor move.
//!
//! A foot that would need a force outside the friction cone (|F_t| > mu F_z) or a pull
//! (F_z < 0) stays pinned; the step report says it would have slipped or lifted off. A force
//! no larger than the rounding of its reconstruction ([`force_roundoff`] of the weight: a foot
//! the controller unloaded) counts as zero: no slip, no lift-off, a friction ratio of 0.
//!
//! A foot put down ([`Plant::set_stance`]) is pinned where it is; on a plant with a ground
//! ([`RigidPlant::with_ground`]) it is first put on the ground exactly: its anchor is its
//! vertical projection onto the ground plane, and its leg's joints are moved onto it (Newton
//! steps, the body untouched), so a foot a fraction of a millimetre above or below the plane
//! neither stays pinned in the air nor in the ground.

use nalgebra::{Matrix3, Vector3};

use super::error::check_initial;
use super::plant::{
    applied_force, check_state, checked_substeps, force_roundoff, without_roundoff, FootReport,
    JointTorques, Plant, StepReport,
};
use super::{Push, SimError};
use crate::dynamics::linalg::Cholesky;
use crate::dynamics::{
    chi_transpose_times, independent_velocity, mass_rows_times_chi, singular_stance_leg, AllTerms,
    Dynamics, FootJacobians, FootPositions, MatrixV, VectorQ, SINGULAR_DET,
};
use crate::{ContactSet, Leg, JOINTS_PER_LEG, NV, N_LEGS};

/// The default substep of the rigid plant (s): one per tick of the 1 kHz controller.
pub const RIGID_SUBSTEP: f64 = 1e-3;
/// A stance foot is back on its anchor when it is closer than this (m).
pub const PROJECTION_TOLERANCE: f64 = 1e-12;
const PROJECTION_ITERATIONS: usize = 10;

/// The rigid plant of docs/method.md section 5: stance feet held fixed.
#[derive(Debug, Clone)]
pub struct RigidPlant<D: Dynamics> {
    dynamics: D,
    q: VectorQ,
    v: VectorQ,
    time: f64,
    stance: ContactSet,
    anchors: FootPositions,
    substep: f64,
    mu: f64,
    /// The ground plane's height onto which touch-downs are projected (a foot sphere's bottom
    /// on it, its centre a radius above), if any.
    ground: Option<f64>,
    /// Forces up to this magnitude are rounding ([`force_roundoff`] of the weight, N).
    roundoff: f64,
    /// Workspace: the dynamics terms of the current substep.
    terms: AllTerms,
}

impl<D: Dynamics> RigidPlant<D> {
    /// A plant at `q`, moving at `v`, with the feet of `stance` pinned where they are at `q`.
    /// `v` is made consistent with the pinned feet: v = chi v_ind with v_ind taken from `v`
    /// (the body rates and the swing-leg joint rates).
    pub fn new(dynamics: D, q: VectorQ, v: VectorQ, stance: ContactSet) -> Result<Self, SimError> {
        check_initial(&q, &v)?;
        let model = dynamics.model();
        let mu = model.friction_coefficient;
        let roundoff = force_roundoff(model.total_mass() * model.gravity);
        let mut plant = RigidPlant {
            dynamics,
            q,
            v,
            time: 0.0,
            stance,
            anchors: FootPositions::zeros(),
            substep: RIGID_SUBSTEP,
            mu,
            ground: None,
            roundoff,
            terms: AllTerms::default(),
        };
        plant.check_regular(&q)?;
        plant.dynamics.foot_positions(&q, &mut plant.anchors);
        let mut chi = MatrixV::zeros();
        plant.dynamics.chi(stance, &q, &mut chi);
        plant.v = chi * independent_velocity(stance, &v);
        Ok(plant)
    }

    /// The same plant integrating with substeps of at most `substep` seconds.
    pub fn with_substep(mut self, substep: f64) -> Result<Self, SimError> {
        if !(substep.is_finite() && substep > 0.0) {
            return Err(SimError::InvalidStep { dt: substep });
        }
        self.substep = substep;
        Ok(self)
    }

    /// The same plant with a ground plane at height `height` (m, world z): a foot put down
    /// from then on is projected onto it ([`Plant::set_stance`]). The feet already down stay
    /// where they are.
    pub fn with_ground(mut self, height: f64) -> Result<Self, SimError> {
        if !height.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "ground height",
                value: height,
                reason: "must be finite",
            });
        }
        self.ground = Some(height);
        Ok(self)
    }

    /// The ground plane's height onto which touch-downs are projected, if any.
    pub fn ground(&self) -> Option<f64> {
        self.ground
    }

    /// The dynamics the plant integrates.
    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// The pinned feet.
    pub fn stance(&self) -> ContactSet {
        self.stance
    }

    /// The substep (s).
    pub fn substep(&self) -> f64 {
        self.substep
    }

    fn check_regular(&self, q: &VectorQ) -> Result<(), SimError> {
        let det = self.dynamics.leg_jacobian_determinants(q);
        match singular_stance_leg(self.stance, &det, SINGULAR_DET) {
            Some((leg, det)) => Err(SimError::SingularLeg {
                leg,
                det,
                time: self.time,
            }),
            None => Ok(()),
        }
    }

    /// One substep of `h` seconds under the generalized applied force `applied`
    /// ([0; tau] + J_push^T F_push). Returns the stance-foot forces (columns per leg, zero for
    /// swing legs) and leaves the new state in `self.q`, `self.v`.
    fn substep_once(&mut self, applied: &VectorQ, h: f64) -> Result<FootPositions, SimError> {
        let set = self.stance;
        let n_ind = set.n_ind();
        let q = self.q;
        let time = self.time;
        self.dynamics.all_terms(&q, &self.v, &mut self.terms);
        let t = &self.terms;
        if let Some((leg, det)) =
            singular_stance_leg(set, &t.leg_jacobian_determinants, SINGULAR_DET)
        {
            return Err(SimError::SingularLeg { leg, det, time });
        }
        let (m, bias, jac) = (&t.mass_matrix, &t.nonlinear_effects, &t.foot_jacobians);
        let mut chi = MatrixV::zeros();
        let mut chidot_v = VectorQ::zeros();
        let v_ind = independent_velocity(set, &self.v);
        self.dynamics
            .contact_terms(set, &q, &v_ind, &mut chi, &mut chidot_v);

        // M_ind = chi^T M chi and its right-hand side, by the patterns of chi and M.
        let rhs_full = applied - bias - m * chidot_v;
        let mut m_ind = chi_transpose_times(&chi, set, &mass_rows_times_chi::<NV>(m, &chi, set, 0));
        let rhs = chi_transpose_times(&chi, set, &rhs_full);
        // The unused trailing block of M_ind is zero; the identity there keeps the fixed-size
        // factorization regular without touching the leading n_ind x n_ind block.
        for i in n_ind..NV {
            m_ind[(i, i)] = 1.0;
        }
        let chol = Cholesky::from_matrix(&m_ind).ok_or(SimError::Cholesky {
            which: "reduced",
            time,
        })?;
        let a_ind = chol.solve_vector(&rhs);

        // Contact forces from the stance legs' actuated rows.
        let qdd = chi * a_ind + chidot_v;
        let jt_f = m * qdd + bias - applied;
        let mut forces = FootPositions::zeros();
        for leg in set.stance_legs() {
            let first = leg.first_coordinate();
            let jl: Matrix3<f64> = jac
                .fixed_view::<3, JOINTS_PER_LEG>(3 * leg.index(), first)
                .into_owned();
            let rows: Vector3<f64> = jt_f.fixed_rows::<JOINTS_PER_LEG>(first).into_owned();
            let f = jl
                .transpose()
                .lu()
                .solve(&rows)
                .ok_or(SimError::SingularLeg {
                    leg,
                    det: jl.determinant(),
                    time,
                })?;
            forces.set_column(leg.index(), &f);
        }

        // Semi-implicit Euler in the independent coordinates, then back onto the constraint.
        let v_ind_new = v_ind + a_ind * h;
        let mut q_new = q + chi * v_ind_new * h;
        // Checked before the projection, which would otherwise report an overflow as a foot
        // that could not be held.
        check_state(&q_new, &(chi * v_ind_new), Some(&forces), time)?;
        self.project(&mut q_new)?;
        let mut chi_new = MatrixV::zeros();
        self.dynamics.chi(set, &q_new, &mut chi_new);
        let v_new = chi_new * v_ind_new;
        check_state(&q_new, &v_new, None, time)?;
        self.q = q_new;
        self.v = v_new;
        Ok(forces)
    }

    /// Newton steps on each stance leg's joints until its foot is back on its anchor.
    fn project(&self, q: &mut VectorQ) -> Result<(), SimError> {
        let mut p = FootPositions::zeros();
        let mut jac = FootJacobians::zeros();
        let mut worst = (Leg::LF, f64::INFINITY);
        for _ in 0..=PROJECTION_ITERATIONS {
            self.dynamics.foot_positions(q, &mut p);
            worst = (Leg::LF, 0.0);
            for leg in self.stance.stance_legs() {
                let e = (self.anchors.column(leg.index()) - p.column(leg.index())).norm();
                // NaN counts as the worst error.
                if e.is_nan() || e > worst.1 {
                    worst = (leg, e);
                }
            }
            if worst.1 <= PROJECTION_TOLERANCE {
                return Ok(());
            }
            self.dynamics.foot_jacobians(q, &mut jac);
            for leg in self.stance.stance_legs() {
                let first = leg.first_coordinate();
                let jl: Matrix3<f64> = jac
                    .fixed_view::<3, JOINTS_PER_LEG>(3 * leg.index(), first)
                    .into_owned();
                let e: Vector3<f64> =
                    (self.anchors.column(leg.index()) - p.column(leg.index())).into_owned();
                if let Some(dq) = jl.lu().solve(&e) {
                    for k in 0..JOINTS_PER_LEG {
                        q[first + k] += dq[k];
                    }
                }
            }
        }
        Err(SimError::Projection {
            leg: worst.0,
            residual: worst.1,
            time: self.time,
        })
    }
}

impl<D: Dynamics> Plant for RigidPlant<D> {
    fn name(&self) -> &'static str {
        "rigid"
    }

    fn q(&self) -> &VectorQ {
        &self.q
    }

    fn v(&self) -> &VectorQ {
        &self.v
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn contacts(&self) -> ContactSet {
        self.stance
    }

    fn anchors(&self) -> [Option<Vector3<f64>>; N_LEGS] {
        Leg::ALL.map(|leg| {
            self.stance
                .contains(leg)
                .then(|| self.anchors.column(leg.index()).into_owned())
        })
    }

    fn set_stance(&mut self, set: ContactSet) -> Result<(), SimError> {
        if set == self.stance {
            return Ok(());
        }
        let old = self.stance;
        self.stance = set;
        if let Err(e) = self.check_regular(&self.q) {
            self.stance = old;
            return Err(e);
        }
        let mut p = FootPositions::zeros();
        self.dynamics.foot_positions(&self.q, &mut p);
        let (old_anchors, old_q) = (self.anchors, self.q);
        for leg in set.stance_legs().filter(|&l| !old.contains(l)) {
            let mut anchor: Vector3<f64> = p.column(leg.index()).into_owned();
            if let Some(height) = self.ground {
                // The foot point is the centre of the foot's sphere: it rests a radius up.
                anchor.z = height + self.dynamics.model().legs[leg.index()].foot_radius;
            }
            self.anchors.set_column(leg.index(), &anchor);
        }
        if self.ground.is_some() {
            let mut q = self.q;
            let projected = self.project(&mut q).and_then(|()| {
                self.check_regular(&q)?;
                Ok(q)
            });
            match projected {
                Ok(q) => self.q = q,
                Err(e) => {
                    self.stance = old;
                    self.anchors = old_anchors;
                    return Err(e);
                }
            }
        }
        // Plastic impact: v+ = chi (chi^T M chi)^-1 chi^T M v-, the velocity of the new
        // constraint closest to v- in the kinetic-energy metric (no change for a release).
        let mut m = MatrixV::zeros();
        let mut chi = MatrixV::zeros();
        self.dynamics.mass_matrix(&self.q, &mut m);
        self.dynamics.chi(set, &self.q, &mut chi);
        let mut m_ind = chi.transpose() * (m * chi);
        for i in set.n_ind()..NV {
            m_ind[(i, i)] = 1.0;
        }
        let Some(chol) = m_ind.cholesky() else {
            (self.stance, self.anchors, self.q) = (old, old_anchors, old_q);
            return Err(SimError::Cholesky {
                which: "reduced",
                time: self.time,
            });
        };
        self.v = chi * chol.solve(&(chi.transpose() * (m * self.v)));
        Ok(())
    }

    fn step(&mut self, tau: &JointTorques, push: &Push, dt: f64) -> Result<StepReport, SimError> {
        let t0 = self.time;
        let n = checked_substeps(tau, push, dt, self.substep, t0)?;
        let h = dt / n as f64;
        let (q0, v0) = (self.q, self.v);
        let mut mean = FootPositions::zeros();
        let mut report = StepReport {
            time: t0 + dt,
            substeps: n,
            ..StepReport::default()
        };
        for k in 0..n {
            let (ta, tb) = (
                t0 + dt * k as f64 / n as f64,
                t0 + dt * (k + 1) as f64 / n as f64,
            );
            self.time = ta;
            let applied = match applied_force(&self.q, tau, push, ta, tb) {
                Ok(a) => a,
                Err(e) => {
                    (self.q, self.v, self.time) = (q0, v0, t0);
                    return Err(e);
                }
            };
            let mut forces = match self.substep_once(&applied, h) {
                Ok(f) => f,
                Err(e) => {
                    (self.q, self.v, self.time) = (q0, v0, t0);
                    return Err(e);
                }
            };
            for leg in self.stance.stance_legs() {
                let f = without_roundoff(forces.column(leg.index()).into_owned(), self.roundoff);
                forces.set_column(leg.index(), &f);
                let foot = &mut report.feet[leg.index()];
                foot.slipping |= f.x.hypot(f.y) > self.mu * f.z;
                foot.lift_off |= f.z < 0.0;
            }
            mean += forces / n as f64;
        }
        self.time = t0 + dt;
        for leg in Leg::ALL {
            let foot = &mut report.feet[leg.index()];
            let (slipping, lift_off) = (foot.slipping, foot.lift_off);
            *foot = FootReport::with_force(
                self.stance.contains(leg),
                mean.column(leg.index()).into_owned(),
            );
            foot.slipping = slipping;
            foot.lift_off = lift_off;
        }
        Ok(report)
    }
}
