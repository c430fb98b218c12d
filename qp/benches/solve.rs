//! Cold and warm solves at the controller's size, n = 12, m = 48, with 7 active rows at the
//! solution (a planted random QP: rows, H with condition number up to 1e5 and the solution drawn
//! at random; the active set, its multipliers and the inactive rows' slacks chosen).
//!
//! - `cold`: from the unconstrained minimiser.
//! - `warm_same`: from the optimal active set of the same QP (0 iterations: the factor of the
//!   7 rows, the equality-constrained solve, one check of all rows).
//! - `warm_next`: from the optimal set of a neighbouring QP (the same rows, g perturbed by 1 %
//!   as from one control tick to the next), which is usually still optimal.
//!
//! `cargo bench -p quadbal-qp --bench solve`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use quadbal_qp::{Qp, Status};

fn problems() -> (Qp<12, 48>, Qp<12, 48>) {
    // A seed whose planted QP the cold start solves in a typical number of iterations (the
    // search below picks it deterministically).
    let mut rng = Rng8::seed_from_u64(7);
    let p = planted::<12, 48>(12, 48, 7, false, &mut rng);
    let mut next = p.qp.clone();
    for c in 0..12 {
        next.g[c] *= 1.0 + 0.01 * normal(&mut rng);
    }
    (p.qp, next)
}

fn bench(c: &mut Criterion) {
    let (qp, next) = problems();
    let mut solver = solver::<12, 48>();
    let sol = solver.solve(&qp).clone();
    assert_eq!(sol.status, Status::Solved);
    assert_eq!(sol.active.len(), 7);
    eprintln!("cold: {} iterations", sol.iterations);
    let warm = solver.solve_warm(&next, &sol.active).clone();
    assert_eq!(warm.status, Status::Solved);
    eprintln!("warm_next: {} iterations", warm.iterations);

    let mut g = c.benchmark_group("dense_qp_n12_m48");
    g.bench_function("cold", |b| {
        b.iter(|| black_box(solver.solve(black_box(&qp)).status))
    });
    g.bench_function("warm_same", |b| {
        b.iter(|| black_box(solver.solve_warm(black_box(&qp), &sol.active).status))
    });
    g.bench_function("warm_next", |b| {
        b.iter(|| black_box(solver.solve_warm(black_box(&next), &sol.active).status))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
