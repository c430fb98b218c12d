//! `quadbal.Scenario` (a scenario file: robot, push, gait, criteria), `quadbal.Gait` (its
//! reference and contact schedule at any time) and `quadbal.Simulation` (the scenario run to
//! its end on the project's plants or on a plant written in Python, writing the same outputs
//! as `quadbal simulate`).

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadbal::dynamics::FootPositions;
use quadbal::report::Summary;
use quadbal::scenario::{self, ControllerKind, Gait, PlantKind, Scenario, Simulation};
use quadbal::Dynamics;

use quadbal_cli::simulate::Outputs;

use crate::arrays::array1;
use crate::controller::{PyReference, PySettings};
use crate::errors;
use crate::model::PyModel;
use crate::plant::{PyPlant, PyPush};
use crate::stance::names;

/// A pair of new numpy vectors.
type VectorPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// A scenario: a shipped one by name (`standing-push`, `oblique-push`, `walking-push`) or a
/// scenario file's path.
#[pyclass(name = "Scenario", module = "quadbal")]
#[derive(Clone)]
pub struct PyScenario {
    pub inner: Scenario,
}

#[pymethods]
impl PyScenario {
    /// A shipped scenario by name, or a scenario file. Errors name the file and the field.
    #[staticmethod]
    fn load(name_or_path: &str) -> PyResult<Self> {
        Scenario::resolve(name_or_path)
            .map(|inner| PyScenario { inner })
            .map_err(errors::scenario)
    }

    /// The same scenario on another built-in robot: a push given as a fraction of the weight
    /// and the crawl's lengths scale to it.
    fn with_robot(&self, robot: &str) -> PyResult<Self> {
        self.inner
            .clone()
            .with_robot(robot)
            .map(|inner| PyScenario { inner })
            .map_err(errors::scenario)
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Its description.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// The built-in robot it runs.
    #[getter]
    fn robot(&self) -> &str {
        &self.inner.robot
    }

    /// The robot's model.
    #[getter]
    fn model(&self) -> PyResult<PyModel> {
        quadbal::builtin::robot_model(&self.inner.robot)
            .map(|inner| PyModel { inner })
            .map_err(errors::model)
    }

    /// Simulated duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    /// Control period (s), 1 / control_rate.
    #[getter]
    fn control_period(&self) -> f64 {
        self.inner.control_period()
    }

    /// Number of control ticks.
    #[getter]
    fn ticks(&self) -> usize {
        self.inner.ticks()
    }

    /// `rigid` or `compliant`: the project's plant the scenario runs on, and for a plant of
    /// your own, how touch-downs are found (`compliant`: when the plant feels the ground).
    #[getter]
    fn get_plant(&self) -> &'static str {
        self.inner.plant.name()
    }

    #[setter]
    fn set_plant(&mut self, plant: &str) -> PyResult<()> {
        self.inner.plant = plant
            .parse::<PlantKind>()
            .map_err(|e| PyValueError::new_err(format!("plant: {e}")))?;
        Ok(())
    }

