//! The numeric reference dynamics (`quadbal::dynamics::numeric`) against identities that any correct
//! implementation satisfies and against independent direct computations, at seeded random
//! states.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use quadbal::dynamics::numeric::kinematics::link_poses;
use quadbal::dynamics::numeric::tree::JointKind;
use quadbal::dynamics::numeric::{NumericDynamics, SingularLeg};
use quadbal::dynamics::{FootJacobians, FootPositions, FootVector, MatrixV, VectorQ};
use quadbal::{ContactSet, Dynamics, Joint, Leg, Model, NV, N_BASE};

const STATES: usize = 200;
/// States for the per-contact-set checks, each run for all 16 sets (800 cases per check).
const CONTACT_STATES: usize = 50;
/// Exact identities (different algorithms for the same quantity), relative.
const EXACT: f64 = 1e-9;
/// Five-point central differences along a unit direction in q with step `FD_STEP`: truncation
/// ~ FD_STEP^4, round-off ~ eps / FD_STEP, both well below sqrt(eps) ~ 1.5e-8, relative, even
/// at the near-singular legs that uniform sampling within the joint limits produces (the
/// three-point rule does not reach sqrt(eps) there: chi grows like the inverse condition number
/// of J_L and its third derivative like its cube).
const FD_STEP: f64 = 1e-4;
const FD: f64 = 2e-8;

/// d/ds f(s) at s = 0 by the five-point stencil with step `FD_STEP`.
fn derivative<const R: usize, const C: usize>(
    f: impl Fn(f64) -> nalgebra::SMatrix<f64, R, C>,
) -> nalgebra::SMatrix<f64, R, C> {
    let h = FD_STEP;
    ((f(h) - f(-h)) * 8.0 - f(2.0 * h) + f(-2.0 * h)) / (12.0 * h)
}

fn model() -> Model {
    Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap()
}

fn dynamics() -> NumericDynamics {
    NumericDynamics::new(model())
}

/// A standard normal sample (Box-Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = 1.0 - rng.gen::<f64>();
    let v: f64 = rng.gen();
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// Joint angles uniform within the position limits, body position in a box, yaw, pitch, roll
/// in +-0.5 rad.
fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> VectorQ {
    let mut q = VectorQ::zeros();
    q[0] = rng.gen_range(-1.0..1.0);
    q[1] = rng.gen_range(-1.0..1.0);
    q[2] = rng.gen_range(0.1..0.6);
    for i in 3..6 {
        q[i] = rng.gen_range(-0.5..0.5);
    }
    for leg in Leg::ALL {
        for joint in Joint::ALL {
            let [lo, hi] = model.legs[leg.index()].position_limits[joint.index()];
            q[leg.first_coordinate() + joint.index()] = rng.gen_range(lo..hi);
        }
    }
    q
}

fn random_v(rng: &mut ChaCha8Rng) -> VectorQ {
    VectorQ::from_fn(|_, _| normal(rng))
}

fn states(seed: u64) -> impl Iterator<Item = (VectorQ, VectorQ)> {
    some_states(seed, STATES)
}

fn some_states(seed: u64, count: usize) -> impl Iterator<Item = (VectorQ, VectorQ)> {
    let model = model();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count).map(move |_| {
        let q = random_q(&model, &mut rng);
        let v = random_v(&mut rng);
        (q, v)
    })
}

/// |a - b| <= tol * max(|a|, |b|, floor), Frobenius norms.
#[track_caller]
fn assert_close<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
    tol: f64,
    floor: f64,
    what: &str,
) {
    let err = (a - b).norm();
    let scale = a.norm().max(b.norm()).max(floor);
    assert!(
        err <= tol * scale,
        "{what}: error {err:e} > {tol:e} * {scale:e}\n{a}\n{b}"
    );
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let d = dynamics();
    let mut m = MatrixV::zeros();
    for (q, _) in states(1) {
        d.mass_matrix(&q, &mut m);
        assert_close(&m, &m.transpose(), 1e-14, 0.0, "M symmetric");
        assert!(m.cholesky().is_some(), "M not positive definite at {q}");
    }
}

#[test]
fn mass_matrix_columns_equal_inverse_dynamics_of_unit_accelerations() {
    let d = dynamics();
    let mut m = MatrixV::zeros();
    let mut h = VectorQ::zeros();
    for (q, v) in states(2) {
        d.mass_matrix(&q, &mut m);
        d.nonlinear_effects(&q, &v, &mut h);
        let mut from_rnea = MatrixV::zeros();
        for i in 0..NV {
            let column = d.rnea(&q, &v, &VectorQ::ith(i, 1.0)) - h;
            from_rnea.set_column(i, &column);
        }
        assert_close(&m, &from_rnea, EXACT, 0.0, "M vs RNEA(e_i) - h");
    }
}

