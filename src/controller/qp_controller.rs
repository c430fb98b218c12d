//! The balance controller of docs/method.md section 4: PD law, the QP of eq. (36-37) with the
//! dynamics rows eliminated analytically (`qp::formulation`), and inverse-dynamics torques.

use std::time::Instant;

use clarabel::solver::SolverStatus;
use nalgebra::{SMatrix, SVector};

use crate::controller::error::{ControlError, QpFailure};
use crate::controller::forces::{clear_swing_forces, project_on_friction_set};
use crate::controller::hold::LastForces;
use crate::controller::pd::desired_accelerations;
use crate::controller::polygon::{centre_of_pressure, SupportPolygon};
use crate::controller::qp::formulation;
use crate::controller::qp::{
    qp_status, usable, DenseProblem, ExactOutcome, ExactProblem, ExactQp, QpData, QpInstance,
    Scaling, NX,
};
use crate::controller::reference::{
    Command, Fallback, FallbackReason, Motion, QpRun, QpSolvers, Reference, Relaxation, State,
    TickStatus, N_JOINTS,
};
use crate::controller::settings::{FrictionModel, Settings};
use crate::controller::terms::{check_inputs, Terms};
use crate::controller::BalanceController;
use crate::dynamics::{Dynamics, FootPositions, VectorQ};
use crate::{ContactSet, Leg, JOINTS_PER_LEG, N_BASE, N_LEGS};

// Defined here before the QP had a module for Clarabel; kept at this path.
pub use crate::controller::qp::status_name;

/// The per-tick workspace (preallocated; `step` only overwrites it).
#[derive(Debug, Clone)]
struct Workspace {
    terms: Terms,
    desired: VectorQ,
    data: QpData,
    /// a_b = gx x + g0.
    gx: SMatrix<f64, N_BASE, NX>,
    g0: SVector<f64, N_BASE>,
    /// The weight of ||F - F_0||^2 (per N^2) against W in the last tick's cost.
    force_weight: f64,
    /// The contact set of the last tick, if the active-set solver's solution was its answer.
    last_exact: Option<ContactSet>,
    /// The contact set whose QP data `data` holds.
    last_contacts: Option<ContactSet>,
}

/// The QP balance controller over dynamics `D`.
pub struct QpController<D: Dynamics> {
    dynamics: D,
    settings: Settings,
    nominal: VectorQ,
    nominal_det: [f64; N_LEGS],
    torque_limits: [f64; N_JOINTS],
    total_mass: f64,
    gravity: f64,
    /// Indexed by `ContactSet::bits()`; `None` for flight (no constraints, no solver).
    primary: Vec<Option<QpInstance>>,
    relaxed: Vec<Option<QpInstance>>,
    /// The active-set solver of the primary QPs, with the pyramid (and `solver.active_set`);
    /// `None` with the cone, whose QPs are Clarabel's.
    exact: Option<ExactQp>,
    ws: Workspace,
    /// The last computed tick's forces, for a singular-leg hold.
    last: LastForces,
}

