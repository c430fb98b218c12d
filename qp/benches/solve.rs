//! Solve times at the controller's size, n = 12, m = 48, with about 7 active rows:
//!
//! - `push_7_active`: the controller's own QP during the oblique push (four feet, 48 rows:
//!   F_z, COP, torque pairs, pyramid facets; 7 rows active at the solution), from
//!   `tests/fixtures/controller_qps.json` (`oblique-push/rigid/tick725/stance1111`).
//! - `random_7_active`: a planted random QP (n = 12, m = 48, 7 active rows, two-sided and
//!   one-sided rows, H with condition number up to 1e5).
//! - `fixture_all_33`: the 33 fixture QPs one after the other (0 to 8 active rows; divide by
//!   33 for the mean).
//!
//! For each: `cold` from the unconstrained minimiser; `warm` from the optimal active set (as
//! when the last tick's set is still optimal: 0 iterations; the factor of the set is built,
//! the equality-constrained minimiser computed and every row checked). And Clarabel (the
//! controller's settings, re-solving the same data) on `push_7_active` for comparison.
//!
//! `cargo bench -p quadbal-qp --bench solve`.

#[path = "../tests/common/mod.rs"]
mod common;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use common::*;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use quadbal_qp::{ActiveSet, Qp, Status};

type Fixture = Vec<(String, Qp<12, 48>)>;

fn fixture() -> Fixture {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/controller_qps.json"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    json["qps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|q| {
            let (n, m) = (
                q["n"].as_u64().unwrap() as usize,
                q["m"].as_u64().unwrap() as usize,
            );
            let mut qp = Qp::<12, 48>::new(n, m).unwrap();
            for i in 0..n {
                for j in 0..n {
                    qp.h[(i, j)] = num(&q["p"][i][j]);
                }
                qp.g[i] = num(&q["q"][i]);
            }
            for r in 0..m {
                for c in 0..n {
                    qp.a[(r, c)] = num(&q["a"][r][c]);
                }
                qp.u[r] = num(&q["b"][r]);
            }
            (q["name"].as_str().unwrap().to_string(), qp)
        })
        .collect()
}

/// Clarabel on `qp` (one-sided rows only) with the controller's solver settings.
fn clarabel_solver(qp: &Qp<12, 48>) -> DefaultSolver<f64> {
    let (n, m) = (qp.n(), qp.m());
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..=j {
            pi.push(i);
            pj.push(j);
            pv.push(qp.h[(i, j)]);
        }
    }
    let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..m {
        for c in 0..n {
            if qp.a[(r, c)] != 0.0 {
                ai.push(r);
                aj.push(c);
                av.push(qp.a[(r, c)]);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(n, n, pi, pj, pv);
    let a = CscMatrix::new_from_triplets(m, n, ai, aj, av);
    let q: Vec<f64> = (0..n).map(|c| qp.g[c]).collect();
    let b: Vec<f64> = (0..m).map(|r| qp.u[r]).collect();
    // quadbal's defaults (controller::Settings::solver): 50 iterations, 1e-8 tolerances,
    // no presolve.
    let settings = DefaultSettings {
        verbose: false,
        presolve_enable: false,
        max_iter: 50,
        tol_gap_abs: 1e-8,
        tol_gap_rel: 1e-8,
        tol_feas: 1e-8,
        ..DefaultSettings::default()
    };
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap()
}

fn bench(c: &mut Criterion) {
    let fixture = fixture();
    let push = fixture
        .iter()
        .find(|(name, _)| name == "oblique-push/rigid/tick725/stance1111")
        .unwrap()
        .1
        .clone();
    let mut rng = Rng8::seed_from_u64(7);
    let random = planted::<12, 48>(12, 48, 7, true, &mut rng).qp;
    let mut solver = solver::<12, 48>();
    let mut sets: Vec<ActiveSet<12>> = Vec::new();
    for (name, qp) in &fixture {
        let sol = solver.solve(qp);
        assert_eq!(sol.status, Status::Solved, "{name}");
        sets.push(sol.active);
    }
    for (what, qp) in [("push_7_active", &push), ("random_7_active", &random)] {
        let sol = solver.solve(qp).clone();
        assert_eq!(sol.status, Status::Solved);
        assert_eq!(sol.active.len(), 7, "{what}");
        eprintln!(
            "{what}: m = {}, {} active, cold {} iterations",
            qp.m(),
            sol.active.len(),
            sol.iterations
        );
        let mut g = c.benchmark_group(format!("dense_qp/{what}"));
        g.bench_function("cold", |b| {
            b.iter(|| black_box(solver.solve(black_box(qp)).status))
        });
        g.bench_function("warm", |b| {
            b.iter(|| black_box(solver.solve_warm(black_box(qp), &sol.active).status))
        });
        g.finish();
    }
    let mut g = c.benchmark_group("dense_qp/fixture_all_33");
    g.bench_function("cold", |b| {
        b.iter(|| {
            for (_, qp) in &fixture {
                black_box(solver.solve(black_box(qp)).status);
            }
        })
    });
    g.bench_function("warm", |b| {
        b.iter(|| {
            for ((_, qp), set) in fixture.iter().zip(&sets) {
                black_box(solver.solve_warm(black_box(qp), set).status);
            }
        })
    });
    g.finish();

    let mut clarabel = clarabel_solver(&push);
    clarabel.solve();
    assert_eq!(
        clarabel.solution.status,
        clarabel::solver::SolverStatus::Solved
    );
    c.bench_function("clarabel/push_7_active", |b| {
        b.iter(|| {
            clarabel.solve();
            black_box(clarabel.solution.iterations)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
