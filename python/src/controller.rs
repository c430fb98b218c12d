//! `quadbal.Settings`, `quadbal.Reference`, `quadbal.Controller` and its `quadbal.Tick`: the
//! balance controller with its state (the QP solvers, built once, warm-started from tick to
//! tick) kept between calls.

use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadbal::controller::{
    BalanceController, Command, FootTarget, FrictionModel, PseudoInverseController, QpController,
    QpStatus, Reference, Robust, Settings, State,
};
use quadbal::{Leg, VectorQ};

use crate::arrays::{array1, array2_t, vector};
use crate::dynamics::AnyDynamics;
use crate::errors;
use crate::model::PyModel;
use crate::stance::{names, stance};

/// The controller's settings. `Settings.for_model(model)` gives the defaults for a real robot
/// (torque limits on, friction margin 0.1, COP margins scaled to the stance);
/// `Settings.paper()` the paper's QP. Fields are plain attributes, checked when a controller
/// is built (the error names the field).
#[pyclass(name = "Settings", module = "quadbal")]
#[derive(Clone)]
pub struct PySettings {
    /// Body PD stiffness per coordinate x, y, z, yaw, pitch, roll (1/s^2).
    #[pyo3(get, set)]
    pub kp_body: [f64; 6],
    /// Body PD damping per coordinate (1/s).
    #[pyo3(get, set)]
    pub kv_body: [f64; 6],
    /// Joint-space stiffness of a swing leg without a foot target (1/s^2).
    #[pyo3(get, set)]
    pub kp_swing: f64,
    /// Joint-space damping of a swing leg (1/s).
    #[pyo3(get, set)]
    pub kv_swing: f64,
    /// Cartesian stiffness of a swing foot with a target (1/s^2).
    #[pyo3(get, set)]
    pub kp_foot: f64,
    /// Cartesian damping of a swing foot (1/s).
    #[pyo3(get, set)]
    pub kv_foot: f64,
    /// Cost weights of the body accelerations.
    #[pyo3(get, set)]
    pub weight_body: [f64; 6],
    /// Cost weights of a swing leg's accelerations.
    #[pyo3(get, set)]
    pub weight_swing: [f64; 3],
    /// Weight of the force regularisation, relative to the largest cost curvature.
    #[pyo3(get, set)]
    pub force_regularization: f64,
    /// The friction coefficient mu the controller assumes.
    #[pyo3(get, set)]
    pub friction_coefficient: f64,
    /// `"pyramid"` (the paper's, |F_x|, |F_y| <= mu F_z / sqrt 2) or `"cone"`.
    #[pyo3(get, set)]
    pub friction_model: String,
    /// Fraction of mu kept in reserve: the QP plans with mu (1 - margin).
    #[pyo3(get, set)]
    pub friction_margin: f64,
    /// Minimum normal force per stance foot (N).
    #[pyo3(get, set)]
    pub min_normal_force: f64,
    /// COP margin inside the support polygon with four feet (m).
    #[pyo3(get, set)]
    pub margin_four_feet: f64,
    /// COP margin with three feet (m).
    #[pyo3(get, set)]
    pub margin_three_feet: f64,
    /// COP margin with two feet (m).
    #[pyo3(get, set)]
    pub margin_two_feet: f64,
    /// The model's joint torque limits as rows of the QP.
    #[pyo3(get, set)]
    pub torque_limits: bool,
    /// A stance leg with |det J_L| below this fraction of its nominal value is singular.
    #[pyo3(get, set)]
    pub singular_leg_ratio: f64,
    /// A singular stance leg raises ControlError instead of a hold tick.
    #[pyo3(get, set)]
    pub strict: bool,
    /// Warm-start the QP from the previous tick's active set.
    #[pyo3(get, set)]
    pub warm_start: bool,
    /// Clarabel's iteration limit.
    #[pyo3(get, set)]
    pub max_iter: u32,
    /// Integral gain on the body pose error per coordinate (1/s^3); 0: the paper's PD law.
    #[pyo3(get, set)]
    pub integral_gain: [f64; 6],
    /// Clamp on the integrated error (m, rad).
    #[pyo3(get, set)]
    pub integral_band: [f64; 6],
    /// Anti-windup clamp on the integral (m/s^2, rad/s^2).
    #[pyo3(get, set)]
    pub integral_limit: [f64; 6],
    /// The integral runs only below this body speed (m/s; 0: always).
    #[pyo3(get, set)]
    pub integral_speed_gate: f64,
    /// Reset the integral on every contact change.
    #[pyo3(get, set)]
    pub integral_reset_on_contact_change: bool,
    /// Cutoff of the base-velocity low-pass filter (Hz; 0: off).
    #[pyo3(get, set)]
    pub velocity_filter: f64,
    /// A stance foot faster than this (m/s) is slipping: its friction bound is scaled (0: off).
    #[pyo3(get, set)]
    pub slip_speed: f64,
    /// The factor on a slipping foot's friction bound.
    #[pyo3(get, set)]
    pub slip_friction_scale: f64,
    /// Everything not mirrored here keeps the value of the settings this came from.
    rest: Settings,
}

