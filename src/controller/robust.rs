//! The terms a real robot needs around a balance controller, as a wrapper of any
//! [`BalanceController`]: the base-velocity filter ([`VelocityFilter`]) on what it measures and
//! the integral action on the body pose ([`BodyIntegral`]), given to it as the reference's
//! feed-forward acceleration. The wrapped controller is unchanged; with both terms off (the
//! paper's [`Settings::default`]) the wrapper passes everything through untouched.

use crate::controller::integral::BodyIntegral;
use crate::controller::reference::{Command, Reference, State};
use crate::controller::settings::Settings;
use crate::controller::velocity_filter::VelocityFilter;
use crate::controller::{BalanceController, ControlError};
use crate::{ContactSet, N_BASE};

/// A balance controller `C` with the integral and the velocity filter of its [`Settings`].
pub struct Robust<C> {
    inner: C,
    integral: BodyIntegral,
    filter: VelocityFilter,
}

impl<C: BalanceController> Robust<C> {
    /// `inner` with the terms of `settings` (`integral_*`, `velocity_filter`), ticking every
    /// `dt` s.
    pub fn new(inner: C, settings: &Settings, dt: f64) -> Self {
        Robust {
            inner,
            integral: BodyIntegral::new(settings, dt),
            filter: VelocityFilter::new(settings.velocity_filter, dt),
        }
    }

    /// Whether either term does anything (otherwise the wrapper is the wrapped controller).
    pub fn is_active(&self) -> bool {
        self.integral.is_active() || self.filter.is_active()
    }

    /// The integral term.
    pub fn integral(&self) -> &BodyIntegral {
        &self.integral
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }
}

impl<C: BalanceController> BalanceController for Robust<C> {
    /// Filters the state's base velocity, updates the integral on it and steps the wrapped
    /// controller with the integral added to the reference's body feed-forward. Does not
    /// allocate.
    fn step(
        &mut self,
        state: &State,
        reference: &Reference,
        contacts: ContactSet,
    ) -> Result<Command, ControlError> {
        if !self.is_active() {
            return self.inner.step(state, reference, contacts);
        }
        let seen = self.filter.filter(state);
        let mut r = *reference;
        if self.integral.is_active() {
            let value = self.integral.update(&seen, reference, contacts);
            for (i, x) in value.iter().enumerate() {
                r.feedforward[i] += x;
            }
        }
        self.inner.step(&seen, &r, contacts)
    }
}

/// Checks the fields of the integral and the filter; the error names the first bad one.
pub(crate) fn validate(s: &Settings) -> Result<(), ControlError> {
    const GAIN: [&str; 6] = [
        "integral_gain[0]",
        "integral_gain[1]",
        "integral_gain[2]",
        "integral_gain[3]",
        "integral_gain[4]",
        "integral_gain[5]",
    ];
    const BAND: [&str; 6] = [
        "integral_band[0]",
        "integral_band[1]",
        "integral_band[2]",
        "integral_band[3]",
        "integral_band[4]",
        "integral_band[5]",
    ];
    const LIMIT: [&str; 6] = [
        "integral_limit[0]",
        "integral_limit[1]",
        "integral_limit[2]",
        "integral_limit[3]",
        "integral_limit[4]",
        "integral_limit[5]",
    ];
    let bad = |field, reason| Err(ControlError::InvalidSettings { field, reason });
    for i in 0..N_BASE {
        for (name, x) in [
            (GAIN[i], s.integral_gain[i]),
            (BAND[i], s.integral_band[i]),
            (LIMIT[i], s.integral_limit[i]),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return bad(name, "must be finite and >= 0");
            }
        }
        // s^3 + k_v s^2 + k_p s + k_i is stable only for k_i < k_v k_p (Routh-Hurwitz).
        if s.integral_gain[i] > 0.0 && s.integral_gain[i] >= s.kv_body[i] * s.kp_body[i] {
            return bad(
                GAIN[i],
                "must be below kv_body * kp_body (else the loop is unstable)",
            );
        }
    }
    if !(s.integral_speed_gate.is_finite() && s.integral_speed_gate >= 0.0) {
        return bad("integral_speed_gate", "must be finite and >= 0");
    }
    if !(s.slip_speed.is_finite() && s.slip_speed >= 0.0) {
        return bad("slip_speed", "must be finite and >= 0");
    }
    if !(s.slip_friction_scale > 0.0 && s.slip_friction_scale <= 1.0) {
        return bad("slip_friction_scale", "must be in (0, 1]");
    }
    if !(s.velocity_filter.is_finite() && s.velocity_filter >= 0.0) {
        return bad("velocity_filter", "must be finite and >= 0");
    }
    Ok(())
}

/// A boxed controller is a controller (the simulation wraps its boxed one).
impl<C: BalanceController + ?Sized> BalanceController for Box<C> {
    fn step(
        &mut self,
        state: &State,
        reference: &Reference,
        contacts: ContactSet,
    ) -> Result<Command, ControlError> {
        (**self).step(state, reference, contacts)
    }
}
