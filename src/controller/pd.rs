//! The PD law on the independent coordinates (the paper's eq. 22, docs/method.md section 4), with an optional Cartesian PD for
//! swing feet mapped through the leg Jacobian.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};

use crate::controller::reference::{Reference, State};
use crate::controller::settings::Settings;
use crate::controller::terms::Terms;
use crate::dynamics::VectorQ;
use crate::{ContactSet, JOINTS_PER_LEG, N_BASE};

/// `a` wrapped into [-pi, pi): the error of an Euler angle.
pub fn wrap_angle(a: f64) -> f64 {
    a - 2.0 * PI * ((a + PI) / (2.0 * PI)).floor()
}

/// Writes qdd_ind^d = K_v (qd_ind^d - qd_ind) + K_p (q_ind^d - q_ind) + feed-forward into the
/// first `contacts.n_ind()` entries of `out` (the rest zero). The angle errors (yaw, pitch,
/// roll) are wrapped into [-pi, pi).
///
/// A swing leg with a foot target in `reference.swing_feet` instead tracks
/// a* = a_t + k_v,foot (v_t - v_foot) + k_p,foot (p_t - p_foot) through
/// qdd_L^d = J_L^-1 (a* - J_b qdd_b^d - (Jdot v)_foot) (damped least squares, so a straight
/// swing leg stays finite). `terms.jdot_v` must then hold Jdot v.
pub fn desired_accelerations(
    settings: &Settings,
    contacts: ContactSet,
    state: &State,
    reference: &Reference,
    terms: &Terms,
    out: &mut VectorQ,
) {
    out.fill(0.0);
    for i in 0..N_BASE {
        let mut e = reference.q[i] - state.q[i];
        if i >= 3 {
            e = wrap_angle(e);
        }
        out[i] = settings.kv_body[i] * (reference.v[i] - state.v[i])
            + settings.kp_body[i] * e
            + reference.feedforward[i];
    }
    for leg in contacts.swing_legs() {
        let Some(col) = contacts.independent_index(leg) else {
            continue;
        };
        let first = leg.first_coordinate();
        if let Some(target) = &reference.swing_feet[leg.index()] {
            let row = 3 * leg.index();
            let jac = &terms.all.foot_jacobians;
            let p = terms.all.foot_positions.column(leg.index()).into_owned();
            let v_foot: Vector3<f64> = jac.fixed_view::<3, { crate::NV }>(row, 0) * state.v;
            let a_star = target.acceleration
                + (target.velocity - v_foot) * settings.kv_foot
                + (target.position - p) * settings.kp_foot;
            let jb = jac.fixed_view::<3, N_BASE>(row, 0);
            let ab = out.fixed_rows::<N_BASE>(0).into_owned();
            let rhs = a_star - jb * ab - terms.jdot_v.fixed_rows::<3>(row);
            let jl: Matrix3<f64> = jac.fixed_view::<3, 3>(row, first).into_owned();
            let jtj = jl.transpose() * jl;
            let damping = 1e-9 * (jtj.trace() + 1e-12);
            let qdd = (jtj + Matrix3::identity() * damping)
                .cholesky()
                .map(|c| c.solve(&(jl.transpose() * rhs)))
                .unwrap_or_else(Vector3::zeros);
            out.fixed_rows_mut::<JOINTS_PER_LEG>(col).copy_from(&qdd);
        } else {
            for k in 0..JOINTS_PER_LEG {
                let j = first + k;
                out[col + k] = settings.kv_swing * (reference.v[j] - state.v[j])
                    + settings.kp_swing * (reference.q[j] - state.q[j])
                    + reference.feedforward[j];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::wrap_angle;
    use std::f64::consts::PI;

    #[test]
    fn wraps_into_half_open_interval() {
        assert!((wrap_angle(0.1) - 0.1).abs() < 1e-15);
        assert!((wrap_angle(2.0 * PI + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrap_angle(-2.0 * PI - 0.1) + 0.1).abs() < 1e-12);
        assert!((wrap_angle(PI) + PI).abs() < 1e-12);
    }
}
