//! The active-set solver against Clarabel on the controller's own QPs (issue 22): on every
//! shipped robot, every contact set with two or more feet, and seeded states the robot can be
//! in near its stance (stance feet still), with the defaults for a real robot
//! (`Settings::for_model`: torque rows, a minimum normal force, the friction margin), each
//! tick's primary QP is solved again by Clarabel at tight tolerances. The tick's solution
//! (cold, and warm from the previous state's active set) must be certified (`Solved`), its
//! objective within 1e-9 relative of Clarabel's (and never above it by more), its KKT
//! conditions hold to 1e-9 in the QP's scaled units, and the command keep the force, COP and
//! torque constraints. A tick the active-set solver finds infeasible must be one Clarabel finds
//! infeasible too. Prints the iteration counts (`--nocapture`).

use crate::support::*;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT,
};
use quadbal::controller::{
    BalanceController, DenseProblem, QpController, QpSolvers, Reference, Settings, TickStatus,
};
use quadbal::{ContactSet, Leg, NumericDynamics};

/// Clarabel on the dense QP (nonnegative rows only: the pyramid), at tolerances far below the
/// comparison's. Its status and objective.
fn clarabel(d: &DenseProblem) -> (SolverStatus, f64) {
    let n = d.p.nrows();
    let m = d.a.nrows();
    let mut p = d.p.clone();
    for j in 0..n {
        for i in j + 1..n {
            p[(i, j)] = 0.0;
        }
    }
    let pm = CscMatrix::from(
        p.row_iter()
            .map(|r| r.iter().copied().collect::<Vec<_>>())
            .collect::<Vec<_>>()
            .as_slice(),
    );
    let am = CscMatrix::from(
        d.a.row_iter()
            .map(|r| r.iter().copied().collect::<Vec<_>>())
            .collect::<Vec<_>>()
            .as_slice(),
    );
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        max_iter: 200,
        ..DefaultSettings::default()
    };
    let q: Vec<f64> = d.q.iter().copied().collect();
    let b: Vec<f64> = d.b.iter().copied().collect();
    let mut solver =
        DefaultSolver::new(&pm, &q, &am, &b, &[NonnegativeConeT(m)], settings).unwrap();
    solver.solve();
    (solver.solution.status, solver.solution.obj_val)
}

fn objective(d: &DenseProblem) -> f64 {
    0.5 * (d.x.transpose() * &d.p * &d.x)[0] + d.q.dot(&d.x)
}

/// The KKT residuals of (x, z) in Clarabel's form A x <= b, P x + q + A^T z = 0, z >= 0, each
/// over the magnitude of its terms floored at 1 (as quadbal-qp's `KktResidual`).
fn kkt(d: &DenseProblem) -> f64 {
    let ax = &d.a * &d.x;
    let axa = d.a.abs() * d.x.abs();
    let r = &d.p * &d.x + &d.q + d.a.transpose() * &d.z;
    let mag = d.p.abs() * d.x.abs() + d.q.abs() + d.a.transpose().abs() * d.z.abs();
    let stationarity = r.abs().max() / mag.max().max(1.0);
    let y_scale = d.z.abs().max().max(1.0);
    let mut worst = stationarity;
    for i in 0..d.a.nrows() {
        let scale = axa[i].max(1.0);
        worst = worst.max((ax[i] - d.b[i]).max(0.0) / scale);
        worst = worst.max((-d.z[i]).max(0.0) / y_scale);
        worst = worst.max((d.z[i] * (d.b[i] - ax[i])).abs() / (y_scale * scale));
    }
    worst
}

