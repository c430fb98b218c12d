//! `quadbal.Settings`, `quadbal.Reference`, `quadbal.Controller` and its `quadbal.Tick`: the
//! balance controller with its state (the QP solvers, built once, warm-started from tick to
//! tick) kept between calls.

use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::{PyAttributeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadbal::controller::{
    BalanceController, Command, FootTarget, FrictionModel, OverlayError, PseudoInverseController,
    QpController, Reference, Robust, Settings, SettingsOverlay, State, TickStatus,
};
use quadbal::{Leg, VectorQ};

use crate::arrays::{array1, array2_t, vector};
use crate::dynamics::AnyDynamics;
use crate::errors;
use crate::model::PyModel;
use crate::stance::{names, stance};

/// The controller's settings: the Rust `Settings` (its one definition), its fields as
/// attributes by the same names, the groups (`integral`, `slip`, `solver`, `slack_weights`) as
/// objects of their own (`s.integral.gain = [...]`). `Settings.for_model(model)` gives the
/// defaults for a real robot (torque limits on, friction margin 0.1, COP margins scaled to the
/// stance); `Settings.paper()` the paper's QP. Setting an attribute checks its name and type
/// (AttributeError, TypeError, ValueError); the bounds are checked when a controller is built
/// (ControlError naming the field) or by `validate()`.
#[pyclass(name = "Settings", module = "quadbal")]
#[derive(Clone)]
pub struct PySettings {
    pub inner: Settings,
}

/// A group of the settings (`Settings.integral`, ...): its fields as attributes, read from and
/// written to the settings it belongs to.
#[pyclass(name = "SettingsGroup", module = "quadbal")]
pub struct PySettingsGroup {
    parent: Py<PySettings>,
    path: String,
}

impl PySettings {
    pub fn from_settings(inner: Settings) -> Self {
        PySettings { inner }
    }

    /// The Rust settings, validated (ControlError naming the field).
    pub fn to_settings(&self) -> PyResult<Settings> {
        self.inner.validate().map_err(errors::control)?;
        Ok(self.inner.clone())
    }

    fn get(slf: &Bound<'_, Self>, path: String) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        match slf.borrow().inner.field(&path) {
            Some(toml::Value::Table(_)) => Ok(Py::new(
                py,
                PySettingsGroup {
                    parent: slf.clone().unbind(),
                    path,
                },
            )?
            .into_any()),
            Some(value) => to_python(py, &value),
            None => Err(PyAttributeError::new_err(format!(
                "Settings has no field `{path}` (Settings.fields() lists them)"
            ))),
        }
    }

    fn set(&mut self, path: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let value = to_toml(value).map_err(|m| PyTypeError::new_err(format!("{path}: {m}")))?;
        let overlay = SettingsOverlay::new()
            .set(path, value)
            .map(|o| o.clone())
            .map_err(overlay_error)?;
        self.inner = overlay.apply(&self.inner);
        Ok(())
    }
}

/// An overlay's error as Python's: an unknown name is an AttributeError, an unknown choice a
/// ValueError, a wrong type a TypeError.
pub fn overlay_error(e: OverlayError) -> PyErr {
    if e.message.starts_with("unknown field") {
        PyAttributeError::new_err(e.to_string())
    } else if e.message.starts_with("unknown variant") {
        PyValueError::new_err(e.to_string())
    } else {
        PyTypeError::new_err(e.to_string())
    }
}

