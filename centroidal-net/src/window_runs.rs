//! The planner's first layer: the product with the contact window taken over runs.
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

use std::mem::size_of;
use std::sync::Arc;

use faer::traits::pulp::{Simd, WithSimd};

use crate::error::{NetError, check_len};
use crate::features::{CONTACT_ENTRIES, FeatureLayout, WINDOW_SAMPLES};
use crate::inference::Workspace;
use crate::mlp::{Mlp, MlpConfig};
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
pub(crate) fn contact_runs(contacts: &[f64], n_effectors: usize, e: usize) -> Vec<Run> {
    let row_len = n_effectors * CONTACT_ENTRIES;
    let mut runs: Vec<Run> = Vec::new();
    // The previous entry, and the run's time increment once it has two rows.
    let mut last: Option<&[f64]> = None;
    let mut slope: Option<f64> = None;
    for (r, row) in contacts.chunks_exact(row_len).enumerate() {
        let entry = &row[e * CONTACT_ENTRIES..(e + 1) * CONTACT_ENTRIES];
        let swing = entry[3] != 0.0;
        let continues = last.is_some_and(|l| {
            let step = entry[3] - l[3];
            l[..3] == entry[..3]
                && (l[3] != 0.0) == swing
                && slope.is_none_or(|s| (step - s).abs() <= SLOPE_TOLERANCE)
        });
        if continues {
            slope = slope.or(last.map(|l| entry[3] - l[3]));
        } else {
            runs.push(Run { start: r, swing });
            slope = None;
        }
        last = Some(entry);
    }
    runs
}

/// The network arranged for the planner: the first layer cut to the dense columns (an
/// [`Mlp`] of the same layers on `history + flag` inputs), and the window's part of the first
/// layer as prefix sums (see the module docs). Immutable and shared (behind an [`Arc`]) by
/// every planner of the same network; each planner has its own buffers.
#[derive(Debug)]
struct WindowTables<T: Scalar> {
    dense: Mlp<T>,
    fan_out: usize,
    n_effectors: usize,
    /// Per effector `e` and sample `w = 0..=WINDOW_SAMPLES`, [`CHANNELS`] prefix sums of
    /// `fan_out` entries each, at `((e · (WINDOW_SAMPLES + 1) + w) · CHANNELS + ch) · fan_out`:
    /// `P_{e,k}[w]` for the coordinates `k = 0, 1, 2`, then `T_e[w] = Σ_{w' < w} W_{col(w', e, 3)} / σ`
    /// and `S_e[w] = Σ_{w' < w} w' W_{col(w', e, 3)} / σ` for the times. A run boundary is
    /// then one contiguous block.
    prefix: Vec<f64>,
    /// `−Σ_{j∈C} W_j μ_j / σ_j`.
    offset: Vec<f64>,
}

