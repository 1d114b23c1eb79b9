//! The measured state of the online loop: the simulator's state as a state estimator gives it,
//! with optional zero-mean Gaussian noise, drawn afresh every control tick from a seeded
//! generator.
//!
//! The noise acts on the estimate's parts separately (σ per part, [`StateNoise`]): base
//! position (world axes), base orientation (a rotation vector in the base frame, applied as
//! `R exp([δθ]×)`), base linear and angular velocity (base frame, as `v` holds them), joint
//! positions and joint rates. With every σ zero the estimate is the state itself.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use wbc::StateEstimate;

/// Standard deviations of the estimate's noise, per part.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StateNoise {
    /// Base position (m).
    pub base_position: f64,
    /// Base orientation (rad, per axis of the rotation vector).
    pub base_orientation: f64,
    /// Base linear velocity (m/s).
    pub base_linear_velocity: f64,
    /// Base angular velocity (rad/s).
    pub base_angular_velocity: f64,
    /// Joint positions (rad).
    pub joint_position: f64,
    /// Joint rates (rad/s).
    pub joint_rate: f64,
}

impl StateNoise {
    /// The noise of a legged robot's state estimator fusing joint encoders, an IMU and leg
    /// odometry: 2 mm and 0.5° on the base pose, 2 cm/s and 0.05 rad/s on its twist,
    /// 1 mrad and 0.05 rad/s on the joints.
    #[must_use]
    pub fn estimator() -> Self {
        Self {
            base_position: 0.002,
            base_orientation: 0.5_f64.to_radians(),
            base_linear_velocity: 0.02,
            base_angular_velocity: 0.05,
            joint_position: 0.001,
            joint_rate: 0.05,
        }
    }

    /// Whether every σ is zero.
    #[must_use]
    pub fn is_zero(&self) -> bool {
        *self == Self::default()
    }
}

/// A [`StateEstimate`] with [`StateNoise`]; its estimates allocate nothing.
#[derive(Clone, Debug)]
pub struct NoisyEstimate {
    noise: StateNoise,
    rng: ChaCha8Rng,
    q: Vec<f64>,
    v: Vec<f64>,
}

impl NoisyEstimate {
    /// An estimate of a robot with `nq` and `nv` coordinates, its noise drawn from `seed`.
    #[must_use]
    pub fn new(noise: StateNoise, nq: usize, nv: usize, seed: u64) -> Self {
        Self {
            noise,
            rng: ChaCha8Rng::seed_from_u64(seed),
            q: vec![0.0; nq],
            v: vec![0.0; nv],
        }
    }

    fn draw(&mut self, sigma: f64) -> f64 {
        let z: f64 = StandardNormal.sample(&mut self.rng);
        sigma * z
    }

    fn draw3(&mut self, sigma: f64) -> Vector3<f64> {
        Vector3::new(self.draw(sigma), self.draw(sigma), self.draw(sigma))
    }
}

impl StateEstimate for NoisyEstimate {
    fn estimate<'a>(&'a mut self, q: &'a [f64], v: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        if self.noise.is_zero() || q.len() != self.q.len() || v.len() != self.v.len() {
            return (q, v);
        }
        let n = self.noise;
        let dp = self.draw3(n.base_position);
        let dtheta = self.draw3(n.base_orientation);
        let dlin = self.draw3(n.base_linear_velocity);
        let dang = self.draw3(n.base_angular_velocity);
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        for (x, d) in self.q[..3].iter_mut().zip(dp.iter()) {
            *x += d;
        }
        let r = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
        let noisy = r * UnitQuaternion::from_scaled_axis(dtheta);
        self.q[3..7].copy_from_slice(&[noisy.i, noisy.j, noisy.k, noisy.w]);
        for (x, d) in self.v[..6].iter_mut().zip(dlin.iter().chain(dang.iter())) {
            *x += d;
        }
        for k in 7..self.q.len() {
            self.q[k] += self.draw(n.joint_position);
        }
        for k in 6..self.v.len() {
            self.v[k] += self.draw(n.joint_rate);
        }
        (&self.q, &self.v)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    fn standing() -> (Vec<f64>, Vec<f64>) {
        let mut q = vec![0.0; 19];
        q[2] = 0.235;
        q[6] = 1.0;
        (q, vec![0.0; 18])
    }

    #[test]
    fn zero_noise_is_the_state() {
        let (q, v) = standing();
        let mut e = NoisyEstimate::new(StateNoise::default(), 19, 18, 1);
        let (eq, ev) = e.estimate(&q, &v);
        assert_eq!((eq, ev), (&q[..], &v[..]));
    }

    #[test]
    fn the_noise_has_its_standard_deviations_and_a_unit_quaternion() {
        let (q, v) = standing();
        let noise = StateNoise::estimator();
        let mut e = NoisyEstimate::new(noise, 19, 18, 2);
        let n = 20_000;
        let (mut px, mut jr, mut qn) = (0.0, 0.0, 0.0_f64);
        for _ in 0..n {
            let (eq, ev) = e.estimate(&q, &v);
            px += eq[0] * eq[0];
            jr += ev[10] * ev[10];
            let norm = eq[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            qn = qn.max((norm - 1.0).abs());
        }
        let sd = |s: f64| (s / n as f64).sqrt();
        assert!(
            (sd(px) / noise.base_position - 1.0).abs() < 0.03,
            "{}",
            sd(px)
        );
        assert!((sd(jr) / noise.joint_rate - 1.0).abs() < 0.03, "{}", sd(jr));
        assert!(qn < 1e-12);
    }

    #[test]
    fn the_same_seed_gives_the_same_noise() {
        let (q, v) = standing();
        let mut a = NoisyEstimate::new(StateNoise::estimator(), 19, 18, 5);
        let mut b = NoisyEstimate::new(StateNoise::estimator(), 19, 18, 5);
        for _ in 0..10 {
            let x = a.estimate(&q, &v).0.to_vec();
            assert_eq!(x, b.estimate(&q, &v).0);
        }
    }
}
