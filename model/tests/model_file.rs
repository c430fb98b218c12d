//! A malformed model file is rejected with an error that names the file and the field.

use quadbal_model::{Model, ModelError};

const GOOD: &str = include_str!("../../models/starleth.toml");

fn load(text: &str) -> Result<Model, ModelError> {
    Model::from_toml_str(text, "models/broken.toml")
}

/// Replaces the only occurrence of `from` after the line `[after]`.
fn edit(after: &str, from: &str, to: &str) -> String {
    let start = GOOD
        .find(after)
        .unwrap_or_else(|| panic!("no `{after}` in the model"));
    let at = start
        + GOOD[start..]
            .find(from)
            .unwrap_or_else(|| panic!("no `{from}` after `{after}`"));
    format!("{}{}{}", &GOOD[..at], to, &GOOD[at + from.len()..])
}

fn expect(text: &str, field: &str, message_part: &str) {
    let err = load(text).expect_err("the model must be rejected");
    assert_eq!(err.field(), field, "{err}");
    let shown = err.to_string();
    if field.is_empty() {
        // An error of the whole file names no field (no empty quotes).
        assert!(shown.starts_with("models/broken.toml: "), "{shown}");
        assert!(!shown.contains("field ``"), "{shown}");
    } else {
        let prefix = format!("models/broken.toml: field `{field}`: ");
        assert!(shown.starts_with(&prefix), "{shown}");
    }
    assert!(
        shown.contains(message_part),
        "`{shown}` lacks `{message_part}`"
    );
}

#[test]
fn the_shipped_model_loads() {
    let m = Model::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/starleth.toml"
    ))
    .unwrap();
    assert_eq!(m.name, "starleth");
    assert!((m.total_mass() - 50.0).abs() < 1e-12);
    assert_eq!(m.source.sha256.len(), 64);
    assert_eq!(m.imported_from, None);
    for leg in &m.legs {
        assert_eq!(leg.foot_radius, 0.0);
    }
}

#[test]
fn sha256_is_of_the_file_bytes() {
    use sha2::{Digest, Sha256};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/starleth.toml");
    let m = Model::from_file(path).unwrap();
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(m.source.sha256, format!("{:x}", Sha256::digest(bytes)));
    assert_eq!(m.source.path, std::path::Path::new(path));
}

#[test]
fn missing_field() {
    expect(
        &edit("[legs.RF.thigh]", "mass = 2.0\n", ""),
        "legs.RF.thigh",
        "missing field `mass`",
    );
}

#[test]
fn missing_top_level_field() {
    expect(
        &GOOD.replace("gravity = 9.81", ""),
        "",
        "missing field `gravity`",
    );
}

#[test]
fn unknown_field() {
    expect(
        &edit("[body]", "mass = 40.0", "mas = 40.0"),
        "body.mas",
        "unknown field `mas`",
    );
}

#[test]
fn unknown_table() {
    expect(
        &GOOD.replace("[contact]", "[contacts]"),
        "contacts",
        "unknown field `contacts`",
    );
}

#[test]
fn wrong_type() {
    expect(
        &edit("[contact]", "0.25", "\"low\""),
        "contact.friction_coefficient",
        "expected f64",
    );
}

#[test]
fn boolean_is_not_a_number() {
    expect(
        &edit("[legs.LF]", "[1.0, 0.0, 0.0]", "[true, 0.0, 0.0]"),
        "legs.LF.axes[0][0]",
        "boolean",
    );
}

#[test]
fn wrong_vector_length() {
    expect(
        &edit(
            "[legs.LH]",
            "foot = [0.0, 0.0, -0.22]",
            "foot = [0.0, -0.22]",
        ),
        "legs.LH.foot",
        "invalid length 2",
    );
}

#[test]
fn negative_mass() {
    expect(
        &edit("[legs.LH.shank]", "mass = 0.5", "mass = -0.5"),
        "legs.LH.shank.mass",
        "negative",
    );
}

#[test]
fn not_a_number() {
    expect(
        &edit("[body]", "mass = 40.0", "mass = nan"),
        "body.mass",
        "not a finite number",
    );
}

