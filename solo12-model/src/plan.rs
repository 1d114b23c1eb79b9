//! The evaluation plan of the passes, built once per [`crate::Data`]: the joints grouped into
//! work items of one or two lanes, parents first.
//!
//! Two sibling subtrees are congruent when they have the same shape and every joint of both is a
//! revolute joint about the same coordinate axis with a rotation-free placement: the left and
//! right legs of Solo12, for instance. Their joints pair up in depth-first order, `(a + t, b + t)`,
//! into items of two lanes ([`crate::lane::F2`]); a pair's parent is either the siblings' common
//! parent (a lone joint) or another pair. Every other joint is an item of one lane (`f64`). The
//! kernels of the algorithms are written once, generic over the lane type; [`dispatch_item!`]
//! picks the item's joint model and lane type, so each kernel is monomorphised per kind.

use nalgebra::Vector3;

use crate::axis::Axis;
use crate::inertia::{CentroidalInertia, OriginInertia};
use crate::lane::F2;
use crate::model::{Joint, JointKind, Model};
use crate::spatial::Placement;
use crate::vector::{Mot, V3};

/// The joint model of a work item.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum ItemKind {
    /// A free-flyer (one lane).
    FreeFlyer,
    /// Revolute about the coordinate axis `X`, `Y` or `Z` of a rotation-free placement.
    Axis(Axis),
    /// Any other one-degree-of-freedom joint (one lane), with its subspace `S`.
    General(Mot<f64>),
}

/// One work item of a pass: one joint, or two congruent joints in two lanes.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Item {
    /// The joints of lanes 0 and 1 (the same joint twice for an item of one lane).
    pub(crate) joints: [usize; 2],
    /// 1 or 2.
    pub(crate) width: usize,
    pub(crate) kind: ItemKind,
    /// The parent item.
    pub(crate) parent: Option<usize>,
    /// Whether this is a pair whose parent is a lone joint (it receives the lanes' sum).
    pub(crate) lone_parent: bool,
    /// The joints' configuration and velocity coordinates.
    pub(crate) idx_q: [usize; 2],
    pub(crate) idx_v: [usize; 2],
    /// The joints' fixed placements in their parents' frames.
    pub(crate) placement: Placement,
    pub(crate) translation: V3<F2>,
    /// The joints' body inertias, in the joint frames.
    pub(crate) centroidal: CentroidalInertia<F2>,
    pub(crate) origin: OriginInertia<F2>,
}

/// The work items of the passes, parents first; the backward passes run them in reverse.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Plan {
    pub(crate) items: Vec<Item>,
    /// The items of kind [`ItemKind::Axis`], whose joint angles are evaluated together.
    pub(crate) axis_items: Vec<usize>,
    /// Per joint, its item and lane.
    pub(crate) item_of: Vec<(usize, usize)>,
}

/// The item kind of a joint alone.
fn kind_of(joint: &Joint) -> ItemKind {
    let rotation_free = joint.placement.rotation == nalgebra::Matrix3::identity();
    match joint.kind {
        JointKind::FreeFlyer => ItemKind::FreeFlyer,
        JointKind::Revolute { axis } => match Axis::new(&axis) {
            a @ (Axis::X | Axis::Y | Axis::Z) if rotation_free => ItemKind::Axis(a),
            _ => ItemKind::General(Mot::from(&crate::spatial::Motion::new(
                Vector3::zeros(),
                axis.into_inner(),
            ))),
        },
        JointKind::Prismatic { axis } => ItemKind::General(Mot::from(
            &crate::spatial::Motion::new(axis.into_inner(), Vector3::zeros()),
        )),
    }
}

/// Per joint, its partner in a congruent sibling subtree (depth-first, every subtree a
/// contiguous range of joints).
fn partners(joints: &[Joint]) -> Vec<Option<usize>> {
    let n = joints.len();
    let kinds: Vec<ItemKind> = joints.iter().map(kind_of).collect();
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
                matches!(kinds[i], ItemKind::Axis(_))
                    && kinds[i] == kinds[j]
                    && (t == 0
                        || joints[i].parent.map(|p| p + b) == joints[j].parent.map(|p| p + a))
            })
    };
    // The children of each joint, in index order: one pass over the parent indices.
    let mut children_of: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (c, joint) in joints.iter().enumerate() {
        if let Some(p) = joint.parent {
            children_of[p].push(c);
        }
    }
    let mut partner = vec![None; n];
    let mut taken = vec![false; n];
    for children in &children_of {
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
    partner
}

impl Plan {
    /// Pairs the congruent sibling subtrees of the model's tree.
    pub(crate) fn new(model: &Model) -> Self {
        Self::from_partners(model, &partners(&model.joints))
    }

    /// Every joint an item of its own.
    #[cfg(test)]
    pub(crate) fn unpaired(model: &Model) -> Self {
        Self::from_partners(model, &vec![None; model.joints.len()])
    }

