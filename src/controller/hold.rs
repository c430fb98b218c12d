//! The tick a controller cannot compute: a stance leg is singular (a straight knee), so chi,
//! which needs J_L^-1, does not exist. Rather than no torques at all, which leaves a robot's
//! external loop with nothing to send, the controller holds: zero accelerations, and the
//! contact forces of the previous tick (or, with no previous tick on these feet, the smallest
//! forces that carry the body at rest), projected onto the friction set. The torques are
//! inverse dynamics of that hold, tau = (M 0 + h - J^T F)_a: only J_a^T appears, which exists
//! at any singularity, so they are finite wherever the state is.
//!
//! The tick's status says so ([`TickStatus::SingularLegHold`]), naming the leg. A caller that
//! prefers the error sets [`Settings::strict`](crate::controller::Settings::strict).

use nalgebra::SVector;

use crate::controller::error::ControlError;
use crate::controller::forces::{clear_swing_forces, min_norm_forces, project_on_friction_set};
use crate::controller::polygon::{centre_of_pressure, SupportPolygon};
use crate::controller::reference::{Command, Motion, QpRun, SingularHold, TickStatus};
use crate::controller::settings::Settings;
use crate::controller::terms::Terms;
use crate::dynamics::{FootPositions, VectorQ};
use crate::{ContactSet, N_BASE};

/// The forces of the last tick that produced torques, kept for the hold.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LastForces {
    last: Option<(ContactSet, FootPositions)>,
}

impl LastForces {
    /// Remembers the forces of a computed tick (not of a hold: a hold repeats them anyway).
    pub(crate) fn record(&mut self, command: &Command) {
        self.last = Some((command.contacts, command.forces));
    }

    /// What a controller's tick returns when its terms could not be computed: for a singular
    /// stance leg the hold ([`hold`](Self::hold)), unless `settings.strict` makes it the error;
    /// any other error as it is. Both controllers dispatch through here.
    pub(crate) fn hold_or_error(
        &self,
        error: ControlError,
        terms: &Terms,
        contacts: ContactSet,
        settings: &Settings,
        start: std::time::Instant,
    ) -> Result<Command, ControlError> {
        match error {
            ControlError::SingularLeg { leg, det, ratio } if !settings.strict => {
                let hold = SingularHold { leg, det, ratio };
                self.hold(terms, contacts, settings, hold, start)
            }
            e => Err(e),
        }
    }

    /// The hold command for a tick whose stance leg `leg` is singular. `terms.all` must hold
    /// the dynamics at the measured state (the singular-leg test runs after them). A state so
    /// far out that its dynamics are not finite (its det J_L is NaN, which the singular-leg test
    /// counts as singular) has no hold: that is [`ControlError::NonFiniteDynamics`].
    fn hold(
        &self,
        terms: &Terms,
        contacts: ContactSet,
        settings: &Settings,
        hold: SingularHold,
        start: std::time::Instant,
    ) -> Result<Command, ControlError> {
        let all = &terms.all;
        let mut forces = match self.last {
            Some((set, f)) if set == contacts => f,
            // New feet, or the first tick: the least-norm forces of the body's base rows at
            // zero acceleration, J_ua^T F = h_1 (J_ua is the base columns, never singular).
            _ => {
                let h1: SVector<f64, N_BASE> = all.nonlinear_effects.fixed_rows::<N_BASE>(0).into();
                min_norm_forces(contacts, &all.foot_jacobians, &h1)
            }
        };
        clear_swing_forces(contacts, &mut forces);
        project_on_friction_set(contacts, settings, &[1.0; crate::N_LEGS], &mut forces);
        let qdd = VectorQ::zeros();
        let tau = terms.torques(&qdd, &forces);
        if !(tau.iter().all(|t| t.is_finite()) && forces.iter().all(|f| f.is_finite())) {
            return Err(ControlError::NonFiniteDynamics("torques"));
        }
        let weight = all.nonlinear_effects[2].abs();
        let support = SupportPolygon::new(
            contacts,
            &all.foot_positions,
            settings.margin(contacts.n_stance()),
        );
        let cop = centre_of_pressure(contacts, &all.foot_positions, &forces, 1e-6 * weight);
        Ok(Command::new(
            Motion {
                tau,
                contacts,
                qdd_ind_desired: VectorQ::zeros(),
                qdd_ind: VectorQ::zeros(),
                qdd,
                forces,
                cop,
                support,
            },
            TickStatus::SingularLegHold(hold),
            QpRun::NONE,
            start,
        ))
    }
}
