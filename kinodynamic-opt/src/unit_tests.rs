//! Unit tests of the internals: the linearized dynamics rows against the exact cross products,
//! the exact residual against the centroidal-dynamics checker, the objective against the conic
//! cost, the absence of allocation in the refill of a subproblem and in the objective, and the
//! normalization of the weights.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::gait::{GroundPose, Jump, JumpSettings};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use test_support::{CountingAllocator, count_allocations};

use crate::assemble::{CostInputs, emit_a, emit_p, fill_b, fill_q, lever_arm, v3};
use crate::conic::Conic;
use crate::iterate::{dynamics_residual, initial_guess, objective, to_trajectory};
use crate::layout::Layout;
use crate::problem::{G, Problem};
use crate::sparse::{Pattern, refill};
use crate::{MotionDescription, solo12};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations made on this thread while `f` runs.
fn allocations(f: impl FnOnce()) -> usize {
    count_allocations(f).1
}

/// Two jumps: stance, flight and landing phases, reach limits, a free CoP and yaw torques.
fn problem() -> Problem {
    let gait = Jump::new(
        JumpSettings::default(),
        centroidal_dynamics::gait::solo12::footholds(),
    )
    .unwrap()
    .plan(&GroundPose::new(0.3, -0.2, 0.4), &[0.2, 2.0])
    .unwrap();
    let mut d = MotionDescription::from_gait(
        &gait,
        solo12_model::Solo12::new().unwrap().model.total_mass(),
        solo12::reach_limits(0.4).unwrap(),
        Vector3::zeros(),
    );
    d.cop_box =
        Some(centroidal_dynamics::CopBox::centered(nalgebra::Vector2::new(0.01, 0.02)).unwrap());
    d.yaw_torque_limit = 0.1;
    Problem::new(&d).unwrap()
}

fn random_point(l: &Layout, rng: &mut ChaCha8Rng, base: &[f64], scale: f64) -> Vec<f64> {
    (0..l.n)
        .map(|j| base[j] + scale * rng.random_range(-1.0..1.0))
        .collect()
}

/// `A y − b` of the dynamics rows, from the assembled sparse matrix.
fn dynamics_rows(p: &Problem, l: &Layout, lin: &[f64], y: &[f64]) -> Vec<f64> {
    let mut pattern = Pattern::default();
    emit_a(p, l, lin, &mut pattern);
    let a = pattern.finish(l.m, l.n);
    let mut values = vec![0.0; a.slots.len()];
    refill(&mut values, &a.slots, |f| emit_a(p, l, lin, f));
    let mut b = vec![0.0; l.m];
    fill_b(p, l, lin, &mut b);
    let mut r: Vec<f64> = b.iter().map(|v| -v).collect();
    for (c, yc) in y.iter().enumerate() {
        for k in a.matrix.colptr[c]..a.matrix.colptr[c + 1] {
            r[a.matrix.rowval[k]] += values[k] * yc;
        }
    }
    r.truncate(6 * p.steps);
    r
}