#[test]
fn gravity_is_h_at_zero_velocity_and_carries_the_total_weight() {
    let model = model();
    let d = dynamics();
    let weight = model.total_mass() * model.gravity;
    let (mut g, mut h) = (VectorQ::zeros(), VectorQ::zeros());
    for (q, _) in states(3) {
        d.gravity(&q, &mut g);
        d.nonlinear_effects(&q, &VectorQ::zeros(), &mut h);
        assert_close(&g, &h, 1e-15, 0.0, "G vs h(q, 0)");
        // generalised force along the world x, y, z translations: the weight
        let fz = VectorQ::ith(2, weight);
        assert_close(
            &g.fixed_rows::<3>(0).into_owned(),
            &fz.fixed_rows::<3>(0).into_owned(),
            EXACT,
            0.0,
            "G translational part",
        );
        // the yaw axis is vertical: gravity has no moment about it
        assert!(g[3].abs() <= EXACT * weight, "G yaw = {}", g[3]);
    }
}

/// Foot positions by direct composition of rotation matrices (nalgebra's own axis-angle and
/// Euler-angle constructors), independent of the tree code.
fn direct_foot_positions(model: &Model, q: &VectorQ) -> FootPositions {
    let r = Rotation3::from_euler_angles(q[5], q[4], q[3]); // Rz(yaw) Ry(pitch) Rx(roll)
    let body = Vector3::new(q[0], q[1], q[2]);
    let mut p = FootPositions::zeros();
    for leg in Leg::ALL {
        let lm = &model.legs[leg.index()];
        let rot = |k: usize| {
            Rotation3::from_axis_angle(
                &Unit::new_normalize(lm.axes[k]),
                q[leg.first_coordinate() + k],
            )
        };
        let tip =
            lm.origins[0] + rot(0) * (lm.origins[1] + rot(1) * (lm.origins[2] + rot(2) * lm.foot));
        p.set_column(leg.index(), &(body + r * tip));
    }
    p
}

#[test]
fn foot_positions_match_direct_composition() {
    let model = model();
    let d = dynamics();
    let mut p = FootPositions::zeros();
    for (q, _) in states(4) {
        d.foot_positions(&q, &mut p);
        assert_close(&p, &direct_foot_positions(&model, &q), 1e-14, 1.0, "feet");
    }
    // zero angles: legs straight down from the hips
    let mut q = VectorQ::zeros();
    q[2] = 0.5;
    d.foot_positions(&q, &mut p);
    for leg in Leg::ALL {
        let lm = &model.legs[leg.index()];
        let expected =
            Vector3::new(0.0, 0.0, 0.5) + lm.origins[0] + lm.origins[1] + lm.origins[2] + lm.foot;
        assert!((p.column(leg.index()) - expected).norm() < 1e-15, "{leg}");
    }
}

fn foot_positions(d: &NumericDynamics, q: &VectorQ) -> FootVector {
    let mut p = FootPositions::zeros();
    d.foot_positions(q, &mut p);
    FootVector::from_column_slice(p.as_slice())
}

fn foot_jacobians(d: &NumericDynamics, q: &VectorQ) -> FootJacobians {
    let mut j = FootJacobians::zeros();
    d.foot_jacobians(q, &mut j);
    j
}

#[test]
fn foot_jacobians_equal_finite_differences_of_foot_positions() {
    let d = dynamics();
    for (q, _) in states(5) {
        let j = foot_jacobians(&d, &q);
        let mut fd = FootJacobians::zeros();
        for i in 0..NV {
            let col = derivative(|s| foot_positions(&d, &(q + VectorQ::ith(i, s))));
            fd.set_column(i, &col);
        }
        assert_close(&j, &fd, FD, 0.0, "J vs finite differences");
        // each foot depends only on the body and its own leg
        for leg in Leg::ALL {
            for other in Leg::ALL.into_iter().filter(|&o| o != leg) {
                let block = j.fixed_view::<3, 3>(3 * leg.index(), other.first_coordinate());
                assert_eq!(block.norm(), 0.0, "foot {leg} on joints of {other}");
            }
        }
    }
}

