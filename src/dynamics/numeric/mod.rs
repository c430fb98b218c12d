//! The independent numeric reference implementation of the rigid-body terms: Featherstone's
//! spatial algebra, RNEA and CRBA on the kinematic tree of docs/method.md section 2, geometric foot
//! Jacobians, and the contact elimination chi of section 3 computed from those Jacobians.
//!
//! It shares nothing with the code generator but the model file, so that the generated dynamics
//! can be checked against it. No method of [`NumericDynamics`] allocates.

pub mod contact;
pub mod crba;
pub mod kinematics;
pub mod rnea;
pub mod spatial;
pub mod tree;

pub use contact::{SingularLeg, SINGULAR_LEG_TOLERANCE};
pub use tree::Tree;

use crate::dynamics::{Dynamics, FootJacobians, FootPositions, FootVector, MatrixV, VectorQ};
use crate::{ContactSet, Model, N_LEGS};

/// The numeric reference [`Dynamics`]: owns its model and the kinematic tree built from it.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericDynamics {
    model: Model,
    tree: Tree,
}

impl NumericDynamics {
    /// Builds the kinematic tree of `model`. Any model that passed validation will do (no
    /// generated code is involved).
    pub fn new(model: Model) -> Self {
        let tree = Tree::from_model(&model);
        NumericDynamics { model, tree }
    }

    /// The kinematic tree.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// Full inverse dynamics: tau = M(q) a + h(q, v).
    pub fn rnea(&self, q: &VectorQ, v: &VectorQ, a: &VectorQ) -> VectorQ {
        rnea::rnea(&self.tree, q, v, a, self.model.gravity)
    }

    /// [`Dynamics::chi`], reporting a singular stance leg (whose rows are then NaN).
    pub fn try_chi(
        &self,
        set: ContactSet,
        q: &VectorQ,
        chi: &mut MatrixV,
    ) -> Result<(), SingularLeg> {
        contact::chi(&self.tree, set, q, chi)
    }

    /// [`Dynamics::chidot_v`], reporting a singular stance leg (whose rows are then NaN).
    pub fn try_chidot_v(
        &self,
        set: ContactSet,
        q: &VectorQ,
        v_ind: &VectorQ,
        out: &mut VectorQ,
    ) -> Result<(), SingularLeg> {
        contact::chidot_v(&self.tree, set, q, v_ind, out)
    }
}

impl Dynamics for NumericDynamics {
    fn model(&self) -> &Model {
        &self.model
    }

    fn mass_matrix(&self, q: &VectorQ, m: &mut MatrixV) {
        crba::crba(&self.tree, q, m);
    }

    fn nonlinear_effects(&self, q: &VectorQ, v: &VectorQ, h: &mut VectorQ) {
        *h = self.rnea(q, v, &VectorQ::zeros());
    }

    fn gravity(&self, q: &VectorQ, g: &mut VectorQ) {
        *g = self.rnea(q, &VectorQ::zeros(), &VectorQ::zeros());
    }

    fn foot_positions(&self, q: &VectorQ, p: &mut FootPositions) {
        kinematics::foot_positions(&self.tree, q, p);
    }

    fn foot_jacobians(&self, q: &VectorQ, j: &mut FootJacobians) {
        kinematics::foot_jacobians(&self.tree, q, j);
    }

    fn foot_jdot_v(&self, q: &VectorQ, v: &VectorQ, a: &mut FootVector) {
        kinematics::foot_jdot_v(&self.tree, q, v, a);
    }

    fn leg_jacobian_determinants(&self, q: &VectorQ) -> [f64; N_LEGS] {
        let mut j = FootJacobians::zeros();
        kinematics::foot_jacobians(&self.tree, q, &mut j);
        kinematics::leg_jacobian_determinants(&j)
    }

    /// A singular stance leg gets NaN rows (see [`NumericDynamics::try_chi`]).
    fn chi(&self, set: ContactSet, q: &VectorQ, chi: &mut MatrixV) {
        // The error is visible as NaN rows; the trait requires regular stance legs.
        let _ = self.try_chi(set, q, chi);
    }

    /// A singular stance leg gets NaN rows (see [`NumericDynamics::try_chidot_v`]).
    fn chidot_v(&self, set: ContactSet, q: &VectorQ, v_ind: &VectorQ, out: &mut VectorQ) {
        let _ = self.try_chidot_v(set, q, v_ind, out);
    }
}
