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

/// The pseudo-inverse standing push on the compliant plant stops at 0.684 s on a singular
/// stance leg.
#[test]
fn a_stopped_run_says_when_and_why() {
    let s = summary(
        "standing-push",
        PlantKind::Compliant,
        ControllerKind::PseudoInverse,
    );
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
