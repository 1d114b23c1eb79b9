//! Eq. (4): the allocated forces are optimal, checked from the problem data alone.
//!
//! - Feasible wrenches (made from random forces inside the friction pyramids): the status is
//!   `Exact`, the slack exactly zero, `Σ [F_i; r_i × F_i] = W`, every force in its pyramid, the
//!   KKT conditions of `min ½‖F‖² s.t. G F = W, C F >= 0` hold with the reported multipliers
//!   (stationarity `F = Gᵀν + Cᵀλ`, `λ >= 0`, complementarity), and the force norm is no larger
//!   than that of the forces the wrench was made from.
//! - Infeasible wrenches (a pull, a horizontal force beyond the friction of the total normal
//!   force, a yaw moment on one foot): the status is `Relaxed`, the slack non-zero and bounded
//!   (`ηᵀDη <= WᵀDW`), the KKT conditions of the relaxed problem hold, and Clarabel certifies
//!   the exact stage primal infeasible.
//! - Both stages agree with Clarabel: the exact stage's forces, the relaxed stage's cost and
//!   achieved wrench (its forces are ill-conditioned for an interior-point method, see below).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use legged_wbc::{AllocationSettings, AllocationStatus, ClarabelAllocation, ForceAllocation};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MU: f64 = 0.6;

/// Solo12-like contact points relative to the CoM, perturbed.
fn levers(rng: &mut ChaCha8Rng) -> [Vector3<f64>; 4] {
    let mut r = |s: f64| rng.random_range(-s..s);
    let base = [(0.19, 0.17), (0.19, -0.17), (-0.19, 0.17), (-0.19, -0.17)];
    base.map(|(x, y)| Vector3::new(x + r(0.05), y + r(0.05), -0.21 + r(0.03)))
}

fn contacts(rng: &mut ChaCha8Rng, min: usize) -> [bool; 4] {
    loop {
        let c = [0; 4].map(|_| rng.random_bool(0.75));
        if c.iter().filter(|&&x| x).count() >= min {
            return c;
        }
    }
}

/// A force strictly inside the inscribed pyramid `|F_x|, |F_y| <= (μ/√2) F_z`.
fn inside_force(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let fz = rng.random_range(0.5..15.0);
    let m = 0.95 * MU / 2f64.sqrt() * fz;
    Vector3::new(rng.random_range(-m..m), rng.random_range(-m..m), fz)
}

fn wrench_of(forces: &[Vector3<f64>], levers: &[Vector3<f64>], contact: &[bool]) -> Vector6<f64> {
    let mut w = Vector6::zeros();
    for i in 0..forces.len() {
        if contact[i] {
            let m = levers[i].cross(&forces[i]);
            w += Vector6::new(forces[i].x, forces[i].y, forces[i].z, m.x, m.y, m.z);
        }
    }
    w
}

/// `G` (6 × 3n_c) and the pyramid rows `C` (4n_c × 3n_c) of the feet in contact.
fn matrices(levers: &[Vector3<f64>], contact: &[bool]) -> (DMatrix<f64>, DMatrix<f64>, Vec<usize>) {
    let feet: Vec<usize> = (0..4).filter(|&i| contact[i]).collect();
    let n = 3 * feet.len();
    let mut g = DMatrix::zeros(6, n);
    let mut c = DMatrix::zeros(4 * feet.len(), n);
    let mu = MU / 2f64.sqrt();
    for (k, &i) in feet.iter().enumerate() {
        let r = levers[i];
        for a in 0..3 {
            g[(a, 3 * k + a)] = 1.0;
        }
        let skew = nalgebra::Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0);
        g.view_mut((3, 3 * k), (3, 3)).copy_from(&skew);
        let rows = [
            [-1.0, 0.0, mu],
            [1.0, 0.0, mu],
            [0.0, -1.0, mu],
            [0.0, 1.0, mu],
        ];
        for (j, row) in rows.iter().enumerate() {
            for a in 0..3 {
                c[(4 * k + j, 3 * k + a)] = row[a];
            }
        }
    }
    (g, c, feet)
}

fn stacked(alloc: &ForceAllocation, feet: &[usize]) -> DVector<f64> {
    DVector::from_iterator(
        3 * feet.len(),
        feet.iter().flat_map(|&i| alloc.forces()[i].iter().copied()),
    )
}

