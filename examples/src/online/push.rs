//! The push benchmark (after the robustness protocol of BiConMP, Meduri et al. 2023): a
//! horizontal force on the base, held [`PushSettings::duration`], in each of
//! [`PushSettings::directions`] directions, at a random phase of a test motion; the force grows
//! by [`PushSettings::growth`] from [`PushSettings::first_force`] until the robot falls, and the
//! result is the largest impulse survived (N·s).
//!
//! Each (direction, seed) draws one test motion of the family (`(seed · directions + j) mod
//! motions`, so that every motion is pushed) and a push time uniform in the motion, at least
//! [`PushSettings::settle`] after its start and [`PushSettings::recovery`] plus the push
//! before its end. Every subject gets the same pushes: the optimizer's plan tracked offline,
//! the network's plan tracked offline, and the network replanning online. A run stops
//! [`PushSettings::recovery`] after the push ends (a fall shows within it) or at the motion's
//! end; a push that no controller survives is a fall, never an error.
//!
//! The largest survived level is found on the grid `F_n = F_0 gⁿ` by probing levels whose
//! steps double (1, 3, 7, 15, …) until a fall, then bisecting between the last survived and the first fallen level: the same answer
//! as growing the force one level at a time when survival is monotone in the force, in a
//! logarithmic number of runs.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::ExperimentError;

/// The benchmark's settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PushSettings {
    /// Push directions, evenly spaced from the motion's heading (the first along it).
    pub directions: usize,
    /// Seeds per direction (each a motion and a push time).
    pub seeds: usize,
    /// How long each push acts (s).
    pub duration: f64,
    /// The first force (N).
    pub first_force: f64,
    /// The factor between consecutive forces.
    pub growth: f64,
    /// The force, as a multiple of the robot's weight, up to which levels are tried: the top
    /// level is the first at or above it.
    pub max_force_per_weight: f64,
    /// Earliest push after the motion's start (s).
    pub settle: f64,
    /// Time after the push within which a fall counts (s).
    pub recovery: f64,
}

impl Default for PushSettings {
    /// 12 directions, 5 seeds, 0.1 s pushes from 1 N growing by ×1.1 up to 10 times the
    /// weight, at least 0.3 s into the motion, 1 s of recovery.
    fn default() -> Self {
        Self {
            directions: 12,
            seeds: 5,
            duration: 0.1,
            first_force: 1.0,
            growth: 1.1,
            max_force_per_weight: 10.0,
            settle: 0.3,
            recovery: 1.0,
        }
    }
}

impl PushSettings {
    /// The quick variant: 4 directions, 1 seed.
    #[must_use]
    pub fn quick() -> Self {
        Self {
            directions: 4,
            seeds: 1,
            ..Self::default()
        }
    }

    /// Checks the settings: at least one direction and seed, a duration, first force, settle
    /// and recovery time that are finite and positive (settle may be zero), a growth above 1
    /// and a largest force per weight of at least 1.
    ///
    /// # Errors
    /// [`ExperimentError::InvalidOption`] naming the first bad setting.
    pub fn validate(&self) -> Result<(), ExperimentError> {
        let bad = |name: &'static str, reason: String| {
            Err(ExperimentError::InvalidOption { name, reason })
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if self.directions == 0 || self.seeds == 0 {
            return bad("pushes", "at least one direction and one seed".into());
        }
        if !(positive(self.duration) && positive(self.first_force) && positive(self.recovery)) {
            return bad(
                "pushes",
                "duration, first force and recovery must be > 0".into(),
            );
        }
        if !(self.settle.is_finite() && self.settle >= 0.0) {
            return bad("pushes", format!("settle {} must be >= 0", self.settle));
        }
        if !(self.growth.is_finite() && self.growth > 1.0 && self.growth <= 10.0) {
            return bad(
                "pushes",
                format!("growth {} must be in (1, 10]", self.growth),
            );
        }
        if !(self.max_force_per_weight.is_finite()
            && (1.0..=1e3).contains(&self.max_force_per_weight))
        {
            return bad(
                "pushes",
                "the largest force per weight must be in [1, 1000]".into(),
            );
        }
        Ok(())
    }

    /// The force of level `n` (N).
    #[must_use]
    pub fn force(&self, n: usize) -> f64 {
        self.first_force * self.growth.powi(n as i32)
    }

    /// The highest level tried for a robot of weight `weight` (N).
    #[must_use]
    pub fn max_level(&self, weight: f64) -> usize {
        let top = self.max_force_per_weight * weight / self.first_force;
        (top.ln() / self.growth.ln()).ceil().max(0.0) as usize
    }

    /// Direction `j`'s angle from the heading (rad).
    #[must_use]
    pub fn angle(&self, j: usize) -> f64 {
        std::f64::consts::TAU * j as f64 / self.directions as f64
    }
}

/// One push case: which motion, when, which way.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PushCase {
    /// Direction index.
    pub direction: usize,
    /// Seed index.
    pub seed: usize,
    /// Index of the motion among the family's test motions.
    pub motion: usize,
    /// Plan time of the push (s).
    pub time: f64,
    /// Unit direction on world axes (horizontal).
    pub unit: [f64; 3],
}

