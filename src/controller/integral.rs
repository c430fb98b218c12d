//! Integral action on the body pose: what removes the steady error a constant model error
//! leaves under the PD law of eq. (22).
//!
//! The PD law asks for K_p e of acceleration to hold an error e; a body heavier than the model
//! (a payload) sags until K_p e makes up the missing weight, dm g / (m K_p) (20 mm for 10 kg on
//! the paper's robot), and a centre of mass off the model's tilts the body until K_p e makes up
//! the moment. An integral of the error, added to the desired accelerations as a feed-forward
//! term, grows until the error is gone: it is then the acceleration-units estimate of the
//! constant disturbance wrench (the unknown load, the COM's moment), the same in every contact
//! set, so it carries over stance changes.
//!
//! Its guards: it integrates only while the body's speed is below a gate (a push's transient
//! is not a load; a load's error is there at rest); the integrated error is clamped to a band (a push's large transient error does
//! not wind the integral up; it integrates at most `band` per second); the integral itself is
//! clamped (anti-windup: it never asks for more than `limit`); it is reset when no foot is on
//! the ground (there is no load to estimate in flight, and the touch-down starts afresh), and
//! optionally on every change of the contact set (`integral.reset_on_contact_change`; off by
//! default: a payload's weight does not change when a foot lifts, and a crawl that forgets it
//! at every lift-off and touch-down sags again each time).
//! Without a model error the error is zero at rest and the integral stays at zero.

use crate::controller::pd::wrap_angle;
use crate::controller::reference::{Reference, State};
use crate::controller::settings::Settings;
use crate::{ContactSet, N_BASE};

/// The integral of the body pose error (x, y, z, yaw, pitch, roll), in acceleration units
/// (m/s^2, rad/s^2): K_i times the integral of the band-clamped error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyIntegral {
    gain: [f64; N_BASE],
    band: [f64; N_BASE],
    limit: [f64; N_BASE],
    speed_gate: f64,
    reset_on_contact_change: bool,
    dt: f64,
    value: [f64; N_BASE],
    /// The contact set of the last update.
    last: Option<ContactSet>,
}

impl BodyIntegral {
    /// The integral of `settings` (its `integral` group) at
    /// the control period `dt` (s), starting at zero.
    pub fn new(settings: &Settings, dt: f64) -> Self {
        BodyIntegral {
            gain: settings.integral.gain,
            band: settings.integral.band,
            limit: settings.integral.limit,
            speed_gate: settings.integral.speed_gate,
            reset_on_contact_change: settings.integral.reset_on_contact_change,
            dt,
            value: [0.0; N_BASE],
            last: None,
        }
    }

    /// Whether any coordinate has a gain (otherwise [`update`](Self::update) is a no-op).
    pub fn is_active(&self) -> bool {
        self.gain.iter().any(|&k| k > 0.0)
    }

    /// The current integral (m/s^2, rad/s^2), x, y, z, yaw, pitch, roll.
    pub fn value(&self) -> &[f64; N_BASE] {
        &self.value
    }

    /// Back to zero.
    pub fn reset(&mut self) {
        self.value = [0.0; N_BASE];
    }

    /// One tick: integrates the error of `state` against `reference` (explicit Euler, the
    /// clamps applied), or resets in flight; returns the new integral.
    pub fn update(
        &mut self,
        state: &State,
        reference: &Reference,
        contacts: ContactSet,
    ) -> &[f64; N_BASE] {
        let changed = self.last.is_some_and(|c| c != contacts);
        self.last = Some(contacts);
        if contacts.n_stance() == 0 || (self.reset_on_contact_change && changed) {
            self.reset();
            return &self.value;
        }
        // Only near rest: a moving body's error is a transient's, not a load's.
        let speed = state.v.fixed_rows::<3>(0).norm();
        if self.speed_gate > 0.0 && speed > self.speed_gate {
            return &self.value;
        }
        for i in 0..N_BASE {
            if self.gain[i] == 0.0 {
                continue;
            }
            let mut e = reference.q[i] - state.q[i];
            if i >= 3 {
                e = wrap_angle(e);
            }
            let e = e.clamp(-self.band[i], self.band[i]);
            let x = self.value[i] + self.gain[i] * e * self.dt;
            self.value[i] = x.clamp(-self.limit[i], self.limit[i]);
        }
        &self.value
    }
}
