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
//! computed. Congruent joints (the left and right legs) run in pairs (the plan of [`crate::Data`]). The full
//! symmetric matrix is written (Pinocchio fills only the upper triangle).

use nalgebra::DMatrix;

use crate::data::Data;
use crate::error::ModelError;
use crate::frame::FrameOps;
use crate::inertia::{Columns, OriginInertia};
use crate::input::{check_configuration, check_result};
use crate::joint::OneDof;
use crate::kinematics::local_frame_pass;
use crate::lane::{F2, Lane};
use crate::model::Model;
use crate::plan::{Plan, dispatch_item};
use crate::vector::{Frc, Mot, Packed, V3, accumulate};

/// The joint-space mass matrix `M(q)` (CRBA). Read it with [`Data::mass_matrix`].
pub fn crba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    local_frame_pass(model, data, q, false);
    mass_matrix_pass(data);
    check_result("crba: mass matrix", data.m.as_slice())?;
    Ok(&data.m)
}

/// The composite inertias and `M` from the local placements of the last pass (of
/// [`local_frame_pass`] or the world placement pass) at the configuration.
pub(crate) fn mass_matrix_pass(data: &mut Data) {
    let mut m = std::mem::take(&mut data.m);
    let nv = m.nrows();
    let mass = MassMatrix {
        entries: m.as_mut_slice(),
        nv,
    };
    data.with_plan(|plan, data| {
        for (ic, item) in data.ic.iter_mut().zip(&plan.items) {
            *ic = item.origin;
        }
        let mut mass = mass;
        for k in (0..plan.items.len()).rev() {
            let item = &plan.items[k];
            dispatch_item!(
                item,
                data.sin_cos[k],
                data.local[k],
                |joint| composite(plan, data, &mut mass, k, &joint),
                free_flyer => composite_free_flyer(plan, data, &mut mass, k)
            );
        }
    });
    data.m = m;
}

/// The column-major `nv × nv` entries of `M`.
struct MassMatrix<'a> {
    entries: &'a mut [f64],
    nv: usize,
}

impl MassMatrix<'_> {
    /// `M[row, col] = M[col, row] = x`.
    #[inline(always)]
    fn set(&mut self, row: usize, col: usize, x: f64) {
        self.entries[col * self.nv + row] = x;
        self.entries[row * self.nv + col] = x;
    }
}

/// The backward step of a one-degree-of-freedom item: `F = I^c_i S_i`, `M_ii = S_iᵀ F`, the
/// composite inertia to the parent, and `F` up the supporting chain.
#[inline(always)]
fn composite<L: Lane, J: OneDof<L>>(
    plan: &Plan,
    data: &mut Data,
    m: &mut MassMatrix<'_>,
    k: usize,
    joint: &J,
) {
    let item = &plan.items[k];
    let y = OriginInertia::<L>::load(&data.ic[k]);
    let f = joint.column(&y);
    let d = joint.project(&f);
    for l in 0..L::WIDTH {
        let col = item.idx_v[l];
        m.entries[col * m.nv + col] = d.lane(l);
    }
    if let Some(p) = item.parent {
        accumulate(&mut data.ic[p], &y.in_parent(joint), item.lone_parent);
        carry_up(plan, data, m, p, &joint.force_to_parent(&f), item.idx_v);
    }
}

/// The backward step of a free-flyer: its block of `M` is its composite inertia itself (`S` is
/// the identity in its frame).
fn composite_free_flyer(plan: &Plan, data: &mut Data, m: &mut MassMatrix<'_>, k: usize) {
    let item = &plan.items[k];
    let y = OriginInertia::<f64>::load(&data.ic[k]);
    let block = y.matrix(0);
    let col = item.idx_v[0];
    for c in 0..6 {
        for r in 0..=c {
            m.set(col + r, col + c, block[(r, c)]);
        }
    }
    if let Some(p) = item.parent {
        let x = data.local[k];
        accumulate(&mut data.ic[p], &y.in_parent(&x), false);
        for c in 0..6 {
            let mut unit = [0.0; 6];
            unit[c] = 1.0;
            let unit = Mot {
                linear: V3([unit[0], unit[1], unit[2]]),
                angular: V3([unit[3], unit[4], unit[5]]),
            };
            let f = x.force_to_parent(&y.apply(&unit));
            carry_up(plan, data, m, p, &f, [col + c; 2]);
        }
    }
}

/// Carries the forces `f` (frame of item `p`, one per lane, produced by unit velocity of
/// coordinates `cols`) up the supporting chain from `p` to the root, writing `M[·, col] = S_jᵀ f`
/// on the way: lane by lane once the chain reaches a lone joint.
#[inline(always)]
fn carry_up<L: Lane>(
    plan: &Plan,
    data: &Data,
    m: &mut MassMatrix<'_>,
    p: usize,
    f: &Frc<L>,
    cols: [usize; 2],
) {
    if plan.items[p].width == 2 {
        walk_pairs(plan, data, m, p, f.store(), cols);
    } else {
        for (l, &col) in cols.iter().enumerate().take(L::WIDTH) {
            walk_lone(plan, data, m, p, f.map(|x| x.lane(l)), col);
        }
    }
}

/// [`carry_up`] through pairs.
#[inline(always)]
fn walk_pairs(
    plan: &Plan,
    data: &Data,
    m: &mut MassMatrix<'_>,
    mut k: usize,
    mut f: Frc<F2>,
    cols: [usize; 2],
) {
    loop {
        let item = &plan.items[k];
        let (entry, up) = dispatch_item!(two: item, data.sin_cos[k], |joint| (
            joint.project(&f),
            joint.force_to_parent(&f)
        ));
        for (l, &col) in cols.iter().enumerate() {
            m.set(item.idx_v[l], col, entry.lane(l));
        }
        match item.parent {
            Some(p) if plan.items[p].width == 2 => (k, f) = (p, up),
            Some(p) => {
                for (l, &col) in cols.iter().enumerate() {
                    walk_lone(plan, data, m, p, up.map(|x| x.lane(l)), col);
                }
                return;
            }
            None => return,
        }
    }
}

/// [`carry_up`] through lone joints.
fn walk_lone(
    plan: &Plan,
    data: &Data,
    m: &mut MassMatrix<'_>,
    mut k: usize,
    mut f: Frc<f64>,
    col: usize,
) {
    loop {
        let item = &plan.items[k];
        let row = item.idx_v[0];
        let moves = item.parent.is_some();
        dispatch_item!(one: item, data.sin_cos[k], data.local[k], |joint| {
            m.set(row, col, joint.project(&f));
            if moves {
                f = joint.force_to_parent(&f);
            }
        }, free_flyer => {
            for r in 0..3 {
                m.set(row + r, col, f.linear.at(r));
                m.set(row + 3 + r, col, f.angular.at(r));
            }
            if moves {
                f = data.local[k].force_to_parent(&f);
            }
        });
        match item.parent {
            Some(p) => k = p,
            None => return,
        }
    }
}
