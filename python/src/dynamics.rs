//! `quadbal.Dynamics`: M, h, G, the feet's positions and world-frame Jacobians, chi and
//! chidot v of a contact set, from the generated code (bound to the model by its hash) or the
//! numeric reference (RNEA/CRBA, any model).

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quadbal::dynamics::{AllTerms, FootJacobians, FootPositions, FootVector, MatrixV};
use quadbal::{ContactSet, Dynamics, GeneratedDynamics, Model, NumericDynamics, VectorQ, N_LEGS};

use crate::arrays::{array1, array2, array2_t, vector};
use crate::errors;
use crate::model::PyModel;
use crate::stance::stance;

/// Either implementation, chosen at run time.
// One value inside each Dynamics or Controller object, never in a collection: the size of the
// larger variant costs nothing, a box would cost an indirection on every call.
#[allow(clippy::large_enum_variant)]
#[derive(Clone)]
pub enum AnyDynamics {
    Generated(GeneratedDynamics),
    Numeric(NumericDynamics),
}

macro_rules! forward {
    ($self:ident, $d:ident => $e:expr) => {
        match $self {
            AnyDynamics::Generated($d) => $e,
            AnyDynamics::Numeric($d) => $e,
        }
    };
}

impl Dynamics for AnyDynamics {
    fn model(&self) -> &Model {
        forward!(self, d => d.model())
    }
    fn mass_matrix(&self, q: &VectorQ, m: &mut MatrixV) {
        forward!(self, d => d.mass_matrix(q, m))
    }
    fn nonlinear_effects(&self, q: &VectorQ, v: &VectorQ, h: &mut VectorQ) {
        forward!(self, d => d.nonlinear_effects(q, v, h))
    }
    fn gravity(&self, q: &VectorQ, g: &mut VectorQ) {
        forward!(self, d => d.gravity(q, g))
    }
    fn foot_positions(&self, q: &VectorQ, p: &mut FootPositions) {
        forward!(self, d => d.foot_positions(q, p))
    }
    fn foot_jacobians(&self, q: &VectorQ, j: &mut FootJacobians) {
        forward!(self, d => d.foot_jacobians(q, j))
    }
    fn foot_jdot_v(&self, q: &VectorQ, v: &VectorQ, a: &mut FootVector) {
        forward!(self, d => d.foot_jdot_v(q, v, a))
    }
    fn leg_jacobian_determinants(&self, q: &VectorQ) -> [f64; N_LEGS] {
        forward!(self, d => d.leg_jacobian_determinants(q))
    }
    fn chi(&self, set: ContactSet, q: &VectorQ, chi: &mut MatrixV) {
        forward!(self, d => d.chi(set, q, chi))
    }
    fn chidot_v(&self, set: ContactSet, q: &VectorQ, v_ind: &VectorQ, out: &mut VectorQ) {
        forward!(self, d => d.chidot_v(set, q, v_ind, out))
    }
    fn all_terms(&self, q: &VectorQ, v: &VectorQ, out: &mut AllTerms) {
        forward!(self, d => d.all_terms(q, v, out))
    }
    fn contact_terms(
        &self,
        set: ContactSet,
        q: &VectorQ,
        v_ind: &VectorQ,
        chi: &mut MatrixV,
        chidot_v: &mut VectorQ,
    ) {
        forward!(self, d => d.contact_terms(set, q, v_ind, chi, chidot_v))
    }
    fn tick_terms(
        &self,
        set: ContactSet,
        q: &VectorQ,
        v: &VectorQ,
        all: &mut AllTerms,
        chi: &mut MatrixV,
        chidot_v: &mut VectorQ,
    ) {
        forward!(self, d => d.tick_terms(set, q, v, all, chi, chidot_v))
    }
}

impl AnyDynamics {
    /// `kind` is `generated` (the default; the model must be a built-in robot's file) or
    /// `numeric`.
    pub fn new(model: Model, kind: &str) -> PyResult<Self> {
        match kind {
            "generated" => GeneratedDynamics::new(model)
                .map(AnyDynamics::Generated)
                .map_err(errors::model),
            "numeric" => Ok(AnyDynamics::Numeric(NumericDynamics::new(model))),
            other => Err(PyValueError::new_err(format!(
                "kind: `{other}` is neither `generated` nor `numeric`"
            ))),
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            AnyDynamics::Generated(_) => "generated",
            AnyDynamics::Numeric(_) => "numeric",
        }
    }
}

/// The rigid-body dynamics of a model, in the project's coordinates: q = [x, y, z, yaw,
/// pitch, roll, q_L] (ZYX Euler angles of the body), v = dq/dt, and
/// M(q) qdd + h(q, v) = [0; tau] + J(q)^T F with F the world-frame foot forces.
///
/// `kind="generated"` (default) runs the code generated for a built-in robot's model;
/// `kind="numeric"` the numeric RNEA/CRBA reference, for any model.
#[pyclass(name = "Dynamics", module = "quadbal", frozen)]
pub struct PyDynamics {
    pub inner: AnyDynamics,
}

