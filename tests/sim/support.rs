//! Shared set-up of the plant tests: the model, its dynamics, the nominal stance, the
//! gravity-compensating torques and the potential energy.
#![allow(dead_code)]

use nalgebra::{SMatrix, Vector6};

use quadbal::dynamics::numeric::kinematics::link_poses;
use quadbal::dynamics::numeric::{NumericDynamics, Tree};
use quadbal::dynamics::{FootJacobians, VectorQ};
use quadbal::sim::JointTorques;
use quadbal::{Dynamics, GeneratedDynamics, Model, NV, N_BASE};

pub fn model() -> Model {
    Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap()
}

/// The dynamics the plants are tested on: the generated code, as in the simulator's default.
pub type Dyn = GeneratedDynamics;

pub fn dynamics() -> Dyn {
    GeneratedDynamics::new(model()).unwrap()
}

/// The numeric reference dynamics.
pub fn numeric_dynamics() -> NumericDynamics {
    NumericDynamics::new(model())
}

pub fn nominal() -> VectorQ {
    model().nominal_configuration()
}

/// Potential energy V(q) = g sum_i m_i z_com,i (J), from the link poses of the numeric tree.
pub fn potential(model: &Model, q: &VectorQ) -> f64 {
    let tree = Tree::from_model(model);
    let poses = link_poses(&tree, q);
    (0..NV)
        .map(|i| {
            let inertia = &tree.inertia[i];
            let moment = poses.rotation[i] * inertia.first_moment;
            inertia.mass * poses.position[i].z + moment.z
        })
        .sum::<f64>()
        * model.gravity
}

/// Total energy 0.5 v^T M v + V(q).
pub fn energy(d: &impl Dynamics, q: &VectorQ, v: &VectorQ) -> f64 {
    let mut m = quadbal::dynamics::MatrixV::zeros();
    d.mass_matrix(q, &mut m);
    0.5 * v.dot(&(m * v)) + potential(d.model(), q)
}

/// The x and y rows of the generalized momentum M v (the robot's horizontal linear momentum).
pub fn horizontal_momentum(d: &impl Dynamics, q: &VectorQ, v: &VectorQ) -> [f64; 2] {
    let mut m = quadbal::dynamics::MatrixV::zeros();
    d.mass_matrix(q, &mut m);
    let p = m * v;
    [p[0], p[1]]
}

/// Static gravity compensation with all four feet down at rest: the least-norm contact forces
/// F with J_ua^T F = G_ua (the 6 unactuated rows), then tau = G_a - J_a^T F. Returns (tau, F).
pub fn gravity_compensation(d: &impl Dynamics, q: &VectorQ) -> (JointTorques, SMatrix<f64, 12, 1>) {
    let mut g = VectorQ::zeros();
    let mut jac = FootJacobians::zeros();
    d.gravity(q, &mut g);
    d.foot_jacobians(q, &mut jac);
    let j_ua: SMatrix<f64, 12, 6> = jac.fixed_columns::<N_BASE>(0).into_owned();
    let g_ua: Vector6<f64> = g.fixed_rows::<N_BASE>(0).into_owned();
    let f = j_ua * (j_ua.transpose() * j_ua).cholesky().unwrap().solve(&g_ua);
    let j_a: SMatrix<f64, 12, 12> = jac.fixed_columns::<12>(N_BASE).into_owned();
    let tau = g.fixed_rows::<12>(N_BASE).into_owned() - j_a.transpose() * f;
    (tau, f)
}

/// A deterministic pseudo-random velocity: body rates and joint rates of a few tenths.
pub fn swirling_velocity() -> VectorQ {
    VectorQ::from_fn(|i, _| 0.4 * ((i as f64 + 1.0) * 1.7).sin())
}

/// Gravity compensation of the nominal stance plus a joint-space PD about the nominal joint
/// angles: the torques of a simple standing controller.
pub struct JointPd {
    pub tau0: JointTorques,
    pub target: JointTorques,
    pub stiffness: f64,
    pub damping: f64,
}

impl JointPd {
    pub fn standing(d: &impl Dynamics, stiffness: f64, damping: f64) -> Self {
        let q0 = nominal();
        JointPd {
            tau0: gravity_compensation(d, &q0).0,
            target: q0.fixed_rows::<12>(N_BASE).into_owned(),
            stiffness,
            damping,
        }
    }

    pub fn torque(&self, q: &VectorQ, v: &VectorQ) -> JointTorques {
        self.tau0 + (self.target - q.fixed_rows::<12>(N_BASE)) * self.stiffness
            - v.fixed_rows::<12>(N_BASE) * self.damping
    }
}
