//! `quadbal.Model`: an immutable, validated robot model (a model file, or a robot built in).

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use quadbal::{Model, N_LEGS};

use crate::arrays::{array1, array2};
use crate::errors;

/// A validated quadruped model: the floating body and four 3-joint legs (LF, RF, LH, RH; HAA,
/// HFE, KFE), with limits, foot radii and the nominal standing pose.
#[pyclass(name = "Model", module = "quadbal", frozen)]
#[derive(Clone)]
pub struct PyModel {
    pub inner: Model,
}

#[pymethods]
impl PyModel {
    /// A robot compiled into quadbal, by name (see `quadbal.robots()`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        quadbal::builtin::robot_model(name)
            .map(|inner| PyModel { inner })
            .map_err(errors::model)
    }

    /// A model file (TOML, format 2). Errors name the file and the field.
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        Model::from_file(&path)
            .map(|inner| PyModel { inner })
            .map_err(errors::model)
    }

    /// A model file's text; `path` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, path = "<string>"))]
    fn from_toml(text: &str, path: &str) -> PyResult<Self> {
        Model::from_toml_str(text, path)
            .map(|inner| PyModel { inner })
            .map_err(errors::model)
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Total mass (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// Gravitational acceleration (m/s^2), along -z.
    #[getter]
    fn gravity(&self) -> f64 {
        self.inner.gravity
    }

    /// The model's Coulomb friction coefficient.
    #[getter]
    fn friction_coefficient(&self) -> f64 {
        self.inner.friction_coefficient
    }

    /// The nominal standing configuration q (18,): [x, y, z, yaw, pitch, roll, q_L].
    #[getter]
    fn nominal_q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.nominal_configuration())
    }

    /// Joint torque limits (4, 3), N m: a row per leg, HAA, HFE, KFE.
    #[getter]
    fn torque_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let m = nalgebra::SMatrix::<f64, N_LEGS, 3>::from_fn(|l, j| {
            self.inner.legs[l].torque_limits[j]
        });
        array2(py, &m)
    }

    /// Foot contact-sphere radii (4,), m (0 for a point foot).
    #[getter]
    fn foot_radius<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let r = nalgebra::SVector::<f64, N_LEGS>::from_fn(|l, _| self.inner.legs[l].foot_radius);
        array1(py, &r)
    }

    /// SHA-256 of the model file's bytes: the generated code of a built-in robot is bound to it.
    #[getter]
    fn sha256(&self) -> &str {
        &self.inner.source.sha256
    }

    /// The path the model was read from.
    #[getter]
    fn path(&self) -> String {
        self.inner.source.path.display().to_string()
    }

    /// The validated model as JSON (`quadbal-model` format, version 1): body and link
    /// inertials, joint origins and axes (body frames aligned at q = 0), feet, limits, the
    /// solved nominal stance. The MJCF writer reads it.
    fn to_json(&self) -> String {
        quadbal::model::json::to_json(&self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model('{}', {:.3} kg, {})",
            self.inner.name,
            self.inner.total_mass(),
            self.inner.source.path.display()
        )
    }
}

/// The names of the robots compiled into this build.
#[pyfunction]
pub fn robots() -> Vec<&'static str> {
    quadbal::builtin::robot_names()
}
