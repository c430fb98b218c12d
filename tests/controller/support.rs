//! Shared helpers of the controller tests: the model, seeded random states near the nominal
//! stance, and independent re-evaluations of the QP's rows from the numeric dynamics.
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector, Vector2};
use quadbal::controller::{
    Command, FrictionModel, IntegralSettings, Reference, Settings, SlipSettings, State,
};
use quadbal::dynamics::{Dynamics, FootJacobians, FootPositions, MatrixV, VectorQ};
use quadbal::{ContactSet, Leg, Model, NumericDynamics};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn model() -> Model {
    Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml"))
        .expect("model file")
}

pub fn dynamics() -> NumericDynamics {
    NumericDynamics::new(model())
}

pub fn nominal() -> VectorQ {
    model().nominal_configuration()
}

/// The paper's QP (eq. 37): the defaults for the model without the rows and terms a real robot
/// adds (torque limits, a friction margin, a minimum normal force, the integral action, the
/// slip reaction), which their own tests turn on.
pub fn settings() -> Settings {
    Settings {
        torque_limits: false,
        friction_margin: 0.0,
        min_normal_force: 0.0,
        integral: IntegralSettings {
            gain: [0.0; 6],
            ..Default::default()
        },
        slip: SlipSettings {
            speed: 0.0,
            ..Default::default()
        },
        ..Settings::for_model(&model())
    }
}

/// Four feet, and three feet with LF (the paper's leg 4) swinging.
pub fn four_feet() -> ContactSet {
    ContactSet::ALL
}

pub fn three_feet() -> ContactSet {
    ContactSet::ALL.without(Leg::LF)
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random state near the nominal stance: body position +-2 cm, angles +-0.05 rad, joints
/// +-0.05 rad, body velocities +-0.3 m/s or rad/s, joint rates +-0.5 rad/s.
pub fn random_state(rng: &mut ChaCha8Rng) -> State {
    random_state_near(&nominal(), rng)
}

/// [`random_state`] near the stance `q0` of any robot.
pub fn random_state_near(q0: &VectorQ, rng: &mut ChaCha8Rng) -> State {
    let mut q = *q0;
    let mut v = VectorQ::zeros();
    for i in 0..3 {
        q[i] += rng.gen_range(-0.02..0.02);
        v[i] = rng.gen_range(-0.3..0.3);
    }
    for i in 3..6 {
        q[i] += rng.gen_range(-0.05..0.05);
        v[i] = rng.gen_range(-0.3..0.3);
    }
    for i in 6..18 {
        q[i] += rng.gen_range(-0.05..0.05);
        v[i] = rng.gen_range(-0.5..0.5);
    }
    State { q, v }
}

/// Evaluated rigid-body terms for independent checks.
pub struct Eval {
    pub m: MatrixV,
    pub h: VectorQ,
    pub jac: FootJacobians,
    pub feet: FootPositions,
    pub chi: MatrixV,
    pub c: VectorQ,
    pub v_ind: VectorQ,
}

pub fn v_ind(contacts: ContactSet, v: &VectorQ) -> VectorQ {
    let mut out = VectorQ::zeros();
    for i in 0..6 {
        out[i] = v[i];
    }
    for leg in contacts.swing_legs() {
        let col = contacts.independent_index(leg).unwrap();
        for k in 0..3 {
            out[col + k] = v[leg.first_coordinate() + k];
        }
    }
    out
}

pub fn eval(d: &NumericDynamics, contacts: ContactSet, state: &State) -> Eval {
    let mut e = Eval {
        m: MatrixV::zeros(),
        h: VectorQ::zeros(),
        jac: FootJacobians::zeros(),
        feet: FootPositions::zeros(),
        chi: MatrixV::zeros(),
        c: VectorQ::zeros(),
        v_ind: v_ind(contacts, &state.v),
    };
    d.mass_matrix(&state.q, &mut e.m);
    d.nonlinear_effects(&state.q, &state.v, &mut e.h);
    d.foot_jacobians(&state.q, &mut e.jac);
    d.foot_positions(&state.q, &mut e.feet);
    d.chi(contacts, &state.q, &mut e.chi);
    d.chidot_v(contacts, &state.q, &e.v_ind, &mut e.c);
    e
}

/// The stance-foot forces stacked (3p) in leg order.
pub fn stacked_forces(cmd: &Command) -> DVector<f64> {
    let f: Vec<f64> = cmd
        .stance_forces()
        .flat_map(|(_, f)| [f.x, f.y, f.z])
        .collect();
    DVector::from_vec(f)
}

/// The residual of the 6 dynamics rows (35), A_dyn T - B_dyn, relative to |B_dyn|.
pub fn dynamics_residual(e: &Eval, contacts: ContactSet, cmd: &Command) -> f64 {
    let qdd = e.chi * cmd.qdd_ind + e.c;
    let mut rhs = e.m.fixed_rows::<6>(0) * qdd + e.h.fixed_rows::<6>(0);
    let scale = (e.m.fixed_rows::<6>(0) * e.c + e.h.fixed_rows::<6>(0)).norm();
    for (leg, f) in cmd.stance_forces() {
        let jb = e.jac.fixed_view::<3, 6>(3 * leg.index(), 0);
        rhs -= jb.transpose() * f;
    }
    let _ = contacts;
    rhs.norm() / scale.max(1.0)
}

/// Worst friction violation (N) of the stance forces: pyramid with mu/sqrt(2) or cone with mu,
/// and -Fz.
pub fn friction_violation(cmd: &Command, mu: f64, model: FrictionModel) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for (_, f) in cmd.stance_forces() {
        let v = match model {
            FrictionModel::Pyramid => {
                let ma = mu / 2f64.sqrt();
                (f.x.abs() - ma * f.z).max(f.y.abs() - ma * f.z)
            }
            FrictionModel::Cone => (f.x * f.x + f.y * f.y).sqrt() - mu * f.z,
        };
        worst = worst.max(v).max(-f.z);
    }
    worst
}

