//! The control tick on every shipped robot with the defaults for a real robot
//! (`Settings::for_model`: torque rows on, a minimum normal force, the friction margin), issue
//! 22's targets: criterion's medians, then a table of medians and 99th percentiles from the
//! ticks' own timings (criterion gives no percentiles).
//!
//! - cold: independent states near the stance that the robot can be in (the stance feet still:
//!   the stance legs' joint velocities from the base velocity through the foot Jacobians, so the
//!   slip reaction does not trigger), four feet and three (LF swinging); `cold` starts every
//!   solve from the unconstrained minimiser (`warm_start = false`), `prev` from the previous,
//!   unrelated state's active set (the defaults);
//! - warm: the robot's own standing push on the compliant plant, tick after tick at 1 kHz;
//! - Clarabel: the cold case with the active-set solver off (Clarabel and its polish);
//! - rows: the QP solve alone on the cold states' QPs, with every row, and with the torque and
//!   COP rows (never active there) left out, to measure what rows that never bind cost.
//!
//! `cargo bench -p quadbal --bench tick` (pin it: build with `--no-run`, then run the binary
//! under `taskset -c 1`; `-- --table-only` skips criterion).

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion};
use quadbal::controller::{BalanceController, QpController, Reference, Settings, State};
use quadbal::dynamics::{Dynamics, FootJacobians, VectorQ};
use quadbal::scenario::{run, PlantKind, Scenario};
use quadbal::{ContactSet, GeneratedDynamics, Leg};
use quadbal_qp::{Qp, Solver, Status};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N_STATES: usize = 1000;

/// A state near the stance `q0` with `contacts`' feet still (see the module doc): pose within
/// 2 cm / 0.05 rad, joints within 0.05 rad, base rates within 0.3, swing joints within 0.5.
fn consistent_state(
    d: &GeneratedDynamics,
    q0: &VectorQ,
    contacts: ContactSet,
    rng: &mut ChaCha8Rng,
) -> State {
    let mut q = *q0;
    let mut v = VectorQ::zeros();
    for i in 0..6 {
        q[i] += if i < 3 {
            rng.gen_range(-0.02..0.02)
        } else {
            rng.gen_range(-0.05..0.05)
        };
        v[i] = rng.gen_range(-0.3..0.3);
    }
    for i in 6..18 {
        q[i] += rng.gen_range(-0.05..0.05);
        v[i] = rng.gen_range(-0.5..0.5);
    }
    let mut jac = FootJacobians::zeros();
    d.foot_jacobians(&q, &mut jac);
    let vb = v.fixed_rows::<6>(0).into_owned();
    for leg in contacts.stance_legs() {
        let j = leg.index();
        let jb = jac.fixed_view::<3, 6>(3 * j, 0);
        let jl = jac
            .fixed_view::<3, 3>(3 * j, leg.first_coordinate())
            .into_owned();
        if let Some(vl) = jl.lu().solve(&(-(jb * vb))) {
            v.fixed_rows_mut::<3>(leg.first_coordinate()).copy_from(&vl);
        }
    }
    State { q, v }
}

struct Case {
    robot: &'static str,
    dynamics: GeneratedDynamics,
    reference: Reference,
    settings: Settings,
    four: Vec<State>,
    three: Vec<State>,
    trajectory: Vec<State>,
}

fn cases() -> Vec<Case> {
    quadbal::builtin::robot_names()
        .into_iter()
        .map(|robot| {
            let dynamics = quadbal::builtin::robot(robot).expect("a robot of the build");
            let model = dynamics.model().clone();
            let q0 = model.nominal_configuration();
            let mut rng = ChaCha8Rng::seed_from_u64(22);
            let four = (0..N_STATES)
                .map(|_| consistent_state(&dynamics, &q0, ContactSet::ALL, &mut rng))
                .collect();
            let three = ContactSet::ALL.without(Leg::LF);
            let three = (0..N_STATES)
                .map(|_| consistent_state(&dynamics, &q0, three, &mut rng))
                .collect();
            let mut scenario = Scenario::resolve("standing-push")
                .and_then(|s| s.with_robot(robot))
                .expect("the shipped scenario runs on every robot");
            scenario.plant = PlantKind::Compliant;
            let trajectory = run(&scenario)
                .expect("the standing push runs")
                .samples
                .iter()
                .map(|s| State { q: s.q, v: s.v })
                .collect();
            Case {
                robot,
                reference: Reference::at_rest(q0),
                settings: Settings::for_model(&model),
                dynamics,
                four,
                three,
                trajectory,
            }
        })
        .collect()
}

fn controller(case: &Case, edit: impl Fn(&mut Settings)) -> QpController<GeneratedDynamics> {
    let mut s = case.settings.clone();
    edit(&mut s);
    QpController::new(case.dynamics.clone(), s).expect("valid settings")
}

fn cold(s: &mut Settings) {
    s.solver.warm_start = false;
}
fn prev(_: &mut Settings) {}
fn clarabel(s: &mut Settings) {
    s.solver.warm_start = false;
    s.solver.active_set = false;
}

/// (label, settings, contact set, which states).
type Variant = (
    &'static str,
    fn(&mut Settings),
    ContactSet,
    fn(&Case) -> &Vec<State>,
);

fn variants() -> Vec<Variant> {
    let three = ContactSet::ALL.without(Leg::LF);
    vec![
        ("cold/4-feet", cold, ContactSet::ALL, |c| &c.four),
        ("prev/4-feet", prev, ContactSet::ALL, |c| &c.four),
        ("cold/3-feet", cold, three, |c| &c.three),
        ("prev/3-feet", prev, three, |c| &c.three),
        ("warm/trajectory", prev, ContactSet::ALL, |c| &c.trajectory),
        ("clarabel/4-feet", clarabel, ContactSet::ALL, |c| &c.four),
    ]
}

