//! The pseudo-inverse baseline of eq. (20-21) against the QP controller: on the paper's
//! standing push the baseline needs more friction than mu on the rigid plant and makes the
//! feet slide on the compliant plant, where the QP controller does neither.

use quadbal::report::Summary;
use quadbal::scenario::{run, ControllerKind, PlantKind, Scenario};

fn summary(name: &str, plant: PlantKind, controller: ControllerKind) -> Summary {
    let mut s = Scenario::resolve(name).unwrap();
    s.plant = plant;
    s.controller = controller;
    let r = run(&s).unwrap();
    Summary::new(&r.info, &r.samples)
}

#[test]
fn baseline_exceeds_the_friction_limit_on_the_rigid_plant_where_the_qp_does_not() {
    let qp = summary("standing-push", PlantKind::Rigid, ControllerKind::Qp);
    let pinv = summary(
        "standing-push",
        PlantKind::Rigid,
        ControllerKind::PseudoInverse,
    );
    let mu = qp.friction_coefficient;
    assert!(
        qp.max_friction_ratio <= mu * (1.0 + 1e-6),
        "{}",
        qp.max_friction_ratio
    );
    assert!(
        pinv.max_friction_ratio > 1.5 * mu,
        "{}",
        pinv.max_friction_ratio
    );
    assert!(pinv.slip_ticks > 0);
    assert!(!pinv.recovered && qp.recovered);
}

#[test]
fn baseline_slips_on_the_compliant_plant_where_the_qp_does_not() {
    let qp = summary("standing-push", PlantKind::Compliant, ControllerKind::Qp);
    let pinv = summary(
        "standing-push",
        PlantKind::Compliant,
        ControllerKind::PseudoInverse,
    );
    assert!(qp.max_foot_slip_m <= 0.001, "{}", qp.max_foot_slip_m);
    assert!(pinv.max_foot_slip_m > 0.01, "{}", pinv.max_foot_slip_m);
    assert!(!pinv.recovered && qp.recovered);
}

#[test]
fn baseline_fails_the_walking_push_on_both_plants() {
    for plant in [PlantKind::Rigid, PlantKind::Compliant] {
        let pinv = summary("walking-push", plant, ControllerKind::PseudoInverse);
        assert!(!pinv.recovered, "{plant:?}");
        assert!(
            pinv.max_friction_ratio > pinv.friction_coefficient * (1.0 + 1e-6)
                || pinv.max_foot_slip_m > 0.001,
            "{plant:?}: {} {}",
            pinv.max_friction_ratio,
            pinv.max_foot_slip_m
        );
    }
}
