//! Against Clarabel on random strictly convex QPs of the controller's sizes (n = 3, 6, 9, 12;
//! m up to 48; and the capacity limit n = 24, m = 64): every solve is `Solved`, KKT to 1e-9,
//! the objective equal to Clarabel's to 1e-9 (relative), and, where the optimum is strictly
//! complementary (and Clarabel's solution resolves every row as clearly active or inactive),
//! the same active set as Clarabel's. Half the problems are planted (solution and
//! active set known by construction, up to n active rows, so many rows are active): there x and
//! the active set must also match the planted ones. And a warm start from the solution's own
//! active set must end after 0 iterations at the same point.
//!
//! Default: 3000 problems per size in a release build (as `make test` runs the tests; a few
//! seconds), 400 in a debug build, whose Clarabel is some twenty times slower
//! (`QUADBAL_QP_CASES` overrides both). The long run, 100,000 per size, is the ignored test:
//! `cargo test --release -p quadbal-qp --test vs_clarabel -- --ignored --nocapture`.

mod common;

use common::*;
use quadbal_qp::{Qp, Status, WarmStart};
use rand::Rng;

#[derive(Debug, Default)]
struct Stats {
    cases: usize,
    planted: usize,
    sets_compared: usize,
    max_objective_diff: f64,
    max_kkt: f64,
    max_planted_x_err: f64,
    max_iterations: u32,
    total_iterations: u64,
    clarabel_not_solved: usize,
    /// Of those, the ones Clarabel could not solve at its default tolerances either.
    clarabel_failed: usize,
    clarabel_statuses: std::collections::BTreeMap<String, usize>,
}

fn check<const N: usize, const M: usize>(n: usize, max_m: usize, cases: usize, seed: u64) -> Stats {
    let mut rng = Rng8::seed_from_u64(seed);
    let mut solver = solver::<N, M>();
    let mut stats = Stats::default();
    for case in 0..cases {
        let m = if case % 3 == 0 {
            max_m
        } else {
            rng.gen_range(1..=max_m)
        };
        let is_planted = case % 2 == 0;
        let (qp, plant): (Qp<N, M>, _) = if is_planted {
            let k = rng.gen_range(0..=n.min(m));
            let p = planted::<N, M>(n, m, k, true, &mut rng);
            (p.qp.clone(), Some(p))
        } else {
            (natural::<N, M>(n, m, &mut rng), None)
        };
        let what = format!("n = {n}, m = {m}, case {case} (seed {seed})");
        let sol = solver.solve(&qp).clone();
        assert_solved(&what, &qp, &sol, 1e-9);
        let kkt = qp.kkt_residual(&sol.x, &sol.y).max();
        stats.max_kkt = stats.max_kkt.max(kkt);
        stats.max_iterations = stats.max_iterations.max(sol.iterations);
        stats.total_iterations += u64::from(sol.iterations);

        if let Some(p) = &plant {
            stats.planted += 1;
            let scale = p.x.amax().max(1.0);
            let err = (sol.x - p.x).amax() / scale;
            stats.max_planted_x_err = stats.max_planted_x_err.max(err);
            assert!(err <= 1e-7, "{what}: planted x off by {err:e}");
            assert_eq!(
                active_per_row(&qp, &sol.active),
                active_per_row(&qp, &p.active),
                "{what}: not the planted active set"
            );
        }

        let reference = clarabel(&qp);
        let xr =
            nalgebra::SVector::<f64, N>::from_fn(|i, _| reference.x.get(i).copied().unwrap_or(0.0));
        if reference.status != clarabel::solver::SolverStatus::Solved {
            // Clarabel at 1e-13 sometimes stops short (AlmostSolved, InsufficientProgress).
            // Its default tolerances (1e-8) then give the reference for the objective, to
            // 1e-7; the active set is not compared (counted). Where Clarabel fails at both, the
            // KKT certificate above is the only check (counted; they must be rare).
            stats.clarabel_not_solved += 1;
            *stats
                .clarabel_statuses
                .entry(format!("{:?}", reference.status))
                .or_default() += 1;
            let defaults = clarabel::solver::DefaultSettings {
                verbose: false,
                ..Default::default()
            };
            let loose = clarabel_with(&qp, defaults);
            if loose.status == clarabel::solver::SolverStatus::Solved {
                let xl = nalgebra::SVector::<f64, N>::from_fn(|i, _| {
                    loose.x.get(i).copied().unwrap_or(0.0)
                });
                let diff = rel_diff(sol.objective, qp.objective(&xl));
                assert!(
                    diff <= 1e-7,
                    "{what}: objective off Clarabel's (1e-8) by {diff:e}"
                );
            } else {
                stats.clarabel_failed += 1;
            }
        } else {
            let diff = rel_diff(sol.objective, qp.objective(&xr));
            stats.max_objective_diff = stats.max_objective_diff.max(diff);
            assert!(
                diff <= 1e-9,
                "{what}: objective {} vs Clarabel's {}: {diff:e}",
                sol.objective,
                qp.objective(&xr)
            );
            let ours = strict_active_set(&qp, &sol, 1e-6);
            if let (Some(ours), false) = (ours, reference.ambiguous) {
                stats.sets_compared += 1;
                assert_eq!(
                    ours,
                    active_per_row(&qp, &sol.active),
                    "{what}: multipliers vs set"
                );
                assert_eq!(
                    ours, reference.active,
                    "{what}: active set differs from Clarabel's"
                );
            }
        }

        // Warm from its own optimal set: no iteration, the same point.
        let warm = solver.solve_warm(&qp, &sol.active);
        assert_eq!(warm.status, Status::Solved, "{what}: warm");
        assert_eq!(warm.warm_start, WarmStart::Used, "{what}: warm");
        assert_eq!(warm.iterations, 0, "{what}: warm from the optimal set");
        let dx = (warm.x - sol.x).amax() / sol.x.amax().max(1.0);
        assert!(dx <= 1e-9, "{what}: warm x differs by {dx:e}");
        stats.cases += 1;
    }
    stats
}

