//! The stepped simulation is the run: stepping a `Simulation` tick by tick gives exactly the
//! samples and facts of `scenario::run` (timing aside), on both plants, walking (the compliant
//! plant's late touch-downs) and stopping on a failure (then with the state it stopped at,
//! `Simulation::stop_sample`, as the run's last sample); and a plant of the test's own, driven
//! through `with_plant`, reproduces the built-in run.

use quadbal::dynamics::VectorQ;
use quadbal::report::{RunInfo, Sample};
use quadbal::scenario::simulation::ground;
use quadbal::scenario::{run, ControllerKind, PlantKind, Scenario, Simulation, Stop};
use quadbal::sim::{CompliantPlant, JointTorques, Plant, Push, RigidPlant, SimError, StepReport};
use quadbal::{ContactSet, Dynamics, N_LEGS};

fn scenario(name: &str, plant: PlantKind, controller: ControllerKind) -> Scenario {
    let mut s = Scenario::resolve(name).unwrap();
    s.plant = plant;
    s.controller = controller;
    s
}

/// The cases: standing and walking on both plants with the QP controller, and the
/// pseudo-inverse on the compliant plant with strict errors, which stops early on a singular
/// stance leg.
fn cases() -> Vec<Scenario> {
    let mut v = Vec::new();
    for name in ["standing-push", "walking-push"] {
        for plant in [PlantKind::Rigid, PlantKind::Compliant] {
            v.push(scenario(name, plant, ControllerKind::Qp));
        }
    }
    let mut strict = scenario(
        "walking-push",
        PlantKind::Compliant,
        ControllerKind::PseudoInverse,
    );
    strict.controller_settings.set("strict", true).unwrap();
    v.push(strict);
    v
}

/// A sample with its wall-time fields zeroed, in a form compared bit for bit: `Debug` prints
/// every `f64` in its shortest round-trip form, so equal texts are equal bits (NaN aside,
/// which prints as NaN whatever its payload).
fn exact(s: &Sample) -> String {
    let mut s = *s;
    s.solve_us = 0.0;
    s.tick_us = 0.0;
    format!("{s:?}")
}

fn untimed(info: &RunInfo) -> RunInfo {
    RunInfo {
        wall_time: 0.0,
        ..info.clone()
    }
}

fn assert_same(tag: &str, expected: &[Sample], got: &[Sample]) {
    assert_eq!(expected.len(), got.len(), "{tag}: number of samples");
    for (k, (a, b)) in expected.iter().zip(got).enumerate() {
        assert_eq!(exact(a), exact(b), "{tag}: tick {k}");
    }
}

#[test]
fn stepping_tick_by_tick_gives_the_samples_of_run() {
    for s in cases() {
        let tag = format!("{} on {:?} with {:?}", s.name, s.plant, s.controller);
        let whole = run(&s).unwrap();

        let mut sim = Simulation::new(&s).unwrap();
        assert_eq!(sim.ticks(), s.ticks(), "{tag}");
        assert_eq!(sim.tick(), 0, "{tag}");
        let mut samples = Vec::new();
        let stop = loop {
            let (k, t) = (sim.tick(), sim.time());
            match sim.step() {
                Ok(sample) => {
                    assert_eq!(sample.t.to_bits(), t.to_bits(), "{tag}: tick {k}");
                    assert_eq!(sim.tick(), k + 1, "{tag}");
                    samples.push(sample);
                }
                Err(stop) => break stop,
            }
        };
        let ticks = samples.len();
        if let Some(last) = sim.stop_sample() {
            assert!(last.is_stop(), "{tag}");
            assert_eq!(last.t, sim.time(), "{tag}: the state at the failing tick");
            assert_eq!(last.q, sim.state().q, "{tag}");
            samples.push(*last);
        }
        assert_same(&tag, &whole.samples, &samples);
        assert_eq!(untimed(sim.info()), untimed(&whole.info), "{tag}");
        assert!(sim.info().wall_time > 0.0, "{tag}");
        assert_eq!(sim.stopped(), Some(&stop), "{tag}");
        match &whole.info.failure {
            None => {
                assert_eq!(stop, Stop::Finished, "{tag}");
                assert_eq!(samples.len(), s.ticks(), "{tag}");
            }
            Some(failure) => {
                assert!(stop.is_failure(), "{tag}");
                assert_eq!(&stop.to_string(), failure, "{tag}");
                let Stop::Controller { t, .. } = stop else {
                    panic!("{tag}: expected the controller to stop the run, got {stop:?}");
                };
                assert_eq!(t, sim.time(), "{tag}: stopped at the failing tick");
                assert!(ticks < s.ticks(), "{tag}");
                assert_eq!(
                    samples.len(),
                    ticks + 1,
                    "{tag}: the ticks and the stop's state"
                );
            }
        }
        // Stopped stays stopped, with the same reason, the plant untouched.
        let state = sim.state();
        assert_eq!(sim.step(), Err(stop.clone()), "{tag}");
        assert_eq!(sim.advance().err(), Some(stop), "{tag}");
        assert_eq!(sim.state(), state, "{tag}");
    }
}

