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

#[test]
fn sweep_sizes_and_resolutions_are_bounded() {
    use quadbal::bounds;
    // The fuzz's reproducers: a job list of 1e12 directions, a bisection below float spacing.
    let mut config = SweepConfig::new().unwrap();
    config.directions = 1_000_000_000_000;
    config.max_force = 400.0;
    config.resolution = 150.0;
    config.threads = 1;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::TooManyDirections(1_000_000_000_000));
    assert!(e.to_string().contains("360"), "{e}");

    let mut config = SweepConfig::new().unwrap();
    config.directions = 1;
    config.max_force = 400.0;
    config.resolution = 1e-300;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::Resolution(1e-300));

    let mut config = SweepConfig::new().unwrap();
    config.directions = bounds::MAX_DIRECTIONS;
    config.cases.push(config.cases[0].clone());
    config.cases.push(config.cases[0].clone());
    let e = config.validate().unwrap_err();
    assert!(matches!(e, SweepError::TooManyPoints(_)), "{e:?}");

    let mut config = SweepConfig::new().unwrap();
    config.max_force = 1e9;
    assert_eq!(config.validate().unwrap_err(), SweepError::MaxForce(1e9));

    let mut config = SweepConfig::new().unwrap();
    config.threads = 0;
    assert_eq!(config.validate().unwrap_err(), SweepError::Threads(0));
}

#[test]
fn a_substep_longer_than_the_control_period_is_refused_as_by_the_scenario_file() {
    // Issue 12 item 5: `sweep --substep 0.01` ran at 1 ms; the scenario file's rule now holds.
    for bad in [0.01, 1e-9] {
        let mut config = SweepConfig::new().unwrap();
        config.cases[0].scenario.physics.compliant_substep = bad;
        let e = config.validate().unwrap_err();
        let file_rule =
            quadbal::scenario::file::check_substep(bad, config.cases[0].scenario.control_period())
                .unwrap_err();
        assert!(
            matches!(&e, SweepError::Substep { reason, .. } if *reason == file_rule),
            "{e:?}"
        );
    }
}
