//! Free fall (zero torque, no contact): total energy and horizontal momentum are conserved to
//! integration accuracy on both plants, and the drift shrinks with the step size.

use crate::support::*;
use quadbal::dynamics::VectorQ;
use quadbal::sim::{CompliantPlant, GroundParams, JointTorques, Plant, Push, RigidPlant};
use quadbal::{ContactSet, Dynamics};

const DURATION: f64 = 0.5;

/// Largest |E - E0| and |p_xy - p_xy,0| over a run, relative to the energy the motion
/// exchanges (the initial kinetic energy plus the largest change of the potential) and to the
/// total mass times the initial body speed.
fn drift(plant: &mut impl Plant, d: &impl Dynamics, dt: f64) -> (f64, f64) {
    let (q0, v0) = (*plant.q(), *plant.v());
    let e0 = energy(d, &q0, &v0);
    let p0 = horizontal_momentum(d, &q0, &v0);
    let mut m = quadbal::dynamics::MatrixV::zeros();
    d.mass_matrix(&q0, &mut m);
    let kinetic = 0.5 * v0.dot(&(m * v0));
    let v_0 = potential(d.model(), &q0);
    let mut exchanged = 0.0f64;
    let scale = d.model().total_mass() * v0.fixed_rows::<3>(0).norm();
    let (mut de, mut dp) = (0.0f64, 0.0f64);
    let steps = (DURATION / dt).round() as usize;
    for _ in 0..steps {
        let r = plant.step(&JointTorques::zeros(), &Push::NONE, dt).unwrap();
        assert!(
            r.contacts() == ContactSet::NONE,
            "a foot touched the ground"
        );
        let (q, v) = (*plant.q(), *plant.v());
        exchanged = exchanged.max((potential(d.model(), &q) - v_0).abs());
        de = de.max((energy(d, &q, &v) - e0).abs());
        let p = horizontal_momentum(d, &q, &v);
        dp = dp.max((p[0] - p0[0]).hypot(p[1] - p0[1]) / scale);
    }
    (de / (kinetic + exchanged), dp)
}

fn start() -> (VectorQ, VectorQ) {
    let mut q = nominal();
    q[2] = 3.0;
    (q, swirling_velocity())
}

#[test]
fn the_potential_is_the_integral_of_gravity() {
    let d = dynamics();
    let (mut q, _) = start();
    q[4] = 0.3;
    q[5] = -0.2;
    q[7] += 0.4;
    let mut g = VectorQ::zeros();
    d.gravity(&q, &mut g);
    for i in 0..quadbal::NV {
        let s = 1e-6;
        let (mut qp, mut qm) = (q, q);
        qp[i] += s;
        qm[i] -= s;
        let fd = (potential(d.model(), &qp) - potential(d.model(), &qm)) / (2.0 * s);
        assert!(
            (fd - g[i]).abs() < 1e-6 * (1.0 + g[i].abs()),
            "row {i}: {fd} vs {}",
            g[i]
        );
    }
}

fn check(name: &str, run: impl Fn(f64) -> (f64, f64)) {
    let coarse = run(2e-4);
    let fine = run(1e-4);
    let finer = run(5e-5);
    eprintln!(
        "{name}: energy drift {:.2e} / {:.2e} / {:.2e}, momentum drift {:.2e} / {:.2e} / {:.2e} \
         (steps 0.2, 0.1, 0.05 ms)",
        coarse.0, fine.0, finer.0, coarse.1, fine.1, finer.1
    );
    // First-order integrator: halving the step about halves the drift.
    assert!(fine.0 < 1e-3, "{name}: energy drift {:e}", fine.0);
    assert!(fine.1 < 1e-3, "{name}: momentum drift {:e}", fine.1);
    for (a, b) in [(coarse, fine), (fine, finer)] {
        assert!(
            b.0 < 0.7 * a.0,
            "{name}: energy drift does not shrink: {a:?} -> {b:?}"
        );
        assert!(
            b.1 < 0.7 * a.1,
            "{name}: momentum drift does not shrink: {a:?} -> {b:?}"
        );
    }
}

#[test]
fn compliant_free_fall_conserves_energy_and_momentum() {
    check("compliant", |dt| {
        let (q, v) = start();
        let d = dynamics();
        let ground = GroundParams::for_model(d.model());
        let mut plant = CompliantPlant::new(d.clone(), q, v, ground)
            .unwrap()
            .with_substep(dt)
            .unwrap();
        drift(&mut plant, &d, dt)
    });
}

#[test]
fn rigid_free_fall_conserves_energy_and_momentum() {
    check("rigid", |dt| {
        let (q, v) = start();
        let d = dynamics();
        let mut plant = RigidPlant::new(d.clone(), q, v, ContactSet::NONE)
            .unwrap()
            .with_substep(dt)
            .unwrap();
        drift(&mut plant, &d, dt)
    });
}
