//! The scenario file: the shipped scenarios parse, names resolve, and each kind of bad file
//! gets an error naming the field.

use quadbal::scenario::{ControllerKind, GaitSpec, PlantKind, Scenario, ScenarioError};

const GOOD: &str = r#"
duration = 3.0
control_rate = 1000.0
controller = "qp"
plant = "rigid"

[push]
force = [200.0, 0.0, 0.0]
point = [0.0, 0.0, 0.0]
start = 0.5
duration = 0.1

[gait]
kind = "stand"
"#;

const CRAWL: &str = r#"
[gait]
kind = "crawl"
sequence = ["LF"]
start = 0.0
shift_duration = 0.4
swing_duration = 0.6
step = [0.08, 0.0]
step_height = 0.05
body_margin = 0.05
"#;

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_str(text, "test.toml")
}

/// `GOOD` with `from` replaced by `to` (which must occur).
fn edited(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

fn crawl(from: &str, to: &str) -> String {
    let base = GOOD.replace("[gait]\nkind = \"stand\"\n", CRAWL);
    assert!(base.contains(from), "{from}");
    base.replacen(from, to, 1)
}

/// The error's field and message; panics if `text` parses.
fn error(text: &str) -> (String, String) {
    let e = parse(text).expect_err("should be rejected");
    let message = e.to_string();
    assert!(message.starts_with("test.toml: "), "{message}");
    (e.field().to_owned(), message)
}

#[test]
fn shipped_scenarios_parse_and_resolve_by_name() {
    for name in ["standing-push", "oblique-push", "walking-push"] {
        let s = Scenario::resolve(name).unwrap();
        assert_eq!(s.name, name);
        assert_eq!(s.controller, ControllerKind::Qp);
        assert_eq!(s.plant, PlantKind::Rigid);
        assert_eq!(s.control_rate, 1000.0);
        let push = s.push.unwrap();
        assert_eq!((push.start, push.duration), (0.5, 0.1));
        // the paper's 200 N (per axis) on its 490.5 N robot, exactly
        let force = push.force.newtons(490.5);
        assert!(force.amax() == 200.0, "{force}");
        assert!(s.duration >= push.end() + s.recovery.window);
    }
    let walking = Scenario::resolve("walking-push").unwrap();
    match &walking.gait {
        GaitSpec::Crawl(c) => {
            // LF swings while the push acts.
            let lift = c.start + c.shift_duration;
            assert!(lift <= 0.5 && lift + c.swing_duration >= 0.6);
            assert_eq!(c.sequence, vec![quadbal::Leg::LF]);
        }
        GaitSpec::Stand => panic!("walking-push must crawl"),
    }
}

#[test]
fn a_path_is_read_as_is_and_a_file_in_scenarios_matches_the_builtin() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/oblique-push.toml");
    let from_file = Scenario::resolve(path).unwrap();
    let builtin = Scenario::resolve("oblique-push").unwrap();
    assert_eq!(from_file.push, builtin.push);
    assert_eq!(from_file.gait, builtin.gait);
    assert_eq!(from_file.source, std::path::PathBuf::from(path));
}

#[test]
fn an_unknown_name_lists_the_shipped_scenarios() {
    let e = Scenario::resolve("no-such-scenario").unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("no-such-scenario") && m.contains("standing-push"),
        "{m}"
    );
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let e = Scenario::resolve("/nonexistent/dir/x.toml").unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }), "{e}");
    assert!(e.to_string().contains("/nonexistent/dir/x.toml"));
}

#[test]
fn a_minimal_file_takes_the_documented_defaults() {
    let s = parse(GOOD).unwrap();
    assert_eq!(s.name, "test");
    assert_eq!(s.physics.rigid_substep, 1e-3);
    assert_eq!(s.physics.compliant_substep, 5e-4);
    assert_eq!(s.recovery.window, 2.0);
    assert_eq!(s.recovery.position_tolerance, 0.005);
    assert_eq!(s.recovery.angle_tolerance, 0.01);
    assert_eq!(s.ticks(), 3000);
}

