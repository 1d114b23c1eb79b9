//! [`CentroidalNet::predict`] restructured for the learned planner: [`WindowedPredict`].
//!
//! The planner evaluates the network it was given, on the features of each step, to the
//! rounding of the network's type; what changes is the order of the work, not the function.
//! Two facts make a planner step cheaper than a plain `predict`: the planner keeps its features
//! from one step to the next (the encoded history slots and a ring of local contact rows,
//! module `planner`), and the contact window (1616 of Solo12's 1977 inputs) mostly repeats.
//!
//! # The contact window in the first layer
//!
//! The first layer's pre-activation is `z = W x̂ + b` with `x̂_j = (x_j − μ_j) / σ_j`. Split the
//! columns into the dense ones `D` (history and flag, standardised as usual) and the contact
//! window `C` (1616 of Solo12's 1977), and fold the standardisation of `C` into the weights:
//!
//! `z = W_D x̂_D + b + Σ_{j∈C} (W_j / σ_j) x_j − Σ_{j∈C} W_j μ_j / σ_j`.
//!
//! The last sum is a constant. In the middle one, an effector's contact location is the same
//! over long runs of window samples (it changes only at lift-off and touchdown), and its time
//! until contact is zero while it is in contact. Over a run `w ∈ [a, b)` of samples of
//! effector `e` with the same location `p`, coordinate `k` contributes
//!
//! `p_k (P_{e,k}[b] − P_{e,k}[a])`, with the prefix sums `P_{e,k}[w] = Σ_{w' < w} W_{col(w', e, k)} / σ`,
//!
//! and the time until contact contributes only in swing, where it is affine in the sample,
//! `t_w = α + β w`: through `T_e = Σ W_{col(w', e, 3)} / σ` and `S_e = Σ w' W_{col(w', e, 3)} / σ`
//! as `α ΔT + β ΔS`. The runs of an effector tile the window and `P[0] = 0`, so the sum over
//! its runs telescopes: `Σ_r c_r (P[b_r] − P[a_r]) = Σ_{r>0} (c_{r−1} − c_r) P[a_r] + c_last P[end]`,
//! one block of prefix sums per run boundary. A window of `n` runs then costs `n` blocks of
//! at most five columns instead of 1616 columns: a few hundred multiply-adds where the plain
//! product had 52 000 (for the paper's 32-wide first layer), and the weights it reads fit in
//! L1 instead of streaming 207 KB from L2. The sums are in `f64`; the result equals the plain
//! product to the rounding of the network's own type.
//!
//! The runs come from the encoder's world-frame contact table (`FeatureEncoder::new`): equal
//! world rows give equal local rows, since every row of a window is moved into the frame by
//! the same function.
//!
//! The dense columns (history and flag) are standardised as `predict` standardises them and
//! multiplied by the same kernel; the layers after the first are the network's own
//! ([`crate::Mlp`]'s single-sample inference from the first layer's pre-activation), and the
//! output is mapped back as `predict` maps it. `tests/integration/windowed.rs` checks the
//! planner's predictions against `predict` on random networks, layouts, contact plans and
//! histories.

use centroidal_dynamics::validate::check_dimension;
use std::mem::size_of;
use std::ops::Range;
use std::sync::Arc;

use faer::traits::pulp::{Simd, WithSimd};

use crate::error::NetError;
use crate::features::{CONTACT_ENTRIES, FeatureLayout, OUTPUT_DIM, WINDOW_SAMPLES};
use crate::inference::{PackedLayer, Workspace};
use crate::network::CentroidalNet;
use crate::scalar::Scalar;

/// One run of an effector's contact samples: from grid row `start` on, the location is the
/// same, and the time until contact is zero throughout (`swing` false) or nonzero and affine
/// in the row (`swing` true).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Run {
    pub(crate) start: usize,
    pub(crate) swing: bool,
}

/// Prefix-sum channels per effector: three coordinates, the time, the time's first moment.
const CHANNELS: usize = 5;