/// The COP rows recomputed from scratch: for every edge of the stance feet's convex hull shrunk
/// by `margin`, sum_i (n . p_i + c) F_z,i, divided by the total normal force (so in metres: how
/// far the COP is outside the shrunk edge). Returns the worst.
pub fn cop_violation(e: &Eval, contacts: ContactSet, cmd: &Command, margin: f64) -> f64 {
    let pts: Vec<Vector2<f64>> = contacts
        .stance_legs()
        .map(|l| Vector2::new(e.feet[(0, l.index())], e.feet[(1, l.index())]))
        .collect();
    let fz: Vec<f64> = contacts
        .stance_legs()
        .map(|l| cmd.force(l).unwrap().z)
        .collect();
    let total: f64 = fz.iter().sum();
    let mut worst = f64::NEG_INFINITY;
    let centroid = pts.iter().fold(Vector2::zeros(), |a, p| a + p) / pts.len() as f64;
    // Every pair of feet whose line has all other feet on one side is a hull edge.
    for a in 0..pts.len() {
        for b in 0..pts.len() {
            if a == b {
                continue;
            }
            let d = pts[b] - pts[a];
            let mut n = Vector2::new(d.y, -d.x).normalize();
            if n.dot(&(centroid - pts[a])) > 0.0 {
                n = -n;
            }
            let off = -n.dot(&pts[a]);
            if pts.iter().any(|p| n.dot(p) + off > 1e-12) {
                continue;
            }
            let row: f64 = pts
                .iter()
                .zip(&fz)
                .map(|(p, f)| (n.dot(p) + off + margin) * f)
                .sum();
            worst = worst.max(row / total);
        }
    }
    worst
}

/// Solves the full equations of motion (4) for qdd given the command's torques and forces.
pub fn plant_acceleration(e: &Eval, cmd: &Command) -> VectorQ {
    let mut rhs = -e.h;
    for i in 0..12 {
        rhs[6 + i] += cmd.tau[i];
    }
    for (leg, f) in cmd.stance_forces() {
        let j = e.jac.fixed_view::<3, 18>(3 * leg.index(), 0);
        rhs += j.transpose() * f;
    }
    e.m.cholesky().expect("M SPD").solve(&rhs)
}

pub fn dmat(m: &MatrixV) -> DMatrix<f64> {
    DMatrix::from_column_slice(18, 18, m.as_slice())
}

pub fn at_rest() -> Reference {
    Reference::at_rest(nominal())
}

/// The nominal stance with the body moved by (dx, dy) in the horizontal plane and the feet
/// left where they are (each stance leg's joints re-solved by Newton's method).
pub fn shifted_stance(dx: f64, dy: f64) -> VectorQ {
    let d = dynamics();
    let q0 = nominal();
    let mut feet0 = FootPositions::zeros();
    d.foot_positions(&q0, &mut feet0);
    let mut q = q0;
    q[0] += dx;
    q[1] += dy;
    let mut feet = FootPositions::zeros();
    let mut jac = FootJacobians::zeros();
    for _ in 0..50 {
        d.foot_positions(&q, &mut feet);
        d.foot_jacobians(&q, &mut jac);
        for leg in Leg::ALL {
            let j = leg.index();
            let e = feet0.column(j) - feet.column(j);
            let jl = jac
                .fixed_view::<3, 3>(3 * j, leg.first_coordinate())
                .into_owned();
            let step = jl.lu().solve(&e).unwrap();
            for k in 0..3 {
                q[leg.first_coordinate() + k] += step[k];
            }
        }
    }
    d.foot_positions(&q, &mut feet);
    assert!((feet - feet0).norm() < 1e-12, "shifted stance IK");
    q
}

/// A state the robot can be in with `contacts` on the ground, near the stance `q0`: the pose
/// and the base and swing-leg velocities as [`random_state_near`], the stance legs' joint
/// velocities from the base velocity through the foot Jacobians (J_L v_L = -J_b v_b), so that
/// the stance feet stand still and the slip reaction does not trigger.
pub fn consistent_state_near<D: Dynamics>(
    dynamics: &D,
    q0: &VectorQ,
    contacts: ContactSet,
    rng: &mut ChaCha8Rng,
) -> State {
    let mut state = random_state_near(q0, rng);
    let mut jac = FootJacobians::zeros();
    dynamics.foot_jacobians(&state.q, &mut jac);
    let vb = state.v.fixed_rows::<6>(0).into_owned();
    for leg in contacts.stance_legs() {
        let j = leg.index();
        let jb = jac.fixed_view::<3, 6>(3 * j, 0);
        let jl = jac
            .fixed_view::<3, 3>(3 * j, leg.first_coordinate())
            .into_owned();
        let vl = jl
            .lu()
            .solve(&(-(jb * vb)))
            .expect("a stance leg near the stance is regular");
        state
            .v
            .fixed_rows_mut::<3>(leg.first_coordinate())
            .copy_from(&vl);
    }
    state
}