#[test]
fn not_toml() {
    let (field, m) = error("duration = = 3");
    assert_eq!(field, "");
    assert!(
        m.starts_with("test.toml: TOML syntax error at line 1, column 12: "),
        "{m}"
    );
    let (_, m) = error(&edited("[gait]\n", "[gait]\n  = 1\n"));
    assert_eq!(
        m,
        "test.toml: TOML syntax error at line 14, column 3: invalid key"
    );
}

#[test]
fn unknown_top_level_key() {
    let (field, m) = error(&edited("duration = 3.0", "duration = 3.0\nspeed = 2.0"));
    assert!(m.contains("unknown field `speed`"), "{m}");
    assert_eq!(field, "speed");
}

#[test]
fn unknown_key_in_a_table() {
    let (field, m) = error(&edited("start = 0.5", "start = 0.5\nforse = 1.0"));
    assert_eq!(field, "push.forse");
    assert!(m.contains("unknown field `forse`"), "{m}");
}

#[test]
fn unknown_key_in_the_gait() {
    let (field, m) = error(&crawl(
        "step_height = 0.05",
        "step_height = 0.05\nspeed = 1.0",
    ));
    assert_eq!(field, "gait");
    assert!(m.contains("unknown field `speed`"), "{m}");
}

#[test]
fn unknown_gait_kind() {
    let (field, m) = error(&edited("kind = \"stand\"", "kind = \"trot\""));
    assert_eq!(field, "gait.kind");
    assert!(m.contains("trot"), "{m}");
}

#[test]
fn missing_key() {
    let (_, m) = error(&edited("control_rate = 1000.0\n", ""));
    assert!(m.contains("missing field `control_rate`"), "{m}");
}

#[test]
fn wrong_type() {
    let (field, m) = error(&edited("duration = 3.0", "duration = \"3\""));
    assert_eq!(field, "duration");
    assert!(
        m.contains("expected f64") || m.contains("invalid type"),
        "{m}"
    );
}

#[test]
fn wrong_array_length() {
    let (field, _) = error(&edited("force = [200.0, 0.0, 0.0]", "force = [200.0, 0.0]"));
    assert_eq!(field, "push.force");
}

#[test]
fn unknown_controller() {
    let (field, m) = error(&edited("controller = \"qp\"", "controller = \"lqr\""));
    assert_eq!(field, "controller");
    assert!(m.contains("lqr") && m.contains("pseudo-inverse"), "{m}");
}

#[test]
fn unknown_plant() {
    let (field, m) = error(&edited("plant = \"rigid\"", "plant = \"soft\""));
    assert_eq!(field, "plant");
    assert!(m.contains("compliant"), "{m}");
}

#[test]
fn negative_duration() {
    let (field, m) = error(&edited("duration = 3.0", "duration = -3.0"));
    assert_eq!(field, "duration");
    assert!(m.contains("must be positive"), "{m}");
}

#[test]
fn nonpositive_control_rate() {
    let (field, _) = error(&edited("control_rate = 1000.0", "control_rate = 0.0"));
    assert_eq!(field, "control_rate");
}

#[test]
fn substep_longer_than_the_control_period() {
    let text = edited(
        "plant = \"rigid\"",
        "plant = \"rigid\"\n[physics]\ncompliant_substep = 0.002",
    );
    let (field, m) = error(&text);
    assert_eq!(field, "physics.compliant_substep");
    assert!(m.contains("longer than the control period"), "{m}");
}

#[test]
fn negative_push_duration() {
    let (field, m) = error(&edited("duration = 0.1", "duration = -0.1"));
    assert_eq!(field, "push.duration");
    assert!(m.contains("must not be negative"), "{m}");
}

#[test]
fn push_starting_after_the_simulated_time() {
    let (field, m) = error(&edited("start = 0.5", "start = 3.5"));
    assert_eq!(field, "push.start");
    assert!(m.contains("not within the simulated 3 s"), "{m}");
}

#[test]
fn push_ending_after_the_simulated_time() {
    let (field, m) = error(&edited("start = 0.5", "start = 2.95"));
    assert_eq!(field, "push.duration");
    assert!(m.contains("after the simulated 3 s"), "{m}");
}

