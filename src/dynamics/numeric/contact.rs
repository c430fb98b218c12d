//! Constraint elimination for a contact set (docs/method.md section 3; the paper's eq. 8-13), computed numerically
//! from the foot Jacobians: qd = chi qd_ind and qdd = chi qdd_ind + chidot qd_ind.
//!
//! Rows of chi: the body rows are the identity on the 6 body columns; the 3 rows of a stance leg
//! j are F_1,j = -J_L,j^-1 J_b,j on the body columns; the 3 rows of a swing leg are the identity
//! on that leg's own columns (columns: 6 body, then the swing legs in leg order, 3 each).

use nalgebra::{Matrix3, SMatrix};

use super::kinematics::{body_jacobian, foot_jacobians, foot_jdot_v, leg_jacobian};
use super::tree::Tree;
use crate::dynamics::{FootJacobians, FootVector, MatrixV, VectorQ};
use crate::{ContactSet, Leg, JOINTS_PER_LEG, N_BASE};

/// A stance leg whose Jacobian J_L,j is numerically singular (e.g. a straight knee, or the foot
/// on the HAA axis): [`leg_conditioning`] `<= SINGULAR_LEG_TOLERANCE`.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("stance leg {leg} is singular: conditioning of J_L = {conditioning:e}")]
pub struct SingularLeg {
    /// The first singular stance leg.
    pub leg: Leg,
    /// Its [`leg_conditioning`], at most [`SINGULAR_LEG_TOLERANCE`], or NaN.
    pub conditioning: f64,
}

/// Threshold of [`leg_conditioning`] at or below which a stance leg is treated as singular:
/// relative errors of order eps in J_L would become ~1e-7 in chi.
pub const SINGULAR_LEG_TOLERANCE: f64 = 1e-9;