/// A settings value in Python: float, int, bool, str, list.
fn to_python(py: Python<'_>, value: &toml::Value) -> PyResult<Py<PyAny>> {
    use pyo3::IntoPyObjectExt;
    match value {
        toml::Value::Float(x) => x.into_py_any(py),
        toml::Value::Integer(i) => i.into_py_any(py),
        toml::Value::Boolean(b) => b.into_py_any(py),
        toml::Value::String(t) => t.into_py_any(py),
        toml::Value::Array(items) => {
            let items = items
                .iter()
                .map(|x| to_python(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            items.into_py_any(py)
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, v) in t {
                d.set_item(k, to_python(py, v)?)?;
            }
            d.into_py_any(py)
        }
        toml::Value::Datetime(_) => Err(PyTypeError::new_err("a date is no setting")),
    }
}

/// A Python value as a settings value: bool, int, float, str, a sequence (list, tuple, numpy
/// array) of them, a dict of them (a group).
pub fn to_toml(obj: &Bound<'_, PyAny>) -> Result<toml::Value, String> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyString};
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(
            obj.extract().map_err(|e: PyErr| e.to_string())?,
        ));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|e| e.to_string());
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(
            obj.extract().map_err(|e: PyErr| e.to_string())?,
        ));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(
            obj.extract().map_err(|e: PyErr| e.to_string())?,
        ));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, v) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| "a group's keys are strings".to_owned())?;
            t.insert(k, to_toml(&v)?);
        }
        return Ok(toml::Value::Table(t));
    }
    // numpy arrays and their scalars (float64 is a float subclass; int64 is not an int).
    if let Ok(list) = obj.call_method0("tolist") {
        if !list.is(obj) {
            return to_toml(&list);
        }
    }
    if let Ok(items) = obj.try_iter() {
        return items
            .map(|x| x.map_err(|e| e.to_string()).and_then(|x| to_toml(&x)))
            .collect::<Result<Vec<_>, _>>()
            .map(toml::Value::Array);
    }
    Err(format!(
        "expected a number, a bool, a string or a sequence, found {}",
        obj.get_type()
    ))
}

#[pymethods]
impl PySettings {
    /// The defaults for `model` on a real robot: its mu with a 0.1 margin, its torque limits
    /// as QP rows, COP margins scaled to its stance width.
    #[staticmethod]
    fn for_model(model: &PyModel) -> Self {
        PySettings::from_settings(Settings::for_model(&model.inner))
    }

    /// The paper's QP (mu 0.25, no torque limits, no friction margin).
    #[staticmethod]
    fn paper() -> Self {
        PySettings::from_settings(Settings::default())
    }

    /// The dotted path of every field (`kp_body`, `integral.gain`, `solver.max_iter`).
    #[staticmethod]
    fn fields() -> Vec<String> {
        Settings::field_paths()
    }

    /// Sets the keys of `table`, a dict as a scenario file's `[controller_settings]` table
    /// (groups as dicts: `{"integral": {"gain": [...]}}`), and returns the settings.
    fn update<'py>(
        mut slf: PyRefMut<'py, Self>,
        table: &Bound<'py, PyDict>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let table = match to_toml(table.as_any()) {
            Ok(toml::Value::Table(t)) => t,
            Ok(_) => unreachable!("a dict converts to a table"),
            Err(m) => return Err(PyTypeError::new_err(m)),
        };
        let overlay = SettingsOverlay::from_table(&table).map_err(overlay_error)?;
        slf.inner = overlay.apply(&slf.inner);
        Ok(slf)
    }

    /// Every field, as nested dicts (the groups as dicts).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let value =
            toml::Value::try_from(&self.inner).map_err(|e| PyValueError::new_err(e.to_string()))?;
        to_python(py, &value)
    }

    /// The friction bound per unit normal force the QP applies to each tangential component:
    /// mu (1 - margin) / sqrt 2 for the pyramid, mu (1 - margin) for the cone.
    fn friction_bound(&self) -> PyResult<f64> {
        Ok(self.to_settings()?.friction_bound())
    }

    /// Raises ControlError naming the first invalid field.
    fn validate(&self) -> PyResult<()> {
        self.to_settings().map(|_| ())
    }

    fn __getattr__(slf: &Bound<'_, Self>, name: String) -> PyResult<Py<PyAny>> {
        PySettings::get(slf, name)
    }

    fn __setattr__(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set(name, value)
    }

    fn __dir__(&self) -> Vec<String> {
        let mut names: Vec<String> = Settings::field_paths()
            .into_iter()
            .map(|p| p.split('.').next().unwrap_or(&p).to_owned())
            .collect();
        names.dedup();
        names.extend(
            [
                "for_model",
                "paper",
                "fields",
                "update",
                "to_dict",
                "friction_bound",
                "validate",
            ]
            .map(String::from),
        );
        names
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Settings(friction_coefficient={}, friction_margin={}, friction_model='{}', \
             torque_limits={}, min_normal_force={}, strict={}, ...)",
            s.friction_coefficient,
            s.friction_margin,
            match s.friction_model {
                FrictionModel::Pyramid => "pyramid",
                FrictionModel::Cone => "cone",
            },
            if s.torque_limits { "True" } else { "False" },
            s.min_normal_force,
            if s.strict { "True" } else { "False" },
        )
    }
}

