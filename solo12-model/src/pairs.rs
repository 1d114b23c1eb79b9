//! Pairs of congruent joints, evaluated together in two SIMD lanes ([`crate::lanes`]).
//!
//! Two sibling subtrees are congruent when they have the same shape and every joint of both is a
//! revolute joint about the same coordinate axis with a rotation-free placement (the fast path of
//! [`crate::local`]): the left and right legs of Solo12, for instance. Their joints pair up in
//! depth-first order, `(a + t, b + t)`; a pair's parent is either the siblings' common parent or
//! another pair. Every other joint is evaluated alone. The [`Schedule`] lists the work items in an
//! order where parents come first; the backward passes run it in reverse.

use crate::inertia::{CentroidalInertia, OriginInertia};
use crate::joint::{Axis, JointMotion};
use crate::lane_inertia::{Artic2, Centroidal2, Origin2};
use crate::lanes::{F2, V3};
use crate::model::Joint;

/// One work item of a pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Item {
    /// A joint evaluated alone.
    Single(usize),
    /// A pair (index into [`Schedule::pairs`]).
    Pair(usize),
}

/// Where a pair's parents are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum PairParent {
    /// Both joints hang from this (unpaired) joint.
    Shared(usize),
    /// The parents form this pair, in the same lane order.
    Pair(usize),
}

/// Two congruent joints.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Pair {
    /// The joints of lanes 0 and 1.
    pub(crate) joints: [usize; 2],
    /// Their common rotation axis (`X`, `Y` or `Z`).
    pub(crate) axis: Axis,
    pub(crate) parent: PairParent,
    /// Their configuration and velocity coordinates.
    pub(crate) idx_q: [usize; 2],
    pub(crate) idx_v: [usize; 2],
    /// Their fixed placements' translations in the parents' frames.
    pub(crate) translation: V3,
    /// Their body inertias.
    pub(crate) centroidal: Centroidal2,
    pub(crate) origin: Origin2,
    /// Their bodies' articulated inertias (those of rigid bodies).
    pub(crate) articulated: Artic2,
}

/// The work items of the passes, parents first.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Schedule {
    pub(crate) items: Vec<Item>,
    pub(crate) pairs: Vec<Pair>,
    /// Per joint, its pair and lane.
    pub(crate) lane_of: Vec<Option<(usize, usize)>>,
}

/// Whether a joint takes the coordinate-axis fast path.
fn fast(motion: &JointMotion, rotation_free: bool) -> bool {
    matches!(motion, JointMotion::Revolute(Axis::X | Axis::Y | Axis::Z)) && rotation_free
}

impl Schedule {
    /// Pairs the congruent sibling subtrees of a tree in depth-first order (every subtree a
    /// contiguous range of joints).
    pub(crate) fn new(
        joints: &[Joint],
        motions: &[JointMotion],
        rotation_free: &[bool],
        centroidal: &[CentroidalInertia],
        origin: &[OriginInertia],
    ) -> Self {
        let n = joints.len();
        let mut size = vec![1; n];
        for i in (0..n).rev() {
            if let Some(p) = joints[i].parent {
                size[p] += size[i];
            }
        }
        let congruent = |a: usize, b: usize| {
            size[a] == size[b]
                && (0..size[a]).all(|t| {
                    let (i, j) = (a + t, b + t);
                    fast(&motions[i], rotation_free[i])
                        && motions[i] == motions[j]
                        && rotation_free[j]
                        && (t == 0
                            || joints[i].parent.map(|p| p + b) == joints[j].parent.map(|p| p + a))
                })
        };
        let mut partner: Vec<Option<usize>> = vec![None; n];
        let mut taken = vec![false; n];
        for p in 0..n {
            let children: Vec<usize> = (p + 1..n)
                .filter(|&c| joints[c].parent == Some(p))
                .collect();
            for (k, &a) in children.iter().enumerate() {
                if taken[a] {
                    continue;
                }
                if let Some(&b) = children[k + 1..]
                    .iter()
                    .find(|&&b| !taken[b] && congruent(a, b))
                {
                    for t in 0..size[a] {
                        partner[a + t] = Some(b + t);
                        taken[a + t] = true;
                        taken[b + t] = true;
                    }
                }
            }
        }
        let mut schedule = Schedule {
            lane_of: vec![None; n],
            ..Default::default()
        };
        for i in 0..n {
            match partner[i] {
                Some(j) => {
                    let index = schedule.pairs.len();
                    let parent = match joints[i].parent {
                        Some(p) => match schedule.lane_of[p] {
                            Some((pair, _)) => PairParent::Pair(pair),
                            None => PairParent::Shared(p),
                        },
                        // Unreachable: paired joints are children.
                        None => continue,
                    };
                    let axis = match motions[i] {
                        JointMotion::Revolute(axis) => axis,
                        _ => continue,
                    };
                    schedule.pairs.push(Pair {
                        joints: [i, j],
                        axis,
                        parent,
                        idx_q: [joints[i].idx_q, joints[j].idx_q],
                        idx_v: [joints[i].idx_v, joints[j].idx_v],
                        translation: V3::from_lanes(
                            &joints[i].placement.translation,
                            &joints[j].placement.translation,
                        ),
                        centroidal: Centroidal2::from_lanes(&centroidal[i], &centroidal[j]),
                        origin: Origin2::from_lanes(&origin[i], &origin[j]),
                        articulated: Artic2::from(&Origin2::from_lanes(&origin[i], &origin[j])),
                    });
                    schedule.lane_of[i] = Some((index, 0));
                    schedule.lane_of[j] = Some((index, 1));
                    schedule.items.push(Item::Pair(index));
                }
                None if schedule.lane_of[i].is_none() => schedule.items.push(Item::Single(i)),
                None => {}
            }
        }
        schedule
    }
}

