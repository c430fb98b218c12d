//! The rigid-body terms of one tick (M, h, foot positions and Jacobians, chi, chidot qd_ind),
//! the input checks, and the inverse-dynamics torques shared by both controllers.

use nalgebra::SMatrix;

use crate::controller::error::ControlError;
use crate::controller::reference::{Reference, State, Torques, N_JOINTS};
use crate::dynamics::{
    mass_rows_times_chi, AllTerms, Dynamics, FootPositions, FootVector, MatrixV, VectorQ,
};
use crate::finite::first_non_finite;
use crate::{ContactSet, JOINTS_PER_LEG, NV, N_BASE, N_LEGS};

/// The dynamics terms of one tick, preallocated.
#[derive(Debug, Clone)]
pub struct Terms {
    /// M, h, foot positions and Jacobians, det J_L of each leg.
    pub all: AllTerms,
    /// Jdot v of all feet; only computed when a swing foot has a Cartesian target.
    pub jdot_v: FootVector,
    /// chi of the tick's contact set (qd = chi qd_ind, eq. 8-10): its first `n_ind` columns,
    /// the rest zero.
    pub chi: MatrixV,
    /// chidot qd_ind.
    pub chidot_v: VectorQ,
    /// qd_ind: the body velocities and the swing-leg joint rates.
    pub v_ind: VectorQ,
}

impl Default for Terms {
    fn default() -> Self {
        Terms {
            all: AllTerms::default(),
            jdot_v: FootVector::zeros(),
            chi: MatrixV::zeros(),
            chidot_v: VectorQ::zeros(),
            v_ind: VectorQ::zeros(),
        }
    }
}

/// Whether every entry is finite, without branches: x * 0 is 0 for a finite x and NaN for an
/// infinite or NaN one, and eight independent sums let the compiler vectorize (a check of
/// the ~900 entries of a tick's terms with an early exit costs more than the QP's set-up).
pub(crate) fn all_finite(v: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let chunks = v.chunks_exact(8);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (a, x) in acc.iter_mut().zip(chunk) {
            *a += x * 0.0;
        }
    }
    for (a, x) in acc.iter_mut().zip(rest) {
        *a += x * 0.0;
    }
    acc.iter().sum::<f64>() == 0.0
}

/// A non-finite state or reference is an error (before any dynamics are evaluated).
pub fn check_inputs(state: &State, reference: &Reference) -> Result<(), ControlError> {
    for (which, v) in [("q", &state.q), ("v", &state.v)] {
        if let Some((index, value)) = first_non_finite(v.as_slice()) {
            return Err(ControlError::NonFiniteState {
                which,
                index,
                value,
            });
        }
    }
    for (which, v) in [
        ("q", &reference.q),
        ("v", &reference.v),
        ("feedforward", &reference.feedforward),
    ] {
        if let Some((index, value)) = first_non_finite(v.as_slice()) {
            return Err(ControlError::NonFiniteReference {
                which,
                index,
                value,
            });
        }
    }
    for target in reference.swing_feet.iter().flatten() {
        for (which, v) in [
            ("swing_feet.position", &target.position),
            ("swing_feet.velocity", &target.velocity),
            ("swing_feet.acceleration", &target.acceleration),
        ] {
            if let Some((index, value)) = first_non_finite(v.as_slice()) {
                return Err(ControlError::NonFiniteReference {
                    which,
                    index,
                    value,
                });
            }
        }
    }
    Ok(())
}