#[test]
fn jdot_v_equals_finite_differences_of_j_v_along_v() {
    let d = dynamics();
    let mut jdv = FootVector::zeros();
    for (q, v) in states(6) {
        d.foot_jdot_v(&q, &v, &mut jdv);
        let u = v / v.norm();
        let fd = derivative(|s| foot_jacobians(&d, &(q + u * s))) * v * v.norm();
        assert_close(&jdv, &fd, FD, 0.0, "Jdot v vs finite differences");
    }
}

#[test]
fn leg_jacobian_determinants_are_those_of_the_leg_blocks() {
    let d = dynamics();
    for (q, _) in states(7) {
        let j = foot_jacobians(&d, &q);
        let dets = d.leg_jacobian_determinants(&q);
        for leg in Leg::ALL {
            let block = j
                .fixed_view::<3, 3>(3 * leg.index(), leg.first_coordinate())
                .into_owned();
            let det = block.determinant();
            assert!((dets[leg.index()] - det).abs() <= 1e-15, "{leg}");
        }
    }
}

/// 0.5 sum_i (m_i |v_com,i|^2 + w_i^T I_i w_i), with each link's world velocities from the
/// geometric chain of its ancestors' joint axes and the model's own inertials.
fn direct_kinetic_energy(d: &NumericDynamics, q: &VectorQ, v: &VectorQ) -> f64 {
    let model = d.model();
    let tree = d.tree();
    let poses = link_poses(tree, q);
    let mut energy = 0.0;
    let links = inertials(model);
    for (i, inertial) in links {
        let com = poses.position[i] + poses.rotation[i] * inertial.com;
        let (mut w, mut vc) = (Vector3::zeros(), Vector3::zeros());
        let mut k = Some(i);
        while let Some(j) = k {
            let axis = poses.rotation[j] * tree.joint[j].axis();
            match tree.joint[j] {
                JointKind::Prismatic(_) => vc += axis * v[j],
                JointKind::Revolute(_) => {
                    w += axis * v[j];
                    vc += axis.cross(&(com - poses.position[j])) * v[j];
                }
            }
            k = tree.parent[j];
        }
        let inertia: Matrix3<f64> =
            poses.rotation[i] * inertial.inertia * poses.rotation[i].transpose();
        energy += 0.5 * inertial.mass * vc.norm_squared() + 0.5 * w.dot(&(inertia * w));
    }
    energy
}

#[test]
fn kinetic_energy_equals_the_sum_over_bodies() {
    let d = dynamics();
    let mut m = MatrixV::zeros();
    for (q, v) in states(8) {
        d.mass_matrix(&q, &mut m);
        let from_m = 0.5 * v.dot(&(m * v));
        let direct = direct_kinetic_energy(&d, &q, &v);
        assert!(
            (from_m - direct).abs() <= EXACT * direct,
            "T from M {from_m} vs direct {direct}"
        );
    }
}

fn stance_rows(set: ContactSet, j: &FootJacobians) -> Vec<[f64; NV]> {
    set.stance_legs()
        .flat_map(|leg| (0..3).map(move |r| 3 * leg.index() + r))
        .map(|row| {
            let mut out = [0.0; NV];
            for (c, o) in out.iter_mut().enumerate() {
                *o = j[(row, c)];
            }
            out
        })
        .collect()
}

