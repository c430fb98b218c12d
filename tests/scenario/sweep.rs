//! The capability map: bisection on the push (in robot weights) finds the recovery limit, the
//! QP controller's limit is above the paper's 200 N push and above the pseudo-inverse
//! baseline's; the walking case pushes across the swing; shards merged are the one run.

use quadbal::scenario::ControllerKind;
use quadbal::sweep::{
    from_csv, merge, sweep, to_csv, Case, CaseRecord, ConfigRecord, MergeError, Part, Shard,
    SweepConfig, SweepError, SweepPoint, SweepRecord, HEADER, VERSION,
};

/// The paper's 200 N push on its robot, in weights.
const PAPER_PUSH: f64 = 0.4077471967380224;

#[test]
fn qp_recovers_from_larger_pushes_than_the_baseline() {
    let mut config = SweepConfig::new().unwrap();
    config.cases.truncate(1); // standing
    config.directions = 2; // +x and -x
    config.max_push = 1.6;
    config.resolution = 0.1;
    config.validate().unwrap();
    let points = sweep(&config, None, &|_, _| {}).unwrap();
    assert_eq!(points.len(), 4);
    for dir in [0.0, 180.0] {
        let at = |c: ControllerKind| {
            points
                .iter()
                .find(|p| p.point.controller == c && p.point.direction_deg == dir)
                .unwrap()
        };
        let (qp, pinv) = (at(ControllerKind::Qp), at(ControllerKind::PseudoInverse));
        assert!(
            qp.max_push >= PAPER_PUSH,
            "the QP must recover the paper's push: {qp:?}"
        );
        let failed = qp
            .failed_at
            .expect("1.6 weights for 0.1 s is more than any controller can take");
        assert!(failed - qp.max_push <= 0.1, "bracket width {qp:?}");
        assert!(
            pinv.max_push < qp.max_push,
            "baseline {pinv:?} vs QP {qp:?}"
        );
        assert_eq!(
            qp.weight_n,
            quadbal::bounds::builtin_weight_and_diagonal().0
        );
        assert_eq!(qp.max_push_n(), qp.max_push * qp.weight_n);
    }
    let csv = to_csv(&points);
    assert_eq!(csv.lines().count(), 5);
    assert!(csv.starts_with(&format!("{HEADER}\n")));
    assert_eq!(from_csv(&csv).unwrap(), points, "the CSV reads back");
}

#[test]
fn the_walking_case_pushes_across_the_swing_and_ends_before_touch_down() {
    let config = SweepConfig::new().unwrap();
    let walking = &config.cases[1];
    assert_eq!(walking.name, "walking");
    // LF swings 0.4-1.0 s: a 0.1 s push centred in each quarter of the swing.
    assert_eq!(walking.push_starts, [0.425, 0.575, 0.725, 0.875]);
    assert_eq!(config.cases[0].push_starts, [0.5]);
    assert_eq!(config.point_count(), 2 * (1 + 4) * 16);
    let one = Case::across_swing("w", walking.scenario.clone(), 1).unwrap();
    assert_eq!(one.push_starts, [0.65]);
    let e = Case::across_swing("s", config.cases[0].scenario.clone(), 4).unwrap_err();
    assert!(matches!(e, SweepError::NoSwing { .. }), "{e:?}");
    let e = Case::across_swing("w", walking.scenario.clone(), 0).unwrap_err();
    assert!(e.to_string().starts_with("push_starts"), "{e}");
}

#[test]
fn bad_sweep_settings_are_refused() {
    let mut config = SweepConfig::new().unwrap();
    config.directions = 0;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::NoDirections);
    assert!(e.to_string().starts_with("directions"), "{e}");
    for bad in [-1.0, 3.5] {
        let mut config = SweepConfig::new().unwrap();
        config.resolution = bad;
        let e = config.validate().unwrap_err();
        assert_eq!(e, SweepError::Resolution(bad));
        assert!(e.to_string().starts_with("resolution"), "{e}");
    }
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

    let mut config = SweepConfig::new().unwrap();
    config.cases[1].push_starts.push(2.95);
    let e = config.validate().unwrap_err();
    assert!(
        matches!(e, SweepError::PushStart { start, .. } if start == 2.95),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("push_starts"), "{e}");

    let mut config = SweepConfig::new().unwrap();
    config.robots = vec!["spot".into()];
    let e = config.validate().unwrap_err();
    assert!(e.to_string().contains("spot"), "{e}");
    config.robots = vec!["go1".into(), "go1".into()];
    let e = config.validate().unwrap_err();
    assert!(e.to_string().starts_with("robots: `go1`"), "{e}");
    config.robots.clear();
    assert_eq!(config.validate().unwrap_err(), SweepError::Empty);
}

