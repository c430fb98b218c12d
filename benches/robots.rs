//! Per robot: the terms one control tick needs with four feet in stance, for every model in
//! `models/`: the fused generated `tick_terms(ContactSet::ALL, ..)` the tick calls (`fused`),
//! and the two calls it replaced (`all_terms` then `contact_terms(ContactSet::ALL, ..)`), the
//! generated code against the numeric RNEA/CRBA; the whole control tick on random states and on the robot's
//! standing-push trajectory; and the compliant plant's scenario runs (the real-time factor). `scripts/bench_robots.py` puts the medians beside Pinocchio's
//! (`scripts/bench_pinocchio.sh`) on the same robots; `make bench-robots` runs all three.
//!
//! Each iteration takes the next of a fixed set of seeded states near the nominal stance, so
//! that the times are not those of one input that the branch predictor has learnt.

use std::path::PathBuf;
use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use quadbal::controller::{BalanceController, QpController, Reference, Settings, State};
use quadbal::dynamics::{independent_velocity, AllTerms, Dynamics, VectorQ};
use quadbal::scenario::{run, PlantKind, Scenario};
use quadbal::{ContactSet, GeneratedDynamics, MatrixV, Model, NumericDynamics};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A power of two, so the cycling index is a mask.
const N_STATES: usize = 64;

/// The distribution `benches/pinocchio/tick_set.cpp` draws from too: the nominal
/// configuration with the body moved up to 5 cm and turned up to 0.2 rad about each axis, each
/// joint up to 0.2 rad off, and every velocity uniform in [-1, 1] (m/s, rad/s).
fn states(model: &Model) -> Vec<(VectorQ, VectorQ)> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let nominal = model.nominal_configuration();
    (0..N_STATES)
        .map(|_| {
            let q = VectorQ::from_fn(|i, _| {
                let half_width = if i < 3 { 0.05 } else { 0.2 };
                nominal[i] + rng.gen_range(-half_width..half_width)
            });
            let v = VectorQ::from_fn(|_, _| rng.gen_range(-1.0..1.0));
            (q, v)
        })
        .collect()
}

fn model_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir("models")
        .expect("the benchmarks run from the repository root")
        .map(|entry| entry.expect("models/ is readable").path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("robot_tick_set");
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    for path in model_files() {
        let model = Model::from_file(&path).expect("model loads");
        let gen = GeneratedDynamics::new(model.clone()).expect("generated code matches the model");
        let num = NumericDynamics::new(model.clone());
        let impls: [(&str, &dyn Dynamics); 2] = [("generated", &gen), ("numeric", &num)];
        // v_ind is part of the controller's input, not of the tick set: computed up front.
        let inputs: Vec<(VectorQ, VectorQ, VectorQ)> = states(&model)
            .into_iter()
            .map(|(q, v)| {
                let v_ind = independent_velocity(ContactSet::ALL, &v);
                (q, v, v_ind)
            })
            .collect();
        // The tick's one call since `tick_terms` (the generated function of the set; the
        // numeric reference's is its default, the two calls below).
        {
            let (mut terms, mut chi, mut chidot_v) =
                (AllTerms::default(), MatrixV::zeros(), VectorQ::zeros());
            let mut next = 0;
            g.bench_function(BenchmarkId::new("fused", &model.name), |b| {
                b.iter(|| {
                    let (q, v, _) = &inputs[next];
                    next = (next + 1) & (N_STATES - 1);
                    gen.tick_terms(
                        ContactSet::ALL,
                        black_box(q),
                        black_box(v),
                        &mut terms,
                        &mut chi,
                        &mut chidot_v,
                    );
                })
            });
        }
        // The two calls the tick made before (`all_terms`, then `contact_terms` of the set).
        for (name, d) in impls {
            let (mut terms, mut chi, mut chidot_v) =
                (AllTerms::default(), MatrixV::zeros(), VectorQ::zeros());
            let mut next = 0;
            g.bench_function(BenchmarkId::new(name, &model.name), |b| {
                b.iter(|| {
                    let (q, v, v_ind) = &inputs[next];
                    next = (next + 1) & (N_STATES - 1);
                    d.all_terms(black_box(q), black_box(v), &mut terms);
                    d.contact_terms(
                        ContactSet::ALL,
                        black_box(q),
                        black_box(v_ind),
                        &mut chi,
                        &mut chidot_v,
                    );
                })
            });
        }
    }
    g.finish();
}

/// The control tick (`QpController::step` with the defaults for the robot, four feet) on
/// random states near the stance and on the states of the robot's own standing push (the
/// compliant plant's trajectory, where the active set changes as the push comes and goes).
fn control_tick(c: &mut Criterion) {
    let mut g = c.benchmark_group("robot_control_tick");
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    for robot in quadbal::builtin::robot_names() {
        let dynamics = quadbal::builtin::robot(robot).expect("a robot of the build");
        let model = dynamics.model().clone();
        let reference = Reference::at_rest(model.nominal_configuration());
        // The controller bench's distribution (benches/controller.rs): every coordinate within
        // 2 cm or 0.02 rad of the stance, every rate within 0.3: a robot being balanced, not
        // the tick-set's wider spread.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let q0 = model.nominal_configuration();
        let random: Vec<State> = (0..N_STATES)
            .map(|_| State {
                q: VectorQ::from_fn(|i, _| q0[i] + rng.gen_range(-0.02..0.02)),
                v: VectorQ::from_fn(|_, _| rng.gen_range(-0.3..0.3)),
            })
            .collect();
        let mut scenario = Scenario::resolve("standing-push")
            .and_then(|s| s.with_robot(robot))
            .expect("the shipped scenario runs on every robot");
        scenario.plant = PlantKind::Compliant;
        let trajectory: Vec<State> = run(&scenario)
            .expect("the standing push runs")
            .samples
            .iter()
            .map(|s| State { q: s.q, v: s.v })
            .collect();
        for (label, inputs) in [("random", &random), ("trajectory", &trajectory)] {
            let mut ctrl = QpController::new(dynamics.clone(), Settings::for_model(&model))
                .expect("the defaults are valid");
            let mut next = 0;
            g.bench_function(BenchmarkId::new(label, robot), |b| {
                b.iter(|| {
                    let state = &inputs[next];
                    next = (next + 1) % inputs.len();
                    ctrl.step(black_box(state), &reference, ContactSet::ALL)
                        .expect("a tick near the stance")
                        .tau
                })
            });
        }
    }
    g.finish();
}

/// The standing and walking pushes on the compliant plant with the QP, per robot: the
/// simulation loop's wall time (what `summary.json`'s `realtime_factor` divides; 3 s simulated).
fn compliant_runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("robot_compliant_run");
    g.sample_size(10);
    for robot in quadbal::builtin::robot_names() {
        for name in ["standing-push", "walking-push"] {
            let mut scenario = Scenario::resolve(name)
                .and_then(|s| s.with_robot(robot))
                .expect("the shipped scenario runs on every robot");
            scenario.plant = PlantKind::Compliant;
            g.bench_function(BenchmarkId::new(name, robot), |b| {
                b.iter_custom(|iters| {
                    (0..iters)
                        .map(|_| {
                            let r = run(&scenario).expect("the run starts");
                            assert!(r.info.failure.is_none(), "{:?}", r.info.failure);
                            Duration::from_secs_f64(r.info.wall_time)
                        })
                        .sum()
                })
            });
        }
    }
    g.finish();
}

criterion_group!(robots, bench, control_tick, compliant_runs);
criterion_main!(robots);
