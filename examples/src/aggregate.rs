//! From the plans and runs of the test motions to the numbers of the report: per task, per
//! family (one row per planner and reference, with ratios to the default optimizer) and the
//! Table I analogue.

use centroidal_dynamics::CentroidalTrajectory;

use crate::summary::{
    DegradedTicks, Family, FamilyOptimality, FamilyRow, FamilySummary, OptimalityTiming, Planner,
    PredictionError, Ratios, Reference, TaskSummary, TimingRow,
};

/// RMS over the common samples `1..` (sample 0 is shared) of the differences between two
/// centroidal plans (world axes).
pub fn prediction_error(
    optimizer: &CentroidalTrajectory,
    network: &CentroidalTrajectory,
) -> PredictionError {
    let n = optimizer.len().min(network.len());
    let mut sums = [0.0; 5];
    for i in 1..n {
        let (a, b) = (&optimizer.states()[i], &network.states()[i]);
        let (wa, wb) = (&optimizer.wrenches()[i], &network.wrenches()[i]);
        sums[0] += (a.com - b.com).norm_squared();
        sums[1] += (a.linear_momentum - b.linear_momentum).norm_squared();
        sums[2] += (a.angular_momentum - b.angular_momentum).norm_squared();
        sums[3] += (wa.force - wb.force).norm_squared();
        sums[4] += (wa.moment - wb.moment).norm_squared();
    }
    let rms = |s: f64| (s / (n.saturating_sub(1).max(1)) as f64).sqrt();
    PredictionError {
        com_mm: rms(sums[0]) * 1e3,
        linear_momentum: rms(sums[1]),
        angular_momentum: rms(sums[2]),
        force: rms(sums[3]),
        moment: rms(sums[4]),
    }
}

/// The family's aggregates over its tasks. A task whose optimization did not converge is
/// counted in `failed_optimizations` and has no run, so it enters no row and no ratio.
pub fn family_summary(family: Family, tasks: &[TaskSummary]) -> FamilySummary {
    let of: Vec<&TaskSummary> = tasks.iter().filter(|t| t.family == family).collect();
    let tracked: Vec<&TaskSummary> = of
        .iter()
        .copied()
        .filter(|t| t.optimizer.converged)
        .collect();
    let mut rows = Vec::new();
    for reference in Reference::ALL {
        let baseline = row(&tracked, Planner::Optimizer, reference);
        for planner in Planner::ALL {
            if let (Some(base), Some(mut r)) = (&baseline, row(&tracked, planner, reference)) {
                r.ratios = ratios(&r, base);
                rows.push(r);
            }
        }
    }
    FamilySummary {
        family,
        tasks: of.len(),
        failed_optimizations: of.len() - tracked.len(),
        rows,
        prediction: mean_prediction(tracked.iter().filter_map(|t| t.prediction.as_ref())),
        prediction_paper: mean_prediction(
            tracked.iter().filter_map(|t| t.prediction_paper.as_ref()),
        ),
        optimality: optimality(&tracked),
    }
}

/// The row of `planner` against `reference` over `tasks` (ratios left at 1), or `None` if no
/// task has that run.
fn row(tasks: &[&TaskSummary], planner: Planner, reference: Reference) -> Option<FamilyRow> {
    let runs: Vec<_> = tasks
        .iter()
        .filter_map(|t| t.run(planner, reference))
        .collect();
    if runs.is_empty() {
        return None;
    }
    let n = runs.len() as f64;
    let mean =
        |f: fn(&crate::summary::TrackingSummary) -> f64| runs.iter().map(|r| f(r)).sum::<f64>() / n;
    let mut degraded = DegradedTicks::default();
    for r in &runs {
        degraded += r.degraded;
    }
    Some(FamilyRow {
        planner,
        reference,
        motions: runs.len(),
        falls: runs.iter().filter(|r| r.fell()).count(),
        com_mean_mm: mean(|r| r.com_mean_mm),
        com_max_mm: mean(|r| r.com_max_mm),
        orientation_mean_deg: mean(|r| r.orientation_mean_deg),
        orientation_max_deg: mean(|r| r.orientation_max_deg),
        degraded,
        ratios: Ratios {
            com_mean: 1.0,
            com_max: 1.0,
            orientation_mean: 1.0,
            orientation_max: 1.0,
        },
    })
}

/// `row`'s errors over `base`'s.
fn ratios(row: &FamilyRow, base: &FamilyRow) -> Ratios {
    Ratios {
        com_mean: row.com_mean_mm / base.com_mean_mm,
        com_max: row.com_max_mm / base.com_max_mm,
        orientation_mean: row.orientation_mean_deg / base.orientation_mean_deg,
        orientation_max: row.orientation_max_deg / base.orientation_max_deg,
    }
}

