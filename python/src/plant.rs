//! A plant written in Python (MuJoCo, a robot's own simulator) driving the Rust simulation:
//! the object answers `state()`, `set_stance(legs)` and `step(tau, push, dt)`, and this
//! adapter makes it a [`Plant`], so the run gets the same reference, contact schedule, records
//! and outputs as `quadbal simulate`.
//!
//! A Python exception in the plant ends the run (the simulation records it as the plant's
//! failure) and is raised again to the caller once the run's outputs are written. A step that
//! returns `{"error": message}` instead fails as a built-in plant's step does: the run ends,
//! the message is its recorded failure, nothing is raised (MuJoCo's plant does this when MuJoCo
//! finds its state unstable and resets it).

use std::cell::RefCell;
use std::rc::Rc;

use nalgebra::Vector3;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quadbal::sim::{FootReport, JointTorques, Plant, Push, SimError, StepReport};
use quadbal::{ContactSet, VectorQ, N_LEGS};

use crate::arrays::{any_vector, array1, vector};
use crate::stance::names;

/// The push of a scenario, as the plant sees it: a world-frame force (N) at a point of the body
/// frame (m), acting over [start, start + duration).
#[pyclass(name = "Push", module = "quadbal", frozen)]
#[derive(Clone, Copy)]
pub struct PyPush {
    pub inner: Push,
}

#[pymethods]
impl PyPush {
    /// World-frame force (3,), N.
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.force)
    }

    /// Application point (3,) in the body frame, m.
    #[getter]
    fn point<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.point)
    }

    /// Start of the window (s).
    #[getter]
    fn start(&self) -> f64 {
        self.inner.start
    }

    /// Length of the window (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    /// End of the window (s).
    #[getter]
    fn end(&self) -> f64 {
        self.inner.end()
    }

    /// The force acting at time t (3,): `force` inside the window, zero outside.
    fn force_at<'py>(&self, py: Python<'py>, t: f64) -> Bound<'py, PyArray1<f64>> {
        let p = &self.inner;
        let on = t >= p.start && t < p.end();
        array1(py, &if on { p.force } else { Vector3::zeros() })
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "Push(force=[{}, {}, {}] N, point=[{}, {}, {}] m, start={} s, duration={} s)",
            p.force.x, p.force.y, p.force.z, p.point.x, p.point.y, p.point.z, p.start, p.duration
        )
    }
}

/// What one `step` answer holds: q, v, the time, the feet's reports, their anchors.
type StepAnswer = (
    VectorQ,
    VectorQ,
    f64,
    StepReport,
    [Option<Vector3<f64>>; N_LEGS],
);

/// The plant object and what its last answer said.
pub struct PyPlant {
    obj: Py<PyAny>,
    name: &'static str,
    mu: Option<f64>,
    q: VectorQ,
    v: VectorQ,
    time: f64,
    contacts: ContactSet,
    anchors: [Option<Vector3<f64>>; N_LEGS],
    /// The Python exception that ended the run, for the caller.
    pub error: Rc<RefCell<Option<PyErr>>>,
}

impl PyPlant {
    /// Reads the plant's name, friction and initial state.
    pub fn new(py: Python<'_>, obj: Py<PyAny>) -> PyResult<Self> {
        let o = obj.bind(py);
        let name: String = o.getattr("name")?.extract()?;
        // The run's records keep the name for their lifetime (a `&'static str`, as the
        // built-in plants' are); one short string per plant object.
        let name: &'static str = Box::leak(name.into_boxed_str());
        let mu = match o.getattr("friction_coefficient") {
            Ok(m) => Some(m.extract::<f64>()?),
            Err(_) => None,
        };
        let (q, v, time): (Bound<'_, PyAny>, Bound<'_, PyAny>, f64) =
            o.call_method0("state")?.extract()?;
        Ok(PyPlant {
            q: vector::<18>("plant.state() q", &q)?,
            v: vector::<18>("plant.state() v", &v)?,
            time,
            name,
            mu,
            obj,
            contacts: ContactSet::NONE,
            anchors: [None; N_LEGS],
            error: Rc::new(RefCell::new(None)),
        })
    }

    fn fail(&self, py: Python<'_>, e: PyErr) -> SimError {
        let message = e.value(py).to_string();
        let kind = e
            .get_type(py)
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default();
        *self.error.borrow_mut() = Some(e);
        SimError::External {
            plant: self.name,
            time: self.time,
            message: format!("{kind}: {message}"),
        }
    }

