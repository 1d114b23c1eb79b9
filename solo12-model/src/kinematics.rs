//! Forward kinematics: the world placement of every joint, and the world-frame motion subspace of
//! every joint (the columns of the joint Jacobian), in one pass from the root.
//!
//! For joint `i` with parent `λ(i)`: `oMi = oMλ(i) · λMi(placement) · jMi(q_i)`. The motion
//! subspace in the world frame is `oS_i = oXi S_i`, where `S_i` is `[0; a]` for a revolute joint of
//! axis `a`, `[a; 0]` for a prismatic joint and the identity for the free-flyer. Column `k` of the
//! joint Jacobian is the spatial velocity, at the world origin on world axes, that unit `v_k`
//! gives the bodies it moves.

use crate::data::Data;
use crate::error::ModelError;
use crate::frames::Kinematics;
use crate::input::{all_finite, check_configuration, check_placements};
use crate::joint::OneDof;
use crate::lane::Lane;
use crate::model::Model;
use crate::plan::{Item, ItemKind, Plan, dispatch_item};
use crate::spatial::Placement;
use crate::trig::sin_cos_lanes;
use crate::vector::{Mot, Packed, Pose, SinCos};

/// Fills the local placements `λMi(q)` of the plan's items: `(sin, cos)` of every
/// coordinate-axis joint angle (twelve at a time: the angles do not depend on the tree walk, so
/// computing them first and together lets their polynomial chains overlap instead of each
/// waiting on its parent's placement), and the placement of every other joint (with `roots`,
/// also of the roots, whose placement in the world does not enter the local-frame algorithms).
/// `q` must have been checked.
pub(crate) fn local_frame_pass(model: &Model, data: &mut Data, q: &[f64], roots: bool) {
    let Data {
        plan,
        sin_cos,
        local,
        ..
    } = data;
    let done = fill_sin_cos::<6, 12>(plan, &plan.axis_items, q, sin_cos);
    let done = done + fill_sin_cos::<2, 4>(plan, &plan.axis_items[done..], q, sin_cos);
    fill_sin_cos::<1, 2>(plan, &plan.axis_items[done..], q, sin_cos);
    for (item, local) in plan.items.iter().zip(local.iter_mut()) {
        if matches!(item.kind, ItemKind::Axis(_)) || (!roots && item.parent.is_none()) {
            continue;
        }
        let joint = &model.joints[item.joints[0]];
        let own = joint
            .kind
            .transform(&q[joint.idx_q..joint.idx_q + joint.kind.nq()]);
        *local = Pose::from(&if joint.placement == Placement::identity() {
            own
        } else {
            joint.placement.compose(&own)
        });
    }
}

/// `(sin, cos)` of the joint angles of whole chunks of `P` axis items (`L = 2 P` angles); returns
/// how many items it filled.
#[inline(always)]
fn fill_sin_cos<const P: usize, const L: usize>(
    plan: &Plan,
    items: &[usize],
    q: &[f64],
    out: &mut [SinCos],
) -> usize {
    let chunks = items.chunks_exact(P);
    let filled = chunks.len() * P;
    for chunk in chunks {
        let (s, c) = sin_cos_lanes::<L>(std::array::from_fn(|l| {
            q[plan.items[chunk[l / 2]].idx_q[l % 2]]
        }));
        for (k, &item) in chunk.iter().enumerate() {
            out[item] = (
                crate::lane::F2([s[2 * k], s[2 * k + 1]]),
                crate::lane::F2([c[2 * k], c[2 * k + 1]]),
            );
        }
    }
    filled
}

/// The placement pass shared by the world-frame algorithms: fills the local placements
/// `λMi(q)`, the world placements `oMi = oMλ(i) · λMi(q)`, and with `jacobian` the world joint
/// Jacobian columns `oS_i`. `q` must have been checked.
pub(crate) fn placement_pass(model: &Model, data: &mut Data, q: &[f64], jacobian: bool) {
    local_frame_pass(model, data, q, true);
    data.with_plan(|plan, data| {
        for (k, item) in plan.items.iter().enumerate() {
            dispatch_item!(
                item,
                data.sin_cos[k],
                data.local[k],
                |joint| place(data, item, k, &joint, jacobian),
                free_flyer => place_free_flyer(data, item, k, jacobian)
            );
        }
    });
}