#[test]
fn chi_spans_the_stance_constraints_for_every_contact_set() {
    let d = dynamics();
    let mut chi = MatrixV::zeros();
    for (q, _) in some_states(9, CONTACT_STATES) {
        let j = foot_jacobians(&d, &q);
        for set in ContactSet::all() {
            d.try_chi(set, &q, &mut chi).unwrap();
            let n = set.n_ind();
            // structure: body rows identity, swing rows identity on their own columns,
            // unused columns zero
            for r in 0..N_BASE {
                for c in 0..NV {
                    assert_eq!(
                        chi[(r, c)],
                        if r == c { 1.0 } else { 0.0 },
                        "{set} body row"
                    );
                }
            }
            for c in n..NV {
                assert_eq!(chi.column(c).norm(), 0.0, "{set} unused column {c}");
            }
            for leg in set.swing_legs() {
                let col = set.independent_index(leg).unwrap();
                for k in 0..3 {
                    for c in 0..NV {
                        let expected = if c == col + k { 1.0 } else { 0.0 };
                        assert_eq!(
                            chi[(leg.first_coordinate() + k, c)],
                            expected,
                            "{set} swing {leg}"
                        );
                    }
                }
            }
            // J_stance chi = 0 and chi^T J_stance^T = 0, relative to |J| |chi|
            let scale = j.norm() * chi.norm();
            for row in stance_rows(set, &j) {
                let jc: f64 = (0..n)
                    .map(|c| (0..NV).map(|k| row[k] * chi[(k, c)]).sum::<f64>().powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(jc <= 1e-10 * scale, "{set}: |J chi| = {jc:e}");
                let jrow = nalgebra::SVector::<f64, NV>::from_column_slice(&row);
                let ct_jt = chi.transpose() * jrow;
                assert!(
                    ct_jt.norm() <= 1e-10 * scale,
                    "{set}: |chi^T J^T| = {:e}",
                    ct_jt.norm()
                );
            }
        }
    }
}

#[test]
fn chidot_v_equals_finite_differences_of_chi_along_qd() {
    let d = dynamics();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let mut chi = MatrixV::zeros();
    let mut out = VectorQ::zeros();
    for (q, _) in some_states(11, CONTACT_STATES) {
        for set in ContactSet::all() {
            let n = set.n_ind();
            // entries past n_ind must not be read: make them poison
            let v_ind = VectorQ::from_fn(|i, _| if i < n { normal(&mut rng) } else { f64::NAN });
            let v_used = VectorQ::from_fn(|i, _| if i < n { v_ind[i] } else { 0.0 });
            d.try_chi(set, &q, &mut chi).unwrap();
            let qd = chi * v_used;
            d.try_chidot_v(set, &q, &v_ind, &mut out).unwrap();
            let u = qd / qd.norm();
            let fd = derivative(|s| {
                let mut c = MatrixV::zeros();
                d.chi(set, &(q + u * s), &mut c);
                c * v_used
            }) * qd.norm();
            assert_close(&out, &fd, FD, 0.0, &format!("chidot v of {set}"));
            for leg in set.swing_legs() {
                for k in 0..3 {
                    assert_eq!(out[leg.first_coordinate() + k], 0.0);
                }
            }
            for r in 0..N_BASE {
                assert_eq!(out[r], 0.0);
            }
        }
    }
}

#[test]
fn chidot_v_keeps_stance_feet_unaccelerated() {
    // qdd = chi qdd_ind + chidot qd_ind makes J qdd + Jdot qd = 0 on the stance feet.
    let d = dynamics();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut chi, mut cdv, mut jdv) = (MatrixV::zeros(), VectorQ::zeros(), FootVector::zeros());
    for (q, _) in some_states(13, CONTACT_STATES) {
        let j = foot_jacobians(&d, &q);
        for set in ContactSet::all() {
            let n = set.n_ind();
            let v_ind = VectorQ::from_fn(|i, _| if i < n { normal(&mut rng) } else { 0.0 });
            let a_ind = VectorQ::from_fn(|i, _| if i < n { normal(&mut rng) } else { 0.0 });
            d.chi(set, &q, &mut chi);
            d.chidot_v(set, &q, &v_ind, &mut cdv);
            let qd = chi * v_ind;
            let qdd = chi * a_ind + cdv;
            d.foot_jdot_v(&q, &qd, &mut jdv);
            let acc = j * qdd + jdv;
            let scale = (j * qdd).norm() + jdv.norm();
            for leg in set.stance_legs() {
                let a = acc.fixed_rows::<3>(3 * leg.index()).norm();
                assert!(
                    a <= EXACT * scale,
                    "{set}: stance {leg} accelerates by {a:e}"
                );
            }
        }
    }
}

#[test]
fn a_straight_knee_is_reported_not_divided_by() {
    let d = dynamics();
    let mut q = VectorQ::zeros();
    q[2] = 0.42;
    let dets = d.leg_jacobian_determinants(&q);
    assert!(dets.iter().all(|x| x.abs() < 1e-15), "{dets:?}");
    let mut chi = MatrixV::zeros();
    let err = d.try_chi(ContactSet::ALL, &q, &mut chi).unwrap_err();
    assert_eq!(err.leg, Leg::LF);
    let rows = chi.fixed_view::<3, N_BASE>(Leg::LF.first_coordinate(), 0);
    assert!(rows.iter().all(|x| x.is_nan()), "{chi}");
    // a swinging straight leg is fine
    let set = ContactSet::ALL
        .without(Leg::LF)
        .without(Leg::RF)
        .without(Leg::LH)
        .without(Leg::RH);
    assert_eq!(d.try_chi(set, &q, &mut chi), Ok::<(), SingularLeg>(()));
    let mut out = VectorQ::zeros();
    assert!(d
        .try_chidot_v(ContactSet::ALL, &q, &VectorQ::zeros(), &mut out)
        .is_err());
}