/// The cases of a family of `motions` test motions with durations `durations` (s) and
/// headings `headings` (rad), drawn from `seed`.
#[must_use]
pub fn cases(
    settings: &PushSettings,
    durations: &[f64],
    headings: &[f64],
    seed: u64,
) -> Vec<PushCase> {
    let n = durations.len().min(headings.len());
    let mut out = Vec::with_capacity(settings.directions * settings.seeds);
    if n == 0 {
        return out;
    }
    for s in 0..settings.seeds {
        for j in 0..settings.directions {
            let motion = (s * settings.directions + j) % n;
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (((s as u64) << 32) | j as u64));
            let latest = durations[motion] - settings.duration - settings.recovery;
            let earliest = settings.settle.min(latest.max(0.0));
            let time = if latest > earliest {
                rng.random_range(earliest..latest)
            } else {
                earliest
            };
            let angle = headings[motion] + settings.angle(j);
            out.push(PushCase {
                direction: j,
                seed: s,
                motion,
                time,
                unit: [angle.cos(), angle.sin(), 0.0],
            });
        }
    }
    out
}

impl PushCase {
    /// The push of `force` newtons for `duration` seconds.
    #[must_use]
    pub fn push(&self, force: f64, duration: f64) -> wbc::Push {
        let [x, y, z] = self.unit;
        wbc::Push {
            time: self.time,
            wrench: legged_sim::BaseWrench::force(Vector3::new(x, y, z) * force, duration),
        }
    }
}

/// The largest level `n ≤ max_level` that `survives(n)` holds for, with every lower level
/// assumed survived once a higher one is (see the [module docs](self)); `None` if level 0 is
/// not survived. Errors of `survives` stop the search.
///
/// # Errors
/// The first error of `survives`.
pub fn largest_survived<E>(
    max_level: usize,
    mut survives: impl FnMut(usize) -> Result<bool, E>,
) -> Result<Option<usize>, E> {
    if !survives(0)? {
        return Ok(None);
    }
    // Doubling: level `good` survived; the first fallen level found is `bad`.
    let (mut good, mut step, mut bad) = (0, 1, None);
    loop {
        let probe = (good + step).min(max_level);
        if probe == good {
            break;
        }
        if survives(probe)? {
            good = probe;
            step *= 2;
        } else {
            bad = Some(probe);
            break;
        }
    }
    let Some(mut bad) = bad else {
        return Ok(Some(good));
    };
    while bad - good > 1 {
        let mid = good + (bad - good) / 2;
        if survives(mid)? {
            good = mid;
        } else {
            bad = mid;
        }
    }
    Ok(Some(good))
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn the_search_finds_the_threshold_of_a_monotone_survival() {
        for max in [0, 1, 2, 5, 17, 60] {
            for threshold in 0..=max + 1 {
                // Survives levels below `threshold`.
                let mut runs = 0;
                let got = largest_survived::<()>(max, |n| {
                    runs += 1;
                    Ok(n < threshold)
                })
                .unwrap();
                let want = threshold.checked_sub(1).map(|t| t.min(max));
                assert_eq!(got, want, "max {max}, threshold {threshold}");
                assert!(
                    runs <= 2 * (usize::BITS - max.leading_zeros()) as usize + 3,
                    "{runs} runs"
                );
            }
        }
    }

    #[test]
    fn bad_settings_are_refused() {
        assert!(PushSettings::default().validate().is_ok());
        assert!(PushSettings::quick().validate().is_ok());
        for bad in [
            PushSettings {
                growth: 1.0,
                ..PushSettings::default()
            },
            PushSettings {
                growth: f64::NAN,
                ..PushSettings::default()
            },
            PushSettings {
                directions: 0,
                ..PushSettings::default()
            },
            PushSettings {
                duration: -0.1,
                ..PushSettings::default()
            },
            PushSettings {
                max_force_per_weight: f64::INFINITY,
                ..PushSettings::default()
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn the_levels_grow_by_ten_percent_from_one_newton() {
        let s = PushSettings::default();
        assert_eq!(s.force(0), 1.0);
        assert!((s.force(2) - 1.21).abs() < 1e-12);
        let top = s.max_level(24.5);
        assert!(s.force(top) >= 245.0 && s.force(top - 1) < 245.0);
    }

    #[test]
    fn the_cases_push_every_motion_within_its_window() {
        let s = PushSettings::default();
        let durations = [4.0, 5.0, 3.0, 6.0, 4.0, 4.0, 5.0, 4.5];
        let headings = [0.0, 0.5, 1.0, -0.5, 2.0, 0.1, 0.2, 0.3];
        let c = cases(&s, &durations, &headings, 9);
        assert_eq!(c.len(), 60);
        for m in 0..8 {
            assert!(c.iter().any(|k| k.motion == m));
        }
        for k in &c {
            assert!(
                k.time >= s.settle && k.time <= durations[k.motion] - 1.1,
                "{k:?}"
            );
            let [x, y, z] = k.unit;
            assert!(((x * x + y * y).sqrt() - 1.0).abs() < 1e-12 && z == 0.0);
        }
        assert_eq!(c, cases(&s, &durations, &headings, 9));
        assert_ne!(c, cases(&s, &durations, &headings, 10));
    }
}