/// The reciprocal Frobenius condition number of a leg Jacobian, scaled to [0, 1]:
/// 3 / (|J|_F |J^-1|_F) = 3 |det J| / (|J|_F |adj J|_F). Scale-free, 1 for a scaled rotation,
/// 0 for a singular J (NaN for NaN input). The determinant alone, or its ratio to the column
/// norms, misses a singularity where one column vanishes (the foot on the HAA axis).
pub fn leg_conditioning(j: &Matrix3<f64>) -> f64 {
    let (a, b, c) = (
        j.column(0).into_owned(),
        j.column(1).into_owned(),
        j.column(2).into_owned(),
    );
    let adjugate =
        (b.cross(&c).norm_squared() + c.cross(&a).norm_squared() + a.cross(&b).norm_squared())
            .sqrt();
    let denominator = j.norm() * adjugate;
    if denominator > 0.0 {
        3.0 * j.determinant().abs() / denominator
    } else if denominator == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

/// `J_L^-1 b` for a stance leg, or the reason it is singular.
fn solve_leg<const C: usize>(
    jac: &FootJacobians,
    leg: Leg,
    b: &SMatrix<f64, 3, C>,
) -> Result<SMatrix<f64, 3, C>, SingularLeg> {
    let jl = leg_jacobian(jac, leg);
    let conditioning = leg_conditioning(&jl);
    let singular = SingularLeg { leg, conditioning };
    if conditioning.is_nan() || conditioning <= SINGULAR_LEG_TOLERANCE {
        return Err(singular);
    }
    jl.lu().solve(b).ok_or(singular)
}

/// F_1,j = -J_L,j^-1 J_b,j: the stance leg's joint rates per unit body rate.
pub fn stance_leg_map(
    jac: &FootJacobians,
    leg: Leg,
) -> Result<SMatrix<f64, JOINTS_PER_LEG, N_BASE>, SingularLeg> {
    solve_leg(jac, leg, &body_jacobian(jac, leg)).map(|x| -x)
}

/// Writes chi of `set` from the foot Jacobians `jac` (first `set.n_ind()` columns; the rest
/// zero). The rows of a singular stance leg are set to NaN and the first such leg is reported;
/// every element is written either way.
pub fn chi_from_jacobians(
    set: ContactSet,
    jac: &FootJacobians,
    chi: &mut MatrixV,
) -> Result<(), SingularLeg> {
    chi.fill(0.0);
    chi.fixed_view_mut::<N_BASE, N_BASE>(0, 0)
        .fill_with_identity();
    let mut result = Ok(());
    for leg in Leg::ALL {
        let row = leg.first_coordinate();
        if let Some(col) = set.independent_index(leg) {
            chi.fixed_view_mut::<JOINTS_PER_LEG, JOINTS_PER_LEG>(row, col)
                .fill_with_identity();
            continue;
        }
        match stance_leg_map(jac, leg) {
            Ok(f) => chi
                .fixed_view_mut::<JOINTS_PER_LEG, N_BASE>(row, 0)
                .copy_from(&f),
            Err(e) => {
                chi.fixed_view_mut::<JOINTS_PER_LEG, N_BASE>(row, 0)
                    .fill(f64::NAN);
                if result.is_ok() {
                    result = Err(e);
                }
            }
        }
    }
    result
}

/// chi(q) of `set`; see [`chi_from_jacobians`].
pub fn chi(
    tree: &Tree,
    set: ContactSet,
    q: &VectorQ,
    chi: &mut MatrixV,
) -> Result<(), SingularLeg> {
    let mut jac = FootJacobians::zeros();
    foot_jacobians(tree, q, &mut jac);
    chi_from_jacobians(set, &jac, chi)
}

/// qd = chi qd_ind, reading only the first `set.n_ind()` entries of `v_ind`. A singular stance
/// leg gets NaN rates.
pub fn full_velocity(
    set: ContactSet,
    jac: &FootJacobians,
    v_ind: &VectorQ,
) -> Result<VectorQ, SingularLeg> {
    let mut qd = VectorQ::zeros();
    let vb = v_ind.fixed_rows::<N_BASE>(0).into_owned();
    qd.fixed_rows_mut::<N_BASE>(0).copy_from(&vb);
    let mut result = Ok(());
    for leg in Leg::ALL {
        let row = leg.first_coordinate();
        if let Some(col) = set.independent_index(leg) {
            let vl = v_ind.fixed_rows::<JOINTS_PER_LEG>(col).into_owned();
            qd.fixed_rows_mut::<JOINTS_PER_LEG>(row).copy_from(&vl);
            continue;
        }
        match stance_leg_map(jac, leg) {
            Ok(f) => qd
                .fixed_rows_mut::<JOINTS_PER_LEG>(row)
                .copy_from(&(f * vb)),
            Err(e) => {
                qd.fixed_rows_mut::<JOINTS_PER_LEG>(row).fill(f64::NAN);
                if result.is_ok() {
                    result = Err(e);
                }
            }
        }
    }
    result.map(|()| qd)
}

/// chidot(q, qd) qd_ind with qd = chi(q) qd_ind: on the rows of stance leg j,
/// -J_L,j^-1 (Jdot qd)_j (from differentiating J_j qd = 0), zero on every other row. Rows of a
/// singular stance leg are NaN and the first such leg is reported.
pub fn chidot_v(
    tree: &Tree,
    set: ContactSet,
    q: &VectorQ,
    v_ind: &VectorQ,
    out: &mut VectorQ,
) -> Result<(), SingularLeg> {
    out.fill(0.0);
    let mut jac = FootJacobians::zeros();
    foot_jacobians(tree, q, &mut jac);
    let qd = match full_velocity(set, &jac, v_ind) {
        Ok(qd) => qd,
        Err(e) => {
            for leg in set.stance_legs() {
                out.fixed_rows_mut::<JOINTS_PER_LEG>(leg.first_coordinate())
                    .fill(f64::NAN);
            }
            return Err(e);
        }
    };
    let mut jdot_qd = FootVector::zeros();
    foot_jdot_v(tree, q, &qd, &mut jdot_qd);
    for leg in set.stance_legs() {
        let b = jdot_qd.fixed_rows::<3>(3 * leg.index()).into_owned();
        // The leg was already found regular by `full_velocity`.
        let x = solve_leg(&jac, leg, &b)?;
        out.fixed_rows_mut::<JOINTS_PER_LEG>(leg.first_coordinate())
            .copy_from(&(-x));
    }
    Ok(())
}