fn criterion_benches(c: &mut Criterion, cases: &[Case]) {
    let mut g = c.benchmark_group("tick");
    g.warm_up_time(Duration::from_millis(300));
    g.measurement_time(Duration::from_secs(1));
    for case in cases {
        for (label, edit, set, states) in variants() {
            let mut ctrl = controller(case, edit);
            let states = states(case);
            let mut next = 0;
            g.bench_function(BenchmarkId::new(label, case.robot), |b| {
                b.iter(|| {
                    let state = &states[next];
                    next = (next + 1) % states.len();
                    ctrl.step(black_box(state), &case.reference, set)
                        .expect("a tick")
                        .tau
                })
            });
        }
    }
    g.finish();
}

/// Median and 99th percentile (nearest rank) in µs of `f` over `states`, `rounds` times.
fn percentiles(rounds: usize, states: &[State], mut f: impl FnMut(&State)) -> (f64, f64) {
    let mut t = Vec::with_capacity(rounds * states.len());
    for _ in 0..rounds {
        for s in states {
            let start = Instant::now();
            f(s);
            t.push(start.elapsed().as_secs_f64() * 1e6);
        }
    }
    t.sort_by(f64::total_cmp);
    let at = |p: f64| t[((t.len() - 1) as f64 * p).round() as usize];
    (at(0.5), at(0.99))
}

/// The QP of the tick `ctrl` just computed, and the same without its torque and COP rows.
fn qp_pair(ctrl: &QpController<GeneratedDynamics>) -> (Qp<12, 36>, Qp<12, 36>) {
    let (contacts, qp) = ctrl
        .last_active_set_qp()
        .expect("the active-set solver ran");
    let full = qp.clone();
    // The row order of the two-sided form: F_z, COP, torque, pyramid.
    let p = contacts.n_stance();
    let pyramid = 4 * p;
    let fz = if ctrl.settings().min_normal_force > 0.0 {
        p
    } else {
        0
    };
    let m = full.m();
    let mut reduced = Qp::<12, 36>::new(12, fz + pyramid).expect("within capacity");
    reduced.h = full.h;
    reduced.g = full.g;
    for (dst, src) in (0..fz).chain(m - pyramid..m).enumerate() {
        reduced.a.set_row(dst, &full.a.row(src));
        reduced.l[dst] = full.l[src];
        reduced.u[dst] = full.u[src];
    }
    (full, reduced)
}

fn table(cases: &[Case]) {
    let rounds = 5;
    println!();
    println!("Per tick, µs, median / p99 over {rounds} rounds of {N_STATES} states (the trajectory: its 3,000 ticks, in order)");
    println!();
    print!("| robot |");
    for (label, ..) in variants() {
        print!(" {label} |");
    }
    println!(" torques off, cold/4-feet | QP alone, all rows | QP alone, no torque or COP rows | iterations cold 4-feet median / max |");
    print!("|---|");
    for _ in 0..variants().len() + 4 {
        print!("---:|");
    }
    println!();
    for case in cases {
        print!("| {} |", case.robot);
        for (_, edit, set, states) in variants() {
            let mut ctrl = controller(case, edit);
            let states = states(case);
            ctrl.step(&states[0], &case.reference, set).expect("a tick");
            let (m, p) = percentiles(rounds, states, |s| {
                black_box(
                    ctrl.step(black_box(s), &case.reference, set)
                        .expect("a tick"),
                );
            });
            print!(" {m:.2} / {p:.2} |");
        }
        let mut ctrl = controller(case, |s| {
            cold(s);
            s.torque_limits = false;
        });
        let (m, p) = percentiles(rounds, &case.four, |s| {
            black_box(
                ctrl.step(black_box(s), &case.reference, ContactSet::ALL)
                    .expect("a tick"),
            );
        });
        print!(" {m:.2} / {p:.2} |");
        // The QP solve alone, from cold, on each state's QP with and without the rows.
        let mut ctrl = controller(case, cold);
        let mut pairs = Vec::with_capacity(case.four.len());
        let mut iters = Vec::with_capacity(case.four.len());
        for s in &case.four {
            let cmd = ctrl
                .step(s, &case.reference, ContactSet::ALL)
                .expect("a tick");
            iters.push(cmd.active_set_iterations);
            pairs.push(qp_pair(&ctrl));
        }
        let mut solver = Solver::<12, 36>::new(quadbal_qp::Settings::default()).expect("defaults");
        for (label, pick) in [("all", 0usize), ("reduced", 1)] {
            let mut t = Vec::new();
            for _ in 0..rounds {
                for pair in &pairs {
                    let qp = if pick == 0 { &pair.0 } else { &pair.1 };
                    let start = Instant::now();
                    let st = black_box(solver.solve(black_box(qp))).status;
                    t.push(start.elapsed().as_secs_f64() * 1e6);
                    assert_eq!(st, Status::Solved, "{label}");
                }
            }
            t.sort_by(f64::total_cmp);
            let at = |p: f64| t[((t.len() - 1) as f64 * p).round() as usize];
            print!(" {:.2} / {:.2} |", at(0.5), at(0.99));
        }
        iters.sort_unstable();
        println!(" {} / {} |", iters[iters.len() / 2], iters[iters.len() - 1]);
    }
}

fn main() {
    let table_only = std::env::args().any(|a| a == "--table-only");
    let cases = cases();
    if !table_only {
        let mut c = Criterion::default().configure_from_args();
        criterion_benches(&mut c, &cases);
        c.final_summary();
    }
    table(&cases);
}
