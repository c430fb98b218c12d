//! The controller's own QPs: 33 primary QPs of quadbal's controller, taken from its scenarios
//! (`tests/fixtures/controller_qps.json`, written by `tests/fixtures/gen`, which says how and
//! from which ticks; rows A z <= b in the controller's layout and scaled units). Each is solved
//! as it is (48, 42 or 36 one-sided rows) and with each torque pair (+tau <= 1, -tau <= 1)
//! merged into one two-sided row: `Solved`, KKT to 1e-9, Clarabel's objective to 1e-9, the
//! same active set as Clarabel's where strictly complementary, both forms the same solution,
//! and a warm start from the previous sampled tick's active set (same run, same contact set)
//! the same solution again.

mod common;

use common::*;
use nalgebra::SVector;
use quadbal_qp::{Qp, Status, WarmStart};

struct Fixture {
    name: String,
    one_sided: Qp<12, 48>,
    two_sided: Qp<12, 48>,
}

fn load() -> Vec<Fixture> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/controller_qps.json"
    );
    let text = std::fs::read_to_string(path).expect("the fixture (see tests/fixtures/gen)");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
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
            let two_sided = merge_pairs(&qp);
            Fixture {
                name: q["name"].as_str().unwrap().to_string(),
                one_sided: qp,
                two_sided,
            }
        })
        .collect()
}

/// The same QP with every pair of consecutive rows a x <= b1, -a x <= b2 as -b2 <= a x <= b1.
fn merge_pairs(qp: &Qp<12, 48>) -> Qp<12, 48> {
    let (n, m) = (qp.n(), qp.m());
    let mut out = Qp::<12, 48>::new(n, 0).unwrap();
    out.h = qp.h;
    out.g = qp.g;
    let mut k = 0;
    let mut r = 0;
    while r < m {
        for c in 0..n {
            out.a[(k, c)] = qp.a[(r, c)];
        }
        out.u[k] = qp.u[r];
        let opposite = r + 1 < m
            && (0..n).any(|c| qp.a[(r, c)] != 0.0)
            && (0..n).all(|c| qp.a[(r + 1, c)] == -qp.a[(r, c)]);
        if opposite {
            out.l[k] = -qp.u[r + 1];
            r += 2;
        } else {
            r += 1;
        }
        k += 1;
    }
    out.set_dimensions(n, k).unwrap();
    out
}

#[test]
fn controller_qps_match_clarabel() {
    let fixtures = load();
    assert_eq!(fixtures.len(), 33);
    let mut solver = solver::<12, 48>();
    let (mut compared, mut merged_rows, mut most_active) = (0, 0, 0);
    for f in &fixtures {
        let qp = &f.one_sided;
        let sol = solver.solve(qp).clone();
        assert_solved(&f.name, qp, &sol, 1e-9);
        most_active = most_active.max(sol.active.len());
        let reference = clarabel(qp);
        assert_eq!(
            reference.status,
            clarabel::solver::SolverStatus::Solved,
            "{}",
            f.name
        );
        let xr = SVector::<f64, 12>::from_fn(|i, _| reference.x.get(i).copied().unwrap_or(0.0));
        let diff = rel_diff(sol.objective, qp.objective(&xr));
        assert!(diff <= 1e-9, "{}: objective differs by {diff:e}", f.name);
        let ours = strict_active_set(qp, &sol, 1e-6);
        if let (Some(ours), false) = (ours, reference.ambiguous) {
            assert_eq!(ours, reference.active, "{}: active set", f.name);
            compared += 1;
        }

        // The two-sided form: the same QP, fewer rows.
        let two = &f.two_sided;
        merged_rows += qp.m() - two.m();
        let sol2 = solver.solve(two).clone();
        assert_solved(&f.name, two, &sol2, 1e-9);
        let dx = (sol2.x - sol.x).amax() / sol.x.amax().max(1.0);
        assert!(dx <= 1e-9, "{}: two-sided form differs by {dx:e}", f.name);
        assert_eq!(sol2.active.len(), sol.active.len(), "{}", f.name);
    }
    eprintln!(
        "{} QPs, {compared} active sets compared, {merged_rows} row pairs merged, at most \
         {most_active} active rows",
        fixtures.len()
    );
    // The fixture has the push's QPs with 7 and 8 active rows, and the torque pairs.
    assert!(most_active >= 7);
    assert!(merged_rows >= 12 * fixtures.len());
    assert!(compared * 3 >= fixtures.len() * 2);
}

#[test]
fn warm_start_from_the_previous_tick() {
    let fixtures = load();
    let mut solver = solver::<12, 48>();
    let mut warm_iterations = 0;
    let mut cold_iterations = 0;
    let mut pairs = 0;
    for (i, f) in fixtures.iter().enumerate() {
        let Some(prev) = fixtures[..i]
            .iter()
            .rev()
            .find(|p| same_sequence(&p.name, &f.name))
        else {
            continue;
        };
        let last = solver.solve(&prev.one_sided).active;
        let cold = solver.solve(&f.one_sided).clone();
        let warm = solver.solve_warm(&f.one_sided, &last).clone();
        assert_eq!(warm.status, Status::Solved, "{}", f.name);
        assert_eq!(warm.warm_start, WarmStart::Used, "{}", f.name);
        let dx = (warm.x - cold.x).amax() / cold.x.amax().max(1.0);
        assert!(dx <= 1e-9, "{}: warm differs from cold by {dx:e}", f.name);
        assert!(warm.active.same_rows(&cold.active), "{}", f.name);
        warm_iterations += warm.iterations;
        cold_iterations += cold.iterations;
        pairs += 1;
    }
    eprintln!("{pairs} tick pairs: iterations warm {warm_iterations}, cold {cold_iterations}");
    assert!(pairs >= 20);
}

/// Whether two fixture names are the same run, plant and contact set.
fn same_sequence(a: &str, b: &str) -> bool {
    let key = |s: &str| {
        let p: Vec<&str> = s.split('/').collect();
        (p[0].to_string(), p[1].to_string(), p[3].to_string())
    };
    key(a) == key(b)
}
