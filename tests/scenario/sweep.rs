//! The capability map: bisection on the push force finds the recovery limit, and the QP
//! controller's limit is above the paper's 200 N push and above the pseudo-inverse baseline's.

use quadbal::scenario::ControllerKind;
use quadbal::sweep::{sweep, to_csv, SweepConfig, SweepError};

#[test]
fn qp_recovers_from_larger_pushes_than_the_baseline() {
    let mut config = SweepConfig::new().unwrap();
    config.cases.truncate(1); // standing
    config.directions = 2; // +x and -x
    config.max_force = 800.0;
    config.resolution = 50.0;
    config.validate().unwrap();
    let points = sweep(&config, &|_, _| {}).unwrap();
    assert_eq!(points.len(), 4);
    for dir in [0.0, 180.0] {
        let at = |c: ControllerKind| {
            points
                .iter()
                .find(|p| p.controller == c.name() && (p.direction_deg - dir).abs() < 1e-9)
                .unwrap()
        };
        let (qp, pinv) = (at(ControllerKind::Qp), at(ControllerKind::PseudoInverse));
        assert!(
            qp.max_force_n >= 200.0,
            "the QP must recover the paper's push: {qp:?}"
        );
        assert!(
            qp.failed_at_n.is_some(),
            "800 N for 0.1 s is more than any controller can take"
        );
        assert!(
            qp.failed_at_n.unwrap() - qp.max_force_n <= 50.0,
            "bracket width {qp:?}"
        );
        assert!(
            pinv.max_force_n < qp.max_force_n,
            "baseline {pinv:?} vs QP {qp:?}"
        );
    }
    let csv = to_csv(&points);
    assert_eq!(csv.lines().count(), 5);
    assert!(csv.starts_with("case,controller,direction_deg,max_force_n,failed_at_n,runs\n"));
}

#[test]
fn bad_sweep_settings_are_refused() {
    let mut config = SweepConfig::new().unwrap();
    config.directions = 0;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::NoDirections);
    assert!(e.to_string().starts_with("directions"), "{e}");
    let mut config = SweepConfig::new().unwrap();
    config.resolution = -1.0;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::Resolution(-1.0));
    assert!(e.to_string().starts_with("resolution"), "{e}");
    for bad in [0.0, -1e-4, f64::NAN] {
        let mut config = SweepConfig::new().unwrap();
        config.cases[0].scenario.physics.compliant_substep = bad;
        let e = config.validate().unwrap_err();
        assert!(
            matches!(&e, SweepError::Substep { substep, .. } if substep.to_bits() == bad.to_bits()),
            "{e:?}"
        );
        assert!(e.to_string().contains("compliant_substep"), "{e}");
    }
    let mut config = SweepConfig::new().unwrap();
    config.cases[0].scenario.push = None;
    let e = config.validate().unwrap_err();
    assert!(matches!(e, SweepError::NoPush { .. }), "{e:?}");
    assert!(e.to_string().starts_with("cases"), "{e}");
}