/// States per robot and contact set: 40 in `cargo test`; `QUADBAL_QP_STATES` for a longer run
/// (`QUADBAL_QP_STATES=2000 cargo test --release --test controller active_set_vs_clarabel --
/// --nocapture` compares 220,000 QPs in a few minutes).
fn states_per_set() -> usize {
    std::env::var("QUADBAL_QP_STATES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40)
}

#[test]
fn the_active_set_solver_finds_clarabels_optimum_on_the_controllers_qps() {
    let states_per_set = states_per_set();
    let mut iterations_cold = Vec::new();
    let mut iterations_warm = Vec::new();
    let (mut compared, mut infeasible, mut clarabel_short) = (0, 0, 0);
    let mut worst_objective: f64 = 0.0;
    let mut worst_kkt: f64 = 0.0;
    for robot in quadbal::builtin::robot_names() {
        let model = quadbal::builtin::robot_model(robot).unwrap();
        let settings = Settings::for_model(&model);
        let mut cold_settings = settings.clone();
        cold_settings.solver.warm_start = false;
        let dynamics = quadbal::builtin::robot(robot).unwrap();
        let mut cold = QpController::new(dynamics.clone(), cold_settings).unwrap();
        let mut warm = QpController::new(dynamics.clone(), settings.clone()).unwrap();
        let numeric = NumericDynamics::new(model.clone());
        let q0 = model.nominal_configuration();
        let reference = Reference::at_rest(q0);
        let mu = settings.friction_coefficient * (1.0 - settings.friction_margin);
        let mut rng = rng(22);
        for contacts in ContactSet::all().filter(|c| c.n_stance() >= 2) {
            let margin = settings.margin(contacts.n_stance());
            for n in 0..states_per_set {
                let state = consistent_state_near(&dynamics, &q0, contacts, &mut rng);
                for (ctrl, warm_start) in [(&mut cold, false), (&mut warm, true)] {
                    let tag = format!("{robot}, {contacts}, case {n}, warm start {warm_start}");
                    let cmd = ctrl.step(&state, &reference, contacts).unwrap();
                    let d = ctrl.last_qp(contacts, false).unwrap();
                    let (status, obj) = clarabel(&d);
                    if let TickStatus::SolvedRelaxed(_) = cmd.status {
                        assert_eq!(cmd.solvers, QpSolvers::ActiveSetThenClarabel, "{tag}");
                        assert!(
                            matches!(
                                status,
                                SolverStatus::PrimalInfeasible
                                    | SolverStatus::AlmostPrimalInfeasible
                            ),
                            "{tag}: the active-set solver says infeasible, Clarabel {status:?}"
                        );
                        infeasible += 1;
                        continue;
                    }
                    assert_eq!(cmd.status, TickStatus::Solved, "{tag}");
                    assert_eq!(cmd.solvers, QpSolvers::ActiveSet, "{tag}");
                    if warm_start {
                        iterations_warm.push(cmd.active_set_iterations);
                    } else {
                        iterations_cold.push(cmd.active_set_iterations);
                    }
                    let r = kkt(&d);
                    worst_kkt = worst_kkt.max(r);
                    assert!(r <= 1e-9, "{tag}: KKT residual {r:e}");
                    let ours = objective(&d);
                    if status == SolverStatus::Solved {
                        let rel = (ours - obj) / obj.abs().max(1.0);
                        worst_objective = worst_objective.max(rel.abs());
                        assert!(
                            rel.abs() <= 1e-9,
                            "{tag}: objective {ours} vs Clarabel's {obj}"
                        );
                        compared += 1;
                    } else {
                        // Clarabel stopping short at 1e-12 (AlmostSolved): the KKT
                        // certificate above is the check.
                        clarabel_short += 1;
                    }
                    let fric = friction_violation(&cmd, mu, settings.friction_model);
                    assert!(
                        fric <= 1e-9 * model.total_mass(),
                        "{tag}: friction by {fric:e} N"
                    );
                    // The COP rows recomputed from the feet (a polygon's edges; two feet have
                    // end caps instead, which the KKT check above covers).
                    if contacts.n_stance() >= 3 {
                        let e = eval(&numeric, contacts, &state);
                        let cop = cop_violation(&e, contacts, &cmd, margin);
                        assert!(cop <= 1e-9, "{tag}: COP outside a margin row by {cop:e} m");
                    }
                    for (leg, f) in cmd.stance_forces() {
                        assert!(
                            f.z >= settings.min_normal_force - 1e-7,
                            "{tag}: {leg} F_z {}",
                            f.z
                        );
                    }
                    for leg in Leg::ALL {
                        for j in 0..3 {
                            let tau = cmd.tau[3 * leg.index() + j];
                            let limit = model.legs[leg.index()].torque_limits[j];
                            assert!(
                                tau.abs() <= limit * (1.0 + 1e-9),
                                "{tag}: {leg} joint {j} tau {tau}"
                            );
                        }
                    }
                }
            }
        }
    }
    let stats = |v: &mut Vec<u32>| {
        v.sort_unstable();
        (v[v.len() / 2], v[(v.len() * 99) / 100], v[v.len() - 1])
    };
    let (c50, c99, cmax) = stats(&mut iterations_cold);
    let (w50, w99, wmax) = stats(&mut iterations_warm);
    eprintln!(
        "{compared} QPs compared with Clarabel (max objective difference {worst_objective:.1e} \
         relative, max KKT residual {worst_kkt:.1e}), {clarabel_short} certified by KKT alone \
         (Clarabel short of 1e-12), {infeasible} infeasible on both; active-set iterations cold \
         median {c50} p99 {c99} max {cmax}, warm from the previous state's set median {w50} \
         p99 {w99} max {wmax}"
    );
    assert!(compared > 1000, "{compared}");
}
