//! The paper's baseline (eq. 20-21): the PD accelerations applied as they are, the contact
//! forces from the Moore-Penrose inverse of the unactuated rows, no constraint at all.

use std::time::Instant;

use nalgebra::SVector;

use crate::controller::error::ControlError;
use crate::controller::forces::min_norm_forces;
use crate::controller::hold::LastForces;
use crate::controller::pd::desired_accelerations;
use crate::controller::polygon::{centre_of_pressure, SupportPolygon};
use crate::controller::reference::{Command, Motion, QpRun, Reference, State, TickStatus};
use crate::controller::settings::Settings;
use crate::controller::terms::{check_inputs, Terms};
use crate::controller::BalanceController;
use crate::dynamics::{Dynamics, VectorQ};
use crate::{ContactSet, Leg, N_BASE, N_LEGS};

/// The pseudo-inverse controller: F_leg = (J_ua^T)^# (M_1 (chi qdd_ind^d + chidot qd_ind) + h_1),
/// computed as J_ua (J_ua^T J_ua)^+ b, and tau from the actuated rows as in the QP controller.
/// Uses the same settings (gains, margins for the reported polygon, singular-leg ratio).
pub struct PseudoInverseController<D: Dynamics> {
    dynamics: D,
    settings: Settings,
    nominal_det: [f64; N_LEGS],
    terms: Terms,
    desired: VectorQ,
    /// The last computed tick's forces, for a singular-leg hold.
    last: LastForces,
}

impl<D: Dynamics> PseudoInverseController<D> {
    /// Validates `settings` and records each leg's det J_L in the model's nominal stance, the
    /// reference of the singular-leg test. No solver is built, and unlike
    /// [`QpController::new`] it does not check that the nominal stance is regular.
    ///
    /// [`QpController::new`]: crate::controller::QpController::new
    pub fn new(dynamics: D, settings: Settings) -> Result<Self, ControlError> {
        settings.validate()?;
        let nominal_det =
            dynamics.leg_jacobian_determinants(&dynamics.model().nominal_configuration());
        Ok(PseudoInverseController {
            dynamics,
            settings,
            nominal_det,
            terms: Terms::default(),
            desired: VectorQ::zeros(),
            last: LastForces::default(),
        })
    }

    /// The dynamics the controller evaluates.
    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// The settings it was built with (validated).
    pub fn settings(&self) -> &Settings {
        &self.settings
    }
}

impl<D: Dynamics> BalanceController for PseudoInverseController<D> {
    fn step(
        &mut self,
        state: &State,
        reference: &Reference,
        contacts: ContactSet,
    ) -> Result<Command, ControlError> {
        let start = Instant::now();
        check_inputs(state, reference)?;
        match self.terms.evaluate(
            &self.dynamics,
            contacts,
            state,
            reference,
            &self.nominal_det,
            self.settings.singular_leg_ratio,
        ) {
            Ok(()) => {}
            Err(e) => {
                return self
                    .last
                    .hold_or_error(e, &self.terms, contacts, &self.settings, start)
            }
        }
        desired_accelerations(
            &self.settings,
            contacts,
            state,
            reference,
            &self.terms,
            &mut self.desired,
        );
        let t = &self.terms;
        let qdd_ind = self.desired;
        let qdd = t.full_acceleration(&qdd_ind);
        let b: SVector<f64, N_BASE> = t.all.mass_matrix.fixed_rows::<N_BASE>(0) * qdd
            + t.all.nonlinear_effects.fixed_rows::<N_BASE>(0);
        let mut forces = min_norm_forces(contacts, &t.all.foot_jacobians, &b);
        for leg in Leg::ALL {
            if !contacts.contains(leg) {
                forces.column_mut(leg.index()).fill(0.0);
            }
        }
        let tau = t.torques(&qdd, &forces);
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFiniteDynamics("torques"));
        }
        let support = SupportPolygon::new(
            contacts,
            &t.all.foot_positions,
            self.settings.margin(contacts.n_stance()),
        );
        let motion = Motion {
            tau,
            contacts,
            qdd_ind_desired: self.desired,
            qdd_ind,
            qdd,
            forces,
            cop: centre_of_pressure(contacts, &t.all.foot_positions, &forces, 0.0),
            support,
        };
        let command = Command::new(motion, TickStatus::Unconstrained, QpRun::NONE, start);
        self.last.record(&command);
        Ok(command)
    }
}