impl<D: Dynamics> QpController<D> {
    /// Validates `settings`, computes the nominal stance (the reference of the singular-leg
    /// test) and builds one primary and one relaxed solver for each of the 15 contact sets with
    /// a stance foot. All allocation happens here.
    pub fn new(dynamics: D, settings: Settings) -> Result<Self, ControlError> {
        settings.validate()?;
        let model = dynamics.model();
        let nominal = model.nominal_configuration();
        let nominal_det = dynamics.leg_jacobian_determinants(&nominal);
        for (leg, det) in Leg::ALL.into_iter().zip(nominal_det) {
            if !(det.abs() > 0.0 && det.is_finite()) {
                return Err(ControlError::SingularNominalStance { leg, det });
            }
        }
        let mut torque_limits = [0.0; N_JOINTS];
        for leg in Leg::ALL {
            for k in 0..JOINTS_PER_LEG {
                torque_limits[3 * leg.index() + k] = model.legs[leg.index()].torque_limits[k];
            }
        }
        if settings.torque_limits && torque_limits.iter().any(|&t| !(t > 0.0 && t.is_finite())) {
            return Err(ControlError::InvalidSettings {
                field: "torque_limits".into(),
                reason: "needs every model torque limit finite and > 0".into(),
            });
        }
        let exact = match settings.friction_model {
            FrictionModel::Pyramid if settings.solver.active_set => Some(ExactQp::new(&settings)?),
            _ => None,
        };
        let mut controller = QpController {
            total_mass: model.total_mass(),
            gravity: model.gravity,
            dynamics,
            settings,
            nominal,
            nominal_det,
            torque_limits,
            primary: Vec::new(),
            relaxed: Vec::new(),
            exact,
            ws: Workspace {
                terms: Terms::default(),
                desired: VectorQ::zeros(),
                data: QpData::default(),
                gx: SMatrix::zeros(),
                g0: SVector::zeros(),
                force_weight: 0.0,
                last_exact: None,
                last_contacts: None,
            },
            last: LastForces::default(),
        };
        let state = State {
            q: nominal,
            v: VectorQ::zeros(),
        };
        let reference = Reference::at_rest(nominal);
        for contacts in ContactSet::all() {
            if contacts.n_stance() == 0 {
                controller.primary.push(None);
                controller.relaxed.push(None);
                continue;
            }
            controller.prepare(&state, &reference, contacts)?;
            let data = &controller.ws.data;
            let s = &controller.settings;
            controller
                .primary
                .push(Some(QpInstance::new(contacts, s, false, data)?));
            controller
                .relaxed
                .push(Some(QpInstance::new(contacts, s, true, data)?));
        }
        Ok(controller)
    }

