//! Simulation speed: one 1 ms plant step (the compliant plant at several substeps, the rigid
//! plant), and the simulation loops of the shipped scenarios on both plants with the QP
//! controller, whose time gives the real-time factor (simulated seconds per wall second;
//! `scripts/bench_table.py` divides it out).

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{SMatrix, Vector6};

use quadbal::dynamics::{FootJacobians, VectorQ};
use quadbal::numeric::nominal_configuration;
use quadbal::scenario::{run, PlantKind, Scenario};
use quadbal::sim::{CompliantPlant, GroundParams, JointTorques, Plant, Push, RigidPlant};
use quadbal::{ContactSet, Dynamics, GeneratedDynamics, Model, N_BASE};

const TICK: f64 = 1e-3;

fn model() -> Model {
    Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap()
}

/// The joint torques that hold the robot still on its four feet at `q` (least-norm forces on
/// the six body rows), so that a plant stepped repeatedly stays where it is.
fn holding_torques(d: &impl Dynamics, q: &VectorQ) -> JointTorques {
    let mut g = VectorQ::zeros();
    let mut jac = FootJacobians::zeros();
    d.gravity(q, &mut g);
    d.foot_jacobians(q, &mut jac);
    let j_ua: SMatrix<f64, 12, 6> = jac.fixed_columns::<N_BASE>(0).into_owned();
    let g_ua: Vector6<f64> = g.fixed_rows::<N_BASE>(0).into_owned();
    let f = j_ua * (j_ua.transpose() * j_ua).cholesky().unwrap().solve(&g_ua);
    let j_a: SMatrix<f64, 12, 12> = jac.fixed_columns::<12>(N_BASE).into_owned();
    g.fixed_rows::<12>(N_BASE).into_owned() - j_a.transpose() * f
}

fn plant_steps(c: &mut Criterion) {
    let model = model();
    let d = GeneratedDynamics::new(model.clone()).unwrap();
    let mut q = nominal_configuration(&model).unwrap();
    let tau = holding_torques(&d, &q);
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
