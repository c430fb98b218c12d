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
//!
//! Friction is decided on the forces that act at the end of the implicit step: every foot on
//! the ground is first held by its stiction spring; one that would have needed a force outside
//! the cone slides, its friction force mu F_z against the direction of that force with F_z
//! still implicit (a rank-one term per sliding foot, solved by Woodbury on the same
//! factorization); one that would have been pulled is released; and the step is solved again.
//! The friction force is then exactly on the cone, at any substep, and the feet's slip
//! converges as the substep shrinks (`tests/sim/substep_convergence.rs`).

use nalgebra::{Matrix4, Vector2, Vector3, Vector4};

use super::arrowhead::{Arrowhead, ArrowheadFactor};
use super::error::check_initial;
use super::ground::{FootContact, GroundParams};
use super::plant::{
    applied_force, check_state, checked_substeps, FootReport, JointTorques, Plant, StepReport,
};
use super::{Push, SimError};
use crate::dynamics::{AllTerms, Dynamics, FootJacobians, FootPositions, VectorQ};
use crate::{ContactSet, Leg, JOINTS_PER_LEG, N_BASE, N_LEGS};

/// The default physics substep of the compliant plant (s): two per tick of the 1 kHz
/// controller. Chosen by accuracy against a converged reference
/// (`tests/sim/substep_convergence.rs`, README "Simulation"): the contact is implicit, so the
/// step is stable at any size; at 0.5 ms the body stays within 0.2 mm and 0.1 mrad of a
/// 1/16 ms run of the oblique push, and the feet's slip within 0.15 mm. Smaller substeps
/// (`physics.compliant_substep` in a scenario) converge at first order.
pub const COMPLIANT_SUBSTEP: f64 = 5e-4;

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
    /// Each foot sphere's radius (the model's): the ground touches the sphere's bottom, this far
    /// below the foot point the dynamics give.
    radii: [f64; N_LEGS],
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
        check_initial(&q, &v)?;
        let mut p = FootPositions::zeros();
        dynamics.foot_positions(&q, &mut p);
        let radii = Leg::ALL.map(|leg| dynamics.model().legs[leg.index()].foot_radius);
        let feet = Leg::ALL.map(|leg| FootContact::new(&sphere_bottom(&p, leg, &radii), &ground));
        Ok(CompliantPlant {
            dynamics,
            ground,
            feet,
            q,
            v,
            time: 0.0,
            substep: COMPLIANT_SUBSTEP,
            radii,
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
        let mut trial = [Vector3::zeros(); N_LEGS];
        let mut gains = [Vector3::zeros(); N_LEGS];
        let mut pdot = [Vector3::zeros(); N_LEGS];
        let mut mode = [Mode::Off; N_LEGS];
        let mut feet = self.feet;
        for leg in Leg::ALL {
            let j = leg.index();
            pdot[j] = foot_rows_times(jac, leg, &v);
            let p = sphere_bottom(&t.foot_positions, leg, &self.radii);
            let c = feet[j].stick(&self.ground, &p, &pdot[j], h);
            (trial[j], gains[j]) = (c.force, c.gains);
            out.released[j] = c.released;
            if c.gains.z > 0.0 {
                mode[j] = Mode::Stick;
            }
        }

        // Every foot on the ground first sticks. Solve (M + h J^T G J) dv = h (applied - bias
        // + J^T F) with the springs and dampers G of the feet implicit, then look at the forces
        // that acted: a foot that would have needed a force outside the friction cone slides
        // instead, a foot that would have been pulled releases; and solve again. Each foot
        // changes at most twice (stick, slide, off), so this ends.
        //
        // A sliding foot's friction force is mu F_z along a fixed direction d, with F_z the
        // implicit normal force: F_t = mu d (F_z,pred - g_n J_z dv). That adds the rank-one,
        // unsymmetric term u v^T, u = h mu g_n J_t^T d, v = J_z^T, to the matrix; it is solved
        // with the symmetric part's factorization (Woodbury).
        let free = (applied - t.nonlinear_effects) * h;
        let mu = self.ground.friction_coefficient;
        let mut dv;
        let mut forces = [Vector3::zeros(); N_LEGS];
        let mut passes = 0;
        loop {
            let mut a = Arrowhead::from_dense(&t.mass_matrix);
            let mut rhs = free;
            let mut sliding = [(Leg::LF, VectorQ::zeros()); N_LEGS];
            let mut n_sliding = 0;
            for leg in Leg::ALL {
                let j = leg.index();
                let (f, g) = match mode[j] {
                    Mode::Off => continue,
                    Mode::Stick => (trial[j], gains[j]),
                    Mode::Slide(d) => {
                        let mut u = VectorQ::zeros();
                        let dt = Vector3::new(d.x, d.y, 0.0) * (h * mu * gains[j].z);
                        add_foot_rows_transpose_times(jac, leg, &dt, &mut u);
                        sliding[n_sliding] = (leg, u);
                        n_sliding += 1;
                        let fz = trial[j].z;
                        (
                            Vector3::new(mu * d.x * fz, mu * d.y * fz, fz),
                            Vector3::new(0.0, 0.0, gains[j].z),
                        )
                    }
                };
                a.add_foot_term(leg, jac, &[g.x * h, g.y * h, g.z * h]);
                add_foot_rows_transpose_times(jac, leg, &(f * h), &mut rhs);
            }
            let factor = a.factor().ok_or(SimError::Cholesky {
                which: "full",
                time,
            })?;
            dv = solve_with_sliding_feet(&factor, &rhs, &sliding[..n_sliding], jac)
                .ok_or(SimError::FrictionCoupling { time })?;
            let mut changed = false;
            for leg in Leg::ALL {
                let j = leg.index();
                let dp = foot_rows_times(jac, leg, &dv);
                let f = match mode[j] {
                    Mode::Off => Vector3::zeros(),
                    Mode::Stick => trial[j] - gains[j].component_mul(&dp),
                    Mode::Slide(d) => {
                        let fz = trial[j].z - gains[j].z * dp.z;
                        Vector3::new(mu * d.x * fz, mu * d.y * fz, fz)
                    }
                };
                forces[j] = f;
                if mode[j] == Mode::Off {
                    continue;
                }
                if f.z < 0.0 {
                    mode[j] = Mode::Off;
                    out.released[j] = true;
                    changed = true;
                } else if mode[j] == Mode::Stick {
                    if let Some(d) = FootContact::slide_direction(&self.ground, &f) {
                        mode[j] = Mode::Slide(d);
                        changed = true;
                    }
                }
            }
            passes += 1;
            if !changed || passes > 2 * N_LEGS {
                break;
            }
        }
        let v_new = v + dv;
        let q_new = q + v_new * h;
        for leg in Leg::ALL {
            out.forces.set_column(leg.index(), &forces[leg.index()]);
        }
        check_state(&q_new, &v_new, Some(&out.forces), time)?;
        for leg in Leg::ALL {
            let j = leg.index();
            if let Mode::Slide(_) = mode[j] {
                // Where the implicit step put the foot (its linearized position).
                let p_new = sphere_bottom(&t.foot_positions, leg, &self.radii)
                    + (pdot[j] + foot_rows_times(jac, leg, &dv)) * h;
                feet[j].slid_to(&self.ground, &p_new, &forces[j].xy());
                out.sliding[j] = true;
            }
        }
        self.feet = feet;
        self.q = q_new;
        self.v = v_new;
        Ok(out)
    }
}

