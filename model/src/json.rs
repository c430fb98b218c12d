//! The validated model as JSON: the contract between this validator and the symbolic derivation
//! (`codegen/python`), written by `quadbal-codegen model-json` and read by
//! `python -m quadbal_codegen derive --model-json`.
//!
//! The derivation trusts this file: it checks the format name and version, nothing else. Every
//! rule on a model lives in the validator behind [`Model::from_toml_str`], so the two sides can
//! never accept different files. The layout (version [`JSON_VERSION`]):
//!
//! ```text
//! { "format": "quadbal-model", "version": 2,
//!   "source": { "path": "models/starleth.toml", "sha256": "<hex>" },
//!   "name": "starleth", "gravity": 9.81, "friction_coefficient": 0.25,
//!   "nominal": { "base_height": 0.35, "joint_angles": [[haa, hfe, kfe] x 4] },
//!   "body": { "mass": 40.0, "com": [x, y, z], "inertia": [[3] x 3], "size": [l, w, h] },
//!   "legs": [ { "name": "LF", "origins": [[3] x 3], "axes": [[3] x 3], "foot": [3],
//!               "foot_radius": r, "position_limits": [[lo, hi] x 3],
//!               "velocity_limits": [3], "torque_limits": [3], "nominal_angles": [3],
//!               "links": [ { "name": "hip", "mass": m, "com": [3], "inertia": [[3] x 3] } x 3 ] }
//!             x 4, in the order LF, RF, LH, RH ] }
//! ```
//!
//! Numbers are written as shortest round-trip decimals, so the derivation sees the very `f64`s
//! the runtime parsed.

use serde::Serialize;

use crate::{Inertial, Model, LEG_NAMES, LINK_NAMES};

/// The `format` field of the file.
pub const JSON_FORMAT: &str = "quadbal-model";
/// The `version` field of the file; bumped on any change of the layout.
pub const JSON_VERSION: u32 = 2;

#[derive(Serialize)]
struct Doc<'a> {
    format: &'static str,
    version: u32,
    source: Source<'a>,
    name: &'a str,
    gravity: f64,
    friction_coefficient: f64,
    nominal: NominalDoc,
    body: BodyDoc,
    legs: Vec<LegDoc>,
}

#[derive(Serialize)]
struct Source<'a> {
    path: String,
    sha256: &'a str,
}

#[derive(Serialize)]
struct NominalDoc {
    base_height: f64,
    joint_angles: [[f64; 3]; 4],
}

#[derive(Serialize)]
struct BodyDoc {
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
    size: [f64; 3],
}

#[derive(Serialize)]
struct LinkDoc {
    name: &'static str,
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
}

#[derive(Serialize)]
struct LegDoc {
    name: &'static str,
    origins: [[f64; 3]; 3],
    axes: [[f64; 3]; 3],
    foot: [f64; 3],
    foot_radius: f64,
    position_limits: [[f64; 2]; 3],
    velocity_limits: [f64; 3],
    torque_limits: [f64; 3],
    nominal_angles: [f64; 3],
    links: Vec<LinkDoc>,
}

fn rows(m: &nalgebra::Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

fn link(name: &'static str, l: &Inertial) -> LinkDoc {
    LinkDoc {
        name,
        mass: l.mass,
        com: l.com.into(),
        inertia: rows(&l.inertia),
    }
}

/// The model as the JSON document described in this module's documentation (pretty-printed,
/// with a final newline).
pub fn to_json(model: &Model) -> String {
    let doc = Doc {
        format: JSON_FORMAT,
        version: JSON_VERSION,
        source: Source {
            path: model.source.path.display().to_string(),
            sha256: &model.source.sha256,
        },
        name: &model.name,
        gravity: model.gravity,
        friction_coefficient: model.friction_coefficient,
        nominal: NominalDoc {
            base_height: model.nominal.base_height,
            joint_angles: model.nominal.joint_angles,
        },
        body: BodyDoc {
            mass: model.body.inertial.mass,
            com: model.body.inertial.com.into(),
            inertia: rows(&model.body.inertial.inertia),
            size: model.body.size.into(),
        },
        legs: model
            .legs
            .iter()
            .zip(LEG_NAMES)
            .map(|(leg, name)| LegDoc {
                name,
                origins: leg.origins.map(Into::into),
                axes: leg.axes.map(Into::into),
                foot: leg.foot.into(),
                foot_radius: leg.foot_radius,
                position_limits: leg.position_limits,
                velocity_limits: leg.velocity_limits,
                torque_limits: leg.torque_limits,
                nominal_angles: leg.nominal_angles,
                links: leg
                    .links
                    .iter()
                    .zip(LINK_NAMES)
                    .map(|(l, n)| link(n, l))
                    .collect(),
            })
            .collect(),
    };
    // Serializing plain numbers, strings and arrays cannot fail.
    let mut text = serde_json::to_string_pretty(&doc).expect("model JSON serializes");
    text.push('\n');
    text
}
