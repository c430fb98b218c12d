//! Every shipped robot balances (issue 10): the paper's three scenarios, their pushes scaled by
//! each robot's weight (0.41 m g for 0.1 s) and the crawl by its standing height, recover on
//! both plants by the recovery criteria (docs/method.md, section 6) (back within 5 mm and 0.01 rad within 2 s, no foot slipping
//! more than 1 mm, no lift-off, no force outside the friction cone), with the controller's
//! defaults for a real robot (the model's torque limits, a 0.1 friction margin), and no tick
//! commands a torque above the model's limits.

use quadbal::report::Summary;
use quadbal::scenario::{run, ControllerKind, PlantKind, Scenario};

#[test]
fn the_papers_scenarios_recover_on_every_robot_and_plant() {
    let mut failures = Vec::new();
    for robot in quadbal::builtin::robot_names() {
        for name in ["standing-push", "oblique-push", "walking-push"] {
            for plant in [PlantKind::Rigid, PlantKind::Compliant] {
                let mut s = Scenario::resolve(name).unwrap().with_robot(robot).unwrap();
                s.plant = plant;
                s.controller = ControllerKind::Qp;
                let r = run(&s).unwrap();
                let sum = Summary::new(&r.info, &r.samples);
                if !sum.recovered {
                    failures.push(format!(
                        "{robot} {name} {plant:?}: {:?}",
                        sum.not_recovered_because
                    ));
                }
                // Torque limits on: no tick commanded more than the model's limits (the QP's
                // rows hold to its tolerance, relative to the limit).
                if sum.max_torque_ratio > 1.0 + 1e-6 {
                    failures.push(format!(
                        "{robot} {name} {plant:?}: a torque of {} times its limit",
                        sum.max_torque_ratio
                    ));
                }
                // The push acted with the robot's weight: 0.41 m g along its direction.
                let weight = r.info.push_force.norm() / (s.push.unwrap().force.newtons(1.0).norm());
                let model = quadbal::builtin::robot_model(robot).unwrap();
                let expected = model.total_mass() * model.gravity;
                assert!(
                    (weight - expected).abs() <= 1e-9 * expected,
                    "{robot} {name}: pushed as if it weighed {weight} N, not {expected} N"
                );
            }
        }
    }
    assert!(
        failures.is_empty(),
        "not recovered:\n{}",
        failures.join("\n")
    );
}

#[test]
fn an_unknown_robot_is_refused_with_the_list() {
    let e = Scenario::resolve("standing-push")
        .unwrap()
        .with_robot("spot")
        .unwrap_err()
        .to_string();
    assert!(e.contains("field `robot`"), "{e}");
    assert!(
        e.contains("unknown robot `spot` (this build has: anymal_c, go1, hyq, solo12, starleth)"),
        "{e}"
    );
}