/// Checks the KKT conditions of the exact stage with the multipliers the solver reports,
/// returning the largest violation (relative to the data's scale).
fn exact_kkt(
    alloc: &ForceAllocation,
    w: &Vector6<f64>,
    levers: &[Vector3<f64>],
    contact: &[bool],
) -> f64 {
    let (g, c, feet) = matrices(levers, contact);
    let f = stacked(alloc, &feet);
    let nu = DVector::from_column_slice(alloc.equality_multipliers().as_slice());
    let mu = DVector::from_column_slice(alloc.friction_multipliers());
    let scale = 1.0 + f.amax() + w.amax();
    let stationarity = (&f - g.transpose() * &nu - c.transpose() * &mu).amax();
    let equality = (&g * &f - DVector::from_column_slice(w.as_slice())).amax();
    let s = &c * &f;
    let mut worst = stationarity.max(equality);
    for j in 0..s.len() {
        worst = worst
            .max((-s[j]).max(0.0))
            .max((-mu[j]).max(0.0))
            .max((mu[j] * s[j]).abs());
    }
    worst / scale
}

fn weights(s: &AllocationSettings) -> DVector<f64> {
    let (a, b) = (s.force_slack_weight, s.moment_slack_weight);
    DVector::from_column_slice(&[a, a, a, b, b, b])
}

/// The KKT conditions of the relaxed stage: `F + GᵀD(GF − W) = Cᵀλ`, `λ >= 0`, `CF >= 0`,
/// complementarity.
fn relaxed_kkt(
    alloc: &ForceAllocation,
    w: &Vector6<f64>,
    levers: &[Vector3<f64>],
    contact: &[bool],
) -> f64 {
    let (g, c, feet) = matrices(levers, contact);
    let f = stacked(alloc, &feet);
    let d = DMatrix::from_diagonal(&weights(alloc.settings()));
    let mu = DVector::from_column_slice(alloc.friction_multipliers());
    let wv = DVector::from_column_slice(w.as_slice());
    let gradient = &f + g.transpose() * &d * (&g * &f - &wv);
    let scale = 1.0 + (g.transpose() * &d * &wv).amax();
    let stationarity = (gradient - c.transpose() * &mu).amax();
    let s = &c * &f;
    let mut worst = stationarity;
    for j in 0..s.len() {
        worst = worst
            .max((-s[j]).max(0.0))
            .max((-mu[j]).max(0.0))
            .max((mu[j] * s[j]).abs());
    }
    worst / scale
}

fn settings() -> AllocationSettings {
    AllocationSettings {
        friction: MU,
        ..AllocationSettings::default()
    }
}

/// A wrench made from forces inside the cones: exact, zero slack, KKT, Clarabel agrees.
/// The largest values seen over the cases, for the report.
#[derive(Debug, Default)]
struct Worst {
    equality: f64,
    kkt: f64,
    clarabel_force: f64,
    clarabel_cost: f64,
    dense_above: f64,
    min_slack_ratio: f64,
    max_slack_ratio: f64,
    /// Exact allocations solved in closed form / by the QP.
    closed_form: usize,
    by_qp: usize,
}

/// A wrench made from forces inside the cones: exact, zero slack, KKT, Clarabel agrees.
fn feasible_wrench_exact(seed: u64, worst: &mut Worst) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = levers(&mut rng);
    let contact = contacts(&mut rng, 1);
    let made: Vec<Vector3<f64>> = (0..4).map(|_| inside_force(&mut rng)).collect();
    let w = wrench_of(&made, &r, &contact);
    let mut alloc = ForceAllocation::new(4, settings()).unwrap();
    let status = alloc.solve(&w, &r, &contact).unwrap();
    assert_eq!(status, AllocationStatus::Exact);
    if alloc.qp_iterations() == 0 {
        worst.closed_form += 1;
    } else {
        worst.by_qp += 1;
    }
    assert_eq!(*alloc.slack(), Vector6::zeros());
    let achieved = wrench_of(alloc.forces(), &r, &contact);
    let equality = (achieved - w).amax() / (1.0 + w.amax());
    worst.equality = worst.equality.max(equality);
    assert!(equality <= 1e-12, "seed {seed}: GF − W = {}", achieved - w);
    let kkt = exact_kkt(&alloc, &w, &r, &contact);
    worst.kkt = worst.kkt.max(kkt);
    assert!(kkt <= 1e-11, "seed {seed}: KKT violation {kkt}");
    let norm = |f: &[Vector3<f64>]| {
        (0..4)
            .filter(|&i| contact[i])
            .map(|i| f[i].norm_squared())
            .sum::<f64>()
    };
    assert!(norm(alloc.forces()) <= norm(&made) * (1.0 + 1e-12));
    for (force, in_contact) in alloc.forces().iter().zip(&contact) {
        if !in_contact {
            assert_eq!(*force, Vector3::zeros());
        }
    }
    let mut clarabel = ClarabelAllocation::new(4, settings()).unwrap();
    assert_eq!(
        clarabel.solve(&w, &r, &contact).unwrap(),
        AllocationStatus::Exact
    );
    for i in 0..4 {
        let d = (clarabel.forces()[i] - alloc.forces()[i]).amax();
        worst.clarabel_force = worst.clarabel_force.max(d / (1.0 + w.amax()));
        assert!(
            d <= 1e-6 * (1.0 + w.amax()),
            "foot {i}: dense {} clarabel {}",
            alloc.forces()[i],
            clarabel.forces()[i]
        );
    }
}

