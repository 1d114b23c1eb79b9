//! The composite rigid-body algorithm (Featherstone 2008, §6.2, Table 6.2), in the joints' own
//! frames.
//!
//! The joint-space inertia `M(q)` with `½ vᵀ M v` the kinetic energy. Backward pass, every quantity
//! in the frame of joint `i`: the composite inertia of the subtree `I^c_i = I_i + Σ_children
//! iX*c I^c_c cXi`; the force `F = I^c_i S_i` that moves the subtree at unit rate; `M_ii = S_iᵀ F`;
//! then `F` is carried to each supporting joint `j` (`F ← λX*j F`) and `M_ji = S_jᵀ F`. Body
//! inertias and motion subspaces are constant in their joint frames, so the only per-state work is
//! the joint placements. For a coordinate-axis revolute joint `I S` is a column of `I` and `Sᵀ F`
//! one entry. The free-flyer's block is the base's composite inertia itself (its `S` is the
//! identity in the base frame), and `M` does not depend on the base placement, which is never
//! computed. Congruent joints (the left and right legs) run in pairs (the `pairs` module). The full
//! symmetric matrix is written (Pinocchio fills only the upper triangle).

use nalgebra::DMatrix;

use crate::data::Data;
use crate::error::ModelError;
use crate::inertia::{Columns, OriginInertia};
use crate::joint::{Axis, AxisX, AxisY, AxisZ, CoordinateAxis, JointMotion, LocalFrame};
use crate::kinematics::check_configuration;
use crate::local::{FrameOps, Subspace, dispatch_joint};
use crate::model::Model;
use crate::pairs::{Item, PairParent, fill_pair_sin_cos};
use crate::spatial::{Force, Motion};

/// Fills the local placement `λMi(q)` of every joint that has a parent (a root's placement in
/// the world does not enter `M`), and the angles of the pairs. `q` must have been checked.
pub(crate) fn local_frame_pass(model: &Model, data: &mut Data, q: &[f64]) {
    fill_pair_sin_cos(&model.schedule.pairs, q, &mut data.pair_sc);
    for item in &model.schedule.items {
        match *item {
            Item::Single(i) => {
                let joint = &model.joints[i];
                if joint.parent.is_some() {
                    data.local_frames[i] = LocalFrame::new(
                        &model.motions[i],
                        &joint.placement,
                        model.rotation_free[i],
                        &joint.kind,
                        &q[joint.idx_q..joint.idx_q + joint.kind.nq()],
                    );
                }
            }
            Item::Pair(_) => {}
        }
    }
}

/// `M[row, col] = M[col, row] = x` in the column-major `nv × nv` slice.
#[inline(always)]
fn set(m: &mut [f64], nv: usize, row: usize, col: usize, x: f64) {
    m[col * nv + row] = x;
    m[row * nv + col] = x;
}

/// Carries the force `f` (frame of joint `j`, produced by unit velocity of coordinate `col`) up
/// the supporting chain from `j` to the root, writing `M[·, col] = S_jᵀ f` on the way.
#[inline(always)]
fn walk_up(model: &Model, data: &Data, m: &mut [f64], mut j: usize, mut f: Force, col: usize) {
    let nv = model.nv;
    loop {
        let joint = &model.joints[j];
        let k = joint.idx_v;
        let motion = &model.motions[j];
        match (motion, &data.local_frames[j]) {
            (JointMotion::FreeFlyer, frame) => {
                let fv = f.to_vector();
                for c in 0..6 {
                    set(m, nv, k + c, col, fv[c]);
                }
                if joint.parent.is_some() {
                    f = frame.placement().force_to_parent(&f);
                }
            }
            (_, frame) => dispatch_joint!(frame, motion, |x, s| {
                set(m, nv, k, col, s.project(&f));
                if joint.parent.is_some() {
                    f = x.force_to_parent(&f);
                }
            }),
        }
        match joint.parent {
            Some(p) => j = p,
            None => return,
        }
    }
}

