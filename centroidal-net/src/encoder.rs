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
//!
//! # Moved footholds
//!
//! [`FeatureEncoder::update_contacts`] re-reads one effector's contacts from a plan whose
//! footholds have moved ([`ContactPlan::move_contact`]) from some step on: the same row
//! function writes those rows, so they are the rows of an encoder built afresh on the moved
//! plan, and the effector's runs are found again from there on. The plan's phase timing must
//! be the one the encoder was built with (it keeps the intervals to check): the patterns, the
//! grid and the runs' swing states depend on it.
//!
//! A row looks at one phase, the first unfinished at its instant: phase `k` is read by the
//! instants in `[end_{k−1}, end_k)` (and the last phase by every instant after its start, a
//! foot that stays up). The encoder keeps the position each phase's rows hold, so an update
//! rewrites the rows of the phases that moved only (with a row's margin either side): a
//! replanning step that moves one foothold costs the rows of one phase, not the rest of the
//! horizon. The runs depend on the locations only through whether neighbouring rows share
//! one, so they are found again only where a move changes that (a foothold moved onto, or
//! off, its neighbour's).

use centroidal_dynamics::validate::check_dimension;
use centroidal_dynamics::{ContactPhase, ContactPlan, EffectorContacts, MotionPatterns};
use nalgebra::{Isometry3, Vector3};
use std::ops::Range;

