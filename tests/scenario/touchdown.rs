//! Issue 12 defect 6: a swing foot that is late at its planned touch-down is put down only once
//! it is on the ground. Under a push the QP gives up some of the swing foot's tracking (its
//! admissible acceleration falls short of the PD law's), and the foot, slow to close the gap
//! on a reference that reaches the ground at rest, arrives a millimetre or more above it at
//! the planned time. On the rigid plant it is then put down within the tolerance and exactly on
//! the ground, never pinned in the air; on the compliant plant the controller treats it as
//! stance only once the ground has it, however long the search for the ground takes. Checked on
//! the shipped walking push and on a later push (t = 0.85 s, near the end of the swing), which
//! used to have the compliant plant's LF treated as stance for 41 ticks 1.15 mm in the air.

use quadbal::scenario::{run, ControllerKind, PlantKind, Run, Scenario, Simulation};
use quadbal::Leg;

fn walking(plant: PlantKind, push_start: f64) -> Scenario {
    let mut s = Scenario::resolve("walking-push").unwrap();
    s.plant = plant;
    s.controller = ControllerKind::Qp;
    s.push.as_mut().unwrap().start = push_start;
    s
}

/// The run, and the ground's height.
fn simulate(plant: PlantKind, push_start: f64) -> (Run, f64) {
    let s = walking(plant, push_start);
    let ground = Simulation::new(&s).unwrap().ground_height();
    let r = run(&s).unwrap();
    assert_eq!(r.info.failure, None);
    assert_eq!(r.samples.len(), s.ticks());
    (r, ground)
}

/// From the lift-off on, LF is on the ground at every tick it is stance, and it lands.
fn check(plant: PlantKind, push_start: f64) {
    let tag = format!("{plant:?}, push at {push_start} s");
    let (r, ground) = simulate(plant, push_start);
    let lf = Leg::LF.index();
    let x = &r.samples;
    let lifted = x
        .iter()
        .position(|y| !y.contacts.contains(Leg::LF))
        .unwrap();
    let mut landed = None;
    for k in lifted..x.len() {
        let y = &x[k];
        if !y.contacts.contains(Leg::LF) {
            assert!(landed.is_none(), "{tag}: LF lifts off again at {}", y.t);
            continue;
        }
        landed.get_or_insert(y.t);
        match plant {
            PlantKind::Rigid => {
                let h = y.feet[(2, lf)] - ground;
                assert!(
                    h.abs() <= 1e-9,
                    "{tag}: LF stance {h} m above the ground at {}",
                    y.t
                );
            }
            PlantKind::Compliant => assert!(
                x[k - 1].plant_contacts.contains(Leg::LF),
                "{tag}: LF stance at {} but off the ground ({} m up)",
                y.t,
                y.feet[(2, lf)] - ground
            ),
        }
    }
    let landed = landed.unwrap_or_else(|| panic!("{tag}: LF never lands"));
    assert!((1.0..1.5).contains(&landed), "{tag}: LF lands at {landed}");
    let slip = x.iter().map(|y| y.slip[lf]).fold(0.0, f64::max);
    assert!(slip <= r.info.max_slip, "{tag}: LF slips {slip} m");
}

#[test]
fn rigid_walking_push_lands_on_the_ground() {
    check(PlantKind::Rigid, 0.5);
}

#[test]
fn rigid_later_push_lands_on_the_ground() {
    check(PlantKind::Rigid, 0.85);
}

#[test]
fn compliant_walking_push_is_stance_only_in_contact() {
    check(PlantKind::Compliant, 0.5);
}

#[test]
fn compliant_later_push_is_stance_only_in_contact() {
    check(PlantKind::Compliant, 0.85);
}