/// Two time increments within this (s) count as the same slope: the table's times are
/// `t_contact − (t0 + r·dt)`, affine in the row to rounding.
const SLOPE_TOLERANCE: f64 = 1e-9;

/// The runs of effector `e` in the contact table `contacts` (rows of `n_effectors` entries of
/// [`CONTACT_ENTRIES`]), in row order: a run starts at row 0 and wherever the location or
/// the swing state changes, or the time until contact leaves the run's slope.
#[cfg(test)]
pub(crate) fn contact_runs(contacts: &[f64], n_effectors: usize, e: usize) -> Vec<Run> {
    let mut runs = Vec::new();
    let rows = contacts.len() / (n_effectors * CONTACT_ENTRIES);
    update_runs(contacts, n_effectors, e, 0..rows, &mut runs);
    runs
}

/// Brings `runs`, the runs of effector `e` in `contacts` (see [`contact_runs`]) of a table
/// whose rows outside `changed` have not changed since, up to date with the table. The runs
/// before the last one that starts before `changed.start` stay, and the rows from that run's
/// start `a` on are scanned again: whether a run starts at a row depends on that row and the
/// rows before it back to the run's start only, so the scan of the whole table starts a run
/// at `a` as well. The scan stops at the first run it starts at or after `changed.end` where
/// an old run starts with the same swing state: from there on both scans read the same rows
/// from the same state, so the old runs stand. The result is the scan of the whole table; an
/// empty `runs` scans all. Allocates nothing while `runs` has the capacity.
pub(crate) fn update_runs(
    contacts: &[f64],
    n_effectors: usize,
    e: usize,
    changed: Range<usize>,
    runs: &mut Vec<Run>,
) {
    let kept = runs
        .partition_point(|r| r.start < changed.start)
        .saturating_sub(1);
    let from = runs.get(kept).map_or(0, |r| r.start);
    let scan = || RunScan::new(contacts, n_effectors, e, from);
    // `fresh` new runs replace the `stale` old ones from `kept` on.
    let old = &runs[kept..];
    let (mut fresh, mut stale) = (0, old.len());
    for run in scan() {
        let same = old.binary_search_by_key(&run.start, |r| r.start);
        if let Some(j) = same
            .ok()
            .filter(|&j| run.start >= changed.end && old[j] == run)
        {
            stale = j;
            break;
        }
        fresh += 1;
    }
    let (len, end) = (runs.len(), kept + stale);
    if fresh > stale {
        let placeholder = Run {
            start: 0,
            swing: false,
        };
        runs.resize(len + fresh - stale, placeholder);
        runs.copy_within(end..len, kept + fresh);
    } else {
        runs.drain(kept + fresh..end);
    }
    for (slot, run) in runs[kept..kept + fresh].iter_mut().zip(scan()) {
        *slot = run;
    }
}

/// The runs of one effector's entries of a contact table, scanned from a row on (that row
/// starts a run).
struct RunScan<'a> {
    rows: std::iter::Skip<std::iter::Enumerate<std::slice::ChunksExact<'a, f64>>>,
    e: usize,
    /// The previous entry, and the run's time increment once it has two rows.
    last: Option<&'a [f64]>,
    slope: Option<f64>,
}

impl<'a> RunScan<'a> {
    fn new(contacts: &'a [f64], n_effectors: usize, e: usize, from: usize) -> Self {
        let row_len = n_effectors * CONTACT_ENTRIES;
        RunScan {
            rows: contacts.chunks_exact(row_len).enumerate().skip(from),
            e,
            last: None,
            slope: None,
        }
    }
}