/// Wrenches no contact forces can produce: relaxed, bounded non-zero slack, KKT, Clarabel
/// certifies infeasibility and agrees on the relaxed forces.
/// Wrenches no contact forces can produce: relaxed, bounded non-zero slack, KKT, Clarabel
/// certifies infeasibility and agrees on the relaxed optimum.
fn infeasible_wrench_relaxed(seed: u64, kind: usize, worst: &mut Worst) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut r = levers(&mut rng);
    let mut contact = contacts(&mut rng, 1);
    let made: Vec<Vector3<f64>> = (0..4).map(|_| inside_force(&mut rng)).collect();
    let mut w = wrench_of(&made, &r, &contact);
    match kind {
        // A pull: Σ F_z < 0.
        0 => w[2] = -rng.random_range(1.0..20.0),
        // A horizontal force beyond μ' Σ F_z (sum of the pyramid rows).
        1 => w[0] = (1.5 + rng.random_range(0.0..1.0)) * MU / 2f64.sqrt() * w[2],
        // One foot right under the CoM with a yaw moment: r × F has no z component for
        // r ∥ e_z.
        _ => {
            contact = [true, false, false, false];
            r[0] = Vector3::new(0.0, 0.0, -0.21);
            w = Vector6::new(0.0, 0.0, 20.0, 0.0, 0.0, rng.random_range(0.2..2.0));
        }
    }
    let mut alloc = ForceAllocation::new(4, settings()).unwrap();
    let status = alloc.solve(&w, &r, &contact).unwrap();
    assert_eq!(status, AllocationStatus::Relaxed);
    let eta = *alloc.slack();
    let achieved = wrench_of(alloc.forces(), &r, &contact);
    assert!((w - achieved - eta).amax() <= 1e-12 * (1.0 + w.amax()));
    let d = weights(alloc.settings());
    let weighted = |v: &Vector6<f64>| (0..6).map(|k| d[k] * v[k] * v[k]).sum::<f64>();
    let ratio = (weighted(&eta) / weighted(&w)).sqrt();
    worst.min_slack_ratio = worst.min_slack_ratio.min(ratio);
    worst.max_slack_ratio = worst.max_slack_ratio.max(ratio);
    assert!(ratio > 1e-3, "seed {seed}: slack {eta} for wrench {w}");
    // F = 0 is feasible: the optimal cost, hence the weighted slack, is at most WᵀDW.
    assert!(weighted(&eta) <= weighted(&w) * (1.0 + 1e-12));
    let kkt = relaxed_kkt(&alloc, &w, &r, &contact);
    worst.kkt = worst.kkt.max(kkt);
    assert!(kkt <= 1e-11, "seed {seed}: KKT violation {kkt}");
    // Clarabel: infeasibility certificate for the exact stage, then the same relaxed
    // optimum. The relaxed objective is dominated by the slack term (weights 1e5–1e6), so
    // an interior-point method resolves the forces along the directions that change only
    // ‖F‖² coarsely: compare objectives tightly, forces loosely.
    let mut clarabel = ClarabelAllocation::new(4, settings()).unwrap();
    assert_eq!(
        clarabel.solve(&w, &r, &contact).unwrap(),
        AllocationStatus::Relaxed
    );
    let cost = |f: &[Vector3<f64>]| {
        let eta = w - wrench_of(f, &r, &contact);
        f.iter().map(|x| x.norm_squared()).sum::<f64>() + weighted(&eta)
    };
    let (jd, jc) = (cost(alloc.forces()), cost(clarabel.forces()));
    // Clarabel's iterate may sit outside the cones by its feasibility tolerance, which,
    // times multipliers of the slack weights' size, can lower its cost by ~1e-9 relative; the
    // dense optimum is verified by its KKT residual above.
    let rel = (jd - jc).abs() / jd.max(1.0);
    worst.clarabel_cost = worst.clarabel_cost.max(rel);
    worst.dense_above = worst.dense_above.max((jd - jc) / jd.max(1.0));
    assert!(
        jd <= jc * (1.0 + 1e-8),
        "seed {seed}: dense cost {jd} above Clarabel's {jc}"
    );
    assert!(rel <= 1e-6, "seed {seed}: costs {jd} vs {jc}");
    // Forces along directions that leave G F unchanged cost only ‖F‖², 1e5–1e6 times less than
    // the slack: Clarabel stops with them off by up to a newton there (the dense solution's
    // KKT residual bounds its own error to ~1e-5 N). Compare what the forces produce.
    let wd = wrench_of(alloc.forces(), &r, &contact);
    let wc = wrench_of(clarabel.forces(), &r, &contact);
    let diff = (wd - wc).amax() / (1.0 + w.amax());
    worst.clarabel_force = worst.clarabel_force.max(diff);
    assert!(diff <= 1e-5, "seed {seed}: G F dense {wd} clarabel {wc}");
}

