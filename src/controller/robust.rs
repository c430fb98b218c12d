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
use crate::ContactSet;

/// A balance controller `C` with the integral and the velocity filter of its [`Settings`].
pub struct Robust<C> {
    inner: C,
    integral: BodyIntegral,
    filter: VelocityFilter,
}

impl<C: BalanceController> Robust<C> {
    /// `inner` with the terms of `settings` (`integral`, `velocity_filter`), ticking every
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
