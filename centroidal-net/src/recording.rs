//! Dataset recording: training samples from an optimized motion, encoded exactly as the
//! learned planner encodes its own steps.

use centroidal_dynamics::{CentroidalTrajectory, WholeBodyTrajectory};
use nalgebra::Isometry3;

use crate::dataset::Dataset;
use crate::encoder::FeatureEncoder;
use crate::error::NetError;
use crate::features::{CentroidalSample, HISTORY_STEPS};

/// Builds training samples from an optimized motion: for every instant `i < N` of the
/// whole-body plan (on the encoder's grid), the input of instant `i` (history padded with
/// sample 0 before the start) and the target of instant `i + 1`, both in the pattern frame of
/// instant `i` — exactly what the planner sees and predicts.
pub fn append_samples(
    dataset: &mut Dataset,
    encoder: &FeatureEncoder,
    whole_body: &WholeBodyTrajectory,
    centroidal: &CentroidalTrajectory,
) -> Result<(), NetError> {
    append_samples_from(dataset, encoder, whole_body, centroidal, 0)
}

/// [`append_samples`] for the instants `i >= first` only, their history still read from the
/// whole plan: the samples of a plan whose part before `first` is already recorded (a plan
/// that leaves the nominal one at `first`, for instance after a push). A `first` at or beyond
/// the last instant appends nothing.
pub fn append_samples_from(
    dataset: &mut Dataset,
    encoder: &FeatureEncoder,
    whole_body: &WholeBodyTrajectory,
    centroidal: &CentroidalTrajectory,
    first: usize,
) -> Result<(), NetError> {
    let n = whole_body
        .len()
        .min(centroidal.len())
        .min(encoder.n_steps() + 1);
    let mut x = vec![0.0; encoder.layout().width()];
    for i in first..n.saturating_sub(1) {
        let hist = |s: usize| {
            let k = (i + s).saturating_sub(HISTORY_STEPS - 1);
            (
                whole_body.q(k).unwrap_or(&[]),
                whole_body.v(k).unwrap_or(&[]),
            )
        };
        encoder.encode(i, hist, &mut x)?;
        let frame = encoder.pattern(i).map_or(Isometry3::identity(), |p| p.0);
        let s = &centroidal.states()[i + 1];
        let w = &centroidal.wrenches()[i + 1];
        let y = CentroidalSample {
            com: s.com,
            linear_momentum: s.linear_momentum,
            angular_momentum: s.angular_momentum,
            force: w.force,
            moment: w.moment,
        }
        .to_local(&frame);
        dataset.push(&x, &y)?;
    }
    Ok(())
}
