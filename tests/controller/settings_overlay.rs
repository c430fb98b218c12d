//! The settings overlay (`[controller_settings]`, Python's `Settings`): every field of
//! `Settings` is a key, set by its dotted path, and nothing else is; errors name the key.

use quadbal::controller::{Settings, SettingsOverlay};

use crate::support::model;

#[test]
fn every_field_is_a_key_and_round_trips_bit_for_bit() {
    let base = Settings::for_model(&model());
    let paths = Settings::field_paths();
    assert!(paths.len() >= 40, "{paths:?}");
    for group in [
        "integral.gain",
        "slip.speed",
        "solver.max_iter",
        "slack_weights.cop",
    ] {
        assert!(paths.iter().any(|p| p == group), "{group}: {paths:?}");
    }
    // Each field set to another value of its type changes that field only.
    for path in &paths {
        let value = base.field(path).unwrap();
        let other = match value {
            toml::Value::Float(x) => toml::Value::Float(x * 0.5 + 0.125),
            toml::Value::Integer(i) => toml::Value::Integer(i + 1),
            toml::Value::Boolean(b) => toml::Value::Boolean(!b),
            toml::Value::String(_) => toml::Value::String("cone".into()),
            toml::Value::Array(a) => toml::Value::Array(
                a.iter()
                    .map(|x| toml::Value::Float(x.as_float().unwrap() * 0.5 + 0.125))
                    .collect(),
            ),
            other => panic!("{path}: {other:?}"),
        };
        let s = SettingsOverlay::new()
            .set(path, other.clone())
            .unwrap_or_else(|e| panic!("{path}: {e}"))
            .apply(&base);
        assert_eq!(s.field(path).unwrap(), other, "{path}");
        for p in paths.iter().filter(|p| *p != path) {
            assert_eq!(s.field(p), base.field(p), "{p} changed by setting {path}");
        }
    }
    assert_eq!(SettingsOverlay::new().apply(&base), base);
}

#[test]
fn a_table_with_groups_and_integers_applies() {
    let table: toml::Table = toml::from_str(
        "kp_body = [50, 50, 50, 50, 50, 50]\nintegral.gain = [0, 0, 100, 0, 100, 100]\n\
         [slip]\nspeed = 0.2\n[solver]\nmax_iter = 20\n",
    )
    .unwrap();
    let base = Settings::for_model(&model());
    let s = SettingsOverlay::from_table(&table).unwrap().apply(&base);
    assert_eq!(s.kp_body, [50.0; 6]);
    assert_eq!(s.integral.gain, [0.0, 0.0, 100.0, 0.0, 100.0, 100.0]);
    assert_eq!(s.integral.band, base.integral.band);
    assert_eq!(s.slip.speed, 0.2);
    assert_eq!(s.slip.friction_scale, base.slip.friction_scale);
    assert_eq!(s.solver.max_iter, 20);
    assert_eq!(s.solver.tol_gap, base.solver.tol_gap);
    s.validate().unwrap();
}

#[test]
fn bad_keys_and_types_name_the_key() {
    let cases: [(&str, toml::Value, &str, &str); 7] = [
        (
            "ki",
            1.0.into(),
            "ki",
            "unknown field `ki`, expected one of",
        ),
        (
            "integral.gian",
            1.0.into(),
            "integral.gian",
            "expected one of `band`, `gain`",
        ),
        ("kp_body", 1.0.into(), "kp_body", "expected array"),
        (
            "kp_body",
            vec![1.0; 5].into(),
            "kp_body",
            "expected 6 values, found 5",
        ),
        ("strict", 1.0.into(), "strict", "expected boolean"),
        (
            "friction_model",
            "cube".into(),
            "friction_model",
            "unknown variant `cube`",
        ),
        (
            "solver.max_iter",
            (-1).into(),
            "solver.max_iter",
            "expected u32",
        ),
    ];
    for (path, value, field, message) in cases {
        let e = SettingsOverlay::new().set(path, value).unwrap_err();
        assert_eq!(e.field, field, "{path}: {e}");
        assert!(e.message.contains(message), "{path}: {e}");
    }
    let e = SettingsOverlay::new().set("integral", 1.0).unwrap_err();
    assert!(e.message.contains("expected a table"), "{e}");
    // A failed key leaves the overlay as it was.
    let mut o = SettingsOverlay::new();
    o.set("kp_swing", 50.0).unwrap();
    o.set("kp_swing", "fast").unwrap_err();
    assert_eq!(o.apply(&Settings::default()).kp_swing, 50.0);
}

#[test]
fn bounds_are_the_validators() {
    let base = Settings::for_model(&model());
    for (path, value, field) in [
        ("kp_body", toml::Value::from(vec![1e300; 6]), "kp_body[0]"),
        (
            "integral.band",
            vec![0.0, 0.0, 0.0, 0.0, 2.0, 0.0].into(),
            "integral.band[4]",
        ),
        ("slip.speed", (-1.0).into(), "slip.speed"),
        ("min_normal_force", 1e9.into(), "min_normal_force"),
    ] {
        let s = SettingsOverlay::new()
            .set(path, value)
            .unwrap()
            .apply(&base);
        match s.validate() {
            Err(quadbal::controller::ControlError::InvalidSettings { field: f, .. }) => {
                assert_eq!(f, field, "{path}")
            }
            other => panic!("{path}: {other:?}"),
        }
    }
}