#[pymethods]
impl PySettingsGroup {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        PySettings::get(self.parent.bind(py), format!("{}.{name}", self.path))
    }

    fn __setattr__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let path = format!("{}.{name}", self.path);
        self.parent.bind(py).borrow_mut().set(&path, value)
    }

    fn __dir__(&self) -> Vec<String> {
        let prefix = format!("{}.", self.path);
        Settings::field_paths()
            .iter()
            .filter_map(|p| p.strip_prefix(&prefix))
            .map(str::to_owned)
            .collect()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let value = self.parent.borrow(py).inner.field(&self.path);
        format!(
            "SettingsGroup({}: {})",
            self.path,
            value.map(|v| v.to_string()).unwrap_or_default()
        )
    }
}

/// What the controller tracks: a desired q and v (18,; the body pose and the swing legs'
/// joints are read), a feed-forward acceleration, and optional Cartesian swing-foot targets
/// (world frame), per leg name: `{"LF": (position, velocity, acceleration)}`.
#[pyclass(name = "Reference", module = "quadbal", frozen)]
#[derive(Clone)]
pub struct PyReference {
    pub inner: Reference,
}

fn vec3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<nalgebra::Vector3<f64>> {
    let a: [f64; 3] = obj
        .extract()
        .map_err(|_| PyValueError::new_err(format!("{name}: expected 3 numbers")))?;
    if let Some((i, x)) = a.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}[{i}] = {x} is not finite"
        )));
    }
    Ok(nalgebra::Vector3::from(a))
}

#[pymethods]
impl PyReference {
    #[new]
    #[pyo3(signature = (q, v = None, feedforward = None, swing_feet = None))]
    fn new(
        q: &Bound<'_, PyAny>,
        v: Option<&Bound<'_, PyAny>>,
        feedforward: Option<&Bound<'_, PyAny>>,
        swing_feet: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut r = Reference::at_rest(vector::<18>("q", q)?);
        if let Some(v) = v {
            r.v = vector::<18>("v", v)?;
        }
        if let Some(a) = feedforward {
            r.feedforward = vector::<18>("feedforward", a)?;
        }
        if let Some(feet) = swing_feet {
            for (key, value) in feet.iter() {
                let name: String = key.extract()?;
                let leg = Leg::ALL
                    .into_iter()
                    .find(|l| l.name() == name)
                    .ok_or_else(|| {
                        PyValueError::new_err(format!(
                            "swing_feet: unknown leg `{name}` (legs: LF, RF, LH, RH)"
                        ))
                    })?;
                let parts: Vec<Bound<'_, PyAny>> = value.extract().map_err(|_| {
                    PyValueError::new_err(format!(
                        "swing_feet[{name}]: expected (position, velocity, acceleration)"
                    ))
                })?;
                if parts.len() != 3 {
                    return Err(PyValueError::new_err(format!(
                        "swing_feet[{name}]: expected (position, velocity, acceleration), got {} items",
                        parts.len()
                    )));
                }
                r.swing_feet[leg.index()] = Some(FootTarget {
                    position: vec3(&format!("swing_feet[{name}].position"), &parts[0])?,
                    velocity: vec3(&format!("swing_feet[{name}].velocity"), &parts[1])?,
                    acceleration: vec3(&format!("swing_feet[{name}].acceleration"), &parts[2])?,
                });
            }
        }
        Ok(PyReference { inner: r })
    }

    /// Hold `q` at rest.
    #[staticmethod]
    fn at_rest(q: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyReference {
            inner: Reference::at_rest(vector::<18>("q", q)?),
        })
    }

    /// Desired q (18,).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.q)
    }

    /// Desired v (18,).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.v)
    }

    /// Feed-forward acceleration (18,).
    #[getter]
    fn feedforward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.feedforward)
    }

    /// The swing-foot targets: leg name -> (position, velocity, acceleration) arrays.
    #[getter]
    fn swing_feet<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for leg in Leg::ALL {
            if let Some(t) = self.inner.swing_feet[leg.index()] {
                d.set_item(
                    leg.name(),
                    (
                        array1(py, &t.position),
                        array1(py, &t.velocity),
                        array1(py, &t.acceleration),
                    ),
                )?;
            }
        }
        Ok(d)
    }
}

/// One control tick's result: the torques, the contact forces, the COP and how the QP went.
/// Arrays are made when read.
#[pyclass(name = "Tick", module = "quadbal", frozen)]
pub struct PyTick {
    pub cmd: Command,
}