use crate::error::NetError;
use crate::features::{
    CONTACT_ENTRIES, FeatureLayout, HISTORY_STEPS, LAST_PATTERN_FLAG, WINDOW_AHEAD, WINDOW_BACK,
    WINDOW_SAMPLES, encode_state,
};
use crate::windowed::{Run, update_runs};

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
    /// Per effector, the runs of rows of `contacts` with the same location and swing state
    /// (capacity for any positions of the effector's phases: [`run_capacity`]).
    runs: Vec<Vec<Run>>,
    /// Per effector, each phase of the plan the encoder was built from: its interval and the
    /// position its rows hold.
    phases: Vec<Vec<HeldPhase>>,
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
        let rows = table_rows(n_steps);
        let runs = plan
            .effectors()
            .iter()
            .enumerate()
            .map(|(e, c)| {
                let mut runs = Vec::with_capacity(run_capacity(c, rows));
                update_runs(&contacts, layout.n_effectors, e, 0..rows, &mut runs);
                runs
            })
            .collect();
        let phases = plan
            .effectors()
            .iter()
            .map(|c| {
                let held = |p: &ContactPhase| HeldPhase {
                    start: p.start(),
                    end: p.end(),
                    position: p.position(),
                    from_row: 0,
                };
                c.phases().iter().map(held).collect()
            })
            .collect();
        Ok(FeatureEncoder {
            layout,
            t0,
            dt,
            n_steps,
            contacts,
            runs,
            phases,
            frames,
        })
    }

    /// Re-reads effector `effector`'s contacts from `plan` into the contact table, for every
    /// row whose instant is `>= from_step − WINDOW_BACK` (table rows `from_step..`, the rows
    /// the windows of the instants `>= from_step` read); the rows before stay. `plan` must
    /// have, for that effector, the phase timing of the plan the encoder was built from (only
    /// the positions may differ, as after [`ContactPlan::move_contact`]). The rows are written
    /// by the function that builds the table, so they equal, bit for bit, those of an encoder
    /// built afresh on `plan`, and [`FeatureEncoder::encode`] at every instant `>= from_step`
    /// gives that encoder's features. Only the rows of phases whose position differs from the
    /// one their rows hold are written (module docs), and the effector's runs of equal samples
    /// are found again from the first of them on if the move can change them (a foothold moved
    /// onto, or off, its neighbour's place). A `from_step` past the grid changes nothing.
    /// Allocates nothing.
    ///
    /// # Errors
    /// [`NetError::DimensionMismatch`] if `plan` has another number of effectors,
    /// [`NetError::OutOfRange`] for an effector index out of range, [`NetError::Incompatible`]
    /// if the effector's phases are not those the encoder was built with (number, starts,
    /// ends). The encoder is unchanged on error.
    pub fn update_contacts(
        &mut self,
        plan: &ContactPlan,
        effector: usize,
        from_step: usize,
    ) -> Result<(), NetError> {
        self.update_contact_rows(plan, effector, from_step)
            .map(|_| ())
    }

    /// [`FeatureEncoder::update_contacts`], returning the table rows it rewrote (empty if
    /// none): the rows outside it are unchanged.
    pub(crate) fn update_contact_rows(
        &mut self,
        plan: &ContactPlan,
        effector: usize,
        from_step: usize,
    ) -> Result<Range<usize>, NetError> {
        let n_e = self.layout.n_effectors;
        check_dimension("contact plan effectors", n_e, plan.len())?;
        let (Some(contacts), Some(held), Some(runs)) = (
            plan.effector(effector),
            self.phases.get_mut(effector),
            self.runs.get_mut(effector),
        ) else {
            return Err(NetError::OutOfRange {
                what: "effector index of the contact update".into(),
                value: effector as f64,
                valid: format!("< {n_e} (the encoder's effectors)"),
            });
        };
        check_same_timing(contacts, held)?;
        let rows = table_rows(self.n_steps);
        let first = from_step.min(rows);
        let grid = (self.t0, self.dt);
        let mut rewritten = rows..first;
        let mut runs_may_change = false;
        for (k, phase) in contacts.phases().iter().enumerate() {
            let kept = &mut held[k];
            if phase.position() == kept.position && kept.from_row <= first {
                continue;
            }
            kept.position = phase.position();
            kept.from_row = first;
            let read = phase_rows(held, k, grid, rows);
            let range = read.start.max(first)..read.end;
            if range.is_empty() {
                continue;
            }
            rewritten = rewritten.start.min(range.start)..rewritten.end.max(range.end);
            runs_may_change |=
                fill_contact_rows(&mut self.contacts, n_e, effector, contacts, grid, range);
        }
        if rewritten.is_empty() {
            return Ok(first..first);
        }
        if runs_may_change {
            update_runs(&self.contacts, n_e, effector, rewritten.clone(), runs);
        }
        Ok(rewritten)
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

/// A phase of the plan an encoder was built from: its interval (s), and the position its rows
/// of the contact table hold from row `from_row` on (rows before keep what an update from a
/// later step left there).
#[derive(Clone, Copy, Debug)]
struct HeldPhase {
    start: f64,
    end: f64,
    position: Vector3<f64>,
    from_row: usize,
}

/// The table rows (of `rows`, on the grid `(t0, dt)`) that read phase `k` of an effector's
/// `phases`, with a row's margin either side: the instants in
/// `[end_{k−1}, end_k)`, from row 0 for the first phase or one whose instants start at `t0`
/// (the rows before `t0` repeat it), to the end for the last phase (after its lift-off a foot
/// stays up at its position).
fn phase_rows(phases: &[HeldPhase], k: usize, (t0, dt): (f64, f64), rows: usize) -> Range<usize> {
    // Row of instant t (real-valued): row WINDOW_BACK is t0.
    let row = |t: f64| WINDOW_BACK as f64 + (t - t0) / dt;
    let start = match k.checked_sub(1).map(|p| row(phases[p].end)) {
        Some(r) if r > WINDOW_BACK as f64 + 1.0 => (r.floor() as usize).saturating_sub(1),
        _ => 0,
    };
    let end = if k + 1 >= phases.len() {
        rows
    } else {
        let r = row(phases[k].end).ceil().max(0.0);
        if r.is_finite() {
            (r as usize + 2).min(rows)
        } else {
            rows
        }
    };
    start.min(end)..end
}

/// Rows of the contact table of a grid of `n_steps` steps: the instants `−WINDOW_BACK` to
/// `n_steps + WINDOW_AHEAD`.
fn table_rows(n_steps: usize) -> usize {
    n_steps + 1 + WINDOW_BACK + WINDOW_AHEAD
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
    let rows = table_rows(n_steps);
    let mut contacts = vec![0.0; rows * e_n * CONTACT_ENTRIES];
    for (e, c) in plan.effectors().iter().enumerate().take(e_n) {
        // The runs of a new table are found from scratch (`FeatureEncoder::new`).
        fill_contact_rows(&mut contacts, e_n, e, c, (t0, dt), 0..rows);
    }
    contacts
}

/// Writes effector `e`'s entries of the table rows `rows` (of `n_effectors` effectors, on the
/// grid `(t0, dt)`) from its contacts: the one implementation of a table row, for the table's
/// construction and its updates. Returns whether the rows' runs (module `windowed`) may have
/// changed: whether any time changed, or whether any row's location, against the row before
/// it, became equal or unequal (the rows `rows.start − 1` and `rows.end` included, which stay).
/// The runs depend on nothing else, so moving a foothold to a new place keeps them.
/// Allocation-free.
fn fill_contact_rows(
    table: &mut [f64],
    n_effectors: usize,
    e: usize,
    contacts: &EffectorContacts,
    (t0, dt): (f64, f64),
    rows: Range<usize>,
) -> bool {
    let stride = n_effectors * CONTACT_ENTRIES;
    let entry_at = |r: usize| (r * n_effectors + e) * CONTACT_ENTRIES;
    let location = |table: &[f64], r: usize| -> [f64; 3] {
        let at = entry_at(r);
        [table[at], table[at + 1], table[at + 2]]
    };
    // The locations of the row before, as it was and as it is now.
    let before = rows.start.checked_sub(1).map(|r| location(table, r));
    let (mut old_prev, mut new_prev) = (before, before);
    let mut changed = false;
    // The rows' times only grow: the phases are searched from the last row's.
    let mut cursor = 0;
    for r in rows.clone() {
        // Before t0 the robot is taken to have been standing as at t0.
        let t = t0 + (r as f64 - WINDOW_BACK as f64).max(0.0) * dt;
        let (p, time_until) = contact_entry(contacts, t, &mut cursor);
        let old = location(table, r);
        let new = [p.x, p.y, p.z];
        let at = entry_at(r);
        let entry = &mut table[at..at + CONTACT_ENTRIES];
        changed |= entry[3].to_bits() != time_until.to_bits()
            || old_prev.is_some_and(|o| o == old) != new_prev.is_some_and(|n| n == new);
        entry[..3].copy_from_slice(&new);
        entry[3] = time_until;
        (old_prev, new_prev) = (Some(old), Some(new));
    }
    if rows.end * stride < table.len() {
        let after = location(table, rows.end);
        changed |= old_prev.is_some_and(|o| o == after) != new_prev.is_some_and(|n| n == after);
    }
    changed
}

/// The contact feature of an effector at `t` (world): the current or next contact's position
/// and the time until it (0 in contact); after the last lift-off the last contact's position
/// and 0 (a foot that stays up); the origin and 0 for an effector without phases. The phases
/// are searched from `cursor` ([`EffectorContacts::around_from`]).
fn contact_entry(contacts: &EffectorContacts, t: f64, cursor: &mut usize) -> (Vector3<f64>, f64) {
    match contacts.around_from(t, cursor).next {
        Some(next) => (next.position, next.time_until),
        None => contacts
            .phases()
            .last()
            .map_or((Vector3::zeros(), 0.0), |last| (last.position(), 0.0)),
    }
}

/// A bound on the number of runs (module `windowed`) of an effector in a table of `rows`
/// rows, for any positions of its `n` phases, so that finding them again after a move
/// allocates nothing. A row's location is that of the phase it looks at (the current or next
/// one), so the location changes only where that phase does, at most `n` times; the rows of
/// one phase are a swing, then a stance, one change of the swing state; the times of a swing
/// fall by `dt` per row but for the rows before `t0`, which repeat `t0`, one change of slope.
/// Hence at most `2n + 1` run boundaries, `2n + 2` runs, and never more than the rows.
fn run_capacity(contacts: &EffectorContacts, rows: usize) -> usize {
    (2 * contacts.phases().len() + 2).min(rows)
}

/// Errors unless `contacts` has the phase intervals of `timing`, exactly.
fn check_same_timing(contacts: &EffectorContacts, timing: &[HeldPhase]) -> Result<(), NetError> {
    let phases = contacts.phases();
    let same = phases.len() == timing.len()
        && phases
            .iter()
            .zip(timing)
            .all(|(p, h)| p.start() == h.start && p.end() == h.end);
    if same {
        return Ok(());
    }
    let differs = phases
        .iter()
        .zip(timing)
        .position(|(p, h)| p.start() != h.start || p.end() != h.end);
    Err(NetError::Incompatible {
        reason: match differs {
            Some(k) => format!(
                "effector {}: phase {k} is [{}, {}) s, the encoder's [{}, {}) s (only positions may change)",
                contacts.name(),
                phases[k].start(),
                phases[k].end(),
                timing[k].start,
                timing[k].end
            ),
            None => format!(
                "effector {} has {} phases, the encoder's plan {} (only positions may change)",
                contacts.name(),
                phases.len(),
                timing.len()
            ),
        },
    })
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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::windowed::contact_runs;
    use centroidal_dynamics::{ContactPhase, MotionPattern, PatternFrame};
    use rand::{RngExt, SeedableRng};

    fn one_pattern() -> MotionPatterns {
        let frame = PatternFrame::from_yaw(Vector3::zeros(), 0.0).unwrap();
        MotionPatterns::new(vec![MotionPattern::new(0.0, 10.0, frame, true).unwrap()]).unwrap()
    }

    fn single_effector(phases: Vec<ContactPhase>) -> ContactPlan {
        ContactPlan::new(vec![EffectorContacts::new("foot", phases).unwrap()]).unwrap()
    }

    /// Two touching stances on one foothold are one run; moving the second splits it. The
    /// runs found again are the scan of the whole updated table, in the buffer they had.
    #[test]
    fn runs_found_again_after_a_move_are_the_scan_of_the_whole_table() {
        let p = Vector3::new(0.2, 0.1, 0.0);
        let plan = single_effector(vec![
            ContactPhase::flat(0.0, 0.3, p, 0.7).unwrap(),
            ContactPhase::flat(0.3, 0.6, p, 0.7).unwrap(),
            ContactPhase::flat(0.8, 2.0, p + Vector3::x() * 0.05, 0.7).unwrap(),
        ]);
        let layout = FeatureLayout::new(7, 6, 1).unwrap();
        let mut encoder =
            FeatureEncoder::new(layout, &plan, &one_pattern(), 0.0, 0.01, 150).unwrap();
        let before = encoder.runs[0].clone();
        let buffer = encoder.runs[0].as_ptr();
        let mut moved = plan.clone();
        moved.move_contact(0, 1, p + Vector3::y() * 0.03).unwrap();
        encoder.update_contacts(&moved, 0, 20).unwrap();
        let after = &encoder.runs[0];
        assert_eq!(after, &contact_runs(&encoder.contacts, 1, 0));
        assert_eq!(after.len(), before.len() + 1, "{before:?} → {after:?}");
        assert_eq!(after.as_ptr(), buffer, "the runs were reallocated");
        // Moving it back from step 0 gives the runs of the original plan.
        encoder.update_contacts(&plan, 0, 0).unwrap();
        assert_eq!(encoder.runs[0], before);
    }

    /// Random moves of random phases from random steps (forward and back, some putting a
    /// foothold back where it was, some onto a neighbouring phase's foothold): after each, the table's rows from the update's step on
    /// are those of an encoder built on the moved plan, bit for bit, and the runs are the scan
    /// of the whole table.
    #[test]
    fn updates_rewrite_the_rows_of_a_fresh_encoder() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let layout = FeatureLayout::new(7, 6, 1).unwrap();
        let n_steps = 200;
        let rows = table_rows(n_steps);
        for case in 0..100 {
            // Half the cases on the grid's instants (t0 = 0 then), where a row reads the
            // phase that starts as the previous one ends.
            let on_grid = case % 2 == 0;
            let snap = |t: f64| {
                if on_grid {
                    (t * 100.0).round() / 100.0
                } else {
                    t
                }
            };
            let mut phases = Vec::new();
            let mut start = snap(rng.random_range(-0.3..0.2));
            while start < 2.5 {
                let end = snap(start + rng.random_range(0.01..0.5));
                let p = Vector3::new(start, 0.1, 0.0);
                phases.push(ContactPhase::flat(start, end, p, 0.7).unwrap());
                start = snap(end + [0.0, 0.005, 0.1, 0.2][rng.random_range(0..4)]);
            }
            let original = single_effector(phases);
            let t0 = if on_grid {
                0.0
            } else {
                rng.random_range(0.0..0.3)
            };
            let mut encoder =
                FeatureEncoder::new(layout, &original, &one_pattern(), t0, 0.01, n_steps).unwrap();
            let mut moved = original.clone();
            let n_phases = original.effector(0).unwrap().phases().len();
            for m in 0..10 {
                let k = rng.random_range(0..n_phases);
                let neighbour = if k > 0 {
                    k - 1
                } else {
                    (k + 1).min(n_phases - 1)
                };
                let p = if m % 4 == 3 {
                    original.effector(0).unwrap().phases()[k].position()
                } else if m % 4 == 1 {
                    // Onto the neighbouring foothold: runs merge (and split when it moves on).
                    moved.effector(0).unwrap().phases()[neighbour].position()
                } else {
                    Vector3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        0.0,
                    )
                };
                moved.move_contact(0, k, p).unwrap();
                let from_step = rng.random_range(0..rows + 5);
                encoder.update_contacts(&moved, 0, from_step).unwrap();
                let fresh =
                    FeatureEncoder::new(layout, &moved, &one_pattern(), t0, 0.01, n_steps).unwrap();
                let first = from_step.min(rows) * CONTACT_ENTRIES;
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&encoder.contacts[first..]),
                    bits(&fresh.contacts[first..]),
                    "case {case}, move {m}: phase {k} from step {from_step}"
                );
                assert_eq!(encoder.runs[0], contact_runs(&encoder.contacts, 1, 0));
            }
        }
    }

    /// The bound of `run_capacity` holds for random plans: stances and swings of random
    /// lengths (touching stances included, some not on the grid), every foothold distinct or
    /// every foothold the same, grids starting in swing or in stance.
    #[test]
    fn runs_stay_within_their_capacity() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let layout = FeatureLayout::new(7, 6, 1).unwrap();
        for case in 0..200 {
            let same_place = case % 2 == 0;
            let mut phases = Vec::new();
            let mut start = rng.random_range(-0.3..0.2);
            while start < 2.5 {
                let end = start + rng.random_range(0.004..0.5);
                let x = if same_place { 0.1 } else { start };
                phases
                    .push(ContactPhase::flat(start, end, Vector3::new(x, 0.0, 0.0), 0.7).unwrap());
                start = end + [0.0, 0.0, 0.005, 0.2][rng.random_range(0..4)];
            }
            let plan = single_effector(phases);
            let t0 = rng.random_range(0.0..0.3);
            let encoder =
                FeatureEncoder::new(layout, &plan, &one_pattern(), t0, 0.01, 200).unwrap();
            let bound = run_capacity(plan.effector(0).unwrap(), table_rows(200));
            assert!(
                encoder.runs[0].len() <= bound,
                "case {case}: {} runs, bound {bound}",
                encoder.runs[0].len()
            );
            assert!(encoder.runs[0].capacity() >= bound);
        }
    }
}