impl Iterator for RunScan<'_> {
    type Item = Run;

    fn next(&mut self) -> Option<Run> {
        for (r, row) in self.rows.by_ref() {
            let entry = &row[self.e * CONTACT_ENTRIES..(self.e + 1) * CONTACT_ENTRIES];
            let swing = entry[3] != 0.0;
            let continues = self.last.is_some_and(|l| {
                let step = entry[3] - l[3];
                l[..3] == entry[..3]
                    && (l[3] != 0.0) == swing
                    && self
                        .slope
                        .is_none_or(|s| (step - s).abs() <= SLOPE_TOLERANCE)
            });
            let previous = self.last.replace(entry);
            if continues {
                self.slope = self.slope.or(previous.map(|l| entry[3] - l[3]));
            } else {
                self.slope = None;
                return Some(Run { start: r, swing });
            }
        }
        None
    }
}

/// The first layer of a network rearranged for the planner's input (see the module docs): its
/// dense columns (history and flag) packed for the single-sample kernel, and its window
/// columns, with the input standardisation folded in, as prefix sums. Derived once from the
/// network's own weights; immutable and shared (behind an [`Arc`]) by every planner of that
/// network.
#[derive(Debug)]
struct WindowedFirstLayer<T: Scalar> {
    /// `W_D`, the first layer's dense columns in input order.
    dense: PackedLayer<T>,
    fan_out: usize,
    n_effectors: usize,
    /// The flag's input column.
    flag_column: usize,
    /// Per effector `e` and sample `w = 0..=WINDOW_SAMPLES`, [`CHANNELS`] prefix sums of
    /// `fan_out` entries each, at `((e · (WINDOW_SAMPLES + 1) + w) · CHANNELS + ch) · fan_out`:
    /// `P_{e,k}[w]` for the coordinates `k = 0, 1, 2`, then `T_e[w] = Σ_{w' < w} W_{col(w', e, 3)} / σ`
    /// and `S_e[w] = Σ_{w' < w} w' W_{col(w', e, 3)} / σ` for the times. A run boundary is
    /// then one contiguous block.
    prefix: Vec<f64>,
    /// `−Σ_{j∈C} W_j μ_j / σ_j`.
    offset: Vec<f64>,
}

/// One planner step's features, in the form the planner keeps them.
pub(crate) struct WindowedInput<'a> {
    /// The encoded history (layout columns `0..HISTORY_STEPS · step_dim`, unstandardised) as
    /// two consecutive pieces: the planner's state ring split at its head.
    pub(crate) history: [&'a [f64]; 2],
    /// The last-pattern flag's value.
    pub(crate) flag: f64,
    /// The local contact rows: window sample `w` is row `(first_slot + w) mod WINDOW_SAMPLES`.
    pub(crate) window: &'a [f64],
    /// The slot of window sample 0.
    pub(crate) first_slot: usize,
    /// The grid row (of the encoder's contact table) of window sample 0.
    pub(crate) first_row: usize,
    /// Per effector, the runs of the contact table, in grid rows.
    pub(crate) runs: &'a [Vec<Run>],
}

/// [`CentroidalNet::predict`], restructured for the learned planner's sliding window.
///
/// For the network it is built from, [`WindowedPredict::predict`] computes the function
/// `predict` computes, `y = σ_out ⊙ f((x − μ_in) / σ_in) + μ_out`, on the features `x` that
/// [`crate::FeatureEncoder::encode`] writes for a planner step; it equals `predict` on them to
/// the rounding of `T`. It takes `x` in the pieces the planner keeps from step to step
/// ([`WindowedInput`]) instead of as one vector, and it evaluates the first layer's product
/// with the contact window over runs of equal samples (module docs): a few hundred
/// multiply-adds instead of 52 000 for the paper's network, from tables that fit in L1. The
/// rest is the network's own: the same standardisation, the same kernel for the dense
/// columns, the network's [`crate::Mlp`] for every layer after the first.
#[derive(Debug)]
pub(crate) struct WindowedPredict<T: Scalar> {
    net: Arc<CentroidalNet<T>>,
    first: Arc<WindowedFirstLayer<T>>,
    /// The network's single-sample workspace.
    ws: Workspace<T>,
    /// Standardised dense input: the history columns, then the flag.
    x: Vec<T>,
    /// The first layer's pre-activation.
    z: Vec<T>,
    /// Standardised output.
    y: Vec<T>,
    /// The window's part of the first layer's pre-activation, summed in `f64`.
    acc: Vec<f64>,
    /// The window's run boundaries, collected per step (capacity for every sample of every
    /// effector).
    terms: Vec<BoundaryTerm>,
}

