//! Joint torque limits as QP rows (tau is affine in the QP variables): with limits tight
//! enough to bind, every torque stays within its limit while the friction and dynamics rows
//! still hold.

use crate::support::*;
use quadbal::controller::{BalanceController, QpController, TickStatus};
use quadbal::{Model, NumericDynamics};

#[test]
fn torques_stay_within_tight_limits() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml");
    let text = std::fs::read_to_string(path).unwrap().replace(
        "torque_limits = [60.0, 60.0, 60.0]",
        "torque_limits = [12.0, 12.0, 12.0]",
    );
    let model = Model::from_toml_str(&text, path).unwrap();
    let mut s = settings();
    s.torque_limits = true;
    let mut with = QpController::new(NumericDynamics::new(model.clone()), s.clone()).unwrap();
    let mut without = QpController::new(NumericDynamics::new(model), settings()).unwrap();
    let d = dynamics();
    let mut rng = rng(51);
    let mut binding = 0;
    for n in 0..100 {
        let state = random_state(&mut rng);
        for set in [four_feet(), three_feet()] {
            let free = without.step(&state, &at_rest(), set).unwrap();
            let cmd = with.step(&state, &at_rest(), set).unwrap();
            if free.tau.amax() > 12.0 {
                binding += 1;
            }
            assert_eq!(cmd.status, TickStatus::Solved, "case {n} {set}");
            let worst = cmd.tau.amax();
            assert!(worst <= 12.0 + 1e-6, "case {n} {set}: |tau| = {worst}");
            let e = eval(&d, set, &state);
            assert!(dynamics_residual(&e, set, &cmd) <= 1e-8);
            assert!(friction_violation(&cmd, s.friction_coefficient, s.friction_model) <= 1e-7);
            let qdd = plant_acceleration(&e, &cmd);
            assert!((qdd - cmd.qdd).norm() <= 1e-8 * cmd.qdd.norm().max(1.0));
        }
    }
    assert!(
        binding > 50,
        "the limits should bind often ({binding} of 200)"
    );
}
