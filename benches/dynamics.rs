//! Generated code vs the hand-written numeric RNEA/CRBA on the same states: each term, the fused
//! calls (`all_terms`, `contact_terms`; for the numeric side the trait's default, the separate
//! calls), and the set one control tick needs (M, h, foot positions and Jacobians, det J_L, chi,
//! chidot v_ind) by separate calls (`tick_terms`) and by the two fused ones (`tick_terms_fused`).
//! The `separate` members of `all_terms` and `contact_terms` are the generated separate calls
//! the fused function replaces.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use quadbal::dynamics::{
    independent_velocity, AllTerms, Dynamics, FootJacobians, FootPositions, FootVector, MatrixV,
    VectorQ,
};
use quadbal::{ContactSet, GeneratedDynamics, Leg, Model, NumericDynamics};

/// The nominal stance with a small offset, moving: a state the controller actually sees.
fn state(model: &Model) -> (VectorQ, VectorQ) {
    let mut q = model.nominal_configuration();
    q[0] += 0.01;
    q[4] += 0.05;
    let v = VectorQ::from_fn(|i, _| 0.1 * ((i as f64) * 0.7).sin());
    (q, v)
}

#[derive(Default)]
struct Tick {
    m: MatrixV,
    h: VectorQ,
    p: FootPositions,
    j: FootJacobians,
    chi: MatrixV,
    chidot_v: VectorQ,
}

fn tick(d: &dyn Dynamics, set: ContactSet, q: &VectorQ, v: &VectorQ, out: &mut Tick) {
    d.mass_matrix(q, &mut out.m);
    d.nonlinear_effects(q, v, &mut out.h);
    d.foot_positions(q, &mut out.p);
    d.foot_jacobians(q, &mut out.j);
    black_box(d.leg_jacobian_determinants(q));
    d.chi(set, q, &mut out.chi);
    let v_ind = independent_velocity(set, v);
    d.chidot_v(set, q, &v_ind, &mut out.chidot_v);
}

/// The five calls `all_terms` fuses, one by one.
fn separate_all_terms(d: &dyn Dynamics, q: &VectorQ, v: &VectorQ, out: &mut AllTerms) {
    d.mass_matrix(q, &mut out.mass_matrix);
    d.nonlinear_effects(q, v, &mut out.nonlinear_effects);
    d.foot_positions(q, &mut out.foot_positions);
    d.foot_jacobians(q, &mut out.foot_jacobians);
    out.leg_jacobian_determinants = d.leg_jacobian_determinants(q);
}

/// The same terms as [`tick`], by the two fused calls.
fn tick_fused(
    d: &dyn Dynamics,
    set: ContactSet,
    q: &VectorQ,
    v: &VectorQ,
    terms: &mut AllTerms,
    out: &mut Tick,
) {
    d.all_terms(q, v, terms);
    let v_ind = independent_velocity(set, v);
    d.contact_terms(set, q, &v_ind, &mut out.chi, &mut out.chidot_v);
}

