//! The QP's data from a tick's dynamics terms, one step per function, in the order
//! [`QpController`](crate::controller::QpController) takes them: the dynamics rows eliminated,
//! the cost, the COP rows, the friction rows, the torque rows. Each writes its part of the
//! [`QpData`] in the QP's scaled units (x = D z, [`variable_scaling`]); none allocates.
//!
//! # Elimination of the dynamics rows
//!
//! With qdd_ind = [a_b; a_s] (body, swing joints) and F the stance forces, the 6 rows (35)
//! read A a_b + M_1 chi_s a_s + M_1 chidot qd_ind + h_1 = J_ua^T F with A = M_1 chi_b, the 6x6
//! block of M_1 chi on the body columns. A = M_bb + M_bL F_1 (the stance legs move with the
//! body) is the inertia the body feels with the stance feet held; it is not symmetric in
//! general (it is M_bb, symmetric positive definite, only for massless legs), so it is factorised
//! by LU with partial pivoting. Then a_b = G x + g0 with x = [a_s; F] is affine in the 12 QP
//! variables, the equality rows hold exactly for any x, and the QP keeps only inequalities.

use nalgebra::{SMatrix, SVector};

use super::{QpData, Scaling, NX};
use crate::controller::error::ControlError;
use crate::controller::forces::min_norm_forces;
use crate::controller::polygon::{cop_coefficient, SupportPolygon};
use crate::controller::reference::{State, N_JOINTS};
use crate::controller::settings::Settings;
use crate::controller::terms::Terms;
use crate::dynamics::VectorQ;
use crate::{ContactSet, N_BASE, N_LEGS};

/// The body accelerations as an affine function of the QP's variables: a_b = gx x + g0.
pub(in crate::controller) struct Elimination {
    pub gx: SMatrix<f64, N_BASE, NX>,
    pub g0: SVector<f64, N_BASE>,
}

/// D of x = D z: swing accelerations in units of g, forces in the nominal foot load.
pub(in crate::controller) fn variable_scaling(
    contacts: ContactSet,
    sc: &Scaling,
) -> SVector<f64, NX> {
    let s = contacts.n_swing();
    SVector::<f64, NX>::from_fn(|k, _| if k < 3 * s { sc.accel } else { sc.force })
}

/// Solves the 6 dynamics rows for the body accelerations (see the module's doc); refuses a
/// body block too ill-conditioned to invert.
pub(in crate::controller) fn eliminate_dynamics(
    t: &Terms,
    contacts: ContactSet,
) -> Result<Elimination, ControlError> {
    let s = contacts.n_swing();
    let m1 = t.all.mass_matrix.fixed_rows::<N_BASE>(0);
    let m1chi: SMatrix<f64, N_BASE, { crate::NV }> = t.mass_rows_times_chi(contacts, 0);
    let a: SMatrix<f64, N_BASE, N_BASE> = m1chi.fixed_columns::<N_BASE>(0).into_owned();
    let mut rhs = SMatrix::<f64, N_BASE, { NX + 1 }>::zeros();
    for k in 0..3 * s {
        rhs.set_column(k, &(-m1chi.column(N_BASE + k)));
    }
    for (i, leg) in contacts.stance_legs().enumerate() {
        for c in 0..3 {
            let row = t
                .all
                .foot_jacobians
                .fixed_view::<1, N_BASE>(3 * leg.index() + c, 0);
            rhs.set_column(3 * s + 3 * i + c, &row.transpose());
        }
    }
    let b0 = m1 * t.chidot_v + t.all.nonlinear_effects.fixed_rows::<N_BASE>(0);
    rhs.set_column(NX, &(-b0));
    let lu = a.lu();
    let u = lu.u();
    let diag = u.diagonal().abs();
    let rcond = diag.min() / diag.max();
    // Also rejects NaN.
    if rcond.is_nan() || rcond <= 1e-12 {
        return Err(ControlError::SingularBaseInertia { rcond });
    }
    let sol = lu
        .solve(&rhs)
        .ok_or(ControlError::SingularBaseInertia { rcond })?;
    Ok(Elimination {
        gx: sol.fixed_columns::<NX>(0).into_owned(),
        g0: sol.column(NX).into_owned(),
    })
}