/// Where foot `leg`'s sphere touches a level ground: its centre (the foot point of `p`) a
/// radius down. Rolling is neglected (docs/method.md, section 5: the compliant plant): the point does not move with the shank's
/// rotation, so its velocity and Jacobian are the centre's.
fn sphere_bottom(p: &FootPositions, leg: Leg, radii: &[f64; N_LEGS]) -> Vector3<f64> {
    let mut bottom: Vector3<f64> = p.column(leg.index()).into_owned();
    bottom.z -= radii[leg.index()];
    bottom
}

/// What a foot's contact does during a substep.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// Off the ground, or released: no force.
    Off,
    /// Held by its stiction spring (implicit).
    Stick,
    /// Sliding: the friction force is mu F_z along this unit direction (world x, y), the
    /// normal force F_z implicit.
    Slide(Vector2<f64>),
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
            c.in_contact.then(|| {
                let centre = self.ground.height + self.radii[leg.index()];
                Vector3::new(c.touchdown.x, c.touchdown.y, centre)
            })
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
            self.time = ta;
            let applied = match applied_force(&self.q, tau, push, ta, tb) {
                Ok(a) => a,
                Err(e) => {
                    (self.q, self.v, self.feet, self.time) = (q0, v0, feet0, t0);
                    return Err(e);
                }
            };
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
            foot.slip = self.feet[j].slip(&sphere_bottom(&p, leg, &self.radii));
        }
        Ok(report)
    }
}

/// x with (A + sum_i u_i v_i^T) x = b, A the factored symmetric part and, for each sliding
/// foot i, v_i = J_z,i^T (its normal row of J) and u_i given: by Woodbury,
/// x = y - Z (I + V^T Z)^-1 V^T y with y = A^-1 b, Z = A^-1 U. `None` if I + V^T Z is singular.
fn solve_with_sliding_feet(
    factor: &ArrowheadFactor,
    b: &VectorQ,
    sliding: &[(Leg, VectorQ)],
    jac: &FootJacobians,
) -> Option<VectorQ> {
    let mut x = factor.solve(b);
    if sliding.is_empty() {
        return Some(x);
    }
    let n = sliding.len();
    let z: [VectorQ; N_LEGS] = std::array::from_fn(|i| {
        sliding
            .get(i)
            .map_or(VectorQ::zeros(), |(_, u)| factor.solve(u))
    });
    let vt = |i: usize, w: &VectorQ| foot_rows_times(jac, sliding[i].0, w).z;
    // Padded to 4 x 4 with the identity, so that one fixed-size LU serves any count.
    let capacitance = Matrix4::from_fn(|r, c| {
        let delta = if r == c { 1.0 } else { 0.0 };
        if r < n && c < n {
            delta + vt(r, &z[c])
        } else {
            delta
        }
    });
    let vy = Vector4::from_fn(|r, _| if r < n { vt(r, &x) } else { 0.0 });
    let w = capacitance.lu().solve(&vy)?;
    for (i, zi) in z.iter().enumerate().take(n) {
        x -= zi * w[i];
    }
    Some(x)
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
