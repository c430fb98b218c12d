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

use nalgebra::{SMatrix, Vector3};

use super::arrowhead;
use super::ground::{FootContact, GroundParams};
use super::plant::{checked_substeps, FootReport, JointTorques, Plant, StepReport};
use super::{Push, SimError};
use crate::dynamics::{Dynamics, FootJacobians, FootPositions, FootVector, MatrixV, VectorQ};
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
        let d = &self.dynamics;
        let (q, v) = (self.q, self.v);
        let mut m = MatrixV::zeros();
        let mut bias = VectorQ::zeros();
        let mut p = FootPositions::zeros();
        let mut jac = FootJacobians::zeros();
        d.mass_matrix(&q, &mut m);
        d.nonlinear_effects(&q, &v, &mut bias);
        d.foot_positions(&q, &mut p);
        d.foot_jacobians(&q, &mut jac);
        let pdot = jac * v;

        let mut out = SubstepFeet::default();
        let mut f_pred = FootVector::zeros();
        let mut gains = FootVector::zeros();
        let mut feet = self.feet;
        for leg in Leg::ALL {
            let j = leg.index();
            let c = feet[j].evaluate(
                &self.ground,
                &p.column(j).into_owned(),
                &pdot.fixed_rows::<3>(3 * j).into_owned(),
                h,
            );
            f_pred.fixed_rows_mut::<3>(3 * j).copy_from(&c.force);
            gains.fixed_rows_mut::<3>(3 * j).copy_from(&c.gains);
            out.sliding[j] = c.sliding;
            out.released[j] = c.released;
        }

        // A = M + h J^T diag(gains) J; rhs = h (applied - bias + J^T F_pred). A foot whose
        // corrected normal force would pull (the implicit correction can overshoot as it is
        // pulled up) is released and the step solved again: the ground never pulls.
        let time = self.time;
        let free = (applied - bias) * h;
        let mut dv;
        let mut f;
        let mut passes = 0;
        loop {
            let mut a = m;
            add_contact_terms(&mut a, &jac, &gains, h);
            let rhs = free + jac.transpose() * f_pred * h;
            dv = arrowhead::solve(&a, &rhs).ok_or(SimError::Cholesky {
                which: "full",
                time,
            })?;
            // The forces that acted: F_pred corrected by the velocity change.
            f = f_pred - gains.component_mul(&(jac * dv));
            let mut pulled = false;
            for j in 0..N_LEGS {
                if gains[3 * j + 2] > 0.0 && f[3 * j + 2] < 0.0 {
                    f_pred.fixed_rows_mut::<3>(3 * j).fill(0.0);
                    gains.fixed_rows_mut::<3>(3 * j).fill(0.0);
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
        for leg in Leg::ALL {
            let j = leg.index();
            out.forces
                .set_column(j, &f.fixed_rows::<3>(3 * j).into_owned());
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

/// a += h J^T diag(gains) J, foot by foot: foot j's Jacobian has nonzero columns only on the
/// body and on leg j, so only those blocks change.
fn add_contact_terms(a: &mut MatrixV, jac: &FootJacobians, gains: &FootVector, h: f64) {
    for leg in Leg::ALL {
        let j = leg.index();
        let g = gains.fixed_rows::<3>(3 * j) * h;
        if g == Vector3::zeros() {
            continue;
        }
        let r = leg.first_coordinate();
        let jb: SMatrix<f64, 3, N_BASE> = jac.fixed_view::<3, N_BASE>(3 * j, 0).into_owned();
        let jl: SMatrix<f64, 3, JOINTS_PER_LEG> =
            jac.fixed_view::<3, JOINTS_PER_LEG>(3 * j, r).into_owned();
        let mut gjb = jb;
        let mut gjl = jl;
        for k in 0..3 {
            gjb.row_mut(k).scale_mut(g[k]);
            gjl.row_mut(k).scale_mut(g[k]);
        }
        let bb = jb.transpose() * gjb;
        let lb = jl.transpose() * gjb;
        let ll = jl.transpose() * gjl;
        let mut v = a.fixed_view_mut::<N_BASE, N_BASE>(0, 0);
        v += bb;
        let mut v = a.fixed_view_mut::<JOINTS_PER_LEG, N_BASE>(r, 0);
        v += lb;
        let mut v = a.fixed_view_mut::<N_BASE, JOINTS_PER_LEG>(0, r);
        v += lb.transpose();
        let mut v = a.fixed_view_mut::<JOINTS_PER_LEG, JOINTS_PER_LEG>(r, r);
        v += ll;
    }
}
