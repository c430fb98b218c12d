//! A first-order low-pass filter on the base velocity the controller sees: a base velocity
//! from an estimator is noisy, and the PD law's K_v multiplies that noise straight into the
//! desired accelerations (and the QP's forces: 0.05 m/s of noise raised the standing push's
//! peak friction ratio from 0.175 to 0.249).
//!
//! The filter trades noise for lag: at a cutoff f_c it delays the velocity by about
//! 1 / (2 pi f_c) (3 ms at 50 Hz), small against the body's 0.3 s time constant.

use crate::controller::reference::State;
use crate::N_BASE;

/// y += alpha (v - y) on the six base velocities, alpha = dt / (dt + 1 / (2 pi f_c)); the
/// joint velocities pass unfiltered (the encoders' are clean).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityFilter {
    alpha: f64,
    value: Option<[f64; N_BASE]>,
}

impl VelocityFilter {
    /// A filter of cutoff `cutoff` (Hz; 0: none) at the control period `dt` (s).
    pub fn new(cutoff: f64, dt: f64) -> Self {
        let alpha = if cutoff > 0.0 {
            let tau = 1.0 / (2.0 * std::f64::consts::PI * cutoff);
            dt / (dt + tau)
        } else {
            1.0
        };
        VelocityFilter { alpha, value: None }
    }

    /// Whether it filters at all.
    pub fn is_active(&self) -> bool {
        self.alpha < 1.0
    }

    /// Starts over: the next state passes unfiltered and seeds the filter.
    pub fn reset(&mut self) {
        self.value = None;
    }

    /// `state` with its base velocity filtered.
    pub fn filter(&mut self, state: &State) -> State {
        let mut out = *state;
        if !self.is_active() {
            return out;
        }
        let y = match &mut self.value {
            Some(y) => {
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi += self.alpha * (state.v[i] - *yi);
                }
                *y
            }
            None => {
                let y = std::array::from_fn(|i| state.v[i]);
                self.value = Some(y);
                y
            }
        };
        for (i, yi) in y.iter().enumerate() {
            out.v[i] = *yi;
        }
        out
    }
}