    /// The dynamics the controller evaluates.
    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// The settings the controller was built with (validated).
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The nominal standing configuration (from the model's inverse kinematics).
    pub fn nominal(&self) -> &VectorQ {
        &self.nominal
    }

    /// |det J_L| of each leg in the nominal stance, the reference of the singular-leg test.
    pub fn nominal_leg_determinants(&self) -> &[f64; N_LEGS] {
        &self.nominal_det
    }

    /// The last primary (`relaxed == false`) or relaxed QP solved for `contacts`, in dense form
    /// with its solution (for tests and diagnostics; allocates), in Clarabel's form (the rows
    /// of [`Layout`](crate::controller::qp::Layout)). When the active-set solver answered the
    /// last tick, and that tick was of `contacts`, the primary is that tick's QP with the
    /// active-set solution and multipliers. `None` for flight.
    pub fn last_qp(&self, contacts: ContactSet, relaxed: bool) -> Option<DenseProblem> {
        let v = if relaxed {
            &self.relaxed
        } else {
            &self.primary
        };
        let qp = v[contacts.bits() as usize].as_ref()?;
        let this_tick = self.ws.last_contacts == Some(contacts);
        match &self.exact {
            Some(exact) if !relaxed && this_tick && self.ws.last_exact == Some(contacts) => {
                let mut y = [0.0; crate::controller::qp::MAX_ROWS];
                exact.multipliers_in_layout(&qp.layout, &mut y);
                Some(qp.dense_problem_with(&self.ws.data, exact.x().as_slice(), &y))
            }
            // The tick's data; the solution is Clarabel's last (this tick's after a fallback).
            Some(_) if !relaxed && this_tick => {
                Some(qp.dense_problem_with(&self.ws.data, qp.x(), qp.z()))
            }
            _ => Some(qp.dense_problem()),
        }
    }

    /// The QP the active-set solver last solved, in its two-sided form, with its contact set;
    /// `None` with the cone or before any such solve (for tests and benchmarks).
    pub fn last_active_set_qp(&self) -> Option<(ContactSet, &ExactProblem)> {
        let exact = self.exact.as_ref()?;
        Some((exact.contacts()?, exact.problem()))
    }

    /// Solves the active-set solver's last QP again (no dynamics, no assembly): cold, or from
    /// its contact set's last certified active set if `warm`. Returns its iterations if it
    /// certified the optimum; `None` otherwise or without the active-set solver (benchmarks).
    pub fn resolve_active_set_qp(&mut self, warm: bool) -> Option<u32> {
        let exact = self.exact.as_mut()?;
        (exact.solve(warm) == ExactOutcome::Optimal).then(|| exact.iterations())
    }

    /// The last tick's cost in physical units is (qdd_ind - qdd_ind^d)^T W (qdd_ind -
    /// qdd_ind^d) + w ||F - F_0||^2 with F_0 the pseudo-inverse forces of the desired
    /// accelerations; this is w (per N^2, against W per (m/s^2)^2).
    pub fn last_force_weight(&self) -> f64 {
        self.ws.force_weight
    }

    /// Solves the primary QP of `contacts` again with Clarabel on the data of the last tick (no
    /// dynamics, no assembly): Clarabel's solve alone, for benchmarks and its tuning. Returns
    /// Clarabel's iterations, `None` for flight.
    pub fn resolve_qp(&mut self, contacts: ContactSet) -> Option<u32> {
        let data = &self.ws.data;
        self.primary[contacts.bits() as usize]
            .as_mut()
            .map(|qp| qp.solve(data).1)
    }

    /// Everything up to the QP data: the checks, the dynamics terms (a singular stance leg is
    /// an error here), the PD law, then the QP's data step by step (`qp::formulation`).
    fn prepare(
        &mut self,
        state: &State,
        reference: &Reference,
        contacts: ContactSet,
    ) -> Result<SupportPolygon, ControlError> {
        check_inputs(state, reference)?;
        let sc = Scaling::new(contacts, self.total_mass, self.gravity);
        let st = &self.settings;
        let ws = &mut self.ws;
        ws.terms.evaluate(
            &self.dynamics,
            contacts,
            state,
            reference,
            &self.nominal_det,
            st.singular_leg_ratio,
        )?;
        desired_accelerations(st, contacts, state, reference, &ws.terms, &mut ws.desired);
        let t = &ws.terms;
        let e = formulation::eliminate_dynamics(t, contacts)?;
        let d = formulation::variable_scaling(contacts, &sc);
        ws.force_weight =
            formulation::cost(st, t, contacts, &sc, &d, &ws.desired, &e, &mut ws.data);
        let support = formulation::cop_rows(st, t, contacts, &mut ws.data);
        formulation::friction_rows(st, t, contacts, state, &sc, &mut ws.data);
        if st.torque_limits {
            formulation::torque_rows(t, contacts, &e, &d, &self.torque_limits, &mut ws.data);
        }
        ws.gx = e.gx;
        ws.g0 = e.g0;
        Ok(support)
    }

    /// Projects each stance force onto {F_z >= f_min} and then its friction pyramid or cone:
    /// removes the interior-point solver's feasibility residual (~tol_feas) so the friction
    /// rows hold to rounding.
    fn polish(&self, contacts: ContactSet, forces: &mut FootPositions) {
        let scale = &self.ws.data.friction_scale;
        project_on_friction_set(contacts, &self.settings, scale, forces);
    }

    /// How far `forces`, the COP and `tau` violate each constraint group.
    fn measure(
        &self,
        contacts: ContactSet,
        forces: &FootPositions,
        support: &SupportPolygon,
        cop: Option<&nalgebra::Vector2<f64>>,
        tau: &SVector<f64, N_JOINTS>,
    ) -> Relaxation {
        let mut r = Relaxation::default();
        for (i, leg) in contacts.stance_legs().enumerate() {
            let mu = self.settings.friction_bound() * self.ws.data.friction_scale[i];
            let f = forces.column(leg.index());
            if self.settings.min_normal_force > 0.0 {
                r.normal_force = r.normal_force.max(self.settings.min_normal_force - f[2]);
            }
            let excess = match self.settings.friction_model {
                FrictionModel::Pyramid => f[0].abs().max(f[1].abs()) - mu * f[2],
                FrictionModel::Cone => (f[0] * f[0] + f[1] * f[1]).sqrt() - mu * f[2],
            };
            r.friction = r.friction.max(excess);
        }
        if let Some(c) = cop {
            if !support.edges().is_empty() {
                r.cop = r.cop.max(support.violation(c));
            }
        }
        if self.settings.torque_limits {
            for j in 0..N_JOINTS {
                r.torque = r.torque.max(tau[j].abs() - self.torque_limits[j]);
            }
        }
        r
    }
}

/// The status's reason for an active-set solve that did not certify.
fn fallback_reason(status: quadbal_qp::Status) -> FallbackReason {
    use quadbal_qp::Status;
    match status {
        Status::MaxIterations => FallbackReason::MaxIterations,
        Status::Solved => FallbackReason::KktCheck,
        Status::NotPositiveDefinite => FallbackReason::NotPositiveDefinite,
        Status::NonFiniteInput => FallbackReason::NonFiniteInput,
        Status::NumericalError | Status::Unsolved | Status::Infeasible => {
            FallbackReason::NumericalError
        }
    }
}

impl<D: Dynamics> BalanceController for QpController<D> {
    /// One control tick. Errors: non-finite state or reference, a singular stance leg, a
    /// singular base block, or both QPs failing. A relaxed or inexact solve is a status, with
    /// finite torques.
    fn step(
        &mut self,
        state: &State,
        reference: &Reference,
        contacts: ContactSet,
    ) -> Result<Command, ControlError> {
        let start = Instant::now();
        self.ws.last_exact = None;
        self.ws.last_contacts = None;
        let support = match self.prepare(state, reference, contacts) {
            Ok(support) => support,
            Err(e) => {
                let t = &self.ws.terms;
                return self
                    .last
                    .hold_or_error(e, t, contacts, &self.settings, start);
            }
        };
        self.ws.last_contacts = Some(contacts);
        let s = contacts.n_swing();
        let sc = Scaling::new(contacts, self.total_mass, self.gravity);
        let idx = contacts.bits() as usize;

        let solve_start = Instant::now();
        let mut z = SVector::<f64, NX>::zeros();
        let mut iterations = 0;
        let mut active_set_iterations = 0;
        let mut polished = false;
        let mut warm = false;
        let mut ran_active_set = false;
        let mut ran_clarabel = false;
        let solver = self.settings.solver;
        let status = match (self.primary[idx].as_mut(), self.relaxed[idx].as_mut()) {
            (Some(primary), Some(relaxed)) => {
                // The active-set solver first (the pyramid): its certified optimum is the
                // tick's answer; a proof of infeasibility sends the tick to the relaxed QP, any
                // other end to Clarabel, with the reason in the status.
                let mut fallback = None;
                let mut infeasible = false;
                let mut exact_status = None;
                if let Some(exact) = self.exact.as_mut() {
                    exact.fill(&primary.layout, &self.ws.data);
                    let outcome = exact.solve(solver.warm_start);
                    ran_active_set = true;
                    active_set_iterations = exact.iterations();
                    match outcome {
                        ExactOutcome::Optimal => {
                            z.copy_from(exact.x());
                            polished = true;
                            warm = exact.warm_started();
                            self.ws.last_exact = Some(contacts);
                            exact_status = Some(TickStatus::Solved);
                        }
                        ExactOutcome::Infeasible => infeasible = true,
                        ExactOutcome::Failed(st, kkt) => {
                            fallback = Some((fallback_reason(st), kkt));
                        }
                    }
                } else if solver.warm_start {
                    warm = primary.warm_start(&self.ws.data, solver.polish_tol, &mut z);
                    if warm {
                        polished = true;
                        exact_status = Some(TickStatus::Solved);
                    }
                }
                match exact_status {
                    Some(st) => st,
                    None => {
                        ran_clarabel = true;
                        let mut st = SolverStatus::PrimalInfeasible;
                        if !infeasible {
                            let (s1, it) = primary.solve(&self.ws.data);
                            iterations += it;
                            st = s1;
                        }
                        if !infeasible && usable(st, primary.x()) {
                            polished = solver.polish
                                && matches!(st, SolverStatus::Solved | SolverStatus::AlmostSolved)
                                && primary.polish(&self.ws.data, solver.polish_tol, &mut z);
                            if !polished {
                                z.copy_from_slice(&primary.x()[..NX]);
                            }
                            match fallback {
                                Some((reason, active_set_kkt)) => TickStatus::Fallback(Fallback {
                                    reason,
                                    active_set_kkt,
                                    clarabel: status_name(st),
                                    exact: polished,
                                }),
                                None if polished => TickStatus::Solved,
                                None => qp_status(st),
                            }
                        } else {
                            let (st2, it2) = relaxed.solve(&self.ws.data);
                            iterations += it2;
                            if !usable(st2, relaxed.x()) {
                                return Err(ControlError::QpFailed(QpFailure::Relaxed {
                                    clarabel: status_name(st2),
                                }));
                            }
                            z.copy_from_slice(&relaxed.x()[..NX]);
                            TickStatus::SolvedRelaxed(Relaxation::default())
                        }
                    }
                }
            }
            _ => {
                // Flight: no constraint; the unconstrained minimiser.
                let h = self.ws.data.hessian;
                let g = self.ws.data.gradient;
                z = h
                    .cholesky()
                    .map(|c| -c.solve(&g))
                    .ok_or(ControlError::QpFailed(QpFailure::FlightHessian))?;
                TickStatus::Solved
            }
        };
        let mut status = status;
        let solvers = match (ran_active_set, ran_clarabel) {
            (false, false) if warm => QpSolvers::LastActiveSet,
            (false, false) => QpSolvers::None,
            (true, false) => QpSolvers::ActiveSet,
            (false, true) => QpSolvers::Clarabel,
            (true, true) => QpSolvers::ActiveSetThenClarabel,
        };
        let solve_time = solve_start.elapsed();

        // Unscale, polish, recover the body accelerations from the (polished) forces.
        let mut x = SVector::<f64, NX>::zeros();
        for k in 0..NX {
            x[k] = z[k] * if k < 3 * s { sc.accel } else { sc.force };
        }
        let mut forces = FootPositions::zeros();
        for (i, leg) in contacts.stance_legs().enumerate() {
            for c in 0..3 {
                forces[(c, leg.index())] = x[3 * s + 3 * i + c];
            }
        }
        clear_swing_forces(contacts, &mut forces);
        let relaxed = matches!(status, TickStatus::SolvedRelaxed(_));
        if !relaxed {
            self.polish(contacts, &mut forces);
            for (i, leg) in contacts.stance_legs().enumerate() {
                for c in 0..3 {
                    x[3 * s + 3 * i + c] = forces[(c, leg.index())];
                }
            }
        }
        let ab = self.ws.gx * x + self.ws.g0;
        let mut qdd_ind = VectorQ::zeros();
        qdd_ind.fixed_rows_mut::<N_BASE>(0).copy_from(&ab);
        for k in 0..3 * s {
            qdd_ind[N_BASE + k] = x[k];
        }
        let t = &self.ws.terms;
        let qdd = t.full_acceleration(&qdd_ind);
        let tau = t.torques(&qdd, &forces);
        // A total normal force below 1e-6 of the weight is the solver's zero.
        let cop = centre_of_pressure(
            contacts,
            &t.all.foot_positions,
            &forces,
            1e-6 * self.total_mass * self.gravity,
        );
        if relaxed {
            status = TickStatus::SolvedRelaxed(self.measure(
                contacts,
                &forces,
                &support,
                cop.as_ref(),
                &tau,
            ));
        }
        if !(tau.iter().all(|v| v.is_finite()) && qdd.iter().all(|v| v.is_finite())) {
            return Err(ControlError::QpFailed(QpFailure::NonFiniteTorques));
        }
        let motion = Motion {
            tau,
            contacts,
            qdd_ind_desired: self.ws.desired,
            qdd_ind,
            qdd,
            forces,
            cop,
            support,
        };
        let qp = QpRun {
            polished,
            warm_started: warm,
            solvers,
            iterations,
            active_set_iterations,
            solve_time,
        };
        let command = Command::new(motion, status, qp, start);
        self.last.record(&command);
        Ok(command)
    }
}