    /// The `error` of a step's answer, if it has one that is not None: the plant could not
    /// step (its state is as before the call).
    fn step_error(&self, out: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
        let d = out.cast::<PyDict>()?;
        match d.get_item("error")? {
            Some(e) if !e.is_none() => Ok(Some(e.str()?.to_string())),
            _ => Ok(None),
        }
    }

    fn read_step(&self, out: &Bound<'_, PyAny>) -> PyResult<StepAnswer> {
        let d = out.cast::<PyDict>()?;
        let get = |k: &str| {
            d.get_item(k)?.ok_or_else(|| {
                pyo3::exceptions::PyKeyError::new_err(format!("plant.step() result lacks `{k}`"))
            })
        };
        let q: PyReadonlyArray1<'_, f64> = get("q")?.extract()?;
        let v: PyReadonlyArray1<'_, f64> = get("v")?.extract()?;
        let time: f64 = get("time")?.extract()?;
        let substeps: u32 = get("substeps")?.extract()?;
        let feet = get("feet")?;
        let feet = feet.cast::<PyList>()?;
        if feet.len() != N_LEGS {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "plant.step() `feet`: expected 4 reports (LF, RF, LH, RH), got {}",
                feet.len()
            )));
        }
        let mut report = StepReport {
            time,
            substeps,
            ..StepReport::default()
        };
        let mut anchors = [None; N_LEGS];
        for (i, f) in feet.iter().enumerate() {
            let f = f.cast::<PyDict>()?;
            let item = |k: &str| {
                f.get_item(k)?.ok_or_else(|| {
                    pyo3::exceptions::PyKeyError::new_err(format!(
                        "plant.step() feet[{i}] lacks `{k}`"
                    ))
                })
            };
            let force: [f64; 3] = item("force")?.extract()?;
            let mut r = FootReport::with_force(item("contact")?.extract()?, Vector3::from(force));
            r.slipping = item("slipping")?.extract()?;
            r.lift_off = item("lift_off")?.extract()?;
            r.slip = item("slip")?.extract()?;
            report.feet[i] = r;
            let anchor = item("anchor")?;
            if !anchor.is_none() {
                let a: [f64; 3] = anchor.extract()?;
                anchors[i] = Some(Vector3::from(a));
            }
        }
        Ok((
            any_vector::<18>("plant.step() q", &q)?,
            any_vector::<18>("plant.step() v", &v)?,
            time,
            report,
            anchors,
        ))
    }
}

impl Plant for PyPlant {
    fn name(&self) -> &'static str {
        self.name
    }

    fn friction_coefficient(&self) -> Option<f64> {
        self.mu
    }

    fn q(&self) -> &VectorQ {
        &self.q
    }

    fn v(&self) -> &VectorQ {
        &self.v
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn contacts(&self) -> ContactSet {
        self.contacts
    }

    fn anchors(&self) -> [Option<Vector3<f64>>; N_LEGS] {
        self.anchors
    }

    fn set_stance(&mut self, set: ContactSet) -> Result<(), SimError> {
        Python::attach(|py| {
            self.obj
                .bind(py)
                .call_method1("set_stance", (names(set),))
                .map(|_| ())
                .map_err(|e| self.fail(py, e))
        })
    }

    fn step(&mut self, tau: &JointTorques, push: &Push, dt: f64) -> Result<StepReport, SimError> {
        Python::attach(|py| {
            let tau = array1(py, tau);
            let push = PyPush { inner: *push };
            let out = self
                .obj
                .bind(py)
                .call_method1("step", (tau, push, dt))
                .map_err(|e| self.fail(py, e))?;
            if let Some(message) = self.step_error(&out).map_err(|e| self.fail(py, e))? {
                return Err(SimError::External {
                    plant: self.name,
                    time: self.time,
                    message,
                });
            }
            let (q, v, time, report, anchors) =
                self.read_step(&out).map_err(|e| self.fail(py, e))?;
            // A plant that returns a non-finite state has diverged: the same check, and the
            // same error, as the built-in plants'.
            if let Some((i, x)) = q
                .iter()
                .chain(v.iter())
                .enumerate()
                .find(|(_, x)| !x.is_finite())
            {
                let (which, coordinate) = if i < 18 { ("q", i) } else { ("v", i - 18) };
                return Err(SimError::NonFiniteState {
                    which,
                    coordinate,
                    value: *x,
                    time,
                });
            }
            self.q = q;
            self.v = v;
            self.time = time;
            self.contacts = report.contacts();
            self.anchors = anchors;
            Ok(report)
        })
    }
}