impl<T: Scalar> Clone for WindowedPredict<T> {
    /// A copy with the same capacity for the run boundaries (a cloned `Vec` only has room for
    /// its length), so that a cloned planner's steps allocate nothing either.
    fn clone(&self) -> Self {
        Self {
            net: Arc::clone(&self.net),
            first: Arc::clone(&self.first),
            ws: self.ws.clone(),
            x: self.x.clone(),
            z: self.z.clone(),
            y: self.y.clone(),
            acc: self.acc.clone(),
            terms: Vec::with_capacity(self.terms.capacity()),
        }
    }
}

/// One boundary's part of the window product: `Σ_ch coef[ch] prefix[at + ch·f..]`.
#[derive(Clone, Copy, Debug)]
struct BoundaryTerm {
    at: usize,
    coef: [f64; CHANNELS],
}

/// `acc += Σ_terms Σ_ch coef P_at`, compiled for the dispatched instruction set.
///
/// The outputs are taken eight vectors at a time, held in registers over every term and
/// channel, so that each block of prefix sums is only loaded (a sum kept in memory would be
/// loaded and stored again for each of the few dozen blocks). Each output still adds its
/// products in term and channel order, each product rounded before it is added, so the sums
/// are those of the plain loop bit for bit.
struct RunSums<'a> {
    acc: &'a mut [f64],
    prefix: &'a [f64],
    terms: &'a [BoundaryTerm],
}

/// Output vectors per pass of [`RunSums`]: four for the paper's 32-wide first layer on AVX2.
const RUN_SUM_VECTORS: usize = 8;

impl WithSimd for RunSums<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let RunSums { acc, prefix, terms } = self;
        let f = acc.len();
        let lanes = (size_of::<S::f64s>() / size_of::<f64>()).max(1);
        let done = {
            let (vectors, _) = S::as_mut_simd_f64s(acc);
            let (passes, _) = vectors.as_chunks_mut::<RUN_SUM_VECTORS>();
            for (pass, out) in passes.iter_mut().enumerate() {
                let first = pass * RUN_SUM_VECTORS;
                let mut sums = *out;
                for t in terms {
                    let block = &prefix[t.at..t.at + CHANNELS * f];
                    for (&c, column) in t.coef.iter().zip(block.chunks_exact(f)) {
                        if c != 0.0 {
                            let c = simd.splat_f64s(c);
                            let (column, _) = S::as_simd_f64s(column);
                            let column = &column[first..first + RUN_SUM_VECTORS];
                            for (s, &p) in sums.iter_mut().zip(column) {
                                *s = simd.add_f64s(*s, simd.mul_f64s(c, p));
                            }
                        }
                    }
                }
                *out = sums;
            }
            passes.len() * RUN_SUM_VECTORS * lanes
        };
        // The outputs past the whole passes, by the plain loop.
        if done < f {
            for t in terms {
                let block = &prefix[t.at..t.at + CHANNELS * f];
                for (&c, column) in t.coef.iter().zip(block.chunks_exact(f)) {
                    if c != 0.0 {
                        for (acc, &p) in acc[done..].iter_mut().zip(&column[done..]) {
                            *acc += c * p;
                        }
                    }
                }
            }
        }
    }
}

