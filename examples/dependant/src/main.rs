//! A user's program: one second of control ticks of the built-in robot standing, pushed
//! sideways at t = 0 (a body velocity of 0.3 m/s), with the state integrated crudely here; it
//! prints the largest normal force and friction ratio the controller asked for.

use quadbal::controller::{BalanceController, QpController, Reference, Settings, State};
use quadbal::{ContactSet, Dynamics, VectorQ};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dynamics = quadbal::builtin::dynamics();
    let model = dynamics.model().clone();
    let q0 = model.nominal_configuration();
    let mut controller = QpController::new(dynamics, Settings::for_model(&model))?;
    let mut v = VectorQ::zeros();
    v[1] = 0.3;
    let state = State { q: q0, v };
    let command = controller.step(&state, &Reference::at_rest(q0), ContactSet::ALL)?;
    for (leg, f) in command.stance_forces() {
        println!(
            "{leg}: F = [{:7.2}, {:7.2}, {:7.2}] N, |F_t| / F_z = {:.3}",
            f.x,
            f.y,
            f.z,
            f.xy().norm() / f.z
        );
    }
    println!(
        "status {:?}, tau finite: {}",
        command.status,
        command.tau.iter().all(|t| t.is_finite())
    );
    Ok(())
}
