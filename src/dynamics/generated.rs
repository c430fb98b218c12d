//! [`Dynamics`] on the generated code of the `quadbal-generated` crate, which holds one module
//! per robot; a model is bound to its robot's module by the SHA-256 of its file.

use quadbal_generated::{self as gen, Robot, RobotFunctions};

use crate::dynamics::{
    AllTerms, Dynamics, FootJacobians, FootPositions, FootVector, MatrixV, VectorQ,
};
use crate::{ContactSet, Model, N_LEGS};

/// No robot's generated code in this build was derived from this model file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{path}: no generated code was built from this model file (sha256 {file}); this build has \
     code for {known}. {remedy}"
)]
pub struct ModelMismatch {
    /// Where the offered model was read from.
    pub path: String,
    /// SHA-256 of the offered file's bytes (hex).
    pub file: String,
    /// The model files this build has code for, each with the start of its SHA-256.
    pub known: String,
    /// What to do: `make codegen` and a rebuild, or a rebuild only when the repository's
    /// generated tree already has code for this file (`crate::rebuild`).
    pub remedy: String,
}

/// The generated dynamics, bound to the model they were derived from.
#[derive(Debug, Clone)]
pub struct GeneratedDynamics {
    model: Model,
    /// The robot's functions as a table of function pointers, not the `Robot` enum: the table's
    /// type is the same whatever robots exist, so adding one changes neither this type nor the
    /// loops compiled over it (the controller, the plants), and the library rebuilds in seconds
    /// (incrementally) instead of nearly all over.
    code: &'static RobotFunctions,
}

impl GeneratedDynamics {
    /// Binds the generated code to `model`, which must be the very file one robot's code was
    /// generated from.
    pub fn new(model: Model) -> Result<Self, ModelMismatch> {
        let found = gen::ROBOTS
            .iter()
            .find(|r| r.model_sha256 == model.source.sha256);
        match found {
            Some(code) => Ok(Self { model, code }),
            None => Err(ModelMismatch {
                path: model.source.path.display().to_string(),
                remedy: crate::rebuild::for_model_file(
                    &model.name,
                    &model.source.path,
                    &model.source.sha256,
                ),
                file: model.source.sha256.clone(),
                known: gen::ROBOTS
                    .iter()
                    .map(|r| format!("{} (sha256 {}...)", r.model_path, &r.model_sha256[..12]))
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }

    /// The robot whose generated code this is.
    pub fn robot(&self) -> Robot {
        Robot::from_name(self.code.name).expect("the code was found among the robots of this build")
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

/// The generated crate's own copy of the contact set (the two are the same 4-bit set).
fn gen_set(set: ContactSet) -> gen::ContactSet {
    gen::ContactSet::from_bits(set.bits()).expect("a ContactSet has only the 4 legs' bits")
}

impl Dynamics for GeneratedDynamics {
    fn model(&self) -> &Model {
        &self.model
    }

    fn mass_matrix(&self, q: &VectorQ, m: &mut MatrixV) {
        (self.code.mass_matrix)(&q.data.0[0], flat_mut(&mut m.data.0));
    }

    fn nonlinear_effects(&self, q: &VectorQ, v: &VectorQ, h: &mut VectorQ) {
        (self.code.nonlinear_effects)(&q.data.0[0], &v.data.0[0], &mut h.data.0[0]);
    }

    fn gravity(&self, q: &VectorQ, g: &mut VectorQ) {
        (self.code.gravity)(&q.data.0[0], &mut g.data.0[0]);
    }

    fn foot_positions(&self, q: &VectorQ, p: &mut FootPositions) {
        (self.code.foot_positions)(&q.data.0[0], flat_mut(&mut p.data.0));
    }

    fn foot_jacobians(&self, q: &VectorQ, j: &mut FootJacobians) {
        (self.code.foot_jacobians)(&q.data.0[0], flat_mut(&mut j.data.0));
    }

    fn foot_jdot_v(&self, q: &VectorQ, v: &VectorQ, a: &mut FootVector) {
        (self.code.foot_jdot_v)(&q.data.0[0], &v.data.0[0], &mut a.data.0[0]);
    }

    fn leg_jacobian_determinants(&self, q: &VectorQ) -> [f64; N_LEGS] {
        let mut det = [0.0; N_LEGS];
        (self.code.leg_jacobian_determinants)(&q.data.0[0], &mut det);
        det
    }

    fn chi(&self, set: ContactSet, q: &VectorQ, chi: &mut MatrixV) {
        (self.code.chi)(gen_set(set), &q.data.0[0], flat_mut(&mut chi.data.0));
    }

    fn chidot_v(&self, set: ContactSet, q: &VectorQ, v_ind: &VectorQ, out: &mut VectorQ) {
        (self.code.chidot_v)(
            gen_set(set),
            &q.data.0[0],
            &v_ind.data.0[0],
            &mut out.data.0[0],
        );
    }

    /// One generated function (`all_terms`): the five terms share each joint's sine and
    /// cosine and the link rotations.
    fn all_terms(&self, q: &VectorQ, v: &VectorQ, out: &mut AllTerms) {
        (self.code.all_terms)(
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
        (self.code.contact_terms)(
            gen_set(set),
            &q.data.0[0],
            &v_ind.data.0[0],
            flat_mut(&mut chi.data.0),
            &mut chidot_v.data.0[0],
        );
    }

    /// One generated function per contact set (`tick_terms`): `all_terms` and `contact_terms`
    /// on one expression graph, v_ind taken from v inside it.
    fn tick_terms(
        &self,
        set: ContactSet,
        q: &VectorQ,
        v: &VectorQ,
        all: &mut AllTerms,
        chi: &mut MatrixV,
        chidot_v: &mut VectorQ,
    ) {
        (self.code.tick_terms)(
            gen_set(set),
            &q.data.0[0],
            &v.data.0[0],
            flat_mut(&mut all.mass_matrix.data.0),
            &mut all.nonlinear_effects.data.0[0],
            flat_mut(&mut all.foot_positions.data.0),
            flat_mut(&mut all.foot_jacobians.data.0),
            &mut all.leg_jacobian_determinants,
            flat_mut(&mut chi.data.0),
            &mut chidot_v.data.0[0],
        );
    }
}