#[pymethods]
impl PyDynamics {
    #[new]
    #[pyo3(signature = (model, kind = "generated"))]
    fn new(model: &PyModel, kind: &str) -> PyResult<Self> {
        Ok(PyDynamics {
            inner: AnyDynamics::new(model.inner.clone(), kind)?,
        })
    }

    /// `generated` or `numeric`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }

    /// The model.
    #[getter]
    fn model(&self) -> PyModel {
        PyModel {
            inner: self.inner.model().clone(),
        }
    }

    /// The joint-space mass matrix M(q), (18, 18).
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector::<18>("q", q)?;
        let mut m = MatrixV::zeros();
        self.inner.mass_matrix(&q, &mut m);
        Ok(array2(py, &m))
    }

    /// Coriolis, centrifugal and gravity terms h(q, v), (18,).
    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v) = (vector::<18>("q", q)?, vector::<18>("v", v)?);
        let mut h = VectorQ::zeros();
        self.inner.nonlinear_effects(&q, &v, &mut h);
        Ok(array1(py, &h))
    }

    /// The gravity terms G(q) = h(q, 0), (18,).
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vector::<18>("q", q)?;
        let mut g = VectorQ::zeros();
        self.inner.gravity(&q, &mut g);
        Ok(array1(py, &g))
    }

    /// World positions of the feet's sphere centres, (4, 3): a row per leg (LF, RF, LH, RH).
    fn foot_positions<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector::<18>("q", q)?;
        let mut p = FootPositions::zeros();
        self.inner.foot_positions(&q, &mut p);
        Ok(array2_t(py, &p))
    }

    /// The feet's translational Jacobians in the world frame, (12, 18): rows 3i..3i+3 are leg
    /// i's (LF, RF, LH, RH), so that the foot velocity is J v.
    fn foot_jacobians<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector::<18>("q", q)?;
        let mut j = FootJacobians::zeros();
        self.inner.foot_jacobians(&q, &mut j);
        Ok(array2(py, &j))
    }

    /// dJ/dt v, the feet's acceleration at qdd = 0, (12,).
    fn foot_jdot_v<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v) = (vector::<18>("q", q)?, vector::<18>("v", v)?);
        let mut a = FootVector::zeros();
        self.inner.foot_jdot_v(&q, &v, &mut a);
        Ok(array1(py, &a))
    }

    /// det J_L of each leg (4,): the leg's 3x3 block of its foot Jacobian (m^3).
    fn leg_jacobian_determinants<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vector::<18>("q", q)?;
        let d = self.inner.leg_jacobian_determinants(&q);
        Ok(array1(py, &nalgebra::SVector::<f64, N_LEGS>::from(d)))
    }

    /// chi of a contact set, (18, 18): qd = chi qd_ind, with qd_ind the body's six rates and
    /// the swing legs' joint rates (the first 6 + 3 * swing columns; the rest are zero).
    /// A singular stance leg raises ValueError.
    fn chi<'py>(
        &self,
        py: Python<'py>,
        stance_legs: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let set = stance(stance_legs)?;
        let q = vector::<18>("q", q)?;
        self.check_regular(set, &q)?;
        let mut chi = MatrixV::zeros();
        self.inner.chi(set, &q, &mut chi);
        Ok(array2(py, &chi))
    }

    /// chidot qd_ind of a contact set, (18,), for the independent rates `v_ind` (18,; the
    /// first 6 + 3 * swing entries are used).
    fn chidot_v<'py>(
        &self,
        py: Python<'py>,
        stance_legs: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        v_ind: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let set = stance(stance_legs)?;
        let (q, v) = (vector::<18>("q", q)?, vector::<18>("v_ind", v_ind)?);
        self.check_regular(set, &q)?;
        let mut out = VectorQ::zeros();
        self.inner.chidot_v(set, &q, &v, &mut out);
        Ok(array1(py, &out))
    }
}

impl PyDynamics {
    /// chi needs J_L^-1 of every stance leg: refuse a singular one (|det J_L| below 1e-9 of
    /// its nominal-stance value, where chi's entries would be rounding noise times 1e9)
    /// rather than return garbage or infinities.
    fn check_regular(&self, set: ContactSet, q: &VectorQ) -> PyResult<()> {
        let det = self.inner.leg_jacobian_determinants(q);
        let nominal = self
            .inner
            .leg_jacobian_determinants(&self.inner.model().nominal_configuration());
        for leg in set.stance_legs() {
            let d = det[leg.index()];
            let r = (d / nominal[leg.index()]).abs();
            if !(r.is_finite() && r > 1e-9) {
                return Err(PyValueError::new_err(format!(
                    "stance leg {leg} is singular at q: det J_L = {d:e}"
                )));
            }
        }
        Ok(())
    }
}