/// The planner's view of the network: the shared [`WindowTables`] and this planner's
/// workspace.
#[derive(Clone, Debug)]
pub(crate) struct WindowedNet<T: Scalar> {
    tables: Arc<WindowTables<T>>,
    ws: Workspace<T>,
    /// Standardised dense input: the history columns, then the flag.
    x: Vec<T>,
    /// The window's part of the first layer's pre-activation.
    shift: Vec<T>,
    /// Standardised output.
    y: Vec<T>,
    acc: Vec<f64>,
    /// The window's runs, collected per step (capacity for every sample of every effector).
    terms: Vec<BoundaryTerm>,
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

impl<T: Scalar> WindowedNet<T> {
    /// Rearranges `net` (whose input follows `layout`).
    pub(crate) fn new(net: &CentroidalNet<T>, layout: &FeatureLayout) -> Result<Self, NetError> {
        let mlp = net.mlp();
        check_len("network inputs", mlp.input_dim(), layout.width())?;
        let (Some(first), Some(w), Some(b)) =
            (mlp.offsets().first().copied(), mlp.weight(0), mlp.bias(0))
        else {
            return Err(NetError::Incompatible {
                reason: "the network has no layer".into(),
            });
        };
        let (fan_in, fan_out) = (first.fan_in, first.fan_out);
        let c = layout.contact_columns();
        let flag = layout.flag_column();
        let dense_cols: Vec<usize> = (0..c.start).chain(flag..fan_in).collect();

        // The dense network: the first layer's dense columns, then every other layer as is.
        let mut params = Vec::with_capacity(mlp.params().len());
        for r in 0..fan_out {
            params.extend(dense_cols.iter().map(|&j| w[r * fan_in + j]));
        }
        params.extend_from_slice(b);
        params.extend_from_slice(&mlp.params()[first.bias + fan_out..]);
        let config = MlpConfig {
            input_dim: dense_cols.len(),
            layers: mlp.config().layers.clone(),
        };
        let dense = Mlp::from_params(&config, params)?;

        // The window's folded weights.
        let (mean, inv) = (&net.input_norm().mean, net.input_inv_std());
        let e_n = layout.n_effectors;
        let column = |j: usize, r: usize| w[r * fan_in + j].to_f64() * inv[j];
        let block = CHANNELS * fan_out;
        let mut prefix = vec![0.0; e_n * (WINDOW_SAMPLES + 1) * block];
        let mut offset = vec![0.0; fan_out];
        for e in 0..e_n {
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
                        hi[ch * fan_out + r] = lo[ch * fan_out + r] + weight * column(j, r);
                    }
                }
            }
        }
        for j in c.clone() {
            for (r, o) in offset.iter_mut().enumerate() {
                *o -= column(j, r) * mean[j];
            }
        }
        Ok(WindowedNet {
            ws: dense.workspace(),
            x: vec![T::zero_(); dense.input_dim()],
            shift: vec![T::zero_(); fan_out],
            y: vec![T::zero_(); dense.output_dim()],
            acc: vec![0.0; fan_out],
            terms: Vec::with_capacity(e_n * (WINDOW_SAMPLES + 1)),
            tables: Arc::new(WindowTables {
                dense,
                fan_out,
                n_effectors: e_n,
                prefix,
                offset,
            }),
        })
    }

    /// The instruction set the kernels dispatch to.
    pub(crate) fn arch(&self) -> faer::traits::pulp::Arch {
        self.ws.arch()
    }

    /// The dense input to fill with standardised values: the history columns, then the flag.
    pub(crate) fn dense_input_mut(&mut self) -> &mut [T] {
        &mut self.x
    }

    /// The standardised outputs for the dense input in place and the window whose sample `w`
    /// is the local contact row in slot `(first_slot + w) mod WINDOW_SAMPLES` of `window`,
    /// with the runs `runs(e)` of each effector (grid rows, `first_row` being sample 0).
    pub(crate) fn forward<'r>(
        &mut self,
        window: &[f64],
        first_slot: usize,
        first_row: usize,
        runs: impl Fn(usize) -> &'r [Run],
    ) -> Result<&[T], NetError> {
        let tables = &*self.tables;
        let (e_n, f) = (tables.n_effectors, tables.fan_out);
        let row_len = e_n * CONTACT_ENTRIES;
        check_len("contact window", window.len(), WINDOW_SAMPLES * row_len)?;
        let entry = |w: usize, e: usize| {
            let at = ((first_slot + w) % WINDOW_SAMPLES) * row_len + e * CONTACT_ENTRIES;
            &window[at..at + CONTACT_ENTRIES]
        };
        let end_row = first_row + WINDOW_SAMPLES;
        let block = CHANNELS * f;
        self.terms.clear();
        for e in 0..e_n {
            let at = |w: usize| (e * (WINDOW_SAMPLES + 1) + w) * block;
            let mut previous = [0.0; CHANNELS];
            let runs = runs(e);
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
                let p = entry(a, e);
                // In swing, t_w = t_a + β (w − a), so Σ t_w W_w = (t_a − β a) ΔT + β ΔS.
                let (alpha, beta) = if run.swing {
                    let beta = if b - a > 1 {
                        (entry(b - 1, e)[3] - p[3]) / (b - 1 - a) as f64
                    } else {
                        0.0
                    };
                    (p[3] - beta * a as f64, beta)
                } else {
                    (0.0, 0.0)
                };
                // The run's `c (P_b − P_a)`, telescoped with its neighbours': `P_a` is
                // weighted by the previous run's coefficients minus these (`P_0 = 0`).
                let coef = [p[0], p[1], p[2], alpha, beta];
                if a > 0 {
                    self.terms.push(BoundaryTerm {
                        at: at(a),
                        coef: std::array::from_fn(|ch| previous[ch] - coef[ch]),
                    });
                }
                previous = coef;
            }
            self.terms.push(BoundaryTerm {
                at: at(WINDOW_SAMPLES),
                coef: previous,
            });
        }
        self.acc.copy_from_slice(&tables.offset);
        self.ws.arch().dispatch(RunSums {
            acc: &mut self.acc,
            prefix: &tables.prefix,
            terms: &self.terms,
        });
        for (s, &a) in self.shift.iter_mut().zip(&self.acc) {
            *s = T::from_f64(a);
        }
        tables
            .dense
            .forward_one_shifted(&mut self.ws, &self.x, Some(&self.shift), &mut self.y)?;
        Ok(&self.y)
    }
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