/// `oMi` of a one-degree-of-freedom item, and its Jacobian columns.
#[inline(always)]
fn place<L: Lane, J: OneDof<L>>(data: &mut Data, item: &Item, k: usize, joint: &J, jacobian: bool) {
    let parent = match item.parent {
        Some(p) => Pose::<L>::load(&data.world[p]),
        None => Pose::splat(&Placement::identity()),
    };
    let omi = joint.after(&parent);
    store_world(data, item, k, &omi);
    if jacobian {
        let s = joint.world_subspace(&omi);
        for l in 0..L::WIDTH {
            set_column(data, item.idx_v[l], &s.map(|x| x.lane(l)));
        }
    }
}

/// `oMi` of a free-flyer, and its Jacobian columns `oX_i = [[R, [t]× R], [0, R]]`.
fn place_free_flyer(data: &mut Data, item: &Item, k: usize, jacobian: bool) {
    let local = data.local[k];
    let omi = match item.parent {
        Some(p) => Pose::<f64>::load(&data.world[p]).compose(&local),
        None => local,
    };
    store_world(data, item, k, &omi);
    if jacobian {
        for c in 0..3 {
            let r = omi.rotation[c];
            let zero = Default::default();
            let col = item.idx_v[0];
            set_column(
                data,
                col + c,
                &Mot {
                    linear: r,
                    angular: zero,
                },
            );
            let linear = omi.translation.cross(&r);
            set_column(data, col + 3 + c, &Mot { linear, angular: r });
        }
    }
}

/// Stores an item's world placement, in the plan's buffer and per joint.
#[inline(always)]
fn store_world<L: Lane>(data: &mut Data, item: &Item, k: usize, omi: &Pose<L>) {
    // By parts: a whole two-lane placement is copied by a call to `memcpy`.
    let stored = omi.store();
    let slot = &mut data.world[k];
    slot.rotation[0] = stored.rotation[0];
    slot.rotation[1] = stored.rotation[1];
    slot.rotation[2] = stored.rotation[2];
    slot.translation = stored.translation;
    for l in 0..L::WIDTH {
        data.omi[item.joints[l]] = omi.lane(l);
    }
}

/// Writes column `k` of the world joint Jacobian.
#[inline(always)]
fn set_column(data: &mut Data, k: usize, m: &Mot<f64>) {
    let col = &mut data.j.as_mut_slice()[6 * k..6 * k + 6];
    col[..3].copy_from_slice(&m.linear.0);
    col[3..].copy_from_slice(&m.angular.0);
}

/// Forward kinematics: the world placement of every joint and the world joint Jacobian.
///
/// Returns a [`Kinematics`] view through which frame placements and frame Jacobians of this
/// configuration are read; holding it keeps `data` from being overwritten in between.
pub fn forward_kinematics<'a>(
    model: &'a Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<Kinematics<'a>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    placement_pass(model, data, q, true);
    check_kinematics("forward_kinematics", data)?;
    Ok(Kinematics::new(model, data))
}

/// Checks the joint placements of a placement pass, which bounds its joint Jacobian too
/// (`algorithm` names the caller in the error).
pub(crate) fn check_kinematics(algorithm: &str, data: &Data) -> Result<(), ModelError> {
    // Positions within the limit bound every entry of the joint Jacobian.
    check_placements("joint placement", &data.omi)
        .inspect(|()| debug_assert!(all_finite(data.j.as_slice())))
        .map_err(|e| match e {
            ModelError::NonFiniteResult { what, index } => ModelError::NonFiniteResult {
                what: format!("{algorithm}: {what}"),
                index,
            },
            other => other,
        })
}