/// The backward step of joint `i` alone: its composite inertia to its parent, its column of `M`.
#[inline(always)]
fn backward_single(model: &Model, data: &mut Data, ms: &mut [f64], i: usize) {
    let nv = model.nv;
    let joint = &model.joints[i];
    let y: OriginInertia = data.ic[i];
    let k = joint.idx_v;
    let motion = &model.motions[i];
    match (motion, &data.local_frames[i]) {
        (JointMotion::FreeFlyer, frame) => {
            let block = y.matrix();
            for c in 0..6 {
                for r in 0..=c {
                    set(ms, nv, k + r, k + c, block[(r, c)]);
                }
            }
            if let Some(p) = joint.parent {
                let x = frame.placement();
                data.ic[p] += y.in_parent(&x);
                for c in 0..6 {
                    let mut unit = nalgebra::Vector6::zeros();
                    unit[c] = 1.0;
                    let f = x.force_to_parent(&y.apply(&Motion::from_vector(&unit)));
                    walk_up(model, data, ms, p, f, k + c);
                }
            }
        }
        (_, frame) => {
            let parent_force = dispatch_joint!(frame, motion, |x, s| {
                let f = s.column(&y);
                ms[k * nv + k] = s.project(&f);
                joint.parent.map(|p| {
                    data.ic[p] += y.in_parent(&x);
                    x.force_to_parent(&f)
                })
            });
            if let (Some(p), Some(f)) = (joint.parent, parent_force) {
                walk_up(model, data, ms, p, f, k);
            }
        }
    }
}

/// The backward step of pair `k` (axis `A`): composite inertias to the parents, and the pair's
/// two columns of `M`, carried up through the parent pairs and then, lane by lane, the shared
/// ancestors.
#[inline(always)]
fn backward_pair<A: CoordinateAxis>(model: &Model, data: &mut Data, ms: &mut [f64], k: usize) {
    let nv = model.nv;
    let pair = &model.schedule.pairs[k];
    let y = data.pair_ic[k];
    let cols = pair.idx_v;
    let f = y.angular_column::<A>();
    let a = A::INDEX;
    ms[cols[0] * nv + cols[0]] = f.angular.at(a).lane(0);
    ms[cols[1] * nv + cols[1]] = f.angular.at(a).lane(1);
    let (s, c) = data.pair_sc[k];
    let t = &pair.translation;
    let moved = y.in_parent::<A>(s, c, t);
    match pair.parent {
        PairParent::Shared(p) => data.ic[p] += moved.lane_sum(),
        PairParent::Pair(p) => data.pair_ic[p] += moved,
    }
    let mut f = f.in_parent::<A>(s, c, t);
    let mut parent = pair.parent;
    loop {
        match parent {
            PairParent::Shared(p) => {
                walk_up(model, data, ms, p, f.lane(0), cols[0]);
                walk_up(model, data, ms, p, f.lane(1), cols[1]);
                return;
            }
            PairParent::Pair(p) => {
                let up = &model.schedule.pairs[p];
                let (s, c) = data.pair_sc[p];
                let t = &up.translation;
                let (b, next) = match up.axis {
                    Axis::X => (f.angular.at(0), f.in_parent::<AxisX>(s, c, t)),
                    Axis::Y => (f.angular.at(1), f.in_parent::<AxisY>(s, c, t)),
                    _ => (f.angular.at(2), f.in_parent::<AxisZ>(s, c, t)),
                };
                for (lane, &col) in cols.iter().enumerate() {
                    set(ms, nv, up.idx_v[lane], col, b.lane(lane));
                }
                f = next;
                parent = up.parent;
            }
        }
    }
}

/// The joint-space mass matrix `M(q)` (CRBA). Read it with [`Data::mass_matrix`].
pub fn crba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    local_frame_pass(model, data, q);
    mass_matrix_pass(model, data);
    Ok(&data.m)
}

/// The composite inertias and `M` from the local placements of the last pass (of
/// [`local_frame_pass`] or the world placement pass) at the configuration.
pub(crate) fn mass_matrix_pass(model: &Model, data: &mut Data) {
    data.ic.copy_from_slice(&model.origin_inertias);
    for (y, pair) in data.pair_ic.iter_mut().zip(&model.schedule.pairs) {
        *y = pair.origin;
    }
    let mut m = std::mem::take(&mut data.m);
    let ms = m.as_mut_slice();
    for item in model.schedule.items.iter().rev() {
        match *item {
            Item::Single(i) => backward_single(model, data, ms, i),
            Item::Pair(k) => match model.schedule.pairs[k].axis {
                Axis::X => backward_pair::<AxisX>(model, data, ms, k),
                Axis::Y => backward_pair::<AxisY>(model, data, ms, k),
                _ => backward_pair::<AxisZ>(model, data, ms, k),
            },
        }
    }
    data.m = m;
}