/// Fills `out[k]` with `(sin, cos)` of the two joint angles of pair `k` (one per lane), six
/// pairs (twelve angles) at a time where it can: the angles do not depend on the tree walk, so
/// computing them first and together lets their polynomial chains overlap instead of each
/// waiting on its parent's placement.
pub(crate) fn fill_pair_sin_cos(pairs: &[Pair], q: &[f64], out: &mut [(F2, F2)]) {
    let done = fill_chunks::<6, 12>(pairs, q, out);
    let done = done + fill_chunks::<2, 4>(&pairs[done..], q, &mut out[done..]);
    fill_chunks::<1, 2>(&pairs[done..], q, &mut out[done..]);
}

/// [`fill_pair_sin_cos`] on whole chunks of `P` pairs (`L = 2 P` angles); returns how many pairs
/// it filled.
#[inline(always)]
fn fill_chunks<const P: usize, const L: usize>(
    pairs: &[Pair],
    q: &[f64],
    out: &mut [(F2, F2)],
) -> usize {
    let chunks = pairs.chunks_exact(P);
    let filled = chunks.len() * P;
    for (o, p) in out.chunks_exact_mut(P).zip(chunks) {
        let (s, c) =
            crate::trig::sin_cos_lanes::<L>(std::array::from_fn(|l| q[p[l / 2].idx_q[l % 2]]));
        for (k, ok) in o.iter_mut().enumerate() {
            *ok = (F2([s[2 * k], s[2 * k + 1]]), F2([c[2 * k], c[2 * k + 1]]));
        }
    }
    filled
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::{
        Data, Solo12, aba, ccrba, centroidal_drift, crba, forward_kinematics,
        jacobian_center_of_mass, random_configuration, rnea,
    };
    use rand::SeedableRng;

    fn max_diff<'a>(
        a: impl IntoIterator<Item = &'a f64>,
        b: impl IntoIterator<Item = &'a f64>,
    ) -> f64 {
        a.into_iter()
            .zip(b)
            .fold(0.0, |m, (x, y)| m.max((x - y).abs()))
    }

    /// Solo12's legs pair up, and every algorithm gives the same result with the pairs as with
    /// every joint evaluated alone.
    #[test]
    fn paired_and_single_evaluations_agree() {
        let paired = Solo12::new().unwrap().model;
        assert_eq!(paired.schedule.pairs.len(), 6);
        assert_eq!(paired.schedule.items.len(), 7);
        let mut single = paired.clone();
        single.schedule = Schedule {
            items: (0..single.joints.len()).map(Item::Single).collect(),
            pairs: Vec::new(),
            lane_of: vec![None; single.joints.len()],
        };
        let (mut dp, mut ds) = (Data::new(&paired), Data::new(&single));
        // A workspace sized for the other schedule is refused.
        let q0 = crate::neutral(&paired);
        assert!(crba(&paired, &mut ds, &q0).is_err());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..5 {
            let q = random_configuration(&paired, &mut rng);
            let v: Vec<f64> = (0..18).map(|i| (i as f64 * 0.37).sin()).collect();
            let a: Vec<f64> = (0..18).map(|i| (i as f64 * 0.71).cos()).collect();
            let t1 = rnea(&paired, &mut dp, &q, &v, &a).unwrap().clone();
            let t2 = rnea(&single, &mut ds, &q, &v, &a).unwrap().clone();
            assert!(max_diff(t1.iter(), t2.iter()) < 1e-12);
            let m1 = crba(&paired, &mut dp, &q).unwrap().clone();
            let m2 = crba(&single, &mut ds, &q).unwrap().clone();
            assert!(max_diff(m1.iter(), m2.iter()) < 1e-12);
            let a1 = aba(&paired, &mut dp, &q, &v, t1.as_slice())
                .unwrap()
                .clone();
            let a2 = aba(&single, &mut ds, &q, &v, t2.as_slice())
                .unwrap()
                .clone();
            assert!(max_diff(a1.iter(), a2.iter()) < 1e-10);
            let g1 = ccrba(&paired, &mut dp, &q, &v).unwrap().clone();
            let g2 = ccrba(&single, &mut ds, &q, &v).unwrap().clone();
            assert!(max_diff(g1.iter(), g2.iter()) < 1e-12);
            let d1 = centroidal_drift(&paired, &mut dp, &q, &v).unwrap();
            let d2 = centroidal_drift(&single, &mut ds, &q, &v).unwrap();
            assert!(max_diff(d1.iter(), d2.iter()) < 1e-12);
            let c1 = jacobian_center_of_mass(&paired, &mut dp, &q)
                .unwrap()
                .clone();
            let c2 = jacobian_center_of_mass(&single, &mut ds, &q)
                .unwrap()
                .clone();
            assert!(max_diff(c1.iter(), c2.iter()) < 1e-12);
            forward_kinematics(&paired, &mut dp, &q).unwrap();
            forward_kinematics(&single, &mut ds, &q).unwrap();
            for (p1, p2) in dp.joint_placements().iter().zip(ds.joint_placements()) {
                assert!(max_diff(p1.rotation.iter(), p2.rotation.iter()) < 1e-14);
                assert!(max_diff(p1.translation.iter(), p2.translation.iter()) < 1e-14);
            }
            assert!(max_diff(dp.joint_jacobians().iter(), ds.joint_jacobians().iter()) < 1e-14);
        }
    }
}
