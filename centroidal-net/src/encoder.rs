//! The feature encoder of §III-B, shared by dataset generation ([`crate::append_samples`])
//! and the learned planner.
//!
//! # Contact and pattern queries
//!
//! [`centroidal_dynamics::ContactPlan::next_contact`] answers "where and in how long is the
//! current or next contact" (time 0 while in contact), which is exactly the feature. Because a
//! query costs a binary search and the window has 101 × E samples per step, the encoder
//! evaluates it once per grid instant at construction (a table from `t0 − 50·dt` to
//! `t0 + (N + 50)·dt`, world frame); [`FeatureEncoder::encode`] then only transforms
//! 101 × E rows into the current pattern's frame. After an effector's last lift-off there is
//! no next contact: the encoder then uses the last contact's location and a time of 0 (a foot
//! that stays up).
//! Window samples before `t0` repeat the contacts at `t0` (the robot is taken to have stood
//! as at `t0`, consistent with the history padding).
//!
//! The current motion pattern at `t` is the one active at `t`; in a gap between patterns (or
//! before the first, after the last) it is the nearest pattern that started before `t` (or the
//! first pattern if none did).
//!
//! The encoder also finds, once, the runs of equal contact samples in its table, which the
//! planner's evaluation of the first layer uses (module `windowed`).

use centroidal_dynamics::validate::check_dimension;
use centroidal_dynamics::{ContactPlan, MotionPatterns};
use nalgebra::{Isometry3, Vector3};

use crate::error::NetError;
use crate::features::{
    CONTACT_ENTRIES, FeatureLayout, HISTORY_STEPS, LAST_PATTERN_FLAG, WINDOW_AHEAD, WINDOW_BACK,
    WINDOW_SAMPLES, encode_state,
};
use crate::windowed::{Run, contact_runs};

/// Encodes the network input of §III-B for one contact plan and its motion patterns on a
/// fixed grid `t_i = t0 + i·dt`, `i = 0..=n_steps`.
#[derive(Clone, Debug)]
pub struct FeatureEncoder {
    layout: FeatureLayout,
    t0: f64,
    dt: f64,
    n_steps: usize,
    /// Row `r` = grid instant `r − WINDOW_BACK`: per effector `[x, y, z, time until]` (world).
    contacts: Vec<f64>,
    /// Per effector, the runs of rows of `contacts` with the same location and swing state.
    runs: Vec<Vec<Run>>,
    /// Per grid instant `0..=n_steps`: (pattern frame, last flag).
    frames: Vec<(Isometry3<f64>, bool)>,
}

impl FeatureEncoder {
    /// Precomputes the contact table and the pattern of every grid instant.
    pub fn new(
        layout: FeatureLayout,
        plan: &ContactPlan,
        patterns: &MotionPatterns,
        t0: f64,
        dt: f64,
        n_steps: usize,
    ) -> Result<Self, NetError> {
        check_dimension("contact plan effectors", layout.n_effectors, plan.len())?;
        if patterns.is_empty() {
            return Err(NetError::InvalidSetting {
                what: "motion patterns".into(),
                reason: "at least one motion pattern is required".into(),
            });
        }
        if !(t0.is_finite() && dt.is_finite() && dt > 0.0) {
            return Err(NetError::InvalidSetting {
                what: "time grid".into(),
                reason: format!("t0 {t0}, dt {dt}"),
            });
        }
        let contacts = contact_table(&layout, plan, t0, dt, n_steps);
        let frames = pattern_frames(patterns, t0, dt, n_steps);
        let runs = (0..layout.n_effectors)
            .map(|e| contact_runs(&contacts, layout.n_effectors, e))
            .collect();
        Ok(FeatureEncoder {
            layout,
            t0,
            dt,
            n_steps,
            contacts,
            runs,
            frames,
        })
    }

    /// The layout.
    pub fn layout(&self) -> &FeatureLayout {
        &self.layout
    }

    /// The grid's step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of steps of the grid (instants `0..=n_steps`).
    pub fn n_steps(&self) -> usize {
        self.n_steps
    }

    /// Time of instant `i`.
    pub fn time(&self, i: usize) -> f64 {
        self.t0 + i as f64 * self.dt
    }

    /// The current pattern's frame (local → world) and last flag at instant `i`.
    pub fn pattern(&self, i: usize) -> Option<&(Isometry3<f64>, bool)> {
        self.frames.get(i)
    }

