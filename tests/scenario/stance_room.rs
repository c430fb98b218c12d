//! The walking push needs a stance wide enough for it (issue 20). During LF's swing the crawl
//! holds the body's centre of mass `body_margin` inside the triangle of RF, LH and RH; the push
//! (0.41 weights along -y for 0.1 s) then drives the centre of mass toward the RF-RH edge. By the
//! linear inverted pendulum (height z, omega = sqrt(g / z)) a balance controller that does not
//! step can stop it only if the velocity the push gives, w g tau, is at most omega times the room
//! the centre of pressure has beyond the centre of mass, up to the controller's COP margin of that
//! edge: w <= room omega / (g tau). Laikago imported with the pose 0, 0.67, -1.3 stands on feet
//! 0.249 m apart for a centre of mass 0.417 m up; the crawl's shift, perpendicular to the long
//! and narrow stance's RF-LH diagonal, is mostly sideways and leaves 4.7 cm of room: this gives
//! 0.23 weights, and in simulation it held 0.28 and fell at 0.30 (docs/scenarios.md, "What a
//! crawl step can take"). Every shipped robot has room for the shipped push (Go1 the least, 0.50
//! weights); a shipped robot with its stance narrowed to Laikago's proportions has not, and the
//! message says why and what to change. The estimate is the rule's, not the verdict's: the
//! simulation decides whether a push is recovered.

use nalgebra::{Vector2, Vector3};
use quadbal::controller::{Settings, SupportPolygon};
use quadbal::dynamics::numeric::tree::N_BODIES;
use quadbal::dynamics::numeric::{kinematics, Tree};
use quadbal::dynamics::FootPositions;
use quadbal::scenario::{Gait, Scenario};
use quadbal::{ContactSet, Dynamics, Leg, Model, NumericDynamics, VectorQ};

/// The whole robot's centre of mass at `q` (world).
fn centre_of_mass(model: &Model, q: &VectorQ) -> Vector3<f64> {
    let tree = Tree::from_model(model);
    let poses = kinematics::link_poses(&tree, q);
    let (mut m, mut first) = (0.0, Vector3::zeros());
    for i in 0..N_BODIES {
        let body = &tree.inertia[i];
        if body.mass > 0.0 {
            let com = body.first_moment / body.mass;
            first += (poses.position[i] + poses.rotation[i] * com) * body.mass;
            m += body.mass;
        }
    }
    first / m
}

/// Distance from `p` along the unit vector `u` to the boundary of `polygon` (its shrunk edges).
fn room_along(polygon: &SupportPolygon, p: &Vector2<f64>, u: &Vector2<f64>) -> f64 {
    polygon
        .edges()
        .iter()
        .filter(|e| e.normal.dot(u) > 0.0)
        .map(|e| -e.distance(p) / e.normal.dot(u))
        .fold(f64::INFINITY, f64::min)
}

/// What the walking push's LF swing leaves `model`: the room along the push (m, after the
/// controller's three-foot COP margin), the largest push it can stop without a step (weights)
/// and the push it gets (weights).
struct Room {
    room: f64,
    limit: f64,
    push: f64,
    width: f64,
    height: f64,
}

fn walking_push_room(model: &Model) -> Room {
    let scenario = Scenario::resolve("walking-push").unwrap();
    let dynamics = NumericDynamics::new(model.clone());
    let q0 = model.nominal_configuration();
    let mut feet = FootPositions::zeros();
    dynamics.foot_positions(&q0, &mut feet);
    let com0 = model.body.inertial.com.xy();
    let gait = Gait::new(&scenario.gait.on(model), &q0, &feet, com0).unwrap();
    let push = scenario.push_on(model);
    assert!(push.start > 0.0 && push.end() > push.start);
    // The push comes during LF's swing, the body held where the shift left it.
    let during = gait.sample(push.start);
    assert_eq!(during.swing.map(|s| s.0), Some(Leg::LF));
    let shift = Vector2::new(during.reference.q[0] - q0[0], during.reference.q[1] - q0[1]);
    // The robot's centre of mass moves at most as far as the body does (its feet stay).
    let com = centre_of_mass(model, &q0);
    let p = com.xy() + shift;
    let support = ContactSet::ALL.without(Leg::LF);
    let margin = Settings::for_model(model).margin(support.n_stance());
    let polygon = SupportPolygon::new(support, &feet, margin);
    let weight = model.total_mass() * model.gravity;
    let u = push.force.xy() / push.force.xy().norm();
    let room = room_along(&polygon, &p, &u);
    let omega = (model.gravity / com.z).sqrt();
    Room {
        room,
        limit: room * omega / (model.gravity * push.duration),
        push: push.force.norm() / weight,
        width: feet[(1, Leg::LH.index())] - feet[(1, Leg::RH.index())],
        height: com.z,
    }
}

