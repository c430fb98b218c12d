//! Seeded sensor noise: what the controller measures instead of the plant's exact state.
//!
//! A small generator of our own (SplitMix64, Box-Muller for the normal deviates) rather than a
//! dependency: a run must be reproducible from its scenario file alone, on every platform and
//! every version of this crate, and a tick must not allocate. The same seed gives the same
//! noise, bit for bit.

use crate::controller::State;
use crate::{JOINTS_PER_LEG, N_BASE, N_LEGS};

/// SplitMix64 (Steele, Lea and Flood 2014): a 64-bit state, one addition and a mix per draw,
/// which passes BigCrush; plenty for sensor noise, and every seed (0 included) is a good one.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseRng {
    state: u64,
    /// The second deviate of the last Box-Muller pair, handed out by the next call.
    spare: Option<f64>,
}

impl NoiseRng {
    /// The generator started at `seed`.
    pub fn new(seed: u64) -> Self {
        NoiseRng {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform deviate in (0, 1]: never 0, so that its logarithm is finite.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal deviate (Box-Muller, both values of each pair used).
    pub fn normal(&mut self) -> f64 {
        if let Some(x) = self.spare.take() {
            return x;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let phi = 2.0 * std::f64::consts::PI * self.uniform();
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }
}

/// Standard deviations of the white, normal noise on each measured quantity (zero: exact).
/// Every value is per coordinate, in the units of q and v (docs/method.md section 2).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct NoiseLevels {
    /// Base position x, y, z (m).
    pub base_position: f64,
    /// Base orientation: yaw, pitch, roll (rad).
    pub base_orientation: f64,
    /// Base linear velocity (m/s).
    pub base_linear_velocity: f64,
    /// Base angular velocity: the Euler-angle rates (rad/s).
    pub base_angular_velocity: f64,
    /// Joint angles (rad).
    pub joint_position: f64,
    /// Joint velocities (rad/s).
    pub joint_velocity: f64,
}

impl NoiseLevels {
    /// Whether every level is zero (the measurement is the plant's state).
    pub fn is_zero(&self) -> bool {
        *self == NoiseLevels::default()
    }
}

/// The noisy sensors: the plant's state plus seeded normal noise of [`NoiseLevels`].
#[derive(Debug, Clone, PartialEq)]
pub struct SensorNoise {
    levels: NoiseLevels,
    rng: NoiseRng,
}

impl SensorNoise {
    /// Noise of `levels` drawn from the generator seeded with `seed`.
    pub fn new(levels: NoiseLevels, seed: u64) -> Self {
        SensorNoise {
            levels,
            rng: NoiseRng::new(seed),
        }
    }

    /// The levels.
    pub fn levels(&self) -> &NoiseLevels {
        &self.levels
    }

    /// What the sensors report of `state`. Draws the same number of deviates whatever the
    /// levels (36 per call), so a zero level on one quantity leaves the others' noise as it
    /// was: changing one level changes one quantity's noise only.
    pub fn measure(&mut self, state: &State) -> State {
        let l = &self.levels;
        let mut out = *state;
        for i in 0..N_BASE {
            let (sq, sv) = if i < 3 {
                (l.base_position, l.base_linear_velocity)
            } else {
                (l.base_orientation, l.base_angular_velocity)
            };
            out.q[i] += sq * self.rng.normal();
            out.v[i] += sv * self.rng.normal();
        }
        for j in N_BASE..N_BASE + N_LEGS * JOINTS_PER_LEG {
            out.q[j] += l.joint_position * self.rng.normal();
            out.v[j] += l.joint_velocity * self.rng.normal();
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::NoiseRng;

    #[test]
    fn normal_deviates_have_unit_variance() {
        let mut rng = NoiseRng::new(7);
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.02, "{var}");
    }

    #[test]
    fn the_same_seed_gives_the_same_sequence() {
        let mut a = NoiseRng::new(42);
        let mut b = NoiseRng::new(42);
        let mut c = NoiseRng::new(43);
        let xa: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let xb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        let xc: Vec<u64> = (0..8).map(|_| c.next_u64()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }
}