#[test]
fn non_positive_gravity() {
    expect(
        &GOOD.replace("gravity = 9.81", "gravity = 0.0"),
        "gravity",
        "must be positive",
    );
}

#[test]
fn format_1_is_refused_with_the_version_it_needs() {
    expect(
        &GOOD.replace("format_version = 2", "format_version = 1"),
        "format_version",
        "this runtime reads format 2, the file has 1",
    );
}

#[test]
fn a_nominal_angle_outside_its_limits() {
    let text = edit(
        "[legs.RH]",
        "nominal_angles = [0.0,",
        "nominal_angles = [0.9,",
    );
    expect(
        &text,
        "legs.RH.nominal_angles",
        "joint 0: 0.9 rad is outside its position limits [-0.8, 0.8]",
    );
}

#[test]
fn a_negative_or_too_large_foot_radius() {
    let text = edit("[legs.LF]", "foot_radius = 0.0", "foot_radius = -0.01");
    expect(&text, "legs.LF.foot_radius", "must not be negative");
    let text = edit("[legs.LF]", "foot_radius = 0.0", "foot_radius = 0.3");
    expect(&text, "legs.LF.foot_radius", "0.3 m");
}

#[test]
fn a_velocity_limit_not_positive_or_too_large() {
    let text = edit(
        "[legs.LH]",
        "velocity_limits = [20.0,",
        "velocity_limits = [0.0,",
    );
    expect(&text, "legs.LH.velocity_limits", "must be positive");
    let text = edit(
        "[legs.LH]",
        "velocity_limits = [20.0,",
        "velocity_limits = [1000.0,",
    );
    expect(&text, "legs.LH.velocity_limits", "more than 100 rad/s");
}

#[test]
fn a_base_height_that_the_nominal_angles_do_not_fit() {
    // 5 cm lower than the angles stand: the knee must bend about 0.3 rad more.
    expect(
        &edit("[nominal]", "base_height = 0.35", "base_height = 0.30"),
        "legs.LF.nominal_angles",
        "the base height and the nominal angles disagree",
    );
}

#[test]
fn the_source_table_of_an_import_is_read_and_checked() {
    let hash = "ab".repeat(32);
    let table = format!(
        "[source]\nurdf = \"robots/x.urdf\"\nurdf_sha256 = \"{hash}\"\nimporter = \"test\"\n\n[contact]"
    );
    let m = load(&GOOD.replace("[contact]", &table)).unwrap();
    let source = m.imported_from.unwrap();
    assert_eq!((source.urdf.as_str(), source.srdf), ("robots/x.urdf", None));
    let bad = table.replace(&hash, "AB");
    expect(
        &GOOD.replace("[contact]", &bad),
        "source.urdf_sha256",
        "64 lowercase hexadecimal digits",
    );
    let half = table.replace("importer", "srdf = \"x.srdf\"\nimporter");
    expect(
        &GOOD.replace("[contact]", &half),
        "source.srdf_sha256",
        "missing",
    );
}

#[test]
fn inertia_not_positive_definite() {
    let text = edit(
        "[legs.LF.thigh]",
        "[0.0, 0.0, 1.0e-4]",
        "[0.0, 0.0, -1.0e-4]",
    );
    expect(&text, "legs.LF.thigh.inertia", "not positive definite");
}

#[test]
fn inertia_not_symmetric() {
    let text = edit(
        "[body]",
        "[[0.4896666666666667, 0.0, 0.0]",
        "[[0.4896666666666667, 0.1, 0.0]",
    );
    expect(&text, "body.inertia", "not symmetric");
}

#[test]
fn inertia_violating_the_triangle_inequality() {
    let text = edit(
        "[body]",
        "[0.0, 0.0, 1.2896666666666667]",
        "[0.0, 0.0, 9.0]",
    );
    expect(&text, "body.inertia", "triangle inequality");
}