#[test]
fn feasible_wrenches_are_allocated_exactly() {
    let mut worst = Worst::default();
    for seed in 0..400 {
        feasible_wrench_exact(seed, &mut worst);
    }
    println!(
        "400 feasible wrenches ({} in closed form, {} by the QP): max |GF − W|/(1+|W|) {:.1e}, max KKT residual {:.1e}, max |F − F_clarabel|/(1+|W|) {:.1e}",
        worst.closed_form, worst.by_qp, worst.equality, worst.kkt, worst.clarabel_force
    );
    assert!(
        worst.closed_form > 20 && worst.by_qp > 20,
        "both paths exercised"
    );
}

#[test]
fn infeasible_wrenches_get_a_bounded_slack() {
    let mut worst = Worst {
        min_slack_ratio: f64::INFINITY,
        ..Worst::default()
    };
    for seed in 0..400 {
        infeasible_wrench_relaxed(1000 + seed, (seed % 3) as usize, &mut worst);
    }
    println!(
        "400 infeasible wrenches: weighted slack / weighted wrench in [{:.3}, {:.3}], max KKT residual {:.1e}, max relative cost gap to Clarabel {:.1e} (dense above Clarabel by at most {:.1e}), max |G F − G F_clarabel|/(1+|W|) {:.1e}",
        worst.min_slack_ratio,
        worst.max_slack_ratio,
        worst.kkt,
        worst.clarabel_cost,
        worst.dense_above,
        worst.clarabel_force
    );
}

#[test]
fn no_contact_gives_zero_forces_and_the_whole_wrench_as_slack() {
    let mut alloc = ForceAllocation::new(4, settings()).unwrap();
    let w = Vector6::new(1.0, 2.0, 24.5, 0.1, 0.2, 0.3);
    let r = [Vector3::new(0.2, 0.17, -0.2); 4];
    assert_eq!(
        alloc.solve(&w, &r, &[false; 4]).unwrap(),
        AllocationStatus::NoContact
    );
    assert!(alloc.forces().iter().all(|f| *f == Vector3::zeros()));
    assert_eq!(*alloc.slack(), w);
}

#[test]
fn standing_weight_is_shared_equally() {
    // Symmetric stance, pure weight: four equal vertical forces, m g in total.
    let mut alloc = ForceAllocation::new(4, settings()).unwrap();
    let r = [
        Vector3::new(0.1946, 0.1689, -0.1934),
        Vector3::new(0.1946, -0.1689, -0.1934),
        Vector3::new(-0.1946, 0.1689, -0.1934),
        Vector3::new(-0.1946, -0.1689, -0.1934),
    ];
    let mg = solo12_model::Solo12::new().unwrap().model.total_mass() * 9.81;
    let w = Vector6::new(0.0, 0.0, mg, 0.0, 0.0, 0.0);
    assert_eq!(
        alloc.solve(&w, &r, &[true; 4]).unwrap(),
        AllocationStatus::Exact
    );
    for f in alloc.forces() {
        assert!((f - Vector3::new(0.0, 0.0, mg / 4.0)).norm() < 1e-12, "{f}");
    }
}

#[test]
fn non_finite_wrench_fails_safely() {
    let mut alloc = ForceAllocation::new(4, settings()).unwrap();
    let r = [Vector3::new(0.2, 0.17, -0.2); 4];
    let w = Vector6::new(f64::NAN, 0.0, 20.0, 0.0, 0.0, 0.0);
    let status = alloc.solve(&w, &r, &[true; 4]).unwrap();
    assert!(matches!(status, AllocationStatus::Failed(_)), "{status:?}");
    for f in alloc.forces() {
        assert!(f.iter().all(|x| x.is_finite()));
        assert!((f.z - 5.0).abs() < 1e-12 && f.x == 0.0 && f.y == 0.0);
    }
    assert!(alloc.solve(&w, &r[..3], &[true; 4]).is_err());
    assert!(alloc.solve(&w, &r, &[true; 3]).is_err());
}