impl<T: Scalar> WindowedFirstLayer<T> {
    /// Rearranges `net`'s first layer (the network's input follows `layout`).
    fn new(net: &CentroidalNet<T>, layout: &FeatureLayout) -> Result<Self, NetError> {
        let mlp = net.mlp();
        check_dimension("network inputs", layout.width(), mlp.input_dim())?;
        let (Some(first), Some(w)) = (mlp.offsets().first().copied(), mlp.weight(0)) else {
            return Err(NetError::Incompatible {
                reason: "the network has no layer".into(),
            });
        };
        let (fan_in, fan_out) = (first.fan_in, first.fan_out);
        let dense_cols = dense_columns(layout);
        let mut w_dense = Vec::with_capacity(fan_out * dense_cols.len());
        for r in 0..fan_out {
            w_dense.extend(dense_cols.iter().map(|&j| w[r * fan_in + j]));
        }
        let inv = net.input_inv_std();
        let folded = |j: usize, r: usize| w[r * fan_in + j].to_f64() * inv[j];
        let mean = &net.input_norm().mean;
        let offset = (0..fan_out)
            .map(|r| {
                layout
                    .contact_columns()
                    .fold(0.0, |o, j| o - folded(j, r) * mean[j])
            })
            .collect();
        Ok(WindowedFirstLayer {
            dense: PackedLayer::new(&w_dense, fan_out, dense_cols.len())?,
            fan_out,
            n_effectors: layout.n_effectors,
            flag_column: layout.flag_column(),
            prefix: window_prefix_sums(layout, fan_out, folded),
            offset,
        })
    }
}

/// The input columns the first layer takes densely: the history, then the flag.
fn dense_columns(layout: &FeatureLayout) -> Vec<usize> {
    (0..layout.contact_columns().start)
        .chain(layout.flag_column()..layout.width())
        .collect()
}

/// The prefix sums of [`WindowedFirstLayer::prefix`] of the folded window weights
/// `folded(j, r) = W_{r j} / σ_j`.
fn window_prefix_sums(
    layout: &FeatureLayout,
    fan_out: usize,
    folded: impl Fn(usize, usize) -> f64,
) -> Vec<f64> {
    let block = CHANNELS * fan_out;
    let mut prefix = vec![0.0; layout.n_effectors * (WINDOW_SAMPLES + 1) * block];
    for e in 0..layout.n_effectors {
        for s in 0..WINDOW_SAMPLES {
            let j0 = layout.contact_column(s, e);
            let at = (e * (WINDOW_SAMPLES + 1) + s) * block;
            let (lo, hi) = prefix[at..at + 2 * block].split_at_mut(block);
            for ch in 0..CHANNELS {
                // Channel 4 is the time column weighted by the sample index.
                let (j, weight) = if ch < 4 {
                    (j0 + ch, 1.0)
                } else {
                    (j0 + 3, s as f64)
                };
                for r in 0..fan_out {
                    hi[ch * fan_out + r] = lo[ch * fan_out + r] + weight * folded(j, r);
                }
            }
        }
    }
    prefix
}

impl<T: Scalar> WindowedPredict<T> {
    /// Arranges `net` (whose input follows `layout`) for the planner.
    pub(crate) fn new(
        net: Arc<CentroidalNet<T>>,
        layout: &FeatureLayout,
    ) -> Result<Self, NetError> {
        let first = WindowedFirstLayer::new(&net, layout)?;
        let fan_out = first.fan_out;
        Ok(WindowedPredict {
            ws: net.mlp().workspace(),
            x: vec![T::zero_(); dense_columns(layout).len()],
            z: vec![T::zero_(); fan_out],
            y: vec![T::zero_(); net.output_dim()],
            acc: vec![0.0; fan_out],
            terms: Vec::with_capacity(layout.n_effectors * (WINDOW_SAMPLES + 1)),
            first: Arc::new(first),
            net,
        })
    }

