//! Swing-foot trajectories from lift-off to touchdown, in local normalized time `s ∈ [0, 1]`.
//!
//! With `Δ = p₁ − p₀` and the minimum-jerk blend `β(s) = 10s³ − 15s⁴ + 6s⁵`:
//! ```text
//! x(s) = x₀ + Δx β(s),   y(s) = y₀ + Δy β(s)                       (quintic)
//! z(s) = z₀ + Δz β(s) + b · 64 s³ (1 − s)³                          (6th order)
//! b    = max(z₀, z₁) + h − (z₀ + z₁)/2
//! ```
//! `β` has zero first and second derivatives at both ends, and so does the bump
//! `64 s³(1 − s)³` (it vanishes with its first two derivatives at 0 and 1, and equals 1 at
//! `s = 1/2`): the foot leaves and lands with zero velocity and zero acceleration, and at
//! `s = 1/2` it is `h` (the apex height) above the higher of its two ends. World axes.

use nalgebra::Vector3;

/// Position and its first two derivatives with respect to the normalized time `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingSample {
    /// Position (world, m).
    pub position: Vector3<f64>,
    /// `dp/ds` (m per unit of `s`); divide by the swing duration for m/s.
    pub velocity: Vector3<f64>,
    /// `d²p/ds²` (m per unit of `s²`); divide by the squared duration for m/s².
    pub acceleration: Vector3<f64>,
}

/// A swing trajectory from `start` (lift-off) to `end` (touchdown) with apex height `apex`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SwingTrajectory {
    /// Lift-off position (world, m).
    pub start: Vector3<f64>,
    /// Touchdown position (world, m).
    pub end: Vector3<f64>,
    /// Apex height above `max(start.z, end.z)` at `s = 1/2` (m).
    pub apex: f64,
}

impl SwingTrajectory {
    /// A swing from `start` to `end` rising `apex` above the higher end.
    #[must_use]
    pub fn new(start: Vector3<f64>, end: Vector3<f64>, apex: f64) -> Self {
        Self { start, end, apex }
    }

    /// Samples at normalized time `s`, clamped to `[0, 1]` (NaN is taken as 0).
    #[must_use]
    pub fn sample(&self, s: f64) -> SwingSample {
        let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) };
        let (s2, s3) = (s * s, s * s * s);
        let beta = s3 * (10.0 - 15.0 * s + 6.0 * s2);
        let dbeta = 30.0 * s2 * (1.0 - s) * (1.0 - s);
        let ddbeta = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s);
        let u = 1.0 - s;
        // bump = 64 s³u³, bump' = 192 s²u²(u − s), bump'' = 192 (2su(u − s)² − 2s²u²).
        let bump = 64.0 * s3 * u * u * u;
        let dbump = 192.0 * s2 * u * u * (u - s);
        let ddbump = 192.0 * (2.0 * s * u * (u - s) * (u - s) - 2.0 * s2 * u * u);
        let delta = self.end - self.start;
        let b = self.start.z.max(self.end.z) + self.apex - 0.5 * (self.start.z + self.end.z);
        let lift = Vector3::new(0.0, 0.0, b);
        SwingSample {
            position: self.start + delta * beta + lift * bump,
            velocity: delta * dbeta + lift * dbump,
            acceleration: delta * ddbeta + lift * ddbump,
        }
    }

    /// Position at normalized time `s` (clamped to `[0, 1]`).
    #[must_use]
    pub fn position(&self, s: f64) -> Vector3<f64> {
        self.sample(s).position
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_apex() {
        let sw = SwingTrajectory::new(
            Vector3::new(0.1, 0.2, 0.0),
            Vector3::new(0.2, 0.1, 0.02),
            0.05,
        );
        for s in [0.0, 1.0] {
            let x = sw.sample(s);
            assert!(x.velocity.norm() < 1e-12 && x.acceleration.norm() < 1e-12);
        }
        assert!((sw.position(0.0) - sw.start).norm() < 1e-15);
        assert!((sw.position(1.0) - sw.end).norm() < 1e-15);
        assert!((sw.position(0.5).z - 0.07).abs() < 1e-12);
        // derivatives against finite differences
        let h = 1e-6;
        for k in 1..10 {
            let s = f64::from(k) / 10.0;
            let fd_v = (sw.position(s + h) - sw.position(s - h)) / (2.0 * h);
            let fd_a = (sw.sample(s + h).velocity - sw.sample(s - h).velocity) / (2.0 * h);
            assert!((fd_v - sw.sample(s).velocity).norm() < 1e-7);
            assert!((fd_a - sw.sample(s).acceleration).norm() < 1e-6);
        }
    }
}