impl Terms {
    /// Evaluates every term for `contacts` at `state`. A stance leg whose |det J_L| is below
    /// `ratio` times `nominal_det` of that leg is reported as singular before chi is formed.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate<D: Dynamics>(
        &mut self,
        dynamics: &D,
        contacts: ContactSet,
        state: &State,
        reference: &Reference,
        nominal_det: &[f64; N_LEGS],
        ratio: f64,
    ) -> Result<(), ControlError> {
        let q = &state.q;
        // One call for the whole set, so that the generated code shares the work of M, h, the
        // foot Jacobians and chi. A stance leg that the check below finds singular may leave
        // chi's rows non-finite; the check returns before anything reads them.
        dynamics.tick_terms(
            contacts,
            q,
            &state.v,
            &mut self.all,
            &mut self.chi,
            &mut self.chidot_v,
        );
        for leg in contacts.stance_legs() {
            let det = self.all.leg_jacobian_determinants[leg.index()];
            let r = (det / nominal_det[leg.index()]).abs();
            if r.is_nan() || r < ratio {
                return Err(ControlError::SingularLeg { leg, det, ratio: r });
            }
        }
        self.v_ind.fill(0.0);
        for i in 0..N_BASE {
            self.v_ind[i] = state.v[i];
        }
        for leg in contacts.swing_legs() {
            if let Some(col) = contacts.independent_index(leg) {
                for k in 0..JOINTS_PER_LEG {
                    self.v_ind[col + k] = state.v[leg.first_coordinate() + k];
                }
            }
        }
        let swing_targets = contacts
            .swing_legs()
            .any(|leg| reference.swing_feet[leg.index()].is_some());
        if swing_targets {
            dynamics.foot_jdot_v(q, &state.v, &mut self.jdot_v);
        } else {
            self.jdot_v.fill(0.0);
        }
        let checks: [(&'static str, &[f64]); 7] = [
            ("M", self.all.mass_matrix.as_slice()),
            ("h", self.all.nonlinear_effects.as_slice()),
            ("foot positions", self.all.foot_positions.as_slice()),
            ("foot Jacobians", self.all.foot_jacobians.as_slice()),
            ("chi", self.chi.as_slice()),
            ("chidot v", self.chidot_v.as_slice()),
            ("Jdot v", self.jdot_v.as_slice()),
        ];
        for (name, v) in checks {
            if !all_finite(v) {
                return Err(ControlError::NonFiniteDynamics(name));
            }
        }
        Ok(())
    }

    /// qdd = chi qdd_ind + chidot qd_ind.
    pub fn full_acceleration(&self, qdd_ind: &VectorQ) -> VectorQ {
        self.chi * qdd_ind + self.chidot_v
    }

    /// Rows `first..first + R` of M chi for `contacts` (see [`mass_rows_times_chi`]).
    pub fn mass_rows_times_chi<const R: usize>(
        &self,
        contacts: ContactSet,
        first: usize,
    ) -> SMatrix<f64, R, NV> {
        mass_rows_times_chi(&self.all.mass_matrix, &self.chi, contacts, first)
    }

    /// The joint torques of the actuated rows of (4) for the full acceleration `qdd` and the
    /// contact forces `forces` (column per leg; swing columns must be zero):
    /// tau = M_2 qdd + h_a - J_a^T F_leg.
    pub fn torques(&self, qdd: &VectorQ, forces: &FootPositions) -> Torques {
        let f = FootVector::from_column_slice(forces.as_slice());
        let gen = self.all.mass_matrix * qdd + self.all.nonlinear_effects
            - self.all.foot_jacobians.transpose() * f;
        let mut tau = Torques::zeros();
        for i in 0..N_JOINTS {
            tau[i] = gen[N_BASE + i];
        }
        tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::reference::Reference;
    use crate::dynamics::chi_transpose_times;
    use crate::{GeneratedDynamics, Model};

    #[test]
    fn all_finite_finds_any_non_finite_entry() {
        for n in [0, 1, 7, 8, 9, 17, 324] {
            let v: Vec<f64> = (0..n).map(|i| (i as f64 - 3.0) * 1e300).collect();
            assert!(all_finite(&v), "n = {n}");
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for i in 0..n {
                    let mut w = v.clone();
                    w[i] = bad;
                    assert!(!all_finite(&w), "n = {n}, entry {i} = {bad}");
                }
            }
        }
    }

    #[test]
    fn products_with_chi_equal_the_dense_ones() {
        let model =
            Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap();
        let q0 = model.nominal_configuration();
        let d = GeneratedDynamics::new(model).unwrap();
        for bits in 0..16u8 {
            let set = ContactSet::from_bits(bits).unwrap();
            let mut q = q0;
            for i in 3..NV {
                q[i] += 0.1 * ((i * 7 + bits as usize) as f64).sin();
            }
            let state = State {
                q,
                v: VectorQ::from_fn(|i, _| (i as f64).cos()),
            };
            let mut t = Terms::default();
            t.evaluate(&d, set, &state, &Reference::at_rest(q), &[1.0; N_LEGS], 0.0)
                .unwrap();
            let dense = t.all.mass_matrix * t.chi;
            let body: SMatrix<f64, N_BASE, NV> = t.mass_rows_times_chi(set, 0);
            let joints: SMatrix<f64, N_JOINTS, NV> = t.mass_rows_times_chi(set, N_BASE);
            let scale = dense.amax();
            let reduced = chi_transpose_times(&t.chi, set, &dense);
            let dense_reduced = t.chi.transpose() * dense;
            assert!(
                (reduced - dense_reduced).amax() < 1e-14 * dense_reduced.amax(),
                "chi^T M chi, {set:?}"
            );
            assert!(
                (body - dense.fixed_rows::<N_BASE>(0)).amax() < 1e-14 * scale,
                "{set:?}"
            );
            assert!(
                (joints - dense.fixed_rows::<N_JOINTS>(N_BASE)).amax() < 1e-14 * scale,
                "{set:?}"
            );
        }
    }
}
