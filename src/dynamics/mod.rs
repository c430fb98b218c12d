//! The rigid-body terms the controller and the simulator consume, behind one trait with two
//! implementations: the generated code ([`GeneratedDynamics`](crate::GeneratedDynamics)) and the
//! hand-written numeric reference ([`NumericDynamics`](crate::NumericDynamics)).
//!
//! Coordinates are those of docs/method.md section 2: q = [x, y, z, yaw, pitch, roll, q_LF, q_RF, q_LH,
//! q_RH], v = dq/dt. Every Jacobian is in the world frame (rows: world-frame foot-tip velocity).

pub mod generated;
pub mod linalg;
pub mod numeric;

use nalgebra::{SMatrix, SVector};

use crate::{ContactSet, Model, JOINTS_PER_LEG, NV, N_BASE, N_LEGS};

/// A vector over the 18 coordinates of q (and v, qdd, generalized forces), in the order of
/// docs/method.md section 2.
pub type VectorQ = SVector<f64, NV>;
/// An 18 x 18 matrix over the coordinates: M(q), chi.
pub type MatrixV = SMatrix<f64, NV, NV>;
/// Foot positions in the world frame, column j = `Leg::ALL[j]`.
pub type FootPositions = SMatrix<f64, 3, N_LEGS>;
/// Stacked foot Jacobians, rows 3j..3j+3 = `Leg::ALL[j]`.
pub type FootJacobians = SMatrix<f64, { 3 * N_LEGS }, NV>;
/// A 3-vector per foot, stacked like the rows of [`FootJacobians`] (world frame), e.g. Jdot v.
pub type FootVector = SVector<f64, { 3 * N_LEGS }>;

/// The terms of one state that every control tick and every compliant-plant substep needs:
/// what [`Dynamics::all_terms`] evaluates together (Pinocchio's `computeAllTerms`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllTerms {
    /// M(q).
    pub mass_matrix: MatrixV,
    /// h(q, v).
    pub nonlinear_effects: VectorQ,
    /// World foot positions.
    pub foot_positions: FootPositions,
    /// World-frame foot-tip velocity Jacobians.
    pub foot_jacobians: FootJacobians,
    /// det J_L,j of each leg.
    pub leg_jacobian_determinants: [f64; N_LEGS],
}

impl Default for AllTerms {
    fn default() -> Self {
        AllTerms {
            mass_matrix: MatrixV::zeros(),
            nonlinear_effects: VectorQ::zeros(),
            foot_positions: FootPositions::zeros(),
            foot_jacobians: FootJacobians::zeros(),
            leg_jacobian_determinants: [0.0; N_LEGS],
        }
    }
}

/// Rigid-body dynamics and contact kinematics of the model.
///
/// Implementations write every element of their outputs and never allocate.
pub trait Dynamics {
    /// The model these dynamics were built from.
    fn model(&self) -> &Model;
    /// Joint-space inertia matrix M(q).
    fn mass_matrix(&self, q: &VectorQ, m: &mut MatrixV);
    /// h(q, v) = V(q, v) + G(q): Coriolis, centrifugal and gravity forces.
    fn nonlinear_effects(&self, q: &VectorQ, v: &VectorQ, h: &mut VectorQ);
    /// G(q) = h(q, 0).
    fn gravity(&self, q: &VectorQ, g: &mut VectorQ);
    /// World positions of the four feet.
    fn foot_positions(&self, q: &VectorQ, p: &mut FootPositions);
    /// World-frame foot-tip velocity Jacobian of all four feet.
    fn foot_jacobians(&self, q: &VectorQ, j: &mut FootJacobians);
    /// Jdot(q, v) v: the foot-tip acceleration at zero qdd.
    fn foot_jdot_v(&self, q: &VectorQ, v: &VectorQ, a: &mut FootVector);
    /// det J_L,j for each leg: J_L,j = dP_tip,j / dq_L,j (3x3). Near zero = singular leg.
    fn leg_jacobian_determinants(&self, q: &VectorQ) -> [f64; N_LEGS];
    /// chi(q) of eq. (8)-(10) for `set`: qd = chi qd_ind. Writes the first `set.n_ind()`
    /// columns and zeroes the rest. The stance legs must not be singular.
    fn chi(&self, set: ContactSet, q: &VectorQ, chi: &mut MatrixV);
    /// chidot(q, qd) qd_ind with qd = chi(q) qd_ind, of eq. (13). Reads the first `set.n_ind()`
    /// entries of `v_ind`.
    fn chidot_v(&self, set: ContactSet, q: &VectorQ, v_ind: &VectorQ, out: &mut VectorQ);

    /// M, h, the foot positions, the foot Jacobians and the leg-Jacobian determinants at
    /// (q, v), in one call, so that an implementation can share the work they have in common
    /// (the joints' sines and cosines, the link rotations). Equal to the five separate calls.
    fn all_terms(&self, q: &VectorQ, v: &VectorQ, out: &mut AllTerms) {
        self.mass_matrix(q, &mut out.mass_matrix);
        self.nonlinear_effects(q, v, &mut out.nonlinear_effects);
        self.foot_positions(q, &mut out.foot_positions);
        self.foot_jacobians(q, &mut out.foot_jacobians);
        out.leg_jacobian_determinants = self.leg_jacobian_determinants(q);
    }

    /// chi(q) and chidot(q, chi v_ind) v_ind for `set`, in one call: equal to [`Dynamics::chi`]
    /// then [`Dynamics::chidot_v`], which share the stance legs' Jacobian inverses.
    fn contact_terms(
        &self,
        set: ContactSet,
        q: &VectorQ,
        v_ind: &VectorQ,
        chi: &mut MatrixV,
        chidot_v: &mut VectorQ,
    ) {
        self.chi(set, q, chi);
        self.chidot_v(set, q, v_ind, chidot_v);
    }

