//! One control tick of the balance controller (dynamics terms, chi, PD law, elimination, QP
//! assembly, Clarabel solve, torques), the QP solve alone, the dynamics terms alone, and the
//! pseudo-inverse baseline; four and three feet.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use quadbal::controller::{
    BalanceController, PseudoInverseController, QpController, Reference, Settings, State,
};
use quadbal::dynamics::{AllTerms, Dynamics, MatrixV, VectorQ};
use quadbal::{ContactSet, GeneratedDynamics, Leg, Model, NumericDynamics};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn model() -> Model {
    Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap()
}

fn states(n: usize) -> Vec<State> {
    let nominal = model().nominal_configuration();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    (0..n)
        .map(|_| {
            let mut q = nominal;
            let mut v = VectorQ::zeros();
            for i in 0..18 {
                q[i] += rng.gen_range(-0.02..0.02);
                v[i] = rng.gen_range(-0.3..0.3);
            }
            State { q, v }
        })
        .collect()
}

fn sets() -> [(&'static str, ContactSet); 2] {
    [
        ("4feet", ContactSet::ALL),
        ("3feet", ContactSet::ALL.without(Leg::LF)),
    ]
}

fn bench_tick<D: Dynamics, C: BalanceController>(
    c: &mut Criterion,
    name: &str,
    ctrl: &mut C,
    dynamics: &D,
) {
    let states = states(64);
    let nominal = dynamics.model().nominal_configuration();
    let reference = Reference::at_rest(nominal);
    for (label, set) in sets() {
        let mut i = 0;
        c.bench_function(&format!("{name}/{label}"), |b| {
            b.iter(|| {
                i = (i + 1) % states.len();
                ctrl.step(&states[i], &reference, set).unwrap()
            })
        });
    }
}

fn benches(c: &mut Criterion) {
    let settings = Settings::for_model(&model());
    let numeric = NumericDynamics::new(model());

    let generated = GeneratedDynamics::new(model()).unwrap();
    let mut qp_gen = QpController::new(generated.clone(), settings.clone()).unwrap();
    bench_tick(c, "tick_qp_generated", &mut qp_gen, &generated);

    let mut qp = QpController::new(NumericDynamics::new(model()), settings.clone()).unwrap();
    bench_tick(c, "tick_qp_numeric", &mut qp, &numeric);

    let mut pinv =
        PseudoInverseController::new(NumericDynamics::new(model()), settings.clone()).unwrap();
    bench_tick(c, "tick_pinv_numeric", &mut pinv, &numeric);

    // A slow trajectory at 1 kHz (the body swaying 1 cm at 1 Hz, with a sideways velocity
    // error large enough for friction to bind): consecutive ticks, where the warm-started
    // active set usually solves the QP without Clarabel.
    let nominal = *qp_gen.nominal();
    let trajectory: Vec<State> = (0..1000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let w = 2.0 * std::f64::consts::PI;
            let mut q = nominal;
            let mut v = VectorQ::zeros();
            q[0] += 0.01 * (w * t).sin();
            v[0] = 0.01 * w * (w * t).cos();
            v[1] = -0.4;
            State { q, v }
        })
        .collect();
    let reference = Reference::at_rest(nominal);
    for (label, set) in sets() {
        let mut i = 0;
        c.bench_function(&format!("tick_qp_generated_trajectory/{label}"), |b| {
            b.iter(|| {
                i = (i + 1) % trajectory.len();
                qp_gen.step(&trajectory[i], &reference, set).unwrap()
            })
        });
    }

    // The QP solve alone (data update and Clarabel), on the data of each state's tick.
    let states = states(64);
    let reference = Reference::at_rest(*qp.nominal());
    for (label, set) in sets() {
        let mut i = 0;
        c.bench_function(&format!("qp_solve/{label}"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    i = (i + 1) % states.len();
                    qp.step(&states[i], &reference, set).unwrap();
                    let t = Instant::now();
                    black_box(qp.resolve_qp(set));
                    total += t.elapsed();
                }
                total
            })
        });
    }

    // The dynamics terms a tick evaluates, alone.
    bench_terms(c, "terms_generated", &generated, &states);
    bench_terms(c, "terms_numeric", &numeric, &states);
}

/// The dynamics calls of one tick, as `Terms::evaluate` makes them: `all_terms`, then
/// `contact_terms`.
fn bench_terms<D: Dynamics>(c: &mut Criterion, name: &str, dynamics: &D, states: &[State]) {
    for (label, set) in sets() {
        let mut i = 0;
        let mut all = AllTerms::default();
        let mut chi = MatrixV::zeros();
        let mut cv = VectorQ::zeros();
        c.bench_function(&format!("{name}/{label}"), |b| {
            b.iter(|| {
                i = (i + 1) % states.len();
                let s = &states[i];
                dynamics.all_terms(&s.q, &s.v, &mut all);
                dynamics.contact_terms(set, &s.q, &s.v, &mut chi, &mut cv);
                (all.mass_matrix[(0, 0)], cv[0])
            })
        });
    }
}

criterion_group!(controller, benches);
criterion_main!(controller);