#[test]
fn massless_link_with_inertia() {
    let text = edit("[legs.RH.hip]", "[[0.0, 0.0, 0.0]", "[[1.0, 0.0, 0.0]");
    expect(&text, "legs.RH.hip.inertia", "massless");
}

#[test]
fn missing_leg() {
    let start = GOOD
        .find("# ---------------------------------------------------------------- RH")
        .unwrap();
    expect(&GOOD[..start], "legs.RH", "exactly the legs LF, RF, LH, RH");
}

#[test]
fn unknown_leg() {
    let text = GOOD.replace("[legs.RH", "[legs.XX");
    expect(&text, "legs.XX", "unknown leg");
}

#[test]
fn a_fifth_leg() {
    let start = GOOD
        .find("# ---------------------------------------------------------------- RH")
        .unwrap();
    let fifth = GOOD[start..].replace("legs.RH", "legs.RM");
    expect(&format!("{GOOD}{fifth}"), "legs.RM", "unknown leg");
}

#[test]
fn leg_names_are_checked_before_leg_contents() {
    let text = edit("[legs.LF.thigh]", "mass = 2.0", "mass = -2.0").replace("[legs.RH", "[legs.XX");
    expect(&text, "legs.XX", "unknown leg");
}

#[test]
fn axis_not_unit() {
    let text = edit(
        "[legs.RF]",
        "axes = [[1.0, 0.0, 0.0]",
        "axes = [[2.0, 0.0, 0.0]",
    );
    expect(&text, "legs.RF.axes", "unit vector");
}

#[test]
fn limits_reversed() {
    let text = edit("[legs.LF]", "[-0.8, 0.8]", "[0.8, -0.8]");
    expect(&text, "legs.LF.position_limits", "not below");
}

#[test]
fn torque_limit_not_positive() {
    let text = edit(
        "[legs.LH]",
        "torque_limits = [60.0, 60.0, 60.0]",
        "torque_limits = [60.0, 0.0, 60.0]",
    );
    expect(&text, "legs.LH.torque_limits", "must be positive");
}

#[test]
fn unsupported_format_version() {
    expect(
        &GOOD.replace("format_version = 2", "format_version = 7"),
        "format_version",
        "reads format 2",
    );
}

#[test]
fn format_version_must_be_an_integer() {
    expect(
        &GOOD.replace("format_version = 2", "format_version = 2.0"),
        "format_version",
        "expected u32",
    );
}

#[test]
fn not_toml() {
    let err = load("this is [ not toml").unwrap_err();
    assert!(matches!(err, ModelError::Syntax { .. }), "{err}");
    assert_eq!(err.field(), "");
    assert_eq!(
        err.to_string(),
        "models/broken.toml: TOML syntax error at line 1, column 6: expected `.`, `=`"
    );
}

#[test]
fn a_syntax_error_names_its_line_and_column_and_no_field() {
    for (text, shown) in [
        (
            "format_version = 1\n  = 3\n",
            "TOML syntax error at line 2, column 3: invalid key",
        ),
        (
            "format_version = 1\nname = \"a\" b\n",
            "TOML syntax error at line 2, column 12: expected newline, `#`",
        ),
        // An unclosed array ends on its own line (the column is toml's, past the newline).
        (
            "gravity = [1.0, 2.0\n",
            "TOML syntax error at line 1, column 21: invalid array: expected `]`",
        ),
        (
            "[body]\nmass = 1\n[body]\n",
            "TOML syntax error at line 3, column 1: invalid table header: duplicate key `body` in document root",
        ),
    ] {
        let err = load(text).unwrap_err();
        assert!(matches!(err, ModelError::Syntax { .. }), "{err}");
        assert_eq!(err.field(), "");
        assert_eq!(err.to_string(), format!("models/broken.toml: {shown}"));
    }
    // A syntax error deep in a valid model is still one of the whole file, at its line.
    let text = edit("[legs.RF.thigh]", "mass = 2.0", "mass = = 2.0");
    let line = text[..text.find("= = 2.0").unwrap()].lines().count();
    let err = load(&text).unwrap_err();
    assert_eq!(err.field(), "");
    let shown = err.to_string();
    assert!(
        shown.starts_with(&format!(
            "models/broken.toml: TOML syntax error at line {line}, column 8: "
        )),
        "{shown}"
    );
}