/// The scaled, normalised cost: ||a_b - a_b^d||^2_W on the body, the swing legs' tracking,
/// and the force regularisation, into `data.hessian` and `data.gradient`. Returns the
/// regularisation's weight in physical units (per N^2, against W).
#[allow(clippy::too_many_arguments)]
pub(in crate::controller) fn cost(
    st: &Settings,
    t: &Terms,
    contacts: ContactSet,
    sc: &Scaling,
    d: &SVector<f64, NX>,
    desired: &VectorQ,
    e: &Elimination,
    data: &mut QpData,
) -> f64 {
    let s = contacts.n_swing();
    // Accelerations in units of g.
    let mut gn = e.gx;
    for k in 0..NX {
        let f = d[k] / sc.accel;
        gn.column_mut(k).scale_mut(f);
    }
    let wb = SVector::<f64, N_BASE>::from_column_slice(&st.weight_body);
    let rb = (e.g0 - desired.fixed_rows::<N_BASE>(0)) / sc.accel;
    let wgn = SMatrix::<f64, N_BASE, NX>::from_fn(|r, c| wb[r] * gn[(r, c)]);
    let mut hess = gn.tr_mul(&wgn);
    let mut grad = wgn.tr_mul(&rb);
    for k in 0..3 * s {
        let w = st.weight_swing[k % 3];
        hess[(k, k)] += w;
        grad[k] -= w * desired[N_BASE + k] / sc.accel;
    }
    // Normalise the cost by its largest curvature, then add the force regularisation
    // eps ||z_F - z_F0||^2 relative to it. It pulls towards F_0, the smallest forces that
    // produce the desired accelerations (the pseudo-inverse solution), rather than towards
    // zero: it then fixes the internal forces (the null space of J_ua^T) and leaves the
    // accelerations unbiased whenever F_0's wrench is admissible.
    let norm = hess.diagonal().max();
    let norm = if norm > 0.0 && norm.is_finite() {
        norm
    } else {
        1.0
    };
    hess /= norm;
    grad /= norm;
    let m1 = t.all.mass_matrix.fixed_rows::<N_BASE>(0);
    let qdd_d = t.full_acceleration(desired);
    let b_d = m1 * qdd_d + t.all.nonlinear_effects.fixed_rows::<N_BASE>(0);
    let f0 = min_norm_forces(contacts, &t.all.foot_jacobians, &b_d);
    let eps = st.force_regularization;
    for (i, leg) in contacts.stance_legs().enumerate() {
        for c in 0..3 {
            let k = 3 * s + 3 * i + c;
            hess[(k, k)] += eps;
            grad[k] -= eps * f0[(c, leg.index())] / sc.force;
        }
    }
    data.hessian = hess;
    data.gradient = grad;
    eps * norm * sc.accel * sc.accel / (sc.force * sc.force)
}

/// The COP rows, the support polygon's edges shrunk by the stance's margin, each scaled to a
/// largest coefficient of 1, into `data.cop`. Returns the polygon.
pub(in crate::controller) fn cop_rows(
    st: &Settings,
    t: &Terms,
    contacts: ContactSet,
    data: &mut QpData,
) -> SupportPolygon {
    let support = SupportPolygon::new(
        contacts,
        &t.all.foot_positions,
        st.margin(contacts.n_stance()),
    );
    data.cop.fill(0.0);
    for (k, edge) in support.edges().iter().enumerate() {
        let mut big: f64 = 0.0;
        for (i, leg) in contacts.stance_legs().enumerate() {
            let c = cop_coefficient(edge, &t.all.foot_positions, leg);
            data.cop[(k, i)] = c;
            big = big.max(c.abs());
        }
        if big > 0.0 {
            for i in 0..N_LEGS {
                data.cop[(k, i)] /= big;
            }
        }
    }
    support
}

/// The friction rows' data: the minimum normal force and each stance foot's friction scale
/// (the slip reaction's, from the feet's measured speeds).
pub(in crate::controller) fn friction_rows(
    st: &Settings,
    t: &Terms,
    contacts: ContactSet,
    state: &State,
    sc: &Scaling,
    data: &mut QpData,
) {
    data.fz_min = st.min_normal_force / sc.force;
    data.friction_scale =
        crate::controller::slip::friction_scales(st, contacts, &t.all.foot_jacobians, state);
}

/// The torque rows: tau = M_2 chi qdd_ind + (M_2 chidot v + h_a) - J_a^T F, with qdd_ind =
/// [gx x + g0; a_s], each joint's row scaled by 1 / its limit, into `data.tau_a`, `data.tau_b`.
pub(in crate::controller) fn torque_rows(
    t: &Terms,
    contacts: ContactSet,
    e: &Elimination,
    d: &SVector<f64, NX>,
    limits: &[f64; N_JOINTS],
    data: &mut QpData,
) {
    let s = contacts.n_swing();
    let m2 = t.all.mass_matrix.fixed_rows::<N_JOINTS>(N_BASE);
    let m2chi: SMatrix<f64, N_JOINTS, { crate::NV }> = t.mass_rows_times_chi(contacts, N_BASE);
    let m2b = m2chi.fixed_columns::<N_BASE>(0);
    let mut tx: SMatrix<f64, N_JOINTS, NX> = m2b * e.gx;
    for k in 0..3 * s {
        let col = m2chi.column(N_BASE + k).into_owned();
        let mut dst = tx.column_mut(k);
        dst += col;
    }
    for (i, leg) in contacts.stance_legs().enumerate() {
        for c in 0..3 {
            let row = t
                .all
                .foot_jacobians
                .fixed_view::<1, N_JOINTS>(3 * leg.index() + c, N_BASE);
            let mut dst = tx.column_mut(3 * s + 3 * i + c);
            dst -= row.transpose();
        }
    }
    let t0 = m2b * e.g0 + m2 * t.chidot_v + t.all.nonlinear_effects.fixed_rows::<N_JOINTS>(N_BASE);
    for j in 0..N_JOINTS {
        let lim = limits[j];
        for k in 0..NX {
            data.tau_a[(j, k)] = tx[(j, k)] * d[k] / lim;
        }
        data.tau_b[j] = t0[j] / lim;
    }
}