fn report(n: usize, s: &Stats) {
    eprintln!(
        "n = {n}: {} cases ({} planted), {} active sets compared, max |objective - Clarabel's| \
         {:.1e}, max KKT {:.1e}, max planted x error {:.1e}, iterations mean {:.2} max {}, \
         Clarabel not Solved at 1e-13 {} {:?}, nor at its defaults {}",
        s.cases,
        s.planted,
        s.sets_compared,
        s.max_objective_diff,
        s.max_kkt,
        s.max_planted_x_err,
        s.total_iterations as f64 / s.cases as f64,
        s.max_iterations,
        s.clarabel_not_solved,
        s.clarabel_statuses,
        s.clarabel_failed
    );
    // Clarabel must confirm nearly every case, or the comparison proves little.
    assert!(s.clarabel_not_solved * 100 <= s.cases, "{s:?}");
    assert!(s.clarabel_failed * 1000 <= s.cases, "{s:?}");
    assert!(s.sets_compared * 2 >= s.cases, "{s:?}");
}

fn all_sizes(cases: usize) {
    for (k, n) in [3usize, 6, 9, 12].into_iter().enumerate() {
        let s = check::<12, 48>(n, 48, cases, 1000 + k as u64);
        report(n, &s);
    }
    let s = check::<24, 64>(24, 64, cases.div_ceil(10), 2000);
    report(24, &s);
}

#[test]
fn matches_clarabel() {
    all_sizes(cases(if cfg!(debug_assertions) { 400 } else { 3000 }));
}

#[test]
#[ignore = "the long run: 100,000 problems per size (release mode: about a minute per size)"]
fn matches_clarabel_100k() {
    all_sizes(100_000);
}
