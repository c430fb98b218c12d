//! Feet are spheres: both plants put the sphere's bottom, not its centre (the foot point of the
//! dynamics), on the ground. Each robot stands 0.5 s under its QP with no push: on the
//! compliant plant every foot carries load with its centre one radius above the ground, less the
//! ground's sink; on the rigid plant the stance starts with the spheres' bottoms at z = 0.

use quadbal::dynamics::{Dynamics, FootPositions};
use quadbal::report::Recorder;
use quadbal::scenario::{PlantKind, Scenario, Simulation};
use quadbal::ContactSet;

#[test]
fn the_ground_touches_the_bottom_of_each_foot_sphere() {
    for robot in quadbal::builtin::robot_names() {
        let dynamics = quadbal::builtin::robot(robot).unwrap();
        let model = dynamics.model().clone();
        for plant in [PlantKind::Rigid, PlantKind::Compliant] {
            let mut s = Scenario::resolve("standing-push")
                .unwrap()
                .with_robot(robot)
                .unwrap();
            s.plant = plant;
            s.push = None;
            s.duration = 0.5;
            let mut sim = Simulation::new(&s).unwrap();
            let stop = sim.run_to_end(&mut Discard).unwrap();
            assert!(!stop.is_failure(), "{robot} {plant:?}: {stop}");
            assert_eq!(sim.feet_down(), ContactSet::ALL, "{robot} {plant:?}");
            let mut feet = FootPositions::zeros();
            dynamics.foot_positions(&sim.state().q, &mut feet);
            for (j, leg) in model.legs.iter().enumerate() {
                let bottom = feet[(2, j)] - leg.foot_radius;
                // The compliant ground sinks about a millimetre under a quarter of the weight.
                let (lo, hi) = match plant {
                    PlantKind::Rigid => (-1e-9, 1e-9),
                    PlantKind::Compliant => (-5e-3, 0.0),
                };
                assert!(
                    (lo..=hi).contains(&bottom),
                    "{robot} {plant:?} leg {j}: the sphere's bottom at z = {bottom} m (radius {})",
                    leg.foot_radius
                );
            }
        }
    }
}

/// A recorder that keeps nothing.
struct Discard;

impl Recorder for Discard {
    type Error = std::convert::Infallible;
    fn record(&mut self, _: &quadbal::report::Sample) -> Result<(), Self::Error> {
        Ok(())
    }
}