#[test]
fn sweep_sizes_and_resolutions_are_bounded() {
    use quadbal::bounds;
    // The fuzz's reproducers: a job list of 1e12 directions, a bisection below float spacing.
    let mut config = SweepConfig::new().unwrap();
    config.directions = 1_000_000_000_000;
    config.max_push = 0.8;
    config.resolution = 0.3;
    config.threads = 1;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::TooManyDirections(1_000_000_000_000));
    assert!(e.to_string().contains("360"), "{e}");

    let mut config = SweepConfig::new().unwrap();
    config.directions = 1;
    config.max_push = 0.8;
    config.resolution = 1e-300;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::Resolution(1e-300));

    let mut config = SweepConfig::new().unwrap();
    config.directions = bounds::MAX_DIRECTIONS;
    let e = config.validate().unwrap_err();
    assert!(matches!(e, SweepError::TooManyPoints(_)), "{e:?}");

    let mut config = SweepConfig::new().unwrap();
    config.max_push = 20.0;
    let e = config.validate().unwrap_err();
    assert_eq!(e, SweepError::MaxPush(20.0));
    assert!(e.to_string().starts_with("max_push"), "{e}");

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

// ---------------------------------------------------------------- shards

fn record(config: ConfigRecord, shard: Option<Shard>, points: &[SweepPoint]) -> SweepRecord {
    SweepRecord {
        version: VERSION.to_owned(),
        config,
        shard,
        simulations: points.iter().map(|p| p.runs).sum(),
        wall_s: 1.0,
    }
}

fn shard(index: usize, count: usize) -> Shard {
    Shard { index, count }
}

#[test]
fn shards_merged_are_byte_identical_to_one_run() {
    // A tiny map, in seconds: two robots, the QP, standing and two pushes across the swing,
    // three directions, a coarse bracket.
    let mut config = SweepConfig::new().unwrap();
    config.robots = vec!["starleth".into(), "go1".into()];
    config.controllers = vec![ControllerKind::Qp];
    config.cases[1] = Case::across_swing("walking", config.cases[1].scenario.clone(), 2).unwrap();
    config.directions = 3;
    config.max_push = 1.2;
    config.resolution = 0.3;
    config.threads = 2;
    config.validate().unwrap();
    let whole = sweep(&config, None, &|_, _| {}).unwrap();
    assert_eq!(whole.len(), 2 * 3 * 3);
    let expected = to_csv(&whole);

    let count = 3;
    let parts: Vec<Part> = (1..=count)
        .map(|i| {
            let s = shard(i, count);
            let points = sweep(&config, Some(s), &|_, _| {}).unwrap();
            Part {
                name: format!("part {i}"),
                record: record(config.record(), Some(s), &points),
                csv: to_csv(&points),
            }
        })
        .collect();
    // In any order.
    let shuffled = [parts[2].clone(), parts[0].clone(), parts[1].clone()];
    let (merged_record, merged) = merge(&shuffled).unwrap();
    assert_eq!(to_csv(&merged), expected);
    assert_eq!(merged_record.shard, None);
    assert_eq!(merged_record.config, config.record());
    assert_eq!(
        merged_record.simulations,
        whole.iter().map(|p| p.runs).sum::<usize>()
    );
    assert_eq!(merged_record.wall_s, 3.0);
}

/// Parts of a made-up map (no simulation): every point's limit is its index in weights.
fn made_up_parts(count: usize) -> (ConfigRecord, Vec<Part>) {
    let config = ConfigRecord {
        robots: vec!["starleth".into(), "go1".into()],
        controllers: vec![ControllerKind::Qp, ControllerKind::PseudoInverse],
        cases: vec![CaseRecord {
            name: "walking".into(),
            scenario: "walking-push".into(),
            compliant_substep: 0.0005,
            push_duration: 0.1,
            push_starts: vec![0.5, 0.8],
        }],
        directions: 4,
        max_push: 3.0,
        resolution: 0.02,
    };
    let all: Vec<SweepPoint> = config
        .points()
        .into_iter()
        .enumerate()
        .map(|(k, point)| SweepPoint {
            point,
            weight_n: 490.5,
            max_push: k as f64 * 0.01,
            failed_at: (k % 5 != 0).then_some(k as f64 * 0.01 + 0.02),
            runs: 8,
        })
        .collect();
    let parts = (1..=count)
        .map(|i| {
            let s = shard(i, count);
            let mine: Vec<SweepPoint> = all
                .iter()
                .enumerate()
                .filter(|(k, _)| s.takes(*k))
                .map(|(_, p)| p.clone())
                .collect();
            Part {
                name: format!("capability.shard-{i}-of-{count}.csv"),
                record: record(config.clone(), Some(s), &mine),
                csv: to_csv(&mine),
            }
        })
        .collect();
    (config, parts)
}

