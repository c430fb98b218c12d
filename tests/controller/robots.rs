//! The QP on every shipped robot (issue 10), with the defaults for a real robot (torque limits,
//! friction margin, COP margins scaled to the stance): on 100 seeded random states near each
//! robot's nominal stance, with four and with three feet, every force inside the friction
//! pyramid of mu (1 - margin) with F_z >= 0, the COP inside its margin rows, every torque within
//! the model's limits, the dynamics rows satisfied and the torques reproducing the planned
//! accelerations, all checked against that robot's numeric dynamics.

use crate::support::*;
use quadbal::controller::{BalanceController, QpController, Reference, Settings, TickStatus};
use quadbal::{ContactSet, Leg, NumericDynamics};

#[test]
fn the_qp_keeps_its_constraints_on_every_robot() {
    for robot in quadbal::builtin::robot_names() {
        let model = quadbal::builtin::robot_model(robot).unwrap();
        let settings = Settings::for_model(&model);
        let mut ctrl =
            QpController::new(quadbal::builtin::robot(robot).unwrap(), settings.clone()).unwrap();
        let numeric = NumericDynamics::new(model.clone());
        let q0 = model.nominal_configuration();
        let reference = Reference::at_rest(q0);
        let mu = settings.friction_coefficient * (1.0 - settings.friction_margin);
        let mut rng = rng(11);
        for contacts in [ContactSet::ALL, ContactSet::ALL.without(Leg::LF)] {
            let margin = settings.margin(contacts.n_stance());
            for n in 0..100 {
                let state = random_state_near(&q0, &mut rng);
                let tag = format!("{robot}, {contacts}, case {n}");
                let cmd = ctrl.step(&state, &reference, contacts).unwrap();
                assert!(
                    matches!(cmd.status, TickStatus::Solved),
                    "{tag}: {:?}",
                    cmd.status
                );
                let e = eval(&numeric, contacts, &state);
                let fric = friction_violation(&cmd, mu, settings.friction_model);
                assert!(
                    fric <= 1e-7 * model.total_mass(),
                    "{tag}: friction by {fric:e} N"
                );
                let cop = cop_violation(&e, contacts, &cmd, margin);
                assert!(cop <= 1e-7, "{tag}: COP outside a margin row by {cop:e} m");
                let dynres = dynamics_residual(&e, contacts, &cmd);
                assert!(dynres <= 1e-8, "{tag}: dynamics rows residual {dynres:e}");
                let qdd = plant_acceleration(&e, &cmd);
                let err = (qdd - cmd.qdd).norm() / cmd.qdd.norm().max(1.0);
                assert!(err <= 1e-8, "{tag}: the torques give qdd off by {err:e}");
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