#[test]
fn field_errors_keep_their_field_and_line() {
    let text = edit("[body]", "mass = 40.0", "mas = 40.0");
    let line = text[..text.find("mas = 40.0").unwrap()].lines().count() + 1;
    let err = load(&text).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!("models/broken.toml: field `body.mas`: unknown field `mas`, expected one of `mass`, `size`, `com`, `inertia` (line {line})")
    );
}

#[test]
fn unreadable_file_names_the_path() {
    let err = Model::from_file("models/does-not-exist.toml").unwrap_err();
    assert!(matches!(err, ModelError::Io { .. }));
    assert!(
        err.to_string().contains("models/does-not-exist.toml"),
        "{err}"
    );
}

#[test]
fn too_many_elements() {
    let text = edit(
        "[body]",
        "com = [0.0, 0.0, 0.0]",
        "com = [0.0, 0.0, 0.0, 1.0]",
    );
    expect(&text, "body.com", "");
    let text = edit(
        "[legs.RF]",
        "foot = [0.0, 0.0, -0.22]",
        "foot = [0.0, 0.0, -0.22, 0.0]",
    );
    expect(&text, "legs.RF.foot", "");
}

#[test]
fn an_unreachable_nominal_height_names_the_field() {
    // thigh 0.2 m + shank 0.22 m: a foot cannot reach 0.43 m below the hip
    expect(
        &edit("[nominal]", "base_height = 0.35", "base_height = 0.43"),
        "nominal.base_height",
        "nominal stance: leg LF: the foot cannot reach the ground",
    );
}

#[test]
fn a_nominal_stance_outside_the_joint_limits_names_the_leg_and_field() {
    // 1 mm higher, the knee straightens from -1.1729 rad to about -1.168 rad: past a limit at
    // -1.17 rad that the file's angle is within.
    let text = edit("[legs.LH]", "[-2.6, -0.15]]", "[-2.6, -1.17]]");
    expect(
        &text.replace("base_height = 0.35", "base_height = 0.351"),
        "legs.LH.position_limits",
        "nominal KFE angle",
    );
}

#[test]
fn a_reversed_hip_axis_stands_with_the_opposite_hip_angle() {
    // RF's HAA and HFE turn about -x and -y: the same stance as LF's with HAA and HFE negated,
    // which the solve finds from the file's angles. The joints and foot are offset a little (the
    // general model of codegen/python/tests/conftest.py), so the file's angles are only close.
    let mut text = GOOD.to_owned();
    for (from, to) in [
        (
            "origins = [[0.25, -0.185, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -0.2]]",
            "origins = [[0.25, -0.185, 0.01], [0.02, -0.01, 0.0], [0.01, 0.0, -0.2]]",
        ),
        (
            "axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]",
            "axes = [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 1.0, 0.0]]",
        ),
        ("foot = [0.0, 0.0, -0.22]", "foot = [0.01, 0.02, -0.22]"),
        (
            "nominal_angles = [0.0, 0.618",
            "nominal_angles = [0.0, -0.618",
        ),
    ] {
        let at = text.find("[legs.RF]").unwrap();
        let at = at + text[at..].find(from).unwrap();
        text.replace_range(at..at + from.len(), to);
    }
    let m = load(&text).unwrap();
    let [lf, rf, ..] = m.nominal.joint_angles;
    assert!(rf[2] < 0.0 && (rf[2] - lf[2]).abs() < 0.1, "{lf:?} {rf:?}");
    assert!(lf[1] > 0.0 && (rf[1] + lf[1]).abs() < 0.1, "{lf:?} {rf:?}");
    assert!(
        (0..3).any(|j| rf[j] != m.legs[1].nominal_angles[j]),
        "the offsets move the stance"
    );
}

