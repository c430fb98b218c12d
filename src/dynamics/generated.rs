//! [`Dynamics`] on the generated code of the `quadbal-generated` crate.

use quadbal_generated as gen;

use crate::dynamics::{
    AllTerms, Dynamics, FootJacobians, FootPositions, FootVector, MatrixV, VectorQ,
};
use crate::{ContactSet, Model, N_LEGS};

/// The model file differs from the one the generated code was derived from.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{path}: this model file (sha256 {file}) is not the one the generated code was built from \
     ({generated_path}, sha256 {generated}); run `make codegen` after changing a model"
)]
pub struct ModelMismatch {
    /// Where the offered model was read from.
    pub path: String,
    /// SHA-256 of the offered file's bytes (hex).
    pub file: String,
    /// The model file the code was generated from ([`quadbal_generated::MODEL_PATH`]).
    pub generated_path: &'static str,
    /// SHA-256 of that file's bytes (hex), [`quadbal_generated::MODEL_SHA256`].
    pub generated: &'static str,
}

/// The generated dynamics, bound to the model they were derived from.
#[derive(Debug, Clone)]
pub struct GeneratedDynamics {
    model: Model,
}

impl GeneratedDynamics {
    /// Binds the generated code to `model`, which must be the very file it was generated from.
    pub fn new(model: Model) -> Result<Self, ModelMismatch> {
        if model.source.sha256 != gen::MODEL_SHA256 {
            return Err(ModelMismatch {
                path: model.source.path.display().to_string(),
                file: model.source.sha256.clone(),
                generated_path: gen::MODEL_PATH,
                generated: gen::MODEL_SHA256,
            });
        }
        Ok(Self { model })
    }
}

/// The column-major storage of a fixed-size matrix as one flat array, as the generated code
/// takes it. The length check is resolved at compile time.
fn flat_mut<const R: usize, const C: usize, const N: usize>(
    m: &mut [[f64; R]; C],
) -> &mut [f64; N] {
    m.as_flattened_mut()
        .try_into()
        .expect("a matrix of R x C elements is an array of R * C")
}

impl Dynamics for GeneratedDynamics {
    fn model(&self) -> &Model {
        &self.model
    }

    fn mass_matrix(&self, q: &VectorQ, m: &mut MatrixV) {
        gen::mass_matrix(&q.data.0[0], flat_mut(&mut m.data.0));
    }

    fn nonlinear_effects(&self, q: &VectorQ, v: &VectorQ, h: &mut VectorQ) {
        gen::nonlinear_effects(&q.data.0[0], &v.data.0[0], &mut h.data.0[0]);
    }

    fn gravity(&self, q: &VectorQ, g: &mut VectorQ) {
        gen::gravity(&q.data.0[0], &mut g.data.0[0]);
    }

    fn foot_positions(&self, q: &VectorQ, p: &mut FootPositions) {
        gen::foot_positions(&q.data.0[0], flat_mut(&mut p.data.0));
    }

    fn foot_jacobians(&self, q: &VectorQ, j: &mut FootJacobians) {
        gen::foot_jacobians(&q.data.0[0], flat_mut(&mut j.data.0));
    }

    fn foot_jdot_v(&self, q: &VectorQ, v: &VectorQ, a: &mut FootVector) {
        gen::foot_jdot_v(&q.data.0[0], &v.data.0[0], &mut a.data.0[0]);
    }

    fn leg_jacobian_determinants(&self, q: &VectorQ) -> [f64; N_LEGS] {
        let mut det = [0.0; N_LEGS];
        gen::leg_jacobian_determinants(&q.data.0[0], &mut det);
        det
    }

    fn chi(&self, set: ContactSet, q: &VectorQ, chi: &mut MatrixV) {
        gen::contact::chi(set, &q.data.0[0], flat_mut(&mut chi.data.0));
    }

    fn chidot_v(&self, set: ContactSet, q: &VectorQ, v_ind: &VectorQ, out: &mut VectorQ) {
        gen::contact::chidot_v(set, &q.data.0[0], &v_ind.data.0[0], &mut out.data.0[0]);
    }

    /// One generated function (`all_terms`): the five terms share each joint's sine and
    /// cosine and the link rotations.
    fn all_terms(&self, q: &VectorQ, v: &VectorQ, out: &mut AllTerms) {
        gen::all_terms(
            &q.data.0[0],
            &v.data.0[0],
            flat_mut(&mut out.mass_matrix.data.0),
            &mut out.nonlinear_effects.data.0[0],
            flat_mut(&mut out.foot_positions.data.0),
            flat_mut(&mut out.foot_jacobians.data.0),
            &mut out.leg_jacobian_determinants,
        );
    }

    /// One generated function per contact set (`contact_terms`): chi and chidot v_ind share
    /// the stance legs' Jacobian inverses and each joint's sine and cosine.
    fn contact_terms(
        &self,
        set: ContactSet,
        q: &VectorQ,
        v_ind: &VectorQ,
        chi: &mut MatrixV,
        chidot_v: &mut VectorQ,
    ) {
        gen::contact::contact_terms(
            set,
            &q.data.0[0],
            &v_ind.data.0[0],
            flat_mut(&mut chi.data.0),
            &mut chidot_v.data.0[0],
        );
    }
}
