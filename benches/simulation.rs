//! Simulation speed: one 1 ms plant step (the compliant plant at several substeps, the rigid
//! plant), and the simulation loops of the shipped scenarios on both plants with the QP
//! controller, whose time gives the real-time factor (simulated seconds per wall second;
//! `scripts/bench_table.py` divides it out).

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

#[path = "../tests/sim/support.rs"]
mod sim_support;

use quadbal::dynamics::VectorQ;
use quadbal::scenario::{run, PlantKind, Scenario};
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, RigidPlant};
use quadbal::ContactSet;

const TICK: f64 = 1e-3;

fn plant_steps(c: &mut Criterion) {
    let model = sim_support::model();
    let d = sim_support::dynamics();
    let mut q = sim_support::nominal();
    // The torques that hold the robot still on its four feet, so that a plant stepped
    // repeatedly stays where it is.
    let (tau, _) = sim_support::gravity_compensation(&d, &q);
    let none = Push::NONE;

    let mut g = c.benchmark_group("plant_step");
    let rigid = RigidPlant::new(d.clone(), q, VectorQ::zeros(), ContactSet::ALL).unwrap();
    let mut plant = rigid.clone();
    g.bench_function("rigid", |b| {
        b.iter(|| {
            if plant.time() > 0.5 {
                plant = rigid.clone();
            }
            plant.step(&tau, &none, TICK).unwrap()
        })
    });

    let ground = GroundParams::for_model(&model);
    q[2] -= ground.static_sink(model.total_mass() * model.gravity / 4.0);
    for substep in [1e-4, 2.5e-4, 5e-4, 1e-3] {
        let fresh = CompliantPlant::new(d.clone(), q, VectorQ::zeros(), ground)
            .unwrap()
            .with_substep(substep)
            .unwrap();
        let mut plant = fresh.clone();
        g.bench_function(format!("compliant/{}us", (substep * 1e6).round()), |b| {
            b.iter(|| {
                // Restart now and then so that a slow drift never takes the feet off the ground.
                if plant.time() > 0.5 {
                    plant = fresh.clone();
                }
                plant.step(&tau, &none, TICK).unwrap()
            })
        });
    }
    g.finish();
}

fn scenario_runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("scenario");
    g.sample_size(10);
    for name in ["standing-push", "oblique-push", "walking-push"] {
        for plant in [PlantKind::Rigid, PlantKind::Compliant] {
            let mut scenario = Scenario::resolve(name).unwrap();
            scenario.plant = plant;
            // The simulation loop's own wall time (what `summary.json`'s realtime_factor
            // divides), without building the controller and the plant.
            g.bench_function(format!("{name}/{}", plant.name()), |b| {
                b.iter_custom(|iters| {
                    (0..iters)
                        .map(|_| {
                            let r = run(&scenario).unwrap();
                            assert!(r.info.failure.is_none(), "{:?}", r.info.failure);
                            Duration::from_secs_f64(r.info.wall_time)
                        })
                        .sum()
                })
            });
        }
    }
    g.finish();
}

criterion_group!(simulation, plant_steps, scenario_runs);
criterion_main!(simulation);