    /// `qp` or `pseudo-inverse`.
    #[getter]
    fn get_controller(&self) -> &'static str {
        self.inner.controller.name()
    }

    #[setter]
    fn set_controller(&mut self, controller: &str) -> PyResult<()> {
        self.inner.controller = controller
            .parse::<ControllerKind>()
            .map_err(|e| PyValueError::new_err(format!("controller: {e}")))?;
        Ok(())
    }

    /// Sets keys of the scenario's `[controller_settings]`: `table`, a dict as that table
    /// (groups as dicts: `{"integral": {"gain": [0.0] * 6}}`), and keyword arguments, one per
    /// top-level key (`friction_margin=0.0`, `torque_limits=False`; None keeps a key as it
    /// is). Names and types are checked here; the bounds when the simulation is built.
    #[pyo3(signature = (table = None, **keys))]
    fn override_settings(
        &mut self,
        table: Option<&Bound<'_, PyDict>>,
        keys: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let mut overlay = self.inner.controller_settings.clone();
        for dict in [table, keys].into_iter().flatten() {
            for (k, v) in dict.iter() {
                if v.is_none() {
                    continue;
                }
                let k: String = k.extract()?;
                let v = crate::controller::to_toml(&v)
                    .map_err(|m| PyTypeError::new_err(format!("{k}: {m}")))?;
                overlay
                    .set(&k, v)
                    .map_err(crate::controller::overlay_error)?;
            }
        }
        self.inner.controller_settings = overlay;
        Ok(())
    }

    /// The controller's settings for this scenario: the robot's defaults with the scenario's
    /// `[controller_settings]`.
    fn settings(&self) -> PyResult<PySettings> {
        let model = quadbal::builtin::robot_model(&self.inner.robot).map_err(errors::model)?;
        Ok(PySettings::from_settings(scenario::simulation::settings(
            &self.inner,
            &model,
        )))
    }

    /// The plant's ground friction coefficient: `[ground] friction_coefficient` times
    /// `[perturbation] ground_friction_scale`.
    #[getter]
    fn ground_friction(&self) -> PyResult<f64> {
        let model = quadbal::builtin::robot_model(&self.inner.robot).map_err(errors::model)?;
        let mu = scenario::simulation::ground(&self.inner, &model).friction_coefficient;
        Ok(mu * self.inner.perturbation.ground_friction_scale)
    }

    /// The robot the plant simulates: the model with the scenario's `[perturbation]` (mass
    /// scales, payload, COM offset) applied; the model itself when it has none. The controller
    /// keeps the unperturbed model.
    #[getter]
    fn plant_model(&self) -> PyResult<PyModel> {
        let model = quadbal::builtin::robot_model(&self.inner.robot).map_err(errors::model)?;
        Ok(PyModel {
            inner: self.inner.perturbation.apply(&model),
        })
    }

    /// The push on this robot (force in N), or None.
    #[getter]
    fn push(&self) -> PyResult<Option<PyPush>> {
        let model = quadbal::builtin::robot_model(&self.inner.robot).map_err(errors::model)?;
        Ok(self.inner.push.map(|_| PyPush {
            inner: self.inner.push_on(&model),
        }))
    }

    /// The file it was read from (or named after).
    #[getter]
    fn source(&self) -> String {
        self.inner.source.display().to_string()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario('{}', robot='{}', plant='{}', controller='{}', {} s)",
            self.inner.name,
            self.inner.robot,
            self.inner.plant.name(),
            self.inner.controller.name(),
            self.inner.duration
        )
    }
}

/// The scenario's plan: at any time, the feet that should be on the ground and the
/// controller's reference (the body pose, its rates, the swing foot's target).
#[pyclass(name = "Gait", module = "quadbal", frozen)]
pub struct PyGait {
    gait: Gait,
}

#[pymethods]
impl PyGait {
    /// The plan of `scenario` from its initial state (as `Simulation` starts it).
    #[new]
    fn new(scenario: &PyScenario) -> PyResult<Self> {
        let s = &scenario.inner;
        let d = quadbal::builtin::robot(&s.robot).map_err(errors::model)?;
        let model = d.model();
        let q0 = scenario::simulation::initial_configuration(s, model);
        let mut feet0 = FootPositions::zeros();
        d.foot_positions(&q0, &mut feet0);
        let gait = Gait::new(&s.gait.on(model), &q0, &feet0, model.body.inertial.com.xy())
            .map_err(errors::scenario)?;
        Ok(PyGait { gait })
    }

    /// (stance legs, Reference, swing leg or None) at time t (s).
    fn sample(&self, t: f64) -> PyResult<(Vec<&'static str>, PyReference, Option<&'static str>)> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!("t = {t} is not finite")));
        }
        let s = self.gait.sample(t);
        Ok((
            names(s.contacts),
            PyReference { inner: s.reference },
            s.swing.map(|(leg, _)| leg.name()),
        ))
    }

    /// The times at which the planned contact set changes (s).
    fn contact_changes(&self) -> Vec<f64> {
        self.gait.contact_changes().collect()
    }

    /// Whether a leg ever swings.
    #[getter]
    fn has_swing(&self) -> bool {
        self.gait.has_swing()
    }
}

