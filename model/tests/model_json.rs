//! The JSON handed to the derivation (`quadbal_model::json`) carries the validated model exactly:
//! every number as the very `f64` the validator parsed, the source path as given.

use quadbal_model::json::{to_json, JSON_FORMAT, JSON_VERSION};
use quadbal_model::{Model, JOINTS_PER_LEG, LEG_NAMES, LINK_NAMES};
use serde_json::Value;

const GOOD: &str = include_str!("../../models/starleth.toml");

fn vec3(v: &Value) -> [f64; 3] {
    std::array::from_fn(|i| v[i].as_f64().unwrap())
}

#[test]
fn the_json_round_trips_the_validated_model() {
    let m = Model::from_toml_str(GOOD, "models/starleth.toml").unwrap();
    let text = to_json(&m);
    assert!(text.ends_with("}\n"));
    let doc: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(doc["format"], JSON_FORMAT);
    assert_eq!(doc["version"], JSON_VERSION);
    assert_eq!(doc["source"]["path"], "models/starleth.toml");
    assert_eq!(doc["source"]["sha256"], m.source.sha256.as_str());
    assert_eq!(doc["name"], "starleth");
    assert_eq!(doc["gravity"].as_f64(), Some(m.gravity));
    assert_eq!(
        doc["friction_coefficient"].as_f64(),
        Some(m.friction_coefficient)
    );
    assert_eq!(doc["legs"][0]["foot_radius"].as_f64(), Some(0.0));
    assert_eq!(
        doc["legs"][3]["nominal_angles"][1].as_f64(),
        Some(m.legs[3].nominal_angles[1])
    );
    assert_eq!(
        doc["nominal"]["base_height"].as_f64(),
        Some(m.nominal.base_height)
    );
    let b = &m.body.inertial;
    assert_eq!(doc["body"]["mass"].as_f64(), Some(b.mass));
    assert_eq!(vec3(&doc["body"]["com"]), <[f64; 3]>::from(b.com));
    assert_eq!(vec3(&doc["body"]["size"]), <[f64; 3]>::from(m.body.size));
    for r in 0..3 {
        assert_eq!(
            vec3(&doc["body"]["inertia"][r]),
            [0, 1, 2].map(|c| b.inertia[(r, c)])
        );
    }
    let legs = doc["legs"].as_array().unwrap();
    assert_eq!(legs.len(), LEG_NAMES.len());
    for ((leg, name), lm) in legs.iter().zip(LEG_NAMES).zip(&m.legs) {
        assert_eq!(leg["name"], name);
        assert_eq!(vec3(&leg["foot"]), <[f64; 3]>::from(lm.foot));
        assert_eq!(vec3(&leg["torque_limits"]), lm.torque_limits);
        for j in 0..JOINTS_PER_LEG {
            assert_eq!(vec3(&leg["origins"][j]), <[f64; 3]>::from(lm.origins[j]));
            assert_eq!(vec3(&leg["axes"][j]), <[f64; 3]>::from(lm.axes[j]));
            let lim = &leg["position_limits"][j];
            assert_eq!(
                [lim[0].as_f64().unwrap(), lim[1].as_f64().unwrap()],
                lm.position_limits[j]
            );
            let link = &leg["links"][j];
            assert_eq!(link["name"], LINK_NAMES[j]);
            assert_eq!(link["mass"].as_f64(), Some(lm.links[j].mass));
            assert_eq!(vec3(&link["com"]), <[f64; 3]>::from(lm.links[j].com));
        }
    }
    for (i, angles) in m.nominal.joint_angles.iter().enumerate() {
        assert_eq!(&vec3(&doc["nominal"]["joint_angles"][i]), angles);
    }
}

#[test]
fn the_recorded_path_is_the_one_the_model_was_loaded_as() {
    let m = Model::from_toml_str(GOOD, "some/dir/../robot.toml").unwrap();
    let doc: Value = serde_json::from_str(&to_json(&m)).unwrap();
    assert_eq!(doc["source"]["path"], "some/dir/../robot.toml");
}
