//! The Python package `quadbal` (its native part, `quadbal._quadbal`): models and built-in
//! robots, the generated dynamics as numpy arrays, the balance controller with its state kept
//! between ticks, scenarios and their reference, and simulations on the project's plants or
//! on a plant written in Python (MuJoCo: `quadbal.mujoco`).
//!
//! Arrays are float64 numpy arrays in the project's layout: q = [x, y, z, yaw, pitch, roll,
//! q_L] (18), v = dq/dt (18), per-leg rows in the order LF, RF, LH, RH.

#![forbid(unsafe_code)]

use pyo3::prelude::*;

mod arrays;
mod controller;
mod dynamics;
mod errors;
mod model;
mod plant;
mod scenario;
mod stance;

#[pymodule]
fn _quadbal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // What the errors about a model or robot this package has no code for tell the user to do:
    // the package holds the generated code it was built with, so `make codegen` alone does not
    // reach it.
    quadbal::rebuild::set_program(
        "the Python package: `make python` in the repository (or `pip install ./python`), then \
         restart Python",
    );
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("QuadbalError", py.get_type::<errors::QuadbalError>())?;
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add("ControlError", py.get_type::<errors::ControlError>())?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add_function(wrap_pyfunction!(model::robots, m)?)?;
    m.add_function(wrap_pyfunction!(controller::legs, m)?)?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<dynamics::PyDynamics>()?;
    m.add_class::<controller::PySettings>()?;
    m.add_class::<controller::PySettingsGroup>()?;
    m.add_class::<controller::PyReference>()?;
    m.add_class::<controller::PyController>()?;
    m.add_class::<controller::PyTick>()?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<scenario::PyGait>()?;
    m.add_class::<scenario::PySimulation>()?;
    m.add_class::<plant::PyPush>()?;
    Ok(())
}
