//! Seeded random states shared by the integration tests.
#![allow(dead_code)]

use quadbal::dynamics::VectorQ;
use quadbal::{Joint, Leg, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn model() -> Model {
    Model::from_file("models/starleth.toml").expect("the shipped model loads")
}

/// Every shipped model (`models/*.toml`: the paper's robot and the imported ones), by name.
pub fn models() -> Vec<Model> {
    let mut paths: Vec<_> = std::fs::read_dir("models")
        .expect("models/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| Model::from_file(p).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Joint angles uniform over their limits, the body anywhere near the origin with yaw, pitch and
/// roll within +-0.5 rad, velocities of a few units.
pub fn random_state(rng: &mut impl Rng, model: &Model) -> (VectorQ, VectorQ) {
    let mut q = VectorQ::zeros();
    for i in 0..3 {
        q[i] = rng.gen_range(-1.0..1.0);
    }
    q[2] += model.nominal.base_height;
    for i in 3..6 {
        q[i] = rng.gen_range(-0.5..0.5);
    }
    for leg in Leg::ALL {
        for joint in Joint::ALL {
            let [lo, hi] = model.legs[leg.index()].position_limits[joint.index()];
            q[leg.first_coordinate() + joint.index()] = rng.gen_range(lo..hi);
        }
    }
    let v = VectorQ::from_fn(|_, _| rng.gen_range(-2.0..2.0));
    (q, v)
}

/// max |a - b| / max(1, max |b|): relative to the size of the reference, absolute near zero.
pub fn rel_err<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}