#[test]
fn the_nominal_stance_is_solved_at_validation() {
    let m = load(GOOD).unwrap();
    let q = m.nominal_configuration();
    assert_eq!(q[2], 0.35);
    for (leg, angles) in m.nominal.joint_angles.iter().enumerate() {
        // the paper's angles are written as the solve finds them: nothing to correct
        assert_eq!(angles, &m.legs[leg].nominal_angles, "leg {leg}");
        assert_eq!(&q.as_slice()[6 + 3 * leg..9 + 3 * leg], angles.as_slice());
    }
}

// Issue 15: the physical bounds of quadbal_model::bounds, each named in the error.

#[test]
fn an_origin_1e300_away_is_refused() {
    // `legs.LH.origins = [[-0.25, 1e300, 0.0], ...]` gave null in M and chi.
    let text = edit("[legs.LH]", "[-0.25, 0.185, 0.0]", "[-0.25, 1e300, 0.0]");
    expect(&text, "legs.LH.origins", "longest length, 10 m");
}

#[test]
fn a_foot_1e300_away_is_refused() {
    let text = edit(
        "[legs.LH]",
        "foot = [0.0, 0.0, -0.22]",
        "foot = [0.0, 1e300, -0.22]",
    );
    expect(&text, "legs.LH.foot", "longest length");
}

#[test]
fn an_origin_row_1e9_away_is_refused() {
    let text = edit("[legs.LH]", "[0.0, 0.0, 0.0]", "[0.0, 1e9, 0.0]");
    expect(&text, "legs.LH.origins", "longest length");
}

#[test]
fn a_leg_offset_long_relative_to_the_body_is_refused() {
    // 9 m is within the absolute bound but 14 body diagonals (0.63 m) away.
    let text = edit(
        "[legs.LH]",
        "foot = [0.0, 0.0, -0.22]",
        "foot = [0.0, 0.0, -9.0]",
    );
    expect(&text, "legs.LH.foot", "body diagonals");
}

#[test]
fn masses_inertias_and_sizes_are_bounded() {
    expect(
        &edit("[body]", "mass = 40.0", "mass = 1e9"),
        "body.mass",
        "outside",
    );
    expect(
        &edit("[body]", "mass = 40.0", "mass = 0.001"),
        "body.mass",
        "outside",
    );
    expect(
        &edit("[legs.RF.thigh]", "mass = 2.0", "mass = 1e6"),
        "legs.RF.thigh.mass",
        "more than 10000 kg",
    );
    expect(
        &edit(
            "[legs.RF.shank]",
            "[[0.0020166666666666666, 0.0, 0.0], [0.0, 0.0020166666666666666, 0.0], [0.0, 0.0, 1.0e-4]]",
            "[[1e9, 0.0, 0.0], [0.0, 1e9, 0.0], [0.0, 0.0, 1e9]]",
        ),
        "legs.RF.shank.inertia",
        "largest principal moment",
    );
    expect(
        &edit(
            "[body]",
            "size = [0.5, 0.37, 0.1]",
            "size = [0.5, 0.37, 1e-5]",
        ),
        "body.size",
        "outside",
    );
}

#[test]
fn gravity_friction_limits_and_torques_are_bounded() {
    expect(
        &edit("gravity", "9.81", "1e300"),
        "gravity",
        "more than 100",
    );
    expect(
        &edit("[contact]", "0.25", "1e9"),
        "contact.friction_coefficient",
        "more than 10",
    );
    expect(
        &edit("[legs.RH]", "[-0.8, 0.8]", "[-1e300, 0.8]"),
        "legs.RH.position_limits",
        "one turn",
    );
    expect(
        &edit("[legs.RH]", "torque_limits = [60.0", "torque_limits = [1e9"),
        "legs.RH.torque_limits",
        "more than 100000 N m",
    );
}

#[test]
fn a_name_that_cannot_name_a_module_is_refused() {
    for name in ["Go1", "1go", "go-1", "go 1"] {
        expect(
            &GOOD.replace("name = \"starleth\"", &format!("name = \"{name}\"")),
            "name",
            "lowercase letters, digits and `_`",
        );
    }
}
