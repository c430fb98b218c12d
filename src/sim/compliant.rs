//! The compliant plant: the full 18-DoF dynamics M qdd + h = [0; tau] + J^T F + J_push^T F_push
//! on the [ground](super::ground) of spring-dampers and stiction springs, where feet really
//! slide and lift off.
//!
//! Integrator: semi-implicit (symplectic) Euler, v+ = v + h qdd, q+ = q + h v+, with the
//! ground's springs and dampers taken implicitly (linearized backward Euler in the contact
//! forces): with K, C the active spring and damper gains of the feet,
//!
//!   (M + h J^T (C + h K) J) (v+ - v) = h ([0; tau] + J_push^T F_push - h(q, v) + J^T F_pred),
//!
//! F_pred the ground force at the predicted foot positions p + h J v. The matrix is symmetric
//! positive definite (M plus a positive semi-definite term), solved by Cholesky. Without
//! contact this is exactly semi-implicit Euler on M qdd = Q; with contact the implicit terms
//! keep the stiff ground stable on a light foot (whose effective mass is a tenth of a kilogram)
//! at any substep. The matrix keeps the tree's pattern (no coupling between legs), so it is
//! factored by block elimination of the legs ([`arrowhead`](super::arrowhead)).

use nalgebra::Vector3;

use super::arrowhead::Arrowhead;
use super::ground::{FootContact, GroundParams};
use super::plant::{checked_substeps, FootReport, JointTorques, Plant, StepReport};
use super::{Push, SimError};
use crate::dynamics::{AllTerms, Dynamics, FootJacobians, FootPositions, VectorQ};
use crate::{ContactSet, Leg, JOINTS_PER_LEG, N_BASE, N_LEGS};

/// The default physics substep of the compliant plant (s): ten per tick of the 1 kHz
/// controller.
pub const COMPLIANT_SUBSTEP: f64 = 1e-4;

/// The compliant-contact plant.
#[derive(Debug, Clone)]
pub struct CompliantPlant<D: Dynamics> {
    dynamics: D,
    ground: GroundParams,
    feet: [FootContact; N_LEGS],
    q: VectorQ,
    v: VectorQ,
    time: f64,
    substep: f64,
    /// Workspace: the dynamics terms of the current substep.
    terms: AllTerms,
}

/// The per-foot outcome of one substep.
#[derive(Debug, Clone, Copy, Default)]
struct SubstepFeet {
    forces: FootPositions,
    sliding: [bool; N_LEGS],
    released: [bool; N_LEGS],
}

impl<D: Dynamics> CompliantPlant<D> {
    /// A plant at `q`, moving at `v`, on `ground`. Feet at or below the ground start in contact,
    /// their stiction springs anchored where they are.
    pub fn new(
        dynamics: D,
        q: VectorQ,
        v: VectorQ,
        ground: GroundParams,
    ) -> Result<Self, SimError> {
        ground.validate()?;
        if !q.iter().all(|x| x.is_finite()) {
            return Err(SimError::NonFinite {
                what: "initial q",
                time: 0.0,
            });
        }
        if !v.iter().all(|x| x.is_finite()) {
            return Err(SimError::NonFinite {
                what: "initial v",
                time: 0.0,
            });
        }
        let mut p = FootPositions::zeros();
        dynamics.foot_positions(&q, &mut p);
        let feet =
            Leg::ALL.map(|leg| FootContact::new(&p.column(leg.index()).into_owned(), &ground));
        Ok(CompliantPlant {
            dynamics,
            ground,
            feet,
            q,
            v,
            time: 0.0,
            substep: COMPLIANT_SUBSTEP,
            terms: AllTerms::default(),
        })
    }

    /// The same plant integrating with substeps of at most `substep` seconds.
    pub fn with_substep(mut self, substep: f64) -> Result<Self, SimError> {
        if !(substep.is_finite() && substep > 0.0) {
            return Err(SimError::InvalidStep { dt: substep });
        }
        self.substep = substep;
        Ok(self)
    }

    /// The dynamics the plant integrates.
    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// The ground parameters.
    pub fn ground(&self) -> &GroundParams {
        &self.ground
    }

    /// The ground's state under each foot.
    pub fn foot_contacts(&self) -> &[FootContact; N_LEGS] {
        &self.feet
    }

    /// The substep (s).
    pub fn substep(&self) -> f64 {
        self.substep
    }

