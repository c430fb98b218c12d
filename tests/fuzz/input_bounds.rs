//! Issue 15's scenario reproducers, one test each: a shipped file plus one change gives a
//! clean error naming the file, the field and the bound (they panicked, aborted, hung or
//! printed `inf`). And the bounds' edges are accepted.

use quadbal::bounds;
use quadbal::scenario::{file::BUILTIN, Scenario, ScenarioError};

const STANDING: &str = BUILTIN[0].1;

fn refused(text: &str) -> (String, String) {
    match Scenario::from_toml_str(text, "edited.toml") {
        Err(e @ ScenarioError::Invalid { .. }) => (e.field().to_owned(), e.to_string()),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn duration_1e300_is_refused_with_the_tick_limit() {
    let (field, message) = refused(&crate::mutate::set(STANDING, "duration", "1e300"));
    assert_eq!(field, "duration");
    assert!(
        message.starts_with("edited.toml: field `duration`"),
        "{message}"
    );
    assert!(message.contains("100000"), "{message}");
}

#[test]
fn duration_1e7_is_refused_with_the_size_it_would_take() {
    let (field, message) = refused(&crate::mutate::set(STANDING, "duration", "1e7"));
    assert_eq!(field, "duration");
    assert!(message.contains("1e10 control ticks"), "{message}");
    assert!(message.contains("GB"), "{message}");
}

#[test]
fn duration_1000_is_refused_up_front() {
    let (field, message) = refused(&crate::mutate::set(STANDING, "duration", "1000"));
    assert_eq!(field, "duration");
    assert!(message.contains("1e6 control ticks"), "{message}");
}

#[test]
fn the_longest_run_is_accepted() {
    let s = Scenario::from_toml_str(
        &crate::mutate::set(STANDING, "duration", "100"),
        "edited.toml",
    )
    .unwrap();
    assert_eq!(s.ticks(), bounds::MAX_TICKS);
}

#[test]
fn rigid_substep_1e_9_is_refused() {
    let (field, message) = refused(&crate::mutate::set(STANDING, "rigid_substep", "1e-9"));
    assert_eq!(field, "physics.rigid_substep");
    assert!(
        message.contains("shortest substep, 0.000001 s"),
        "{message}"
    );
}

#[test]
fn a_million_substeps_per_tick_are_refused_at_any_substep() {
    // 1e-6 s is the shortest substep; at 10 Hz it would still be 1e5 per tick.
    let text = crate::mutate::set(STANDING, "control_rate", "10");
    let text = crate::mutate::set(&text, "duration", "3.0");
    let text = crate::mutate::set(&text, "rigid_substep", "1e-6");
    let (field, message) = refused(&text);
    assert_eq!(field, "physics.rigid_substep");
    assert!(message.contains("substeps per control period"), "{message}");
}

#[test]
fn push_force_1e300_is_refused_relative_to_the_weight() {
    let text = crate::mutate::set(STANDING, "plant", "\"compliant\"");
    let (field, message) = refused(&crate::mutate::set(
        &text,
        "force_per_weight",
        "[1e300, 0, 0]",
    ));
    assert_eq!(field, "push.force_per_weight");
    assert!(message.contains("10 weights of the robot"), "{message}");
}

#[test]
fn a_push_point_far_outside_the_body_is_refused() {
    let (field, message) = refused(&crate::mutate::set(STANDING, "point", "[0.0, 5.0, 0.0]"));
    assert_eq!(field, "push.point");
    assert!(message.contains("body diagonals"), "{message}");
}

#[test]
fn ground_and_gains_are_bounded() {
    let text = crate::mutate::add(
        &format!("{STANDING}\n[ground]\n"),
        "ground",
        "normal_stiffness",
        "1e300",
    );
    assert_eq!(refused(&text).0, "ground.normal_stiffness");
    let text = format!("{STANDING}\n[controller_settings]\nkp_swing = 1e300\n");
    assert_eq!(refused(&text).0, "controller_settings.kp_swing");
    let text = crate::mutate::set(STANDING, "control_rate", "1e9");
    assert_eq!(refused(&text).0, "control_rate");
}

#[test]
fn a_crawl_phase_shorter_than_the_bound_is_refused() {
    let walking = BUILTIN[2].1;
    let (field, _) = refused(&crate::mutate::set(walking, "swing_duration", "1e-300"));
    assert_eq!(field, "gait.swing_duration");
}

#[test]
fn check_repeats_the_files_rules_on_a_changed_scenario() {
    let mut s = Scenario::resolve("standing-push").unwrap();
    assert!(s.check().is_ok());
    s.physics.compliant_substep = 0.01;
    let e = s.check().unwrap_err();
    assert_eq!(e.field(), "physics.compliant_substep");
    let mut s = Scenario::resolve("standing-push").unwrap();
    s.duration = 1e7;
    assert_eq!(s.check().unwrap_err().field(), "duration");
}
