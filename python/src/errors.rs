//! The package's exceptions: one base class, one subclass per kind of failure, each carrying
//! the Rust error's message. Wrong shapes and non-finite numbers in arguments are
//! `ValueError`s naming the argument, as numpy users expect.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::PyErr;

create_exception!(
    quadbal,
    QuadbalError,
    PyException,
    "Base class of every error quadbal raises (besides ValueError for bad arguments)."
);
create_exception!(
    quadbal,
    ModelError,
    QuadbalError,
    "A model file that cannot be read or is invalid (the message names the field)."
);
create_exception!(
    quadbal,
    ControlError,
    QuadbalError,
    "A control tick that produced no torques, or invalid controller settings."
);
create_exception!(
    quadbal,
    ScenarioError,
    QuadbalError,
    "A scenario file that cannot be read or is invalid, or a run that cannot start."
);
create_exception!(
    quadbal,
    SimulationError,
    QuadbalError,
    "A simulation step that failed, or outputs that could not be written."
);

pub fn model(e: impl std::fmt::Display) -> PyErr {
    ModelError::new_err(e.to_string())
}

pub fn control(e: impl std::fmt::Display) -> PyErr {
    ControlError::new_err(e.to_string())
}

pub fn scenario(e: impl std::fmt::Display) -> PyErr {
    ScenarioError::new_err(e.to_string())
}

pub fn simulation(e: impl std::fmt::Display) -> PyErr {
    SimulationError::new_err(e.to_string())
}