    /// One substep of `h` seconds under the generalized applied force `applied`.
    fn substep_once(&mut self, applied: &VectorQ, h: f64) -> Result<SubstepFeet, SimError> {
        let (q, v, time) = (self.q, self.v, self.time);
        self.dynamics.all_terms(&q, &v, &mut self.terms);
        let t = &self.terms;
        let jac = &t.foot_jacobians;

        let mut out = SubstepFeet::default();
        let mut f_pred = [Vector3::zeros(); N_LEGS];
        let mut gains = [[0.0; 3]; N_LEGS];
        let mut feet = self.feet;
        for leg in Leg::ALL {
            let j = leg.index();
            let p = t.foot_positions.column(j).into_owned();
            let c = feet[j].evaluate(&self.ground, &p, &foot_rows_times(jac, leg, &v), h);
            f_pred[j] = c.force;
            gains[j] = [c.gains.x * h, c.gains.y * h, c.gains.z * h];
            out.sliding[j] = c.sliding;
            out.released[j] = c.released;
        }

        // A = M + h J^T diag(gains) J; rhs = h (applied - bias + J^T F_pred). A foot whose
        // corrected normal force would pull (the implicit correction can overshoot as it is
        // pulled up) is released and the step solved again: the ground never pulls.
        let inertia = Arrowhead::from_dense(&t.mass_matrix);
        let free = (applied - t.nonlinear_effects) * h;
        let mut dv;
        let mut passes = 0;
        loop {
            let mut a = inertia;
            let mut rhs = free;
            for leg in Leg::ALL {
                let j = leg.index();
                a.add_foot_term(leg, jac, &gains[j]);
                add_foot_rows_transpose_times(jac, leg, &(f_pred[j] * h), &mut rhs);
            }
            dv = a.solve(&rhs).ok_or(SimError::Cholesky {
                which: "full",
                time,
            })?;
            // The forces that acted: F_pred corrected by the velocity change.
            let mut pulled = false;
            for leg in Leg::ALL {
                let j = leg.index();
                let dp = foot_rows_times(jac, leg, &dv);
                let g = gains[j];
                let f = f_pred[j] - Vector3::new(g[0] * dp.x, g[1] * dp.y, g[2] * dp.z) / h;
                out.forces.set_column(j, &f);
                if g[2] > 0.0 && f.z < 0.0 {
                    f_pred[j] = Vector3::zeros();
                    gains[j] = [0.0; 3];
                    out.sliding[j] = false;
                    out.released[j] = true;
                    pulled = true;
                }
            }
            passes += 1;
            if !pulled || passes > N_LEGS {
                break;
            }
        }
        let v_new = v + dv;
        let q_new = q + v_new * h;
        if !q_new.iter().chain(v_new.iter()).all(|x| x.is_finite()) {
            return Err(SimError::NonFinite {
                what: "state",
                time,
            });
        }
        self.feet = feet;
        self.q = q_new;
        self.v = v_new;
        Ok(out)
    }
}

impl<D: Dynamics> Plant for CompliantPlant<D> {
    fn name(&self) -> &'static str {
        "compliant"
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
        Leg::ALL
            .into_iter()
            .filter(|l| self.feet[l.index()].in_contact)
            .fold(ContactSet::NONE, |s, l| s.with(l))
    }

    fn anchors(&self) -> [Option<Vector3<f64>>; N_LEGS] {
        Leg::ALL.map(|leg| {
            let c = &self.feet[leg.index()];
            c.in_contact
                .then(|| Vector3::new(c.touchdown.x, c.touchdown.y, self.ground.height))
        })
    }

    /// The ground decides which feet are down: this does nothing.
    fn set_stance(&mut self, _set: ContactSet) -> Result<(), SimError> {
        Ok(())
    }

    fn step(&mut self, tau: &JointTorques, push: &Push, dt: f64) -> Result<StepReport, SimError> {
        let t0 = self.time;
        let n = checked_substeps(tau, push, dt, self.substep, t0)?;
        let h = dt / n as f64;
        let (q0, v0, feet0) = (self.q, self.v, self.feet);
        let mut mean = FootPositions::zeros();
        let mut report = StepReport {
            time: t0 + dt,
            substeps: n,
            ..StepReport::default()
        };
        let was_down = feet0.map(|f| f.in_contact);
        for k in 0..n {
            let (ta, tb) = (
                t0 + dt * k as f64 / n as f64,
                t0 + dt * (k + 1) as f64 / n as f64,
            );
            let mut applied = push.generalized_force(&self.q, &push.mean_force(ta, tb));
            for i in 0..12 {
                applied[N_BASE + i] += tau[i];
            }
            self.time = ta;
            let sub = match self.substep_once(&applied, h) {
                Ok(s) => s,
                Err(e) => {
                    (self.q, self.v, self.feet, self.time) = (q0, v0, feet0, t0);
                    return Err(e);
                }
            };
            for (j, foot) in report.feet.iter_mut().enumerate() {
                foot.slipping |= sub.sliding[j];
                foot.lift_off |= was_down[j] && (sub.released[j] || !self.feet[j].in_contact);
            }
            mean += sub.forces / n as f64;
        }
        self.time = t0 + dt;
        let mut p = FootPositions::zeros();
        self.dynamics.foot_positions(&self.q, &mut p);
        for leg in Leg::ALL {
            let j = leg.index();
            let foot = &mut report.feet[j];
            let (slipping, lift_off) = (foot.slipping, foot.lift_off);
            *foot = FootReport::with_force(self.feet[j].in_contact, mean.column(j).into_owned());
            foot.slipping = slipping;
            foot.lift_off = lift_off;
            foot.slip = self.feet[j].slip(&p.column(j).into_owned());
        }
        Ok(report)
    }
}

/// J_j x for the rows of foot `leg` (non-zero on the body and on the leg's own joints only).
fn foot_rows_times(jac: &FootJacobians, leg: Leg, x: &VectorQ) -> Vector3<f64> {
    let (j, first) = (leg.index(), leg.first_coordinate());
    let mut out = Vector3::zeros();
    for c in 0..N_BASE {
        out += jac.fixed_view::<3, 1>(3 * j, c) * x[c];
    }
    for c in first..first + JOINTS_PER_LEG {
        out += jac.fixed_view::<3, 1>(3 * j, c) * x[c];
    }
    out
}

/// out += J_j^T f for the rows of foot `leg`.
fn add_foot_rows_transpose_times(
    jac: &FootJacobians,
    leg: Leg,
    f: &Vector3<f64>,
    out: &mut VectorQ,
) {
    let (j, first) = (leg.index(), leg.first_coordinate());
    if *f == Vector3::zeros() {
        return;
    }
    for c in (0..N_BASE).chain(first..first + JOINTS_PER_LEG) {
        out[c] += jac.fixed_view::<3, 1>(3 * j, c).dot(f);
    }
}