/// The component-wise mean of prediction errors (NaN for none).
fn mean_prediction<'a>(errors: impl Iterator<Item = &'a PredictionError>) -> PredictionError {
    let errors: Vec<&PredictionError> = errors.collect();
    let n = errors.len() as f64;
    let mean = |f: fn(&PredictionError) -> f64| errors.iter().map(|e| f(e)).sum::<f64>() / n;
    PredictionError {
        com_mm: mean(|e| e.com_mm),
        linear_momentum: mean(|e| e.linear_momentum),
        angular_momentum: mean(|e| e.angular_momentum),
        force: mean(|e| e.force),
        moment: mean(|e| e.moment),
    }
}

/// The optimality study over `tasks` (those that have one).
fn optimality(tasks: &[&TaskSummary]) -> Option<FamilyOptimality> {
    let studied: Vec<_> = tasks
        .iter()
        .filter_map(|t| t.optimality.as_ref().map(|o| (t, o)))
        .collect();
    if studied.is_empty() {
        return None;
    }
    let n = studied.len() as f64;
    let mean = |f: &dyn Fn(&TaskSummary, &crate::summary::OptimalitySummary) -> f64| {
        studied.iter().map(|(t, o)| f(t, o)).sum::<f64>() / n
    };
    Some(FamilyOptimality {
        tasks: studied.len(),
        default_objective: mean(&|t, _| t.optimizer.objective),
        local_objective: mean(&|_, o| o.local_optimum.objective),
        relative_gap_mean: mean(&|_, o| o.relative_gap),
        relative_gap_max: studied
            .iter()
            .map(|(_, o)| o.relative_gap)
            .fold(f64::NEG_INFINITY, f64::max),
        reached_step_cap: studied
            .iter()
            .filter(|(_, o)| o.local_optimum.local_optimum_stop.as_deref() == Some("MaxIterations"))
            .count(),
        default_subproblems: mean(&|t, _| t.optimizer.subproblems as f64),
        local_subproblems: mean(&|_, o| o.local_optimum.subproblems as f64),
        timing: OptimalityTiming {
            default_s: mean(&|_, o| o.timing.default_s),
            local_optimum_s: mean(&|_, o| o.timing.local_optimum_s),
        },
    })
}

/// Which tasks a row of Table I averages over.
type TaskFilter = fn(&TaskSummary) -> bool;

/// Table I rows: the test walks, the marathon, the test jumps, then the gaits run's families
/// (the tasks whose optimization converged; a family without tasks has no row).
pub fn timing_table(tasks: &[TaskSummary]) -> Vec<TimingRow> {
    let groups: [(&str, TaskFilter); 7] = [
        ("walk", |t| t.family == Family::Walk && t.name != "marathon"),
        ("marathon", |t| t.name == "marathon"),
        ("jump", |t| t.family == Family::Jump),
        ("trot", |t| t.family == Family::Trot),
        ("pace", |t| t.family == Family::Pace),
        ("bound", |t| t.family == Family::Bound),
        ("transition", |t| t.family == Family::Transition),
    ];
    groups
        .iter()
        .filter_map(|(name, select)| {
            let of: Vec<&TaskSummary> = tasks
                .iter()
                .filter(|t| select(t) && t.optimizer.converged)
                .collect();
            timing_row(name, &of)
        })
        .collect()
}

/// One row of Table I over `of` (`None` if empty).
fn timing_row(name: &str, of: &[&TaskSummary]) -> Option<TimingRow> {
    let first = of.first()?;
    let n = of.len() as f64;
    let mean = |f: fn(&TaskSummary) -> f64| of.iter().map(|t| f(t)).sum::<f64>() / n;
    let (optimizer_s, network_s) = (mean(|t| t.timing.optimizer_s), mean(|t| t.timing.network_s));
    let optimizer_median_s = mean(|t| t.timing.optimizer_median_s());
    let network_median_s = mean(|t| t.timing.network_median_s());
    let speedups = of.iter().flat_map(|t| t.timing.run_speedups());
    let speedup_range = speedups.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
        (lo.min(s), hi.max(s))
    });
    let unit = first.family.unit();
    Some(TimingRow {
        task: format!("{name}, {} {unit}", first.cycles),
        duration_s: first.duration_s,
        optimizer_s,
        network_s,
        speedup: optimizer_s / network_s,
        optimizer_median_s,
        network_median_s,
        median_speedup: optimizer_median_s / network_median_s,
        speedup_range,
    })
}