    /// The prediction for the features `input` in physical units: [`CentroidalNet::predict`]
    /// on them, to the rounding of `T`. Allocation-free.
    pub(crate) fn predict(
        &mut self,
        input: &WindowedInput<'_>,
        output: &mut [f64; OUTPUT_DIM],
    ) -> Result<(), NetError> {
        self.standardize_dense(input)?;
        self.window_preactivation(input)?;
        let first = &*self.first;
        first
            .dense
            .apply(self.net.mlp().bias(0).unwrap_or(&[]), &self.x, &mut self.z)?;
        for (z, &a) in self.z.iter_mut().zip(&self.acc) {
            *z += T::from_f64(a);
        }
        self.net
            .mlp()
            .forward_one_from_preactivation(&mut self.ws, &self.z, &mut self.y)?;
        self.net.destandardize_output(&self.y, output)
    }

    /// `x̂_D`: the history pieces and the flag, standardised as `predict` standardises them.
    fn standardize_dense(&mut self, input: &WindowedInput<'_>) -> Result<(), NetError> {
        let simd = self.first.dense.arch();
        let [older, newer] = input.history;
        let (split, end) = (older.len(), older.len() + newer.len());
        check_dimension("dense input", end + 1, self.x.len())?;
        let net = &self.net;
        net.standardize_input(simd, 0, older, &mut self.x[..split])?;
        net.standardize_input(simd, split, newer, &mut self.x[split..end])?;
        let flag_column = self.first.flag_column;
        net.standardize_input(simd, flag_column, &[input.flag], &mut self.x[end..])
    }

    /// `acc = Σ_{j∈C} (W_j / σ_j) x_j − Σ_{j∈C} W_j μ_j / σ_j`, the window's part of the first
    /// layer's pre-activation, over the runs of each effector (module docs).
    fn window_preactivation(&mut self, input: &WindowedInput<'_>) -> Result<(), NetError> {
        let first = &*self.first;
        let row_len = first.n_effectors * CONTACT_ENTRIES;
        check_dimension(
            "contact window",
            WINDOW_SAMPLES * row_len,
            input.window.len(),
        )?;
        check_dimension("effectors with runs", first.n_effectors, input.runs.len())?;
        self.terms.clear();
        for (e, runs) in input.runs.iter().enumerate() {
            boundary_terms(input, e, runs, CHANNELS * first.fan_out, &mut self.terms);
        }
        self.acc.copy_from_slice(&first.offset);
        first.dense.arch().dispatch(RunSums {
            acc: &mut self.acc,
            prefix: &first.prefix,
            terms: &self.terms,
        });
        Ok(())
    }
}