impl PySettings {
    pub fn from_settings(s: Settings) -> Self {
        PySettings {
            kp_body: s.kp_body,
            kv_body: s.kv_body,
            kp_swing: s.kp_swing,
            kv_swing: s.kv_swing,
            kp_foot: s.kp_foot,
            kv_foot: s.kv_foot,
            weight_body: s.weight_body,
            weight_swing: s.weight_swing,
            force_regularization: s.force_regularization,
            friction_coefficient: s.friction_coefficient,
            friction_model: match s.friction_model {
                FrictionModel::Pyramid => "pyramid".to_owned(),
                FrictionModel::Cone => "cone".to_owned(),
            },
            friction_margin: s.friction_margin,
            min_normal_force: s.min_normal_force,
            margin_four_feet: s.margin_four_feet,
            margin_three_feet: s.margin_three_feet,
            margin_two_feet: s.margin_two_feet,
            torque_limits: s.torque_limits,
            singular_leg_ratio: s.singular_leg_ratio,
            strict: s.strict,
            warm_start: s.solver.warm_start,
            integral_gain: s.integral_gain,
            integral_band: s.integral_band,
            integral_limit: s.integral_limit,
            integral_speed_gate: s.integral_speed_gate,
            integral_reset_on_contact_change: s.integral_reset_on_contact_change,
            velocity_filter: s.velocity_filter,
            slip_speed: s.slip_speed,
            slip_friction_scale: s.slip_friction_scale,
            max_iter: s.solver.max_iter,
            rest: s,
        }
    }

    /// The Rust settings, validated (ControlError naming the field, ValueError for an
    /// unknown friction model).
    pub fn to_settings(&self) -> PyResult<Settings> {
        let friction_model = match self.friction_model.as_str() {
            "pyramid" => FrictionModel::Pyramid,
            "cone" => FrictionModel::Cone,
            other => {
                return Err(PyValueError::new_err(format!(
                    "friction_model: `{other}` is neither `pyramid` nor `cone`"
                )))
            }
        };
        let mut solver = self.rest.solver;
        solver.warm_start = self.warm_start;
        solver.max_iter = self.max_iter;
        let s = Settings {
            kp_body: self.kp_body,
            kv_body: self.kv_body,
            kp_swing: self.kp_swing,
            kv_swing: self.kv_swing,
            kp_foot: self.kp_foot,
            kv_foot: self.kv_foot,
            weight_body: self.weight_body,
            weight_swing: self.weight_swing,
            force_regularization: self.force_regularization,
            friction_coefficient: self.friction_coefficient,
            friction_model,
            friction_margin: self.friction_margin,
            min_normal_force: self.min_normal_force,
            margin_four_feet: self.margin_four_feet,
            margin_three_feet: self.margin_three_feet,
            margin_two_feet: self.margin_two_feet,
            torque_limits: self.torque_limits,
            singular_leg_ratio: self.singular_leg_ratio,
            strict: self.strict,
            integral_gain: self.integral_gain,
            integral_band: self.integral_band,
            integral_limit: self.integral_limit,
            integral_speed_gate: self.integral_speed_gate,
            integral_reset_on_contact_change: self.integral_reset_on_contact_change,
            velocity_filter: self.velocity_filter,
            slip_speed: self.slip_speed,
            slip_friction_scale: self.slip_friction_scale,
            solver,
            ..self.rest.clone()
        };
        s.validate().map_err(errors::control)?;
        Ok(s)
    }
}

#[pymethods]
impl PySettings {
    /// The defaults for `model` on a real robot: its mu with a 0.1 margin, its torque limits
    /// as QP rows, COP margins scaled to its stance width.
    #[staticmethod]
    fn for_model(model: &PyModel) -> Self {
        PySettings::from_settings(Settings::for_model(&model.inner))
    }

    /// The paper's QP (SPEC section 4, mu 0.25, no torque limits, no friction margin).
    #[staticmethod]
    fn paper() -> Self {
        PySettings::from_settings(Settings::default())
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

    fn __repr__(&self) -> String {
        format!(
            "Settings(friction_coefficient={}, friction_margin={}, friction_model='{}', \
             torque_limits={}, min_normal_force={}, strict={}, ...)",
            self.friction_coefficient,
            self.friction_margin,
            self.friction_model,
            if self.torque_limits { "True" } else { "False" },
            self.min_normal_force,
            if self.strict { "True" } else { "False" },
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
            QpStatus::SolvedRelaxed(r) => {
                d.set_item("normal_force", r.normal_force)?;
                d.set_item("cop", r.cop)?;
                d.set_item("torque", r.torque)?;
                d.set_item("friction", r.friction)?;
            }
            QpStatus::SingularLegHold(h) => {
                d.set_item("leg", h.leg.name())?;
                d.set_item("det", h.det)?;
                d.set_item("ratio", h.ratio)?;
            }
            QpStatus::Fallback(f) => {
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

    /// Clarabel's iterations (0 when the warm start solved the QP).
    #[getter]
    fn iterations(&self) -> u32 {
        self.cmd.iterations
    }

    /// Whether the warm-started active set solved the QP exactly.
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
/// `kind="qp"` (default): the QP of SPEC section 4 (Clarabel, one solver per contact set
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