fn explain(name: &str, r: &Room) -> String {
    format!(
        "{name}: feet {:.3} m apart for a centre of mass {:.3} m up; during LF's swing the crawl \
         leaves {:.1} mm of room along the walking push, enough to stop about {:.2} weights \
         without a step, not the scenario's {:.2}: give the robot a wider stance (spread HAA \
         angles in its nominal pose, `--nominal` of the importer)",
        r.width,
        r.height,
        r.room * 1e3,
        r.limit,
        r.push
    )
}

#[test]
fn every_shipped_robot_has_room_for_the_walking_push() {
    let mut narrow = Vec::new();
    for name in quadbal::builtin::robot_names() {
        let model = quadbal::builtin::robot_model(name).unwrap();
        let r = walking_push_room(&model);
        assert!(r.room > 0.0 && r.limit.is_finite(), "{}", explain(name, &r));
        if r.limit < r.push {
            narrow.push(explain(name, &r));
        }
    }
    assert!(narrow.is_empty(), "{}", narrow.join("\n"));
}

/// The paper's robot with its hips moved in to Laikago's proportions (feet 0.17 m apart for
/// 0.35 m of height: 0.49 where the paper's stance has 1.06 and Laikago's 0.59) fails the rule,
/// and spreading its legs again passes it.
#[test]
fn a_stance_narrowed_to_laikagos_proportions_has_no_room_for_it() {
    let text = quadbal::builtin::MODEL_TEXT;
    assert_eq!(text.matches("0.185, 0.0], [0.0, 0.0, 0.0]").count(), 4);
    let narrowed = text.replace(
        "0.185, 0.0], [0.0, 0.0, 0.0]",
        "0.085, 0.0], [0.0, 0.0, 0.0]",
    );
    let model = Model::from_toml_str(&narrowed, "starleth-narrow.toml").unwrap();
    let paper = walking_push_room(&quadbal::builtin::model());
    let r = walking_push_room(&model);
    assert!((r.width - 0.17).abs() < 1e-9, "{}", r.width);
    assert!(r.limit < r.push, "{}", explain("narrowed starleth", &r));
    assert!(
        r.limit < 0.5 * paper.limit,
        "{} vs {}",
        r.limit,
        paper.limit
    );
    let message = explain("narrowed starleth", &r);
    assert!(message.contains("not the scenario's 0.41"), "{message}");
    // The same legs spread by their HAA joints (0.29 rad outward, the feet 0.37 m apart again,
    // the body lower by the legs' tilt) have the room.
    let spread = with_haa(&narrowed, 0.29).replace("base_height = 0.35 ", "base_height = 0.3354 ");
    let spread = Model::from_toml_str(&spread, "starleth-spread.toml").unwrap();
    let r = walking_push_room(&spread);
    assert!((r.width - 0.37).abs() < 0.02, "{}", r.width);
    assert!(r.limit > r.push, "{}", explain("spread starleth", &r));
}

/// `text` (a model file) with each leg's nominal HAA angle `angle` outward (+ on the left legs,
/// - on the right: the HAA axes are +x).
fn with_haa(text: &str, angle: f64) -> String {
    let mut sign = 0.0;
    let mut out = String::new();
    for line in text.lines() {
        if let Some(leg) = line.strip_prefix("[legs.") {
            sign = match &leg[..2] {
                "LF" | "LH" => 1.0,
                _ => -1.0,
            };
        }
        match line.strip_prefix("nominal_angles = [0.0,") {
            Some(rest) => out.push_str(&format!("nominal_angles = [{},{rest}", sign * angle)),
            None => out.push_str(line),
        }
        out.push('\n');
    }
    assert_eq!(
        out.matches(&format!("nominal_angles = [{angle},")).count(),
        2
    );
    out
}
