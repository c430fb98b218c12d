//! The contact forces that the controllers and the singular-leg hold compute outside the QP:
//! the minimum-norm forces of a wrench (the baseline's and the QP's starting point), the
//! projection onto the friction set (the QP's polish and the hold), and the zero columns of the
//! swing legs.

use nalgebra::{SMatrix, SVector};

use crate::controller::settings::{FrictionModel, Settings};
use crate::dynamics::{FootJacobians, FootPositions, FootVector};
use crate::{ContactSet, Leg, N_BASE, N_LEGS};

/// Relative threshold on the eigenvalues of J_ua^T J_ua below which a direction is treated as
/// outside the range of the contact forces (the pseudo-inverse's cut-off).
pub const PINV_RELATIVE_TOLERANCE: f64 = 1e-12;

/// F = (J_ua^T)^# b = J_ua (J_ua^T J_ua)^+ b for the stance feet of `contacts` (column per
/// leg, zero for swing legs): the smallest forces whose wrench on the 6 unactuated rows is `b`
/// (or, if `b` is outside their range, the least-squares one). Cholesky when J_ua^T J_ua is
/// positive definite (two or more feet), else an eigen-decomposition with the relative
/// cut-off [`PINV_RELATIVE_TOLERANCE`].
pub(crate) fn min_norm_forces(
    contacts: ContactSet,
    jac: &FootJacobians,
    b: &SVector<f64, N_BASE>,
) -> FootPositions {
    // J_ua of the stance feet (rows of swing feet zero): 12 x 6.
    let mut jua = SMatrix::<f64, { 3 * N_LEGS }, N_BASE>::zeros();
    for leg in contacts.stance_legs() {
        let r = 3 * leg.index();
        jua.fixed_view_mut::<3, N_BASE>(r, 0)
            .copy_from(&jac.fixed_view::<3, N_BASE>(r, 0));
    }
    let gram = jua.tr_mul(&jua);
    let y = match gram.cholesky().filter(|_| contacts.n_stance() >= 2) {
        Some(c) => c.solve(b),
        None => {
            let eig = gram.symmetric_eigen();
            let top = eig.eigenvalues.abs().max();
            let mut inv_vals = SVector::<f64, N_BASE>::zeros();
            for i in 0..N_BASE {
                let l = eig.eigenvalues[i];
                if top > 0.0 && l > PINV_RELATIVE_TOLERANCE * top {
                    inv_vals[i] = 1.0 / l;
                }
            }
            eig.eigenvectors * inv_vals.component_mul(&eig.eigenvectors.tr_mul(b))
        }
    };
    let f: FootVector = jua * y;
    FootPositions::from_column_slice(f.as_slice())
}

/// Each stance force onto {F_z >= f_min} and then its friction pyramid or cone of
/// mu (1 - margin), times `scale[i]` for the i-th stance foot (the slip reaction's per-foot
/// factor; 1 for none): the QP's polish, and the hold, which never asks a foot for more than the
/// QP would.
pub(crate) fn project_on_friction_set(
    contacts: ContactSet,
    settings: &Settings,
    scale: &[f64; crate::N_LEGS],
    forces: &mut FootPositions,
) {
    let mu = settings.friction_bound();
    for (i, leg) in contacts.stance_legs().enumerate() {
        let mut f = forces.column_mut(leg.index());
        f[2] = f[2].max(settings.min_normal_force);
        let bound = mu * scale[i] * f[2];
        match settings.friction_model {
            FrictionModel::Pyramid => {
                f[0] = f[0].clamp(-bound, bound);
                f[1] = f[1].clamp(-bound, bound);
            }
            FrictionModel::Cone => {
                let t = (f[0] * f[0] + f[1] * f[1]).sqrt();
                if t > bound {
                    let r = if t > 0.0 { bound / t } else { 0.0 };
                    f[0] *= r;
                    f[1] *= r;
                }
            }
        }
    }
}

/// Zeroes the columns of swing legs.
pub(crate) fn clear_swing_forces(contacts: ContactSet, forces: &mut FootPositions) {
    for leg in Leg::ALL {
        if !contacts.contains(leg) {
            forces.column_mut(leg.index()).fill(0.0);
        }
    }
}
