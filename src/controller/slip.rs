//! The reaction to a slipping stance foot: a stance foot that moves is already at the real
//! friction limit (the ground has less friction than the controller assumed, or the foot's
//! real normal force is below the planned one), and planning the same tangential force on it
//! again keeps it sliding. A foot whose measured velocity J v has a horizontal speed above
//! [`SlipSettings::speed`](crate::controller::SlipSettings::speed) gets its friction bound scaled by
//! [`SlipSettings::friction_scale`](crate::controller::SlipSettings::friction_scale) for that tick, so the QP moves tangential load onto the
//! feet that hold. The detection is the state's alone (no memory): the bound is back as soon
//! as the foot holds again.

use crate::controller::reference::State;
use crate::controller::settings::Settings;
use crate::dynamics::FootJacobians;
use crate::{ContactSet, NV, N_LEGS};

/// The horizontal speed (m/s) of each foot's tip at `state`, from the world-frame Jacobians.
pub fn foot_speeds(jacobians: &FootJacobians, state: &State) -> [f64; N_LEGS] {
    std::array::from_fn(|j| {
        let v = jacobians.fixed_view::<2, NV>(3 * j, 0) * state.v;
        v.norm()
    })
}

/// The factor on each stance foot's friction bound this tick, in the order of the stance feet
/// (the QP's): [`SlipSettings::friction_scale`](crate::controller::SlipSettings::friction_scale) for a slipping foot, 1 for the others and
/// past the stance feet; all 1 with `slip.speed` 0 (off).
pub fn friction_scales(
    settings: &Settings,
    contacts: ContactSet,
    jacobians: &FootJacobians,
    state: &State,
) -> [f64; N_LEGS] {
    let mut scales = [1.0; N_LEGS];
    if settings.slip.speed <= 0.0 {
        return scales;
    }
    let speeds = foot_speeds(jacobians, state);
    for (i, leg) in contacts.stance_legs().enumerate() {
        if speeds[leg.index()] > settings.slip.speed {
            scales[i] = settings.slip.friction_scale;
        }
    }
    scales
}
