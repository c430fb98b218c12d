//! `max_iter` bounds a solve: a QP that needs more iterations ends with
//! `Status::MaxIterations` after exactly `max_iter` of them, with a finite point that is dual
//! feasible and stationary (the last iterate of a dual method), not primal feasible; a limit
//! at the iterations it needs solves it.

mod common;

use common::*;
use quadbal_qp::{Settings, Solver, Status};
use rand::Rng;

#[test]
fn the_limit_stops_the_solve_at_a_dual_feasible_point() {
    let mut rng = Rng8::seed_from_u64(101);
    let mut full = solver::<12, 48>();
    let mut stopped = 0;
    for case in 0..cases(1000) {
        let n = [6, 9, 12][case % 3];
        let qp = natural::<12, 48>(n, 48, &mut rng);
        let needed = full.solve(&qp).iterations;
        if needed < 3 {
            continue;
        }
        let limit = rng.gen_range(1..needed);
        let settings = Settings {
            max_iter: limit,
            ..Settings::default()
        };
        let mut limited = Solver::<12, 48>::new(settings).unwrap();
        let sol = limited.solve(&qp).clone();
        let what = format!("case {case}: needs {needed}, limit {limit}");
        assert_eq!(sol.status, Status::MaxIterations, "{what}");
        assert_eq!(sol.iterations, limit, "{what}");
        assert!(
            sol.x.iter().chain(sol.y.iter()).all(|v| v.is_finite()),
            "{what}"
        );
        let kkt = qp.kkt_residual(&sol.x, &sol.y);
        assert!(kkt.stationarity <= 1e-9, "{what}: {kkt:?}");
        assert_eq!(kkt.dual, 0.0, "{what}: {kkt:?}");
        assert!(
            kkt.primal > 1e-9,
            "{what}: stopped early yet feasible? {kkt:?}"
        );
        // The warm start from the stopped solve's set, with the full budget, finishes it.
        let finished = full.solve_warm(&qp, &sol.active).clone();
        assert_solved(&what, &qp, &finished, 1e-9);
        // With exactly the iterations it needs, it solves.
        let settings = Settings {
            max_iter: needed,
            ..Settings::default()
        };
        let sol = Solver::<12, 48>::new(settings).unwrap().solve(&qp).clone();
        assert_solved(&what, &qp, &sol, 1e-9);
        stopped += 1;
    }
    assert!(stopped > cases(1000) / 2, "{stopped}");
}