    /// Everything one control tick needs for `set` at (q, v), in one call: the terms of
    /// [`Dynamics::all_terms`] into `all`, and chi and chidot(q, chi v_ind) v_ind of
    /// [`Dynamics::contact_terms`] with v_ind = [`independent_velocity`]`(set, v)`. Equal to those
    /// two calls, which is what this default does; the generated code does it in one function,
    /// so that what the two share (the joints' sines and cosines, the rotations, the legs'
    /// Jacobians) is computed once. A singular stance leg (see `all.leg_jacobian_determinants`)
    /// leaves chi and chidot v non-finite on its rows; the caller checks the determinants.
    fn tick_terms(
        &self,
        set: ContactSet,
        q: &VectorQ,
        v: &VectorQ,
        all: &mut AllTerms,
        chi: &mut MatrixV,
        chidot_v: &mut VectorQ,
    ) {
        self.all_terms(q, v, all);
        let v_ind = independent_velocity(set, v);
        self.contact_terms(set, q, &v_ind, chi, chidot_v);
    }
}

/// |det J_L,j| (m^3) below which a stance leg counts as singular and chi is not formed. A leg of
/// the StarlETH model has |det J_L| of about 1e-2 m^3 in its nominal stance and 0 with the
/// knee straight.
pub const SINGULAR_DET: f64 = 1e-9;

/// The first stance leg whose Jacobian determinant is below `tolerance` in magnitude (or not
/// finite), with that determinant.
pub fn singular_stance_leg(
    set: ContactSet,
    det: &[f64; N_LEGS],
    tolerance: f64,
) -> Option<(crate::Leg, f64)> {
    set.stance_legs()
        .map(|leg| (leg, det[leg.index()]))
        .find(|(_, d)| d.is_nan() || d.abs() < tolerance)
}

/// The independent velocities of `set` taken from a full velocity: the 6 body rates, then the
/// joint rates of the swing legs in leg order. Entries past `set.n_ind()` are zero.
pub fn independent_velocity(set: ContactSet, v: &VectorQ) -> VectorQ {
    let mut v_ind = VectorQ::zeros();
    v_ind
        .fixed_rows_mut::<{ crate::N_BASE }>(0)
        .copy_from(&v.fixed_rows::<{ crate::N_BASE }>(0));
    for leg in set.swing_legs() {
        let col = set
            .independent_index(leg)
            .expect("a swing leg has independent coordinates");
        let first = leg.first_coordinate();
        for k in 0..crate::JOINTS_PER_LEG {
            v_ind[col + k] = v[first + k];
        }
    }
    v_ind
}

/// Rows `first..first + R` of M chi for `set`, from the patterns of both factors: chi is the
/// identity on the body and on the swing legs' joints and F_j (3 x 6, body columns only) on
/// each stance leg's, so the body columns of M chi are M_rb + sum_j M_rj F_j and a swing
/// column is a column of M. A third of the flops of the dense product or less.
pub fn mass_rows_times_chi<const R: usize>(
    m: &MatrixV,
    chi: &MatrixV,
    set: ContactSet,
    first: usize,
) -> SMatrix<f64, R, NV> {
    let mut out = SMatrix::<f64, R, NV>::zeros();
    for c in 0..N_BASE {
        for r in 0..R {
            out[(r, c)] = m[(first + r, c)];
        }
    }
    for leg in set.stance_legs() {
        let l0 = leg.first_coordinate();
        for k in 0..JOINTS_PER_LEG {
            let chi_row: [f64; N_BASE] = std::array::from_fn(|c| chi[(l0 + k, c)]);
            for r in 0..R {
                let mk = m[(first + r, l0 + k)];
                if mk == 0.0 {
                    continue;
                }
                for (c, x) in chi_row.iter().enumerate() {
                    out[(r, c)] += mk * x;
                }
            }
        }
    }
    for leg in set.swing_legs() {
        let Some(col) = set.independent_index(leg) else {
            continue;
        };
        for k in 0..JOINTS_PER_LEG {
            for r in 0..R {
                out[(r, col + k)] = m[(first + r, leg.first_coordinate() + k)];
            }
        }
    }
    out
}

/// chi^T x for `set`, from chi's pattern (see [`mass_rows_times_chi`]): row i of the result is
/// row i of x plus the stance legs' rows weighted by column i of F_j for a body column, the
/// row of the swing joint for a swing column, zero past `set.n_ind()`.
pub fn chi_transpose_times<const C: usize>(
    chi: &MatrixV,
    set: ContactSet,
    x: &SMatrix<f64, NV, C>,
) -> SMatrix<f64, NV, C> {
    let mut out = SMatrix::<f64, NV, C>::zeros();
    for i in 0..N_BASE {
        for c in 0..C {
            out[(i, c)] = x[(i, c)];
        }
    }
    for leg in set.stance_legs() {
        let l0 = leg.first_coordinate();
        for k in 0..JOINTS_PER_LEG {
            for i in 0..N_BASE {
                let f = chi[(l0 + k, i)];
                if f == 0.0 {
                    continue;
                }
                for c in 0..C {
                    out[(i, c)] += f * x[(l0 + k, c)];
                }
            }
        }
    }
    for leg in set.swing_legs() {
        let Some(col) = set.independent_index(leg) else {
            continue;
        };
        for k in 0..JOINTS_PER_LEG {
            for c in 0..C {
                out[(col + k, c)] = x[(leg.first_coordinate() + k, c)];
            }
        }
    }
    out
}