/// Appends effector `e`'s run boundaries in the window of `input` to `terms`: per boundary,
/// the prefix-sum block it weights and the coefficients (the telescoped run sums of the
/// module docs). `block` is the length of one block of prefix sums.
fn boundary_terms(
    input: &WindowedInput<'_>,
    e: usize,
    runs: &[Run],
    block: usize,
    terms: &mut Vec<BoundaryTerm>,
) {
    let row_len = input.runs.len() * CONTACT_ENTRIES;
    let entry = |w: usize| {
        let at = ((input.first_slot + w) % WINDOW_SAMPLES) * row_len + e * CONTACT_ENTRIES;
        &input.window[at..at + CONTACT_ENTRIES]
    };
    let (first_row, end_row) = (input.first_row, input.first_row + WINDOW_SAMPLES);
    let at = |w: usize| (e * (WINDOW_SAMPLES + 1) + w) * block;
    let mut previous = [0.0; CHANNELS];
    // The run holding sample 0, then every run starting inside the window.
    let first = runs
        .partition_point(|r| r.start <= first_row)
        .saturating_sub(1);
    for (k, run) in runs.iter().enumerate().skip(first) {
        if run.start >= end_row {
            break;
        }
        let a = run.start.max(first_row) - first_row;
        let b = runs.get(k + 1).map_or(end_row, |n| n.start.min(end_row)) - first_row;
        let p = entry(a);
        // In swing, t_w = t_a + β (w − a), so Σ t_w W_w = (t_a − β a) ΔT + β ΔS.
        let (alpha, beta) = if run.swing {
            let beta = if b - a > 1 {
                (entry(b - 1)[3] - p[3]) / (b - 1 - a) as f64
            } else {
                0.0
            };
            (p[3] - beta * a as f64, beta)
        } else {
            (0.0, 0.0)
        };
        // The run's `c (P_b − P_a)`, telescoped with its neighbours': `P_a` is weighted by
        // the previous run's coefficients minus these (`P_0 = 0`).
        let coef = [p[0], p[1], p[2], alpha, beta];
        if a > 0 {
            terms.push(BoundaryTerm {
                at: at(a),
                coef: std::array::from_fn(|ch| previous[ch] - coef[ch]),
            });
        }
        previous = coef;
    }
    terms.push(BoundaryTerm {
        at: at(WINDOW_SAMPLES),
        coef: previous,
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::traits::pulp::Arch;
    use rand::{RngExt, SeedableRng};

    /// The register-held passes and the scalar rest give the plain loop's sums bit for bit,
    /// for widths below, at and past a whole pass, with some zero coefficients skipped.
    #[test]
    fn run_sums_equal_the_plain_loop_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for f in [3, 12, 32, 40, 75] {
            let prefix: Vec<f64> = (0..7 * CHANNELS * f)
                .map(|_| rng.random_range(-2.0..2.0))
                .collect();
            let terms: Vec<BoundaryTerm> = (0..6)
                .map(|k| BoundaryTerm {
                    at: k * CHANNELS * f,
                    coef: std::array::from_fn(|ch| {
                        if (k + ch) % 3 == 0 {
                            0.0
                        } else {
                            rng.random_range(-1.0..1.0)
                        }
                    }),
                })
                .collect();
            let start: Vec<f64> = (0..f).map(|_| rng.random_range(-1.0..1.0)).collect();
            let mut plain = start.clone();
            for t in &terms {
                for (ch, &c) in t.coef.iter().enumerate() {
                    let column = &prefix[t.at + ch * f..t.at + (ch + 1) * f];
                    if c != 0.0 {
                        for (a, &p) in plain.iter_mut().zip(column) {
                            *a += c * p;
                        }
                    }
                }
            }
            let mut acc = start;
            Arch::new().dispatch(RunSums {
                acc: &mut acc,
                prefix: &prefix,
                terms: &terms,
            });
            assert!(
                acc.iter()
                    .zip(&plain)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "width {f}"
            );
        }
    }

    /// One effector: in contact at p for rows 0..3, in swing towards q for rows 3..6 (times
    /// falling by 0.01), in contact at q for rows 6..8, then a time that jumps (a clamped row).
    #[test]
    fn runs_split_at_location_swing_and_slope_changes() {
        let rows: [[f64; 4]; 9] = [
            [0.1, 0.2, 0.0, 0.0],
            [0.1, 0.2, 0.0, 0.0],
            [0.1, 0.2, 0.0, 0.0],
            [0.3, 0.2, 0.0, 0.03],
            [0.3, 0.2, 0.0, 0.02],
            [0.3, 0.2, 0.0, 0.01],
            [0.3, 0.2, 0.0, 0.0],
            [0.3, 0.2, 0.0, 0.0],
            [0.3, 0.2, 0.0, 0.0],
        ];
        let table: Vec<f64> = rows.iter().flatten().copied().collect();
        let starts = |runs: Vec<Run>| runs.iter().map(|r| (r.start, r.swing)).collect::<Vec<_>>();
        assert_eq!(
            starts(contact_runs(&table, 1, 0)),
            [(0, false), (3, true), (6, false)]
        );
        let mut kinked = table.clone();
        kinked[5 * 4 + 3] = 0.015;
        assert_eq!(
            starts(contact_runs(&kinked, 1, 0)),
            [(0, false), (3, true), (5, true), (6, false)]
        );
    }
}