#[test]
fn nominal_configuration_stands_on_the_ground_below_the_hips() {
    let model = model();
    let d = dynamics();
    let q = model.nominal_configuration();
    let h = model.nominal.base_height;
    assert_eq!(
        q.fixed_rows::<N_BASE>(0).into_owned(),
        VectorQ::ith(2, h).fixed_rows::<N_BASE>(0)
    );
    let mut p = FootPositions::zeros();
    d.foot_positions(&q, &mut p);
    for leg in Leg::ALL {
        let hip = model.legs[leg.index()].origins[0];
        let foot = p.column(leg.index());
        assert!(
            (foot - Vector3::new(hip.x, hip.y, 0.0)).norm() <= 1e-10,
            "{leg}: {foot}"
        );
        let kfe = q[leg.first_coordinate() + Joint::KFE.index()];
        assert!(kfe < 0.0, "{leg} knee {kfe} bends back, as the paper's");
        for joint in Joint::ALL {
            let [lo, hi] = model.legs[leg.index()].position_limits[joint.index()];
            let a = q[leg.first_coordinate() + joint.index()];
            assert!((lo..=hi).contains(&a), "{leg} {joint} = {a}");
        }
    }
    // the analytic knee angle of a planar two-link leg (thigh l1, shank l2) reaching down by h
    let (l1, l2) = (
        model.legs[Leg::RH.index()].origins[2].norm(),
        model.legs[Leg::RH.index()].foot.norm(),
    );
    let c: f64 = (h * h - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    let kfe = q[Leg::RH.first_coordinate() + Joint::KFE.index()];
    assert!(
        (kfe.abs() - c.acos()).abs() < 1e-12,
        "{kfe} vs {}",
        c.acos()
    );
    // the stance is regular
    assert!(d
        .leg_jacobian_determinants(&q)
        .iter()
        .all(|x| x.abs() > 1e-4));
}

/// (link index, inertial) of every body with mass properties, from the model.
fn inertials(model: &Model) -> Vec<(usize, quadbal::model::Inertial)> {
    let mut links = vec![(N_BASE - 1, model.body.inertial.clone())];
    for leg in Leg::ALL {
        for joint in Joint::ALL {
            links.push((
                leg.first_coordinate() + joint.index(),
                model.legs[leg.index()].links[joint.index()].clone(),
            ));
        }
    }
    links
}

#[test]
fn gravity_is_the_gradient_of_the_potential_energy() {
    let model = model();
    let d = dynamics();
    let links = inertials(&model);
    let potential = |q: &VectorQ| -> nalgebra::SMatrix<f64, 1, 1> {
        let poses = link_poses(d.tree(), q);
        let u: f64 = links
            .iter()
            .map(|(i, l)| {
                l.mass * model.gravity * (poses.position[*i] + poses.rotation[*i] * l.com).z
            })
            .sum();
        nalgebra::SMatrix::<f64, 1, 1>::new(u)
    };
    let mut g = VectorQ::zeros();
    for (q, _) in some_states(14, CONTACT_STATES) {
        d.gravity(&q, &mut g);
        let fd = VectorQ::from_fn(|i, _| derivative(|s| potential(&(q + VectorQ::ith(i, s))))[0]);
        assert_close(&g, &fd, FD, 0.0, "G vs dU/dq");
    }
}

#[test]
fn velocity_terms_follow_from_the_mass_matrix() {
    // Lagrange: V(q, v) = Mdot v - d/dq (v^T M v / 2), derivatives of CRBA by finite differences
    // against the velocity terms of RNEA.
    let d = dynamics();
    let mass = |q: &VectorQ| {
        let mut m = MatrixV::zeros();
        d.mass_matrix(q, &mut m);
        m
    };
    let (mut h, mut g) = (VectorQ::zeros(), VectorQ::zeros());
    for (q, v) in some_states(15, 20) {
        d.nonlinear_effects(&q, &v, &mut h);
        d.gravity(&q, &mut g);
        let u = v / v.norm();
        let mdot_v = derivative(|s| mass(&(q + u * s))) * v * v.norm();
        let dt_dq = VectorQ::from_fn(|i, _| {
            derivative(|s| (v.transpose() * mass(&(q + VectorQ::ith(i, s))) * v) * 0.5)[0]
        });
        assert_close(&(h - g), &(mdot_v - dt_dq), FD, 0.0, "V vs Lagrange");
    }
}