    fn from_partners(model: &Model, partner: &[Option<usize>]) -> Self {
        let joints = &model.joints;
        let mut plan = Plan {
            items: Vec::new(),
            axis_items: Vec::new(),
            item_of: vec![(usize::MAX, 0); joints.len()],
        };
        for (i, partner) in partner.iter().enumerate() {
            if plan.item_of[i].0 != usize::MAX {
                continue;
            }
            let lanes = match *partner {
                Some(j) => [i, j],
                None => [i, i],
            };
            let [a, b] = lanes.map(|l| &joints[l]);
            let parent = a.parent.map(|p| plan.item_of[p].0);
            let width = if lanes[0] == lanes[1] { 1 } else { 2 };
            let index = plan.items.len();
            let kind = kind_of(a);
            let (lane0, lane1) = (|x: F2| F2([x.0[0], 0.0]), |x: F2| F2([0.0, x.0[1]]));
            let mut centroidal = CentroidalInertia::splat(&a.inertia).map(lane0);
            centroidal += CentroidalInertia::splat(&b.inertia).map(lane1);
            let mut origin = OriginInertia::splat(&a.inertia).map(lane0);
            origin += OriginInertia::splat(&b.inertia).map(lane1);
            let item = Item {
                joints: lanes,
                width,
                kind,
                parent,
                lone_parent: width == 2 && parent.is_some_and(|p| plan.items[p].width == 1),
                idx_q: [a.idx_q, b.idx_q],
                idx_v: [a.idx_v, b.idx_v],
                placement: a.placement,
                translation: V3(
                    [0, 1, 2].map(|r| F2([a.placement.translation[r], b.placement.translation[r]]))
                ),
                centroidal,
                origin,
            };
            if matches!(kind, ItemKind::Axis(_)) {
                plan.axis_items.push(index);
            }
            plan.items.push(item);
            plan.item_of[lanes[0]] = (index, 0);
            plan.item_of[lanes[1]] = (index, width - 1);
        }
        plan
    }
}

/// Runs `$body` with `$joint` bound to the [`crate::joint::OneDof`] joint of a work item, its
/// lane type and joint model known at compile time: `$sin_cos` is the item's `(sin, cos)`
/// ([`crate::Data`]'s buffer, read for a coordinate-axis joint) and `$local` its general local
/// placement (read for any other one-degree-of-freedom joint); `$free` runs for a free-flyer.
/// `one:` and `two:` restrict the expansion to items of that width (a kernel whose lane type is
/// fixed by its caller); the plain form picks by the item's width.
macro_rules! dispatch_item {
    (two: $item:expr, $sin_cos:expr, |$joint:ident| $body:expr) => {{
        use $crate::axis::{Axis, AxisX, AxisY, AxisZ};
        use $crate::frame::AxisFrame;
        use $crate::lane::F2;
        let item: &$crate::plan::Item = $item;
        let (s, c): (F2, F2) = $sin_cos;
        let t = item.translation;
        match item.kind {
            $crate::plan::ItemKind::Axis(Axis::X) => {
                let $joint = AxisFrame::<AxisX, F2>::new(s, c, t);
                $body
            }
            $crate::plan::ItemKind::Axis(Axis::Y) => {
                let $joint = AxisFrame::<AxisY, F2>::new(s, c, t);
                $body
            }
            // Every item of two lanes is about a coordinate axis (`Plan::new`).
            _ => {
                let $joint = AxisFrame::<AxisZ, F2>::new(s, c, t);
                $body
            }
        }
    }};
    (one: $item:expr, $sin_cos:expr, $local:expr, |$joint:ident| $body:expr,
        free_flyer => $free:expr) => {{
        use $crate::axis::{Axis, AxisX, AxisY, AxisZ};
        use $crate::frame::AxisFrame;
        use $crate::lane::{F2, Lane};
        let item: &$crate::plan::Item = $item;
        match item.kind {
            $crate::plan::ItemKind::FreeFlyer => $free,
            $crate::plan::ItemKind::General(subspace) => {
                let $joint = $crate::joint::GeneralJoint {
                    placement: $local,
                    subspace,
                };
                $body
            }
            $crate::plan::ItemKind::Axis(axis) => {
                let (s, c): (F2, F2) = $sin_cos;
                let (s, c) = (f64::unpack(s), f64::unpack(c));
                let t = item.translation.map(f64::unpack);
                match axis {
                    Axis::X => {
                        let $joint = AxisFrame::<AxisX, f64>::new(s, c, t);
                        $body
                    }
                    Axis::Y => {
                        let $joint = AxisFrame::<AxisY, f64>::new(s, c, t);
                        $body
                    }
                    _ => {
                        let $joint = AxisFrame::<AxisZ, f64>::new(s, c, t);
                        $body
                    }
                }
            }
        }
    }};
    ($item:expr, $sin_cos:expr, $local:expr, |$joint:ident| $body:expr,
        free_flyer => $free:expr) => {{
        let item: &$crate::plan::Item = $item;
        if item.width == 2 {
            $crate::plan::dispatch_item!(two: item, $sin_cos, |$joint| $body)
        } else {
            $crate::plan::dispatch_item!(one: item, $sin_cos, $local, |$joint| $body,
                free_flyer => $free)
        }
    }};
}
pub(crate) use dispatch_item;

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
        let single = paired.clone();
        let plan = Plan::new(&paired);
        assert_eq!(plan.items.iter().filter(|i| i.width == 2).count(), 6);
        assert_eq!(plan.items.len(), 7);
        let (mut dp, mut ds) = (
            Data::new(&paired),
            Data::planned(&single, Plan::unpaired(&single)),
        );
        assert_eq!(ds.plan.items.len(), 13);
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
