//! The robustness map's probes: a +10 kg payload is within what the controller with the new
//! terms survives on all three pushes and beyond what it survives without them; every kind
//! at magnitude 0 is the exact model; the CSV has one row per point.

use quadbal::robustness::{first_failure, to_csv, Kind, RobustnessPoint, Variant};
use quadbal::scenario::{PlantKind, Scenario};

#[test]
fn a_payload_probe_separates_the_variants() {
    let (with, runs) =
        first_failure(Kind::Payload, Variant::With, 10.0, PlantKind::Compliant).unwrap();
    assert_eq!(with, None);
    assert_eq!(runs, 3);
    let (without, runs) =
        first_failure(Kind::Payload, Variant::Without, 10.0, PlantKind::Compliant).unwrap();
    assert_eq!(without, Some("standing-push"));
    assert_eq!(runs, 1);
}

#[test]
fn magnitude_zero_is_the_exact_model() {
    for kind in Kind::ALL {
        let mut s = Scenario::resolve("standing-push").unwrap();
        kind.apply(0.0, &mut s);
        assert!(s.perturbation.is_none(), "{kind:?}");
        assert_eq!(s.sensors.noise.base_linear_velocity, 0.0, "{kind:?}");
        assert_eq!(s.sensors.delay_ticks, 0, "{kind:?}");
        assert!(kind.max() > kind.resolution(), "{kind:?}");
    }
    let mut s = Scenario::resolve("standing-push").unwrap();
    Kind::Delay.apply(0.0204, &mut s);
    assert_eq!(s.sensors.delay_ticks, 20);
}

#[test]
fn the_csv_has_a_row_per_point() {
    let p = RobustnessPoint {
        kind: Kind::ComX,
        variant: Variant::With,
        largest: 0.039,
        failed_at: Some(0.041),
        failed_push: Some("walking-push"),
        runs: 22,
    };
    let csv = to_csv(&[
        p.clone(),
        RobustnessPoint {
            failed_at: None,
            failed_push: None,
            ..p
        },
    ]);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "kind,unit,variant,largest,failed_at,failed_push,runs"
    );
    assert_eq!(lines[1], "com-x,m,with,0.039,0.041,walking-push,22");
    assert_eq!(lines[2], "com-x,m,with,0.039,,,22");
}
