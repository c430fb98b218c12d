//! The one-line verdict says when and why a run stopped, gives QP timing only for the QP
//! controller, and never prints "-0.0"; the summary carries the stop time for the plots.

use quadbal::report::Summary;
use quadbal::scenario::{run, ControllerKind, PlantKind, Scenario};

fn summary(name: &str, plant: PlantKind, controller: ControllerKind) -> Summary {
    let mut s = Scenario::resolve(name).unwrap();
    s.plant = plant;
    s.controller = controller;
    let r = run(&s).unwrap();
    Summary::new(&r.info, &r.samples)
}

/// The pseudo-inverse standing push on the compliant plant, with strict errors, stops at
/// 0.684 s on a singular stance leg.
#[test]
fn a_stopped_run_says_when_and_why() {
    let mut scenario = Scenario::resolve("standing-push").unwrap();
    scenario.plant = PlantKind::Compliant;
    scenario.controller = ControllerKind::PseudoInverse;
    scenario.controller_settings.strict = Some(true);
    let r = run(&scenario).unwrap();
    let s = Summary::new(&r.info, &r.samples);
    let v = s.verdict();
    let stop = s.stopped_at_s.expect("the run stops early");
    assert!((stop - 0.684).abs() < 1e-9, "{stop}");
    assert!((s.duration_s - stop).abs() < 1e-9, "{}", s.duration_s);
    assert!(
        v.contains("NOT recovered, the run stopped early (controller at t = 0.684 s: stance leg"),
        "{v}"
    );
    assert!(v.contains("is singular"), "{v}");
    assert!(!v.contains("QP"), "{v}");
    assert!(v.contains("controller tick median"), "{v}");
    assert!(!v.contains("-0.0"), "{v}");
    assert!(
        s.to_json().contains("\"stopped_at_s\": 0.684"),
        "{}",
        s.to_json()
    );
}

/// Without strict errors the same run holds on the ticks whose stance leg is singular, goes on
/// to its end, and the verdict counts the holds.
#[test]
fn a_run_with_singular_leg_holds_goes_on_and_counts_them() {
    let s = summary(
        "standing-push",
        PlantKind::Compliant,
        ControllerKind::PseudoInverse,
    );
    assert_eq!(s.stopped_at_s, None);
    let holds = s.qp_status.singular_leg_hold;
    assert!(holds > 0, "{}", s.to_json());
    let v = s.verdict();
    assert!(
        v.contains(&format!("NOT recovered, {holds} singular-leg hold tick")),
        "{v}"
    );
    assert!(s
        .to_json()
        .contains(&format!("\"singular_leg_hold\": {holds}")));
}

/// The baseline's oblique push on the compliant plant ends with the robot on its side: the run
/// stops there, saying so, instead of integrating a falling (and then diverging) robot.
#[test]
fn a_fallen_robot_stops_the_run() {
    let s = summary(
        "oblique-push",
        PlantKind::Compliant,
        ControllerKind::PseudoInverse,
    );
    let stop = s.stopped_at_s.expect("the run stops early");
    let v = s.verdict();
    assert!(
        v.contains(&format!("the robot fell at t = {stop:.3} s")),
        "{v}"
    );
    // The record ends on the last tick before the fall: sane numbers, no divergence.
    assert!(s.max_position_error_m < 1.0, "{}", s.max_position_error_m);
    assert!(s.max_angle_error_rad <= quadbal::scenario::simulation::FALL_TILT + 0.1);
}

#[test]
fn a_finished_qp_run_has_qp_timing_and_no_stop() {
    let s = summary("standing-push", PlantKind::Rigid, ControllerKind::Qp);
    let v = s.verdict();
    assert_eq!(s.stopped_at_s, None);
    assert!(v.contains(": recovered ("), "{v}");
    assert!(v.contains("QP median"), "{v}");
    assert!(!v.contains("stopped"), "{v}");
    assert!(!v.contains("-0.0"), "{v}");
}
