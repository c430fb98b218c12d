//! The control tick's wall time with the real-robot terms (issue 14: the minimum normal force
//! rows, the slip reaction, the integral and the filter of the `Robust` wrapper) against the
//! same controller without them: `cargo bench -p quadbal --bench robust_terms` prints the table
//! (timing is not a check, so a bench).

use std::time::Instant;

#[path = "../tests/controller/support.rs"]
mod support;

use quadbal::controller::{
    BalanceController, IntegralSettings, QpController, Robust, Settings, SlipSettings, State,
};
use quadbal::GeneratedDynamics;
use support::*;

fn median_us<C: BalanceController>(ctrl: &mut C, states: &[State]) -> f64 {
    let reference = at_rest();
    let mut times = Vec::with_capacity(states.len() * 20);
    for set in [four_feet(), three_feet()] {
        ctrl.step(&states[0], &reference, set).unwrap();
        for _ in 0..20 {
            for s in states {
                let t = Instant::now();
                std::hint::black_box(ctrl.step(s, &reference, set).unwrap());
                times.push(t.elapsed().as_secs_f64() * 1e6);
            }
        }
    }
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    let mut rng = rng(5);
    let random: Vec<State> = (0..64).map(|_| random_state(&mut rng)).collect();
    // The bench's slow trajectory: the body swaying 1 cm at 1 Hz, ticks at 1 kHz.
    let nominal = nominal();
    let sway: Vec<State> = (0..1000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let w = 2.0 * std::f64::consts::PI;
            let mut s = State {
                q: nominal,
                v: quadbal::VectorQ::zeros(),
            };
            s.q[0] += 0.01 * (w * t).sin();
            s.v[0] = 0.01 * w * (w * t).cos();
            s
        })
        .collect();
    let new = Settings::for_model(&model());
    let old = Settings {
        integral: IntegralSettings {
            gain: [0.0; 6],
            ..Default::default()
        },
        min_normal_force: 0.0,
        slip: SlipSettings {
            speed: 0.0,
            ..Default::default()
        },
        ..new.clone()
    };
    let generated = || GeneratedDynamics::new(model()).unwrap();
    println!("| states | without the new terms (us) | with them (us) | ratio |");
    println!("|---|---:|---:|---:|");
    for (label, states) in [("random", &random), ("sway", &sway)] {
        let mut a = QpController::new(generated(), old.clone()).unwrap();
        let qp = QpController::new(generated(), new.clone()).unwrap();
        let mut b = Robust::new(qp, &new, 1e-3);
        // Interleaved, three rounds each, the best median of each.
        let (mut ta, mut tb) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..3 {
            ta = ta.min(median_us(&mut a, states));
            tb = tb.min(median_us(&mut b, states));
        }
        println!("| {label} | {ta:.2} | {tb:.2} | {:.3} |", tb / ta);
    }
}
