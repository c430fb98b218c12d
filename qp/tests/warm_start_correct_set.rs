//! A warm start from the optimal active set ends after 0 iterations, at the cold solve's
//! point; from the optimal set of a neighbouring QP (the same rows, the data moved a little, as
//! between control ticks) after 0 iterations when the set is still optimal; from the optimal
//! set less one row, at the same point after fewer iterations than the cold start.

mod common;

use common::*;
use quadbal_qp::{ActiveSet, Status, WarmStart};
use rand::Rng;

#[test]
fn from_the_optimal_set_no_iteration() {
    let mut rng = Rng8::seed_from_u64(81);
    let mut solver = solver::<12, 48>();
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(1..=48);
        let qp = if case % 2 == 0 {
            planted::<12, 48>(n, m, rng.gen_range(0..=n.min(m)), true, &mut rng).qp
        } else {
            natural::<12, 48>(n, m, &mut rng)
        };
        let cold = solver.solve(&qp).clone();
        assert_solved("cold", &qp, &cold, 1e-9);
        let warm = solver.solve_warm(&qp, &cold.active).clone();
        let what = format!("case {case}");
        assert_solved(&what, &qp, &warm, 1e-9);
        assert_eq!(warm.warm_start, WarmStart::Used, "{what}");
        assert_eq!(warm.iterations, 0, "{what}");
        assert_eq!(warm.active, cold.active, "{what}");
        let dx = (warm.x - cold.x).amax() / cold.x.amax().max(1.0);
        assert!(dx <= 1e-9, "{what}: {dx:e}");
        // The same through `solve_from_last`.
        let again = solver.solve_from_last(&qp).clone();
        assert_eq!(again.iterations, 0, "{what}");
    }
}

#[test]
fn from_a_neighbouring_qps_set() {
    let mut rng = Rng8::seed_from_u64(82);
    let mut solver = solver::<12, 48>();
    let (mut zero, mut total) = (0, 0);
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(1..=48);
        let p = planted::<12, 48>(n, m, rng.gen_range(0..=n.min(m)), true, &mut rng);
        let set = solver.solve(&p.qp).active;
        // The next tick: g moved by 0.01 % (the planted multipliers >= 0.1 and slacks >= 0.1
        // keep the set optimal for small moves, mostly).
        let mut next = p.qp.clone();
        let scale = next.g.amax().max(1.0);
        for c in 0..n {
            next.g[c] += 1e-4 * normal(&mut rng) * scale;
        }
        let cold = solver.solve(&next).clone();
        let warm = solver.solve_warm(&next, &set).clone();
        let what = format!("case {case}");
        assert_solved(&what, &next, &warm, 1e-9);
        let dx = (warm.x - cold.x).amax() / cold.x.amax().max(1.0);
        assert!(dx <= 1e-9, "{what}: {dx:e}");
        total += 1;
        if warm.active.same_rows(&set) {
            assert_eq!(warm.iterations, 0, "{what}: the set stayed optimal");
            zero += 1;
        }
    }
    assert!(
        zero * 10 >= total * 8,
        "{zero} of {total} needed no iteration"
    );
}

#[test]
fn from_the_optimal_set_less_one_row() {
    let mut rng = Rng8::seed_from_u64(83);
    let mut solver = solver::<12, 48>();
    let (mut warm_iterations, mut cold_iterations) = (0, 0);
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(n..=48);
        let p = planted::<12, 48>(n, m, rng.gen_range(1..=n), false, &mut rng);
        let cold = solver.solve(&p.qp).clone();
        let skip = rng.gen_range(0..cold.active.len());
        let mut set = ActiveSet::<12>::new();
        for (k, (r, b)) in cold.active.iter().enumerate() {
            if k != skip {
                set.push(r, b).unwrap();
            }
        }
        let warm = solver.solve_warm(&p.qp, &set).clone();
        let what = format!("case {case}");
        assert_eq!(warm.status, Status::Solved, "{what}");
        assert_eq!(warm.warm_start, WarmStart::Used, "{what}");
        assert!(warm.active.same_rows(&cold.active), "{what}");
        // The missing row is violated at the start (its multiplier was at least 0.1).
        assert!(warm.iterations >= 1, "{what}");
        warm_iterations += warm.iterations;
        cold_iterations += cold.iterations;
    }
    eprintln!("iterations: warm {warm_iterations}, cold {cold_iterations}");
    assert!(warm_iterations * 2 < cold_iterations);
}