#[test]
fn advance_then_from_tick_is_step() {
    let mut s = scenario("walking-push", PlantKind::Compliant, ControllerKind::Qp);
    s.duration = 0.3;
    let whole = run(&s).unwrap();
    let mut sim = Simulation::new(&s).unwrap();
    let d = quadbal::builtin::dynamics();
    let mut samples = Vec::new();
    while let Ok(tick) = sim.advance() {
        samples.push(Sample::from_tick(&tick, &d));
    }
    assert_eq!(sim.stopped(), Some(&Stop::Finished));
    assert_same("advance", &whole.samples, &samples);
}

/// The test's own plant: a plant built by the test, behind a wrapper that checks what the
/// simulation does with it (the stance it is told, the steps it takes).
struct Watched<P> {
    inner: P,
    stance_changes: usize,
    steps: usize,
}

impl<P: Plant> Plant for Watched<P> {
    fn name(&self) -> &'static str {
        "watched"
    }
    fn q(&self) -> &VectorQ {
        self.inner.q()
    }
    fn v(&self) -> &VectorQ {
        self.inner.v()
    }
    fn time(&self) -> f64 {
        self.inner.time()
    }
    fn contacts(&self) -> ContactSet {
        self.inner.contacts()
    }
    fn anchors(&self) -> [Option<nalgebra::Vector3<f64>>; N_LEGS] {
        self.inner.anchors()
    }
    fn set_stance(&mut self, set: ContactSet) -> Result<(), SimError> {
        self.stance_changes += 1;
        self.inner.set_stance(set)
    }
    fn step(&mut self, tau: &JointTorques, push: &Push, dt: f64) -> Result<StepReport, SimError> {
        self.steps += 1;
        self.inner.step(tau, push, dt)
    }
}

/// The scenario's plant, built by the test where the simulation starts.
fn own_plant(s: &Scenario, sim: &Simulation) -> Box<dyn Plant> {
    let d = quadbal::builtin::dynamics();
    let start = sim.state();
    match s.plant {
        PlantKind::Rigid => Box::new(
            RigidPlant::new(d, start.q, start.v, sim.stance())
                .unwrap()
                .with_substep(s.physics.rigid_substep)
                .unwrap()
                .with_ground(sim.ground_height())
                .unwrap(),
        ),
        PlantKind::Compliant => {
            let ground = ground(s, d.model());
            Box::new(
                CompliantPlant::new(d, start.q, start.v, ground)
                    .unwrap()
                    .with_substep(s.physics.compliant_substep)
                    .unwrap(),
            )
        }
    }
}

#[test]
fn a_plant_of_ones_own_reproduces_the_built_in_run() {
    for s in cases() {
        let tag = format!("{} on {:?} with {:?}", s.name, s.plant, s.controller);
        let whole = run(&s).unwrap();
        let sim = Simulation::new(&s).unwrap();
        let plant = Watched {
            inner: own_plant(&s, &sim),
            stance_changes: 0,
            steps: 0,
        };
        let mut sim = sim.with_plant(plant);
        let mut samples = Vec::new();
        let mut changes = 0;
        loop {
            // What the controller will be told, given the feet on the ground.
            let inputs = sim.tick_inputs(sim.feet_down());
            let before = sim.stance();
            match sim.step() {
                Ok(sample) => {
                    assert_eq!(sample.contacts, inputs.contacts, "{tag}");
                    assert_eq!(sample.q_des, inputs.reference.q, "{tag}");
                    assert_eq!(sim.stance(), sample.contacts, "{tag}");
                    changes += usize::from(before != sample.contacts);
                    samples.push(sample);
                }
                Err(_) => {
                    // A failing tick may have changed the stance before the controller failed.
                    changes += usize::from(before != sim.stance());
                    break;
                }
            }
        }
        let ticks = samples.len();
        samples.extend(sim.stop_sample().copied());
        assert_same(&tag, &whole.samples, &samples);
        // The same facts, but for the plant's name: the record names the plant that ran.
        assert_eq!(sim.info().plant, "watched", "{tag}");
        let mut info = untimed(sim.info());
        info.plant = whole.info.plant;
        assert_eq!(info, untimed(&whole.info), "{tag}");
        let plant = sim.into_plant();
        assert_eq!(plant.steps, ticks, "{tag}");
        assert_eq!(plant.stance_changes, changes, "{tag}");
        if s.name == "walking-push" && whole.info.failure.is_none() {
            // LF lifts off and touches down (on the compliant plant perhaps late).
            assert!(changes >= 2, "{tag}: {changes} stance changes");
        }
    }
}

#[test]
fn the_end_is_a_stop() {
    let mut s = scenario("standing-push", PlantKind::Rigid, ControllerKind::Qp);
    s.duration = 0.02;
    let mut sim = Simulation::new(&s).unwrap();
    assert_eq!(sim.ticks(), 20);
    let mut samples = Vec::new();
    assert_eq!(sim.run_to_end(&mut samples), Ok(Stop::Finished));
    assert_eq!(samples.len(), 20);
    assert_eq!(sim.tick(), 20);
    assert_eq!(sim.time(), 20.0 * sim.control_period());
    assert!(!Stop::Finished.is_failure());
    assert_eq!(sim.step(), Err(Stop::Finished));
    assert_eq!(sim.info().failure, None);
}
