//! Stepping either plant (and changing the rigid plant's stance) never touches the heap: a
//! counting global allocator, armed on this thread only, around the step loop.

use crate::counting_alloc::allocations;
use crate::sim_support::*;
use nalgebra::Vector3;
use quadbal::dynamics::VectorQ;
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, RigidPlant};
use quadbal::{ContactSet, Dynamics, Leg};

#[test]
fn plants_step_without_allocating() {
    let d = dynamics();
    let pd = JointPd::standing(&d, 100.0, 2.0);
    let push = Push::at_centre(Vector3::new(200.0, 0.0, 0.0), 0.02, 0.02);
    let ground = GroundParams::for_model(d.model());
    let mut q = nominal();
    let mut rigid = RigidPlant::new(d.clone(), q, VectorQ::zeros(), ContactSet::ALL).unwrap();
    q[2] -= 1e-3;
    let mut compliant = CompliantPlant::new(d.clone(), q, VectorQ::zeros(), ground).unwrap();
    // On ice every loaded foot slides: the sliding feet's path (Woodbury) runs every substep.
    let ice = GroundParams {
        friction_coefficient: 0.0,
        ..ground
    };
    let mut on_ice = CompliantPlant::new(d, q, VectorQ::zeros(), ice).unwrap();
    let mut slid = false;
    let (allocated, ()) = allocations(|| {
        for k in 0..50 {
            if k == 10 {
                rigid.set_stance(ContactSet::ALL.without(Leg::LF)).unwrap();
            }
            if k == 30 {
                rigid.set_stance(ContactSet::ALL).unwrap();
            }
            let tau = pd.torque(rigid.q(), rigid.v());
            rigid.step(&tau, &push, 1e-3).unwrap();
            let tau = pd.torque(compliant.q(), compliant.v());
            compliant.step(&tau, &push, 1e-3).unwrap();
            let tau = pd.torque(on_ice.q(), on_ice.v());
            slid |= on_ice.step(&tau, &push, 1e-3).unwrap().any_slip();
        }
        // Failing steps do not allocate either.
        let _ = rigid.step(&(pd.tau0 * f64::NAN), &push, 1e-3);
        let _ = compliant.step(&pd.tau0, &push, -1.0);
    });
    assert_eq!(allocated.count, 0, "{allocated:?}");
    assert!(slid, "no foot slid on ice");
}

/// A simulation's `step` (gait, stance change, controller, plant and the sample) does not
/// allocate once the controller has solved each contact set once: every step of the walking
/// push on both plants, with the QP controller and the pseudo-inverse, on every robot, counted in
/// the ticks whose contact set an earlier tick had (the failing tick, which formats its reason,
/// aside).
#[test]
fn simulation_steps_without_allocating() {
    use quadbal::scenario::{ControllerKind, PlantKind, Scenario, Simulation};
    for (robot, plant, controller) in quadbal::builtin::robot_names().into_iter().flat_map(|r| {
        [PlantKind::Rigid, PlantKind::Compliant]
            .into_iter()
            .flat_map(move |p| {
                [ControllerKind::Qp, ControllerKind::PseudoInverse]
                    .into_iter()
                    .map(move |c| (r, p, c))
            })
    }) {
        {
            let mut s = Scenario::resolve("walking-push")
                .unwrap()
                .with_robot(robot)
                .unwrap();
            s.plant = plant;
            s.controller = controller;
            let tag = format!("{robot} {plant:?} with {controller:?}");
            let mut sim = Simulation::new(&s).unwrap();
            let mut seen: Vec<ContactSet> = Vec::with_capacity(64);
            let (mut checked, mut allocated, mut changes) = (0, 0, 0);
            loop {
                let before = sim.stance();
                let (a, sample) = allocations(|| sim.step());
                let Ok(sample) = sample else { break };
                if seen.contains(&sample.contacts) {
                    checked += 1;
                    allocated += a.count;
                    changes += usize::from(before != sample.contacts);
                } else {
                    seen.push(sample.contacts);
                }
            }
            assert_eq!(
                allocated, 0,
                "{tag}: {allocated} allocations in {checked} steps"
            );
            // The baseline may fall early (HyQ's does on the compliant plant).
            let failed = sim.stopped().unwrap().is_failure();
            let enough = if failed { 100 } else { 300 };
            assert!(checked > enough, "{tag}: {checked} steps checked");
            assert!(changes > 0 || failed, "{tag}");
        }
    }
}

/// A perturbed plant (the numeric dynamics of a changed model), noisy sensors and an actuation
/// delay, with the integral action and the velocity filter, add no allocation to a
/// simulation's step: the walking push on the compliant plant.
#[test]
fn perturbed_noisy_delayed_simulation_steps_without_allocating() {
    use quadbal::scenario::{PlantKind, Scenario, Simulation};
    let text = format!(
        "{}\n[perturbation]\npayload_mass = 5.0\ncom_offset = [0.01, 0.01, 0.0]\n\
         [sensors]\nseed = 3\nbase_linear_velocity = 0.02\njoint_position = 0.001\n\
         actuation_delay = 0.003\n[controller_settings]\nvelocity_filter = 50.0\n",
        include_str!("../../scenarios/walking-push.toml")
    );
    let mut s = Scenario::from_toml_str(&text, "perturbed.toml").unwrap();
    s.plant = PlantKind::Compliant;
    let mut sim = Simulation::new(&s).unwrap();
    let mut seen: Vec<ContactSet> = Vec::with_capacity(64);
    let (mut checked, mut allocated) = (0, 0);
    loop {
        let (a, sample) = allocations(|| sim.step());
        let Ok(sample) = sample else { break };
        if seen.contains(&sample.contacts) {
            checked += 1;
            allocated += a.count;
        } else {
            seen.push(sample.contacts);
        }
    }
    assert_eq!(allocated, 0, "{allocated} allocations in {checked} steps");
    assert!(checked > 300, "{checked}");
}