#[test]
fn a_merge_needs_every_shard_once_from_one_configuration() {
    let (config, parts) = made_up_parts(4);
    let (_, merged) = merge(&parts).unwrap();
    assert_eq!(merged.len(), config.points().len());
    assert!(merged
        .iter()
        .enumerate()
        .all(|(k, p)| p.max_push == k as f64 * 0.01));

    let e = merge(&[parts[0].clone(), parts[1].clone(), parts[3].clone()]).unwrap_err();
    assert_eq!(
        e,
        MergeError::Missing {
            missing: vec![3],
            count: 4
        }
    );
    assert_eq!(e.to_string(), "shards [3] of 4 are missing");

    let mut twice = parts.clone();
    twice.push(parts[1].clone());
    let e = merge(&twice).unwrap_err();
    assert!(matches!(e, MergeError::Duplicate { shard, .. } if shard == self::shard(2, 4)));
    assert!(e.to_string().contains("shard 2/4 is given twice"), "{e}");

    let mut other = parts.clone();
    other[2].record.config.resolution = 0.05;
    let e = merge(&other).unwrap_err();
    assert!(
        matches!(&e, MergeError::Config { field, .. } if field == "`resolution`"),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .starts_with("capability.shard-3-of-4.csv: run with another `resolution` than"),
        "{e}"
    );

    let mut other = parts.clone();
    other[1].record.version = "0.0.1".into();
    let e = merge(&other).unwrap_err();
    assert!(
        matches!(&e, MergeError::Config { field, .. } if field == "version"),
        "{e:?}"
    );

    let (_, of_three) = made_up_parts(3);
    let e = merge(&[parts[0].clone(), of_three[1].clone()]).unwrap_err();
    assert!(
        matches!(e, MergeError::ShardCount { count: 4, .. }),
        "{e:?}"
    );

    let mut whole = parts[0].clone();
    whole.record.shard = None;
    let e = merge(&[whole]).unwrap_err();
    assert!(matches!(e, MergeError::NotAShard { .. }), "{e:?}");
    assert_eq!(merge(&[]).unwrap_err(), MergeError::NoParts);
}

#[test]
fn a_merge_checks_each_part_holds_its_shards_points() {
    let (_, parts) = made_up_parts(2);
    // A row lost.
    let mut cut = parts.clone();
    let lines: Vec<&str> = cut[0].csv.lines().collect();
    cut[0].csv = lines[..lines.len() - 1].join("\n") + "\n";
    let e = merge(&cut).unwrap_err();
    assert!(e.to_string().contains("rows, but shard 1/2 has"), "{e}");
    // The other shard's CSV under this shard's record.
    let mut swapped = parts.clone();
    swapped[0].csv = parts[1].csv.clone();
    let e = merge(&swapped).unwrap_err();
    assert!(matches!(e, MergeError::Rows { .. }), "{e:?}");
    assert!(e.to_string().contains("where shard 1/2 has"), "{e}");
    // Not a CSV of the map.
    let mut garbled = parts.clone();
    garbled[1].csv = garbled[1].csv.replacen(",qp,", ",lqr,", 1);
    let e = merge(&garbled).unwrap_err();
    assert!(matches!(e, MergeError::Csv { .. }), "{e:?}");
    assert!(e.to_string().contains("line 2: field 3 (`lqr`)"), "{e}");
}

#[test]
fn shards_parse_as_i_of_n() {
    assert_eq!("2/4".parse::<Shard>().unwrap(), shard(2, 4));
    for bad in ["0/4", "5/4", "1/0", "1", "a/b", "1/4/2"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
    // Round robin over the enumeration: every point in exactly one shard.
    let shards: Vec<Shard> = (1..=3).map(|i| shard(i, 3)).collect();
    for k in 0..30 {
        assert_eq!(shards.iter().filter(|s| s.takes(k)).count(), 1);
    }
}
