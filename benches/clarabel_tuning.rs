//! The table behind the default Clarabel settings (`cargo bench -p quadbal --bench
//! clarabel_tuning`; a table, not a check, so a bench): for each variant, the median and 90th
//! percentile of the QP solve alone, Clarabel's iterations, the worst friction and COP
//! violations and how many of 300 solves the active-set polish made exact, on states with
//! three times the velocities of the accuracy tests (so that rows bind).

#[path = "../tests/controller/support.rs"]
mod support;

use quadbal::controller::{BalanceController, QpController, Settings};
use std::time::Instant;
use support::*;

fn run(label: &str, s: Settings) {
    let mut ctrl = QpController::new(dynamics(), s.clone()).unwrap();
    let d = dynamics();
    let mut rng = rng(99);
    let reference = at_rest();
    for set in [four_feet(), three_feet()] {
        let mut times = Vec::new();
        let mut iters = Vec::new();
        let mut worst_fric: f64 = -1.0;
        let mut worst_cop: f64 = -1.0;
        let mut polished = 0;
        for _ in 0..300 {
            let mut st = random_state(&mut rng);
            st.v *= 3.0;
            let cmd = ctrl.step(&st, &reference, set).unwrap();
            let t = Instant::now();
            ctrl.resolve_qp(set);
            times.push(t.elapsed().as_secs_f64() * 1e6);
            iters.push(cmd.iterations);
            polished += cmd.polished as usize;
            let e = eval(&d, set, &st);
            worst_fric = worst_fric.max(friction_violation(
                &cmd,
                s.friction_coefficient,
                s.friction_model,
            ));
            worst_cop = worst_cop.max(cop_violation(&e, set, &cmd, s.margin(set.n_stance())));
        }
        times.sort_by(|a, b| a.partial_cmp(b).unwrap());
        iters.sort();
        eprintln!("{label:40} {set:12} solve median {:6.1} us  p90 {:6.1}  iters med {} max {}  fric {:e} cop {:e} polished {}",
            times[times.len()/2], times[times.len()*9/10], iters[iters.len()/2], iters[iters.len()-1], worst_fric, worst_cop, polished);
    }
}

fn main() {
    let mut base = settings();
    // Clarabel's settings are the subject: the pyramid's QP on Clarabel, not the active-set
    // solver.
    base.solver.active_set = false;
    run("defaults (tol 1e-8, polish)", base.clone());
    let mut s = base.clone();
    s.solver.polish = false;
    run("no polish", s);
    let mut s = base.clone();
    s.solver.iterative_refinement = true;
    run("iterative refinement", s);
    let mut s = base.clone();
    s.solver.equilibrate = true;
    run("equilibration", s);
    for tol in [1e-9, 1e-7, 1e-6] {
        let mut s = base.clone();
        s.solver.tol_gap = tol;
        s.solver.tol_feas = tol;
        run(&format!("tol {tol:e}"), s);
    }
    for f in [0.995, 0.999] {
        let mut s = base.clone();
        s.solver.max_step_fraction = f;
        s.solver.tol_gap = 1e-8;
        s.solver.tol_feas = 1e-8;
        run(&format!("step {f} tol 1e-8"), s);
    }
    let mut s = base.clone();
    s.friction_model = quadbal::controller::FrictionModel::Cone;
    run("cone", s);
}