    /// Writes the input of instant `i` into `out` (`layout.width()` entries). `history(s)`
    /// returns `(q, v)` (world, Pinocchio layout) of step `i − 9 + s`, `s = 0..10`; the caller
    /// decides what precedes the start (the planner repeats the initial state).
    /// Allocation-free.
    pub fn encode<'h>(
        &self,
        i: usize,
        history: impl Fn(usize) -> (&'h [f64], &'h [f64]),
        out: &mut [f64],
    ) -> Result<(), NetError> {
        let l = &self.layout;
        check_dimension("features", l.width(), out.len())?;
        let Some(&(frame, last)) = self.frames.get(i) else {
            return Err(NetError::OutOfRange {
                what: "step index of the encoder's grid".into(),
                value: i as f64,
                valid: format!("[0, {}]", self.n_steps),
            });
        };
        let sd = l.step_dim();
        for s in 0..HISTORY_STEPS {
            let (q, v) = history(s);
            encode_state(l, &frame, q, v, &mut out[s * sd..(s + 1) * sd])?;
        }
        let c0 = l.contact_columns().start;
        let block = WINDOW_SAMPLES * self.row_len();
        self.contact_rows_local(&frame, i, &mut out[c0..c0 + block])?;
        out[l.flag_column()] = if last { LAST_PATTERN_FLAG } else { 0.0 };
        Ok(())
    }
}

impl FeatureEncoder {
    /// Entries per contact-table row: `CONTACT_ENTRIES` per effector.
    pub(crate) fn row_len(&self) -> usize {
        self.layout.n_effectors * CONTACT_ENTRIES
    }

    /// Per effector, the runs of its contact rows.
    pub(crate) fn all_runs(&self) -> &[Vec<Run>] {
        &self.runs
    }

    /// Contact-table rows `first..first + dst.len() / row_len` (row `r` is grid instant
    /// `r − WINDOW_BACK`, so the window of instant `i` is rows `i..i + WINDOW_SAMPLES`) moved
    /// into `frame`: locations `Rᵀ (p − o)`, times unchanged.
    pub(crate) fn contact_rows_local(
        &self,
        frame: &Isometry3<f64>,
        first: usize,
        dst: &mut [f64],
    ) -> Result<(), NetError> {
        let start = first * self.row_len();
        let Some(src) = self.contacts.get(start..start + dst.len()) else {
            return Err(NetError::OutOfRange {
                what: "end of the contact-table rows".into(),
                value: (start + dst.len()) as f64,
                valid: format!("<= {} (the table's entries)", self.contacts.len()),
            });
        };
        // Rᵀ and the origin once; then 9 multiply-adds per contact entry.
        let rt = frame.rotation.to_rotation_matrix().into_inner().transpose();
        let o = frame.translation.vector;
        for (dst, row) in dst
            .chunks_exact_mut(CONTACT_ENTRIES)
            .zip(src.chunks_exact(CONTACT_ENTRIES))
        {
            let d = [row[0] - o.x, row[1] - o.y, row[2] - o.z];
            for (k, dk) in dst.iter_mut().take(3).enumerate() {
                *dk = rt[(k, 0)] * d[0] + rt[(k, 1)] * d[1] + rt[(k, 2)] * d[2];
            }
            dst[3] = row[3];
        }
        Ok(())
    }
}

/// The world-frame contact table of the grid `t0 + i·dt`: row `r` is instant `r − WINDOW_BACK`
/// (rows before `t0` repeat `t0`), per effector `[x, y, z, time until contact]`.
fn contact_table(
    layout: &FeatureLayout,
    plan: &ContactPlan,
    t0: f64,
    dt: f64,
    n_steps: usize,
) -> Vec<f64> {
    let e_n = layout.n_effectors;
    let rows = n_steps + 1 + WINDOW_BACK + WINDOW_AHEAD;
    let mut contacts = vec![0.0; rows * e_n * CONTACT_ENTRIES];
    // The rows' times only grow: each effector's phases are searched from the last row's.
    let mut cursors = vec![0; e_n];
    for r in 0..rows {
        // Before t0 the robot is taken to have been standing as at t0.
        let t = t0 + (r as f64 - WINDOW_BACK as f64).max(0.0) * dt;
        for (e, cursor) in cursors.iter_mut().enumerate() {
            let row = &mut contacts[(r * e_n + e) * CONTACT_ENTRIES..][..CONTACT_ENTRIES];
            let next = plan.effector(e).and_then(|c| c.around_from(t, cursor).next);
            let (p, tu) = match next {
                Some(nc) => (nc.position, nc.time_until),
                None => match plan.effector(e).and_then(|c| c.phases().last()) {
                    Some(last) => (last.position(), 0.0),
                    None => (Vector3::zeros(), 0.0),
                },
            };
            row[..3].copy_from_slice(p.as_slice());
            row[3] = tu;
        }
    }
    contacts
}

/// The current pattern's frame (local → world) and last flag at every instant `0..=n_steps`
/// of the grid (`patterns` is not empty).
fn pattern_frames(
    patterns: &MotionPatterns,
    t0: f64,
    dt: f64,
    n_steps: usize,
) -> Vec<(Isometry3<f64>, bool)> {
    let list = patterns.patterns();
    (0..=n_steps)
        .filter_map(|i| {
            let t = t0 + i as f64 * dt;
            let k = patterns.active_index(t).unwrap_or_else(|| {
                list.iter()
                    .rposition(|p| p.start() <= t)
                    .unwrap_or_default()
            });
            let p = list.get(k).or(list.last())?;
            Some((p.frame().isometry(), p.is_last()))
        })
        .collect()
}
