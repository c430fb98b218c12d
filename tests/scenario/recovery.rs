//! Issue 4's checks of the paper's three scenarios with the QP controller, on both plants:
//! within 2 s after the push ends the body is back within 5 mm and 0.01 rad of its desired pose
//! (walking: of its planned path); no stance foot lifts off; on the compliant plant none slips
//! more than 1 mm; on the rigid plant none needs more friction than mu; the COP never leaves the
//! support polygon. Checked on the recorded samples, not only on the summary's verdict.

use quadbal::report::summary::pose_errors;
use quadbal::report::Summary;
use quadbal::scenario::{run, ControllerKind, PlantKind, Run, Scenario};
use quadbal::Leg;

fn simulate(name: &str, plant: PlantKind) -> (Run, Summary) {
    let mut s = Scenario::resolve(name).unwrap();
    s.plant = plant;
    s.controller = ControllerKind::Qp;
    let r = run(&s).unwrap();
    let summary = Summary::new(&r.info, &r.samples);
    (r, summary)
}

fn check(name: &str, plant: PlantKind) -> (Run, Summary) {
    let (r, s) = simulate(name, plant);
    let tag = format!("{name} on {plant:?}");
    assert_eq!(r.info.failure, None, "{tag}");
    assert_eq!(r.samples.len(), 3000, "{tag}");
    assert!(s.recovered, "{tag}: {:?}", s.not_recovered_because);
    let (_, push_end) = r.info.push.unwrap();
    let settle = s.settle_time_s.unwrap();
    assert!(settle <= 2.0, "{tag}: settles {settle} s after the push");
    for x in r.samples.iter().filter(|x| x.t >= push_end + 2.0) {
        let (dp, da) = pose_errors(x);
        assert!(
            dp <= 0.005 && da <= 0.01,
            "{tag}: t = {}: {dp} m, {da} rad",
            x.t
        );
    }
    let mu = r.info.mu;
    for x in &r.samples {
        for leg in x.contacts.stance_legs() {
            let j = leg.index();
            assert!(!x.lift_off[j], "{tag}: {leg} lifts off at {}", x.t);
            assert!(x.force[(2, j)] > 0.0, "{tag}: {leg} F_z at {}", x.t);
            // Rigid plant: a ratio above mu is a would-be slip. On the compliant plant the
            // ground bounds the force itself (so the ratio never exceeds mu either) and the
            // slip it allows is measured too.
            assert!(
                x.friction_ratio[j] <= mu * (1.0 + 1e-6),
                "{tag}: {leg} friction ratio {} at {}",
                x.friction_ratio[j],
                x.t
            );
            if plant == PlantKind::Compliant {
                assert!(
                    x.slip[j] <= 0.001,
                    "{tag}: {leg} slips {} m at {}",
                    x.slip[j],
                    x.t
                );
            }
        }
        assert!(
            x.cop_margin >= 0.0,
            "{tag}: COP {} m outside at {}",
            -x.cop_margin,
            x.t
        );
    }
    assert!(s.min_cop_margin_m > 0.0, "{tag}");
    assert!(!s.lift_off, "{tag}");
    (r, s)
}

#[test]
fn standing_push_rigid() {
    check("standing-push", PlantKind::Rigid);
}

#[test]
fn standing_push_compliant() {
    check("standing-push", PlantKind::Compliant);
}

#[test]
fn oblique_push_rigid() {
    check("oblique-push", PlantKind::Rigid);
}

#[test]
fn oblique_push_compliant() {
    check("oblique-push", PlantKind::Compliant);
}

fn check_walking(plant: PlantKind) {
    let (r, _) = check("walking-push", plant);
    let lf = Leg::LF.index();
    // LF swings through the push (0.4-1.0 s), about 5 cm high, and lands near its target.
    for x in r.samples.iter().filter(|x| x.t >= 0.45 && x.t < 0.95) {
        assert!(!x.contacts.contains(Leg::LF), "LF down at {}", x.t);
    }
    let apex = r
        .samples
        .iter()
        .map(|x| x.feet[(2, lf)])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(apex > 0.04 && apex < 0.06, "apex {apex}");
    let start = r.samples[0].feet.column(lf).into_owned();
    let end = r.samples.last().unwrap().feet.column(lf).into_owned();
    let landed = end - start;
    assert!(
        (landed.x - 0.08).abs() < 0.01 && landed.y.abs() < 0.01,
        "{landed:?}"
    );
    assert!(r.samples.last().unwrap().contacts.contains(Leg::LF));
    // The body moved over the support triangle before the lift-off and back afterwards.
    let at = |t: f64| r.samples.iter().find(|x| x.t >= t).unwrap();
    let shifted = at(0.4).q_des;
    assert!(shifted[0] < -0.02 && shifted[1] < -0.02, "{shifted:?}");
    let back = r.samples.last().unwrap().q_des;
    assert!(
        (back[0] - 0.02).abs() < 1e-9 && back[1].abs() < 1e-9,
        "{back:?}"
    );
}

#[test]
fn walking_push_rigid() {
    check_walking(PlantKind::Rigid);
}

#[test]
fn walking_push_compliant() {
    check_walking(PlantKind::Compliant);
}