#[test]
fn negative_push_start() {
    let (field, _) = error(&edited("start = 0.5", "start = -0.5"));
    assert_eq!(field, "push.start");
}

#[test]
fn non_finite_force() {
    let (field, m) = error(&edited(
        "force = [200.0, 0.0, 0.0]",
        "force = [nan, 0.0, 0.0]",
    ));
    assert_eq!(field, "push.force");
    assert!(m.contains("not a finite number"), "{m}");
}

#[test]
fn unknown_leg_in_the_crawl() {
    let (field, m) = error(&crawl("sequence = [\"LF\"]", "sequence = [\"LF\", \"XX\"]"));
    assert_eq!(field, "gait.sequence[1]");
    assert!(m.contains("unknown leg `XX`"), "{m}");
}

#[test]
fn empty_crawl_sequence() {
    let (field, _) = error(&crawl("sequence = [\"LF\"]", "sequence = []"));
    assert_eq!(field, "gait.sequence");
}

#[test]
fn negative_swing_duration() {
    let (field, _) = error(&crawl("swing_duration = 0.6", "swing_duration = -0.6"));
    assert_eq!(field, "gait.swing_duration");
}

#[test]
fn crawl_longer_than_the_simulated_time() {
    let (field, m) = error(&crawl("swing_duration = 0.6", "swing_duration = 3.0"));
    assert_eq!(field, "gait");
    assert!(m.contains("after the simulated"), "{m}");
}

#[test]
fn touchdown_target_above_the_ground() {
    let (field, _) = error(&crawl(
        "body_margin = 0.05",
        "body_margin = 0.05\ntouchdown_offset = 0.01",
    ));
    assert_eq!(field, "gait.touchdown_offset");
}

#[test]
fn step_beyond_reach() {
    let (field, _) = error(&crawl("step = [0.08, 0.0]", "step = [0.5, 0.0]"));
    assert_eq!(field, "gait.step");
}

#[test]
fn body_margin_larger_than_the_support_triangle_allows() {
    // Parses (the feet are not known yet); planning on the robot's feet fails, naming the field.
    let s = parse(&crawl("body_margin = 0.05", "body_margin = 0.2")).unwrap();
    let e = quadbal::scenario::run(&s).unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("gait.body_margin") && m.contains("RF,LH,RH"),
        "{m}"
    );
}

#[test]
fn invalid_controller_setting() {
    let text = edited(
        "plant = \"rigid\"",
        "plant = \"rigid\"\n[controller_settings]\nkp_body = [100.0, 100.0, -1.0, 100.0, 100.0, 100.0]",
    );
    let (field, m) = error(&text);
    assert_eq!(field, "controller_settings.kp_body");
    assert!(m.contains("kp_body[2]"), "{m}");
}

#[test]
fn non_positive_controller_friction_coefficient() {
    let text = edited(
        "plant = \"rigid\"",
        "plant = \"rigid\"\n[controller_settings]\nfriction_coefficient = 0.0",
    );
    let (field, _) = error(&text);
    assert_eq!(field, "controller_settings.friction_coefficient");
}

#[test]
fn unknown_controller_setting() {
    let text = edited(
        "plant = \"rigid\"",
        "plant = \"rigid\"\n[controller_settings]\nki = 1.0",
    );
    let (field, m) = error(&text);
    assert_eq!(field, "controller_settings.ki");
    assert!(m.contains("unknown field `ki`"), "{m}");
}

#[test]
fn invalid_ground_parameter() {
    let text = edited(
        "plant = \"rigid\"",
        "plant = \"rigid\"\n[ground]\nnormal_stiffness = -5.0",
    );
    let (field, _) = error(&text);
    assert_eq!(field, "ground.normal_stiffness");
}

#[test]
fn invalid_recovery_window() {
    let text = edited(
        "plant = \"rigid\"",
        "plant = \"rigid\"\n[recovery]\nwindow = 0.0",
    );
    let (field, _) = error(&text);
    assert_eq!(field, "recovery.window");
}