/// A scenario as a simulation: built like `quadbal simulate` builds it (controller, plant,
/// gait, push), run to its end with `run()`, on the scenario's plant or on `plant`, any Python
/// object with `name`, `state()`, `set_stance(legs)` and `step(tau, push, dt)` (see the
/// package's `Plant` protocol and `quadbal.mujoco`).
#[pyclass(name = "Simulation", module = "quadbal", unsendable)]
pub struct PySimulation {
    sim: Option<Simulation>,
}

impl PySimulation {
    fn sim(&self) -> PyResult<&Simulation> {
        self.sim
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("this simulation has been run already"))
    }
}

#[pymethods]
impl PySimulation {
    #[new]
    fn new(scenario: &PyScenario) -> PyResult<Self> {
        Ok(PySimulation {
            sim: Some(Simulation::new(&scenario.inner).map_err(errors::scenario)?),
        })
    }

    /// The initial state (q, v) a plant of your own starts from: the nominal stance at rest
    /// (on a compliant scenario lowered by the ground's static sink).
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<VectorPair<'py>> {
        let s = self.sim()?.state();
        Ok((array1(py, &s.q), array1(py, &s.v)))
    }

    /// The feet on the ground at the start.
    fn initial_stance(&self) -> PyResult<Vec<&'static str>> {
        Ok(names(self.sim()?.stance()))
    }

    /// The ground plane's height (m).
    #[getter]
    fn ground_height(&self) -> PyResult<f64> {
        Ok(self.sim()?.ground_height())
    }

    /// Control period (s).
    #[getter]
    fn control_period(&self) -> PyResult<f64> {
        Ok(self.sim()?.control_period())
    }

    /// Runs to the end (or the first failure, recorded in the summary) and returns the summary
    /// as a dict, the fields of `summary.json`. With `out`, writes `timeseries.csv`,
    /// `summary.json`, (if `replay`) the 3-D `replay.html` and (if `plots`) the figures there,
    /// as `quadbal simulate` does. With
    /// `plant`, the run is on that Python plant instead of the scenario's; an exception it
    /// raises is raised again here, after the outputs are written.
    #[pyo3(signature = (out = None, plots = true, plant = None, replay = true))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        out: Option<PathBuf>,
        plots: bool,
        plant: Option<Py<PyAny>>,
        replay: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let outputs = Outputs { plots, replay };
        let sim = self
            .sim
            .take()
            .ok_or_else(|| PyRuntimeError::new_err("this simulation has been run already"))?;
        if let Some(dir) = &out {
            quadbal_cli::simulate::prepare_out(dir).map_err(errors::simulation)?;
        }
        let (summary, error) = match plant {
            None => (finish(sim, out.as_deref(), outputs)?, None),
            Some(obj) => {
                let plant = PyPlant::new(py, obj)?;
                let error = plant.error.clone();
                let summary = finish(sim.with_plant(plant), out.as_deref(), outputs)?;
                let raised = error.borrow_mut().take();
                (summary, raised)
            }
        };
        if let Some(e) = error {
            return Err(e);
        }
        py.import("json")?
            .call_method1("loads", (summary.to_json(),))
    }
}

/// Runs `sim` to its end and writes the outputs into `out` if given.
fn finish<P: quadbal::sim::Plant>(
    mut sim: Simulation<P>,
    out: Option<&std::path::Path>,
    outputs: Outputs,
) -> PyResult<Summary> {
    match out {
        Some(dir) => quadbal_cli::simulate::write_run(sim, dir, outputs)
            .map(|(summary, _)| summary)
            .map_err(errors::simulation),
        None => {
            // Every tick, and the state a run that stopped early stopped at.
            let mut samples = Vec::with_capacity(sim.ticks() + 1);
            match sim.run_to_end(&mut samples) {
                Ok(_) => {}
                Err(never) => match never {},
            }
            let info = sim.into_info();
            Ok(Summary::new(&info, &samples))
        }
    }
}