#[test]
fn linearized_rows_differ_from_the_exact_dynamics_by_the_second_order_term() {
    let p = problem();
    let l = Layout::new(&p, &vec![true; p.contacts.len()]);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let guess = initial_guess(&p, &l);
    let lin = random_point(&l, &mut rng, &guess, 0.05);
    let y = random_point(&l, &mut rng, &lin, 0.02);
    let rows = dynamics_rows(&p, &l, &lin, &y);
    let dt = p.grid.dt();
    let mut worst = 0.0_f64;
    for i in 1..=p.steps {
        // Exact residual of the angular rows, minus the dropped term Δ g Σ (r − r̄) × (F − F̄).
        let s = l.state[i];
        let sp = l.state[i - 1];
        let k = v3(&y, s + 3);
        let kp = if sp == crate::layout::NONE {
            p.initial.angular_momentum / p.mass
        } else {
            v3(&y, sp + 3)
        };
        let mut exact = Vector3::zeros();
        let mut dropped = Vector3::zeros();
        for c in p.offsets[i]..p.offsets[i + 1] {
            let f = v3(&y, l.vars[c].force);
            let fbar = v3(&lin, l.vars[c].force);
            let r = lever_arm(&p, &l, &y, i, c);
            let rbar = lever_arm(&p, &l, &lin, i, c);
            let torque = l.vars[c]
                .torque
                .map_or(Vector3::zeros(), |t| p.contacts[c].normal() * y[t]);
            exact += r.cross(&f) + torque;
            dropped += (r - rbar).cross(&(f - fbar));
        }
        let expected = (k - kp) - dt * G * exact + dt * G * dropped;
        for a in 0..3 {
            worst = worst.max((rows[6 * (i - 1) + 3 + a] - expected[a]).abs());
        }
    }
    assert!(worst < 1e-12, "{worst}");
    // The linear rows are the exact linear-momentum update: their largest entry is the scaled
    // linear-momentum residual that `dynamics_residual` reports.
    let (y_traj, _) = (to_trajectory(&p, &l, &y).unwrap(), ());
    let checker = p.model.residual(&y_traj, &p.plan, &p.reach).unwrap();
    let ours = dynamics_residual(&p, &l, &y);
    assert!(
        (ours - checker.max_dynamics()).abs() <= 1e-12 * (1.0 + ours),
        "{ours} {checker:?}"
    );
    let linear = rows
        .chunks(6)
        .flat_map(|c| c[..3].iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        * p.mass;
    assert!((linear - checker.linear_momentum.value).abs() <= 1e-12 * (1.0 + linear));
}

#[test]
fn refilling_a_subproblem_and_its_residual_allocate_nothing() {
    let p = problem();
    let set = vec![true; p.contacts.len()];
    let l = Layout::new(&p, &set);
    let lin = initial_guess(&p, &l);
    let mut conic = Conic::new(&p, &set, &lin).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let other = random_point(&l, &mut rng, &lin, 0.01);
    let tracking = to_trajectory(&p, &l, &other).unwrap();
    let achieved = tracking.states().to_vec();
    let mut residual = 0.0;
    let n = allocations(|| {
        for point in [&lin, &other] {
            conic.update(&p, point, Some(&achieved), 1e3).unwrap();
            conic.update(&p, point, None, 1e9).unwrap();
            residual += dynamics_residual(&p, &conic.layout, point);
        }
    });
    assert!(residual.is_finite());
    assert_eq!(n, 0, "allocations while refilling");
}

#[test]
fn the_objective_is_the_conic_cost_without_the_proximal_term_and_allocates_nothing() {
    let p = problem();
    let l = Layout::new(&p, &vec![true; p.contacts.len()]);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let guess = initial_guess(&p, &l);
    let y = random_point(&l, &mut rng, &guess, 0.05);
    let other = random_point(&l, &mut rng, &guess, 0.02);
    let achieved = to_trajectory(&p, &l, &other).unwrap().states().to_vec();
    for tracking in [None, Some(&achieved[..])] {
        // ½ yᵀPy + qᵀy of the subproblem with ρ = 0, from the assembled upper triangle.
        let inputs = CostInputs {
            rho: 0.0,
            center: &guess,
            tracking,
        };
        let mut pattern = Pattern::default();
        emit_p(&p, &l, &inputs, &mut pattern);
        let pm = pattern.finish(l.n, l.n);
        let mut values = vec![0.0; pm.slots.len()];
        refill(&mut values, &pm.slots, |f| emit_p(&p, &l, &inputs, f));
        let mut q = vec![0.0; l.n];
        fill_q(&p, &l, &inputs, &mut q);
        let quadratic = |y: &[f64]| {
            let mut v: f64 = q.iter().zip(y).map(|(a, b)| a * b).sum();
            for c in 0..l.n {
                let entries = pm.matrix.colptr[c]..pm.matrix.colptr[c + 1];
                for (&r, &value) in pm.matrix.rowval[entries.clone()]
                    .iter()
                    .zip(&values[entries])
                {
                    let half = if r == c { 0.5 } else { 1.0 };
                    v += half * value * y[r] * y[c];
                }
            }
            v
        };
        // The objective differs from it by its constant, the objective at y = 0.
        let zero = vec![0.0; l.n];
        let expected = quadratic(&y) + objective(&p, &l, &zero, tracking);
        let j = objective(&p, &l, &y, tracking);
        assert!((j - expected).abs() <= 1e-9 * j.abs(), "{j} {expected}");
        let n = allocations(|| {
            std::hint::black_box(objective(&p, &l, &y, tracking));
        });
        assert_eq!(n, 0, "allocations in the objective");
    }
}

/// The entries a subproblem emits, counted as [`crate::limits`] counts them.
fn entries(p: &Problem) -> usize {
    let all = vec![true; p.contacts.len()];
    let l = Layout::new(p, &all);
    let lin = initial_guess(p, &l);
    let tracking = vec![p.initial; p.steps + 1];
    let inputs = CostInputs {
        rho: 1.0,
        center: &lin,
        tracking: Some(&tracking),
    };
    let mut count = crate::limits::Count::default();
    emit_a(p, &l, &lin, &mut count);
    emit_p(p, &l, &inputs, &mut count);
    count.0
}

/// A four-foot static walk of [`MAX_STEPS`](crate::MAX_STEPS) steps, every reach cone and the
/// consensus terms included, fits within the entry limit (the entries grow linearly with the
/// steps: measured on a 10-cycle walk, extrapolated).
#[test]
fn a_walk_of_the_step_limit_fits_the_entry_limit() {
    let gait = centroidal_dynamics::gait::StaticWalk::new(
        Default::default(),
        centroidal_dynamics::gait::solo12::footholds(),
    )
    .unwrap()
    .plan(&GroundPose::origin(), &[0.0; 10])
    .unwrap();
    let d = MotionDescription::from_gait(
        &gait,
        2.5,
        solo12::reach_limits(0.0).unwrap(),
        Vector3::zeros(),
    );
    let p = Problem::new(&d).unwrap();
    let per_sample = entries(&p) as f64 / (p.steps + 1) as f64;
    let at_limit = per_sample * (crate::MAX_STEPS + 1) as f64;
    println!("{per_sample:.1} entries per sample, {at_limit:.3e} at the step limit");
    assert!(at_limit <= crate::MAX_MATRIX_ENTRIES as f64);
    // And the count is what the pattern records.
    let all = vec![true; p.contacts.len()];
    let l = Layout::new(&p, &all);
    let lin = initial_guess(&p, &l);
    let mut pattern = crate::limits::Count::default();
    emit_a(&p, &l, &lin, &mut pattern);
    let mut recorded = Pattern::default();
    emit_a(&p, &l, &lin, &mut recorded);
    assert_eq!(recorded.finish(l.m, l.n).slots.len(), pattern.0);
}

#[test]
fn solo12_mass_is_its_models() {
    let model = solo12_model::Solo12::new().unwrap().model.total_mass();
    assert_eq!(crate::solo12::MASS, model);
}

#[test]
fn default_weights_give_solo12_its_tuned_si_weights() {
    let si = crate::CostWeights::default().to_si(crate::solo12::MASS, crate::solo12::LENGTH_SCALE);
    assert_eq!(si.com_final, Vector3::new(1000.0, 1000.0, 10000.0));
    assert_eq!(si.linear_momentum_final, Vector3::new(10.0, 10.0, 100.0));
    assert_eq!(si.angular_momentum_final, Vector3::repeat(100.0));
    assert_eq!(si.linear_momentum, Vector3::repeat(0.1));
    assert_eq!(si.angular_momentum, Vector3::repeat(100.0));
    assert_eq!(si.linear_momentum_rate, Vector3::repeat(1e-3));
    assert_eq!(si.angular_momentum_rate, Vector3::repeat(1.0));
    assert_eq!((si.force, si.cop, si.yaw_torque), (1e-4, 1.0, 1.0));
    assert_eq!(si.force_rate, Vector3::zeros());
    assert_eq!(si.com_tracking, Vector3::repeat(1e3));
    assert_eq!(si.linear_momentum_tracking, Vector3::repeat(10.0));
    assert_eq!(si.angular_momentum_tracking, Vector3::repeat(1e4));
    let s = crate::SolverSettings::default();
    assert_eq!(s.consensus_linear_momentum_tolerance, 5e-2);
    assert_eq!(s.consensus_angular_momentum_tolerance, 1e-2);
}

#[test]
fn weights_scale_with_mass_and_length() {
    // A robot k times heavier and l times longer: momentum weights (per kg·m/s) shrink by
    // k², angular ones by (k l)², force ones by k², torque ones by (k l)²; CoM ones stay.
    let (m, length, k, l) = (2.0, 0.3, 8.0, 1.5);
    let w = crate::CostWeights::default();
    let (a, b) = (w.to_si(m, length), w.to_si(k * m, l * length));
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs();
    assert_eq!(a.com_final, b.com_final);
    assert!(close(a.linear_momentum.x, b.linear_momentum.x * k * k));
    assert!(close(
        a.angular_momentum.x,
        b.angular_momentum.x * (k * l).powi(2)
    ));
    assert!(close(a.force, b.force * k * k));
    assert!(close(a.yaw_torque, b.yaw_torque * (k * l).powi(2)));
    assert!(close(
        a.angular_momentum_rate.y,
        b.angular_momentum_rate.y * (k * l).powi(2)
    ));
}

#[test]
fn length_scale_is_the_leg_length_or_the_standing_height() {
    let gait = centroidal_dynamics::gait::StaticWalk::new(
        Default::default(),
        centroidal_dynamics::gait::solo12::footholds(),
    )
    .unwrap()
    .plan(&GroundPose::origin(), &[0.0])
    .unwrap();
    let mut d = MotionDescription::from_gait(
        &gait,
        2.5,
        solo12::reach_limits(0.3).unwrap(),
        Vector3::zeros(),
    );
    assert_eq!(d.length_scale(), solo12::MAX_LEG_LENGTH);
    d.reach.clear();
    // The walk's footholds are ground points (z = 0).
    assert!((d.length_scale() - gait.com_start().z).abs() < 1e-12);
    d.initial_state.com.z = -1.0;
    assert_eq!(d.length_scale(), crate::MIN_LENGTH_SCALE);
}