#[pymethods]
impl PyTick {
    /// Joint torques (12,), N m: LF, RF, LH, RH; HAA, HFE, KFE.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.cmd.tau)
    }

    /// Contact forces (4, 3), N, world frame, ground on robot: a row per leg (zero when it
    /// swings).
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        array2_t(py, &self.cmd.forces)
    }

    /// The centre of pressure (2,), world x, y; None without normal force.
    #[getter]
    fn cop<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.cmd.cop.map(|c| array1(py, &c))
    }

    /// The stance legs of the tick.
    #[getter]
    fn stance(&self) -> Vec<&'static str> {
        names(self.cmd.contacts)
    }

    /// `solved`, `almost_solved`, `solved_relaxed`, `max_iterations`, `inaccurate`,
    /// `interior_point`, `fallback`, `unconstrained` (the pseudo-inverse baseline) or
    /// `singular_leg_hold`.
    #[getter]
    fn status(&self) -> &'static str {
        quadbal::report::timeseries::status_name(&self.cmd.status)
    }

    /// The status's details: for `solved_relaxed` how much each constraint group was
    /// violated, for `singular_leg_hold` the leg, det J_L and its ratio to nominal, for
    /// `fallback` why (`reason`), the active-set result's KKT residual, Clarabel's status and
    /// whether the answer is exact; else None.
    #[getter]
    fn status_detail<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let d = PyDict::new(py);
        match self.cmd.status {
            TickStatus::SolvedRelaxed(r) => {
                d.set_item("normal_force", r.normal_force)?;
                d.set_item("cop", r.cop)?;
                d.set_item("torque", r.torque)?;
                d.set_item("friction", r.friction)?;
            }
            TickStatus::SingularLegHold(h) => {
                d.set_item("leg", h.leg.name())?;
                d.set_item("det", h.det)?;
                d.set_item("ratio", h.ratio)?;
            }
            TickStatus::Fallback(f) => {
                d.set_item("reason", fallback_reason_name(f.reason))?;
                d.set_item("active_set_kkt", f.active_set_kkt)?;
                d.set_item("clarabel", f.clarabel)?;
                d.set_item("exact", f.exact)?;
            }
            _ => return Ok(None),
        }
        Ok(Some(d))
    }

    /// Full acceleration qdd (18,).
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.cmd.qdd)
    }

    /// The PD law's accelerations of the independent coordinates (the first `n_ind`).
    #[getter]
    fn qdd_ind_desired<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.cmd.qdd_ind_desired_slice())
    }

    /// The admissible accelerations of the independent coordinates.
    #[getter]
    fn qdd_ind<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.cmd.qdd_ind_slice())
    }

    /// The support polygon's vertices (k, 2), world x, y.
    #[getter]
    fn support_polygon<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self.cmd.support.vertices();
        numpy::ndarray::Array2::from_shape_fn((v.len(), 2), |(i, c)| v[i][c]).into_pyarray(py)
    }

    /// Clarabel's iterations (0 when Clarabel did not run: the active-set solver answered).
    #[getter]
    fn iterations(&self) -> u32 {
        self.cmd.iterations
    }

    /// The active-set solver's iterations, rows added plus rows dropped (0 when it did not
    /// run, or when the last tick's active set was already optimal).
    #[getter]
    fn active_set_iterations(&self) -> u32 {
        self.cmd.active_set_iterations
    }

    /// Whether the QP started from the last tick's active set (the active-set solver's warm
    /// start, however many corrections it then took).
    #[getter]
    fn warm_started(&self) -> bool {
        self.cmd.warm_started
    }

    /// Wall time of the QP solve (us).
    #[getter]
    fn solve_time_us(&self) -> f64 {
        self.cmd.solve_time.as_secs_f64() * 1e6
    }

    /// Wall time of the whole tick, in Rust (us).
    #[getter]
    fn tick_time_us(&self) -> f64 {
        self.cmd.tick_time.as_secs_f64() * 1e6
    }

    fn __repr__(&self) -> String {
        format!(
            "Tick(status='{}', stance={:?}, tau=[{}])",
            self.status(),
            self.stance(),
            self.cmd
                .tau
                .iter()
                .map(|t| format!("{t:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

// Either controller inside the wrapper of a real robot's terms (the integral action and the
// velocity filter of its settings), as the simulation runs them.
enum AnyController {
    Qp(Box<Robust<QpController<AnyDynamics>>>),
    PseudoInverse(Box<Robust<PseudoInverseController<AnyDynamics>>>),
}

/// The balance controller of one model, with its state between ticks.
///
/// `kind="qp"` (default): the QP of docs/method.md section 4 (Clarabel, one solver per contact set
/// built here, warm-started from tick to tick); `kind="pseudo-inverse"`: the paper's baseline.
/// `dynamics="generated"` (default, built-in robots) or `"numeric"` (any model). `dt` is the
/// control period (s) that the integral action and the velocity filter of the settings
/// integrate over: call `step` once per `dt`.
#[pyclass(name = "Controller", module = "quadbal", unsendable)]
pub struct PyController {
    inner: AnyController,
    settings: Settings,
    nominal: VectorQ,
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (model, settings = None, kind = "qp", dynamics = "generated", dt = 0.001))]
    fn new(
        model: &PyModel,
        settings: Option<&PySettings>,
        kind: &str,
        dynamics: &str,
        dt: f64,
    ) -> PyResult<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PyValueError::new_err(format!(
                "dt = {dt} must be finite and > 0"
            )));
        }
        let settings = match settings {
            Some(s) => s.to_settings()?,
            None => Settings::for_model(&model.inner),
        };
        let d = AnyDynamics::new(model.inner.clone(), dynamics)?;
        let inner = match kind {
            "qp" => AnyController::Qp(Box::new(Robust::new(
                QpController::new(d, settings.clone()).map_err(errors::control)?,
                &settings,
                dt,
            ))),
            "pseudo-inverse" => AnyController::PseudoInverse(Box::new(Robust::new(
                PseudoInverseController::new(d, settings.clone()).map_err(errors::control)?,
                &settings,
                dt,
            ))),
            other => {
                return Err(PyValueError::new_err(format!(
                    "kind: `{other}` is neither `qp` nor `pseudo-inverse`"
                )))
            }
        };
        Ok(PyController {
            inner,
            settings,
            nominal: model.inner.nominal_configuration(),
        })
    }

    /// One control tick at the measured state (q, v; 18 each) with the feet of `stance` on
    /// the ground ("LF,RF,LH,RH", a list of leg names, or None for flight), tracking
    /// `reference` (default: the nominal stance at rest). Raises ControlError when there are
    /// no torques (a non-finite state is a ValueError before that).
    #[pyo3(signature = (q, v, stance_legs = None, reference = None))]
    fn step(
        &mut self,
        q: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        stance_legs: Option<&Bound<'_, PyAny>>,
        reference: Option<&PyReference>,
    ) -> PyResult<PyTick> {
        let state = State {
            q: vector::<18>("q", q)?,
            v: vector::<18>("v", v)?,
        };
        let contacts = match stance_legs {
            Some(s) => stance(s)?,
            None => quadbal::ContactSet::ALL,
        };
        let at_rest;
        let reference = match reference {
            Some(r) => &r.inner,
            None => {
                at_rest = Reference::at_rest(self.nominal);
                &at_rest
            }
        };
        let cmd = match &mut self.inner {
            AnyController::Qp(c) => c.step(&state, reference, contacts),
            AnyController::PseudoInverse(c) => c.step(&state, reference, contacts),
        }
        .map_err(errors::control)?;
        Ok(PyTick { cmd })
    }

    /// The settings it runs with (a copy).
    #[getter]
    fn settings(&self) -> PySettings {
        PySettings::from_settings(self.settings.clone())
    }

    /// `qp` or `pseudo-inverse`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            AnyController::Qp(_) => "qp",
            AnyController::PseudoInverse(_) => "pseudo-inverse",
        }
    }
}

/// The legs, in the order of every per-leg array: LF, RF, LH, RH.
#[pyfunction]
pub fn legs() -> Vec<&'static str> {
    Leg::ALL.iter().map(|l| l.name()).collect()
}

/// The name of a fallback's reason, as `summary.json` writes it.
fn fallback_reason_name(r: quadbal::controller::FallbackReason) -> &'static str {
    use quadbal::controller::FallbackReason;
    match r {
        FallbackReason::MaxIterations => "max_iterations",
        FallbackReason::KktCheck => "kkt_check",
        FallbackReason::NotPositiveDefinite => "not_positive_definite",
        FallbackReason::NonFiniteInput => "non_finite_input",
        FallbackReason::NumericalError => "numerical_error",
    }
}