fn bench(c: &mut Criterion) {
    let model = Model::from_file("models/starleth.toml").expect("model loads");
    let gen = GeneratedDynamics::new(model.clone()).expect("generated code matches the model");
    let num = NumericDynamics::new(model.clone());
    let impls: [(&str, &dyn Dynamics); 2] = [("generated", &gen), ("numeric", &num)];
    let (q, v) = state(&model);
    let four = ContactSet::ALL;
    let three = ContactSet::ALL.without(Leg::LF);

    let mut g = c.benchmark_group("mass_matrix");
    for (name, d) in impls {
        let mut m = MatrixV::zeros();
        g.bench_function(name, |b| b.iter(|| d.mass_matrix(black_box(&q), &mut m)));
    }
    g.finish();
    let mut g = c.benchmark_group("nonlinear_effects");
    for (name, d) in impls {
        let mut h = VectorQ::zeros();
        g.bench_function(name, |b| {
            b.iter(|| d.nonlinear_effects(black_box(&q), black_box(&v), &mut h))
        });
    }
    g.finish();
    let mut g = c.benchmark_group("foot_jacobians");
    for (name, d) in impls {
        let mut j = FootJacobians::zeros();
        g.bench_function(name, |b| b.iter(|| d.foot_jacobians(black_box(&q), &mut j)));
    }
    g.finish();
    let mut g = c.benchmark_group("foot_jdot_v");
    for (name, d) in impls {
        let mut a = FootVector::zeros();
        g.bench_function(name, |b| {
            b.iter(|| d.foot_jdot_v(black_box(&q), black_box(&v), &mut a))
        });
    }
    g.finish();
    for (group, set) in [("chi", four), ("chi", three)] {
        let mut g = c.benchmark_group(group);
        for (name, d) in impls {
            let mut chi = MatrixV::zeros();
            g.bench_with_input(
                BenchmarkId::new(name, format!("{}-feet", set.n_stance())),
                &set,
                |b, &set| b.iter(|| d.chi(set, black_box(&q), &mut chi)),
            );
        }
        g.finish();
    }
    for set in [four, three] {
        let mut g = c.benchmark_group("chidot_v");
        let v_ind = independent_velocity(set, &v);
        for (name, d) in impls {
            let mut out = VectorQ::zeros();
            g.bench_with_input(
                BenchmarkId::new(name, format!("{}-feet", set.n_stance())),
                &set,
                |b, &set| b.iter(|| d.chidot_v(set, black_box(&q), black_box(&v_ind), &mut out)),
            );
        }
        g.finish();
    }
    let mut g = c.benchmark_group("all_terms");
    for (name, d) in impls {
        let mut out = AllTerms::default();
        g.bench_function(name, |b| {
            b.iter(|| d.all_terms(black_box(&q), black_box(&v), &mut out))
        });
    }
    let mut out = AllTerms::default();
    g.bench_function("separate", |b| {
        b.iter(|| separate_all_terms(&gen, black_box(&q), black_box(&v), &mut out))
    });
    g.finish();
    for set in [four, three] {
        let mut g = c.benchmark_group("contact_terms");
        let v_ind = independent_velocity(set, &v);
        let id = |name| BenchmarkId::new(name, format!("{}-feet", set.n_stance()));
        for (name, d) in impls {
            let (mut chi, mut out) = (MatrixV::zeros(), VectorQ::zeros());
            g.bench_with_input(id(name), &set, |b, &set| {
                b.iter(|| {
                    d.contact_terms(set, black_box(&q), black_box(&v_ind), &mut chi, &mut out)
                })
            });
        }
        let (mut chi, mut out) = (MatrixV::zeros(), VectorQ::zeros());
        g.bench_with_input(id("separate"), &set, |b, &set| {
            b.iter(|| {
                gen.chi(set, black_box(&q), &mut chi);
                gen.chidot_v(set, black_box(&q), black_box(&v_ind), &mut out);
            })
        });
        g.finish();
    }
    for set in [four, three] {
        let mut g = c.benchmark_group("tick_terms");
        for (name, d) in impls {
            let mut out = Tick::default();
            g.bench_with_input(
                BenchmarkId::new(name, format!("{}-feet", set.n_stance())),
                &set,
                |b, &set| b.iter(|| tick(d, set, black_box(&q), black_box(&v), &mut out)),
            );
        }
        g.finish();
    }
    for set in [four, three] {
        let mut g = c.benchmark_group("tick_terms_fused");
        for (name, d) in impls {
            let (mut terms, mut out) = (AllTerms::default(), Tick::default());
            g.bench_with_input(
                BenchmarkId::new(name, format!("{}-feet", set.n_stance())),
                &set,
                |b, &set| {
                    b.iter(|| {
                        tick_fused(d, set, black_box(&q), black_box(&v), &mut terms, &mut out)
                    })
                },
            );
        }
        g.finish();
    }
    // The same terms by the one call the controller's tick makes (`Dynamics::tick_terms`: one
    // generated function per contact set; the numeric side's default is the two calls above).
    for set in [four, three] {
        let mut g = c.benchmark_group("tick_terms_one_call");
        for (name, d) in impls {
            let (mut terms, mut out) = (AllTerms::default(), Tick::default());
            g.bench_with_input(
                BenchmarkId::new(name, format!("{}-feet", set.n_stance())),
                &set,
                |b, &set| {
                    b.iter(|| {
                        d.tick_terms(
                            set,
                            black_box(&q),
                            black_box(&v),
                            &mut terms,
                            &mut out.chi,
                            &mut out.chidot_v,
                        )
                    })
                },
            );
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
