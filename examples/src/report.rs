//! The human-readable report (`report.md`): the tables of a [`Summary`] and its plots.

use std::fmt::Write as _;

use crate::summary::{Family, HEADLINE_REFERENCE, Planner, Summary, TaskSummary, TrackingSummary};

/// Paper's Table I (s): task, motion duration, optimizer, network, speedup.
const PAPER_TABLE: [(&str, f64, f64, f64, f64); 3] = [
    ("walk, 10 cycles", 14.1, 35.4, 1.6, 22.1),
    ("marathon, 50 cycles", 70.1, 236.6, 8.3, 28.5),
    ("jump, 10 jumps", 11.0, 99.1, 2.4, 41.3),
];

/// Renders `summary` as Markdown; `plots` are (caption, file name relative to the report).
pub fn render(summary: &Summary, plots: &[(String, String)]) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Learned centroidal motion planner on {}: results\n",
        summary.robot
    );
    let _ = writeln!(
        md,
        "Seed {}, {} settings, tracking in the `{}` simulator. Every number is also in \
         `summary.json`.\n",
        summary.seed,
        if summary.quick { "quick" } else { "full" },
        summary.backend
    );
    let _ = writeln!(
        md,
        "Every test motion in 3D — both plans and the simulated robot tracking each: open \
         `viewer.html` (beside this report) in a browser.\n"
    );
    timing_table(&mut md, summary);
    family_table(&mut md, summary);
    optimality_table(&mut md, summary);
    task_table(&mut md, summary);
    training_table(&mut md, summary);
    if let Some(online) = &summary.online {
        crate::online::report::render(&mut md, online);
    }
    if !plots.is_empty() {
        let _ = writeln!(md, "## Plots\n");
        for (caption, file) in plots {
            let _ = writeln!(md, "### {caption}\n\n![{caption}]({file})\n");
        }
    }
    md
}

fn timing_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "## Planning time (Table I)\n");
    let _ = writeln!(
        md,
        "Mean wall time per motion, both planners measured in this run on this machine \
         (one thread each). Each motion was planned {} times by each planner, alternating; the \
         table shows the mean over the motions of each planner's fastest run and of its median \
         run, and the smallest and largest speedup of a single run (the optimizer's time over \
         the network's right after it). The optimizer's time includes building its problem \
         and the centroidal motion its whole-body plan realizes; the network's includes its \
         motion's feature encoder and foot plan, the rollout and the same realized motion (the \
         network is arranged for planning once per family, as loading it is). The paper's \
         numbers are in the last columns.\n",
        summary.timing.runs
    );
    let _ = writeln!(
        md,
        "| task | duration (s) | optimizer fastest / median (s) | network fastest / median (s) | speedup fastest / median | speedup range | paper optimizer (s) | paper network (s) | paper speedup |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for row in &summary.timing.table {
        let paper = PAPER_TABLE.iter().find(|p| p.0 == row.task);
        let (po, pn, ps) = paper.map_or(("–".into(), "–".into(), "–".into()), |p| {
            (
                format!("{:.1}", p.2),
                format!("{:.1}", p.3),
                format!("{:.1}×", p.4),
            )
        });
        let _ = writeln!(
            md,
            "| {} | {:.1} | {:.3} / {:.3} | {:.4} / {:.4} | {:.0}× / {:.0}× | {:.0}–{:.0}× | {po} | {pn} | {ps} |",
            row.task,
            row.duration_s,
            row.optimizer_s,
            row.optimizer_median_s,
            row.network_s,
            row.network_median_s,
            row.speedup,
            row.median_speedup,
            row.speedup_range.0,
            row.speedup_range.1
        );
    }
    let _ = writeln!(
        md,
        "\nDatasets {:.1} s, training {:.1} s, whole run {:.1} s.\n",
        summary.timing.datasets_s, summary.timing.training_s, summary.timing.total_s
    );
}

fn family_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "## Tracking in simulation (Fig. 3)\n");
    let _ = writeln!(
        md,
        "The whole-body controller tracks each plan at 1 kHz: its whole-body plan and a \
         centroidal reference, either the centroidal motion the whole-body plan realizes \
         (the headline, for both planners alike) or the planner's own centroidal output with \
         its wrench (the paper's choice). Means over the test motions of each motion's mean \
         and max error; ratios are to the default optimizer with the same reference. A fall \
         (base below 0.10 m, tilt above 1 rad, a body other than a foot on the ground, or a \
         diverging simulation) ends that motion's run. Planners: *network* is ours \
         (`diff_ik::IkSettings::learned_planner`: CoM gain {} /s, the centroidal dynamics in \
         flight); *network, paper variant* evaluates the network on every step, flight \
         included, with the optimizer's IK settings; *optimizer, local optimum* iterates the \
         optimizer's sequential convex approximation until its objective stops decreasing.\n",
        diff_ik::IkSettings::LEARNED_PLANNER_K_COM
    );
    let _ = writeln!(
        md,
        "| family | planner | reference | motions | falls | CoM mean / max (mm) | orientation mean / max (°) | degraded ticks | ratio CoM mean / max | ratio orientation mean / max |"
    );
    let _ = writeln!(md, "|---|---|---|---:|---:|---:|---:|---:|---:|---:|");
    for f in &summary.families {
        for r in &f.rows {
            let q = &r.ratios;
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {:.2} / {:.2} | {:.2} / {:.2} | {} | {:.2} / {:.2} | {:.2} / {:.2} |",
                f.family.name(),
                r.planner.label(),
                r.reference.label(),
                r.motions,
                r.falls,
                r.com_mean_mm,
                r.com_max_mm,
                r.orientation_mean_deg,
                r.orientation_max_deg,
                r.degraded.total,
                q.com_mean,
                q.com_max,
                q.orientation_mean,
                q.orientation_max
            );
        }
    }
    let _ = writeln!(md);
    degraded_table(md, summary);
    failures(md, summary);
    prediction_table(md, summary);
}

/// The degraded ticks of each row by kind: how hard each plan is to track.
fn degraded_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(
        md,
        "### Degraded ticks by kind
"
    );
    let _ = writeln!(
        md,
        "Summed over the family's motions. Each control tick counts once, under the first kind \
         that applies in the order of the columns; a simulator step whose contact solver \
         reached its iteration cap counts once more.\n"
    );
    let _ = writeln!(
        md,
        "| family | planner | reference | allocation failed | controller not ok | allocation relaxed | torque clamped | contact-solver cap | total |"
    );
    let _ = writeln!(md, "|---|---|---|---:|---:|---:|---:|---:|---:|");
    for f in &summary.families {
        for r in &f.rows {
            let d = &r.degraded;
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                f.family.name(),
                r.planner.label(),
                r.reference.label(),
                d.allocation_failed,
                d.controller_not_ok,
                d.allocation_relaxed,
                d.torque_clamped,
                d.contact_iteration_limit,
                d.total
            );
        }
    }
    let _ = writeln!(md);
}

/// Every failed optimization and every fall, with its time and cause.
fn failures(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "### Failed optimizations and falls\n");
    let mut any = false;
    for t in summary.tasks.iter().filter(|t| !t.optimizer.converged) {
        any = true;
        let _ = writeln!(
            md,
            "- {}: the optimizer did not converge ({}; dynamics residual {:.2e}, consensus \
             residual {:.2}): not tracked, left out of every ratio.",
            t.name,
            t.optimizer.status,
            t.optimizer.dynamics_residual,
            t.optimizer.consensus_residual
        );
    }
    for t in &summary.tasks {
        for r in &t.runs {
            if let Some(fall) = &r.tracking.fall {
                any = true;
                let _ = writeln!(
                    md,
                    "- {}, {} plan, reference {}: fell at {:.2} s ({}).",
                    t.name,
                    r.planner.label(),
                    r.reference.label(),
                    fall.time_s,
                    fall.cause
                );
            }
        }
    }
    if !any {
        let _ = writeln!(md, "None: every optimization converged and no run fell.");
    }
    let _ = writeln!(md);
}

fn prediction_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(
        md,
        "### Network against the optimizer on held-out motions\n"
    );
    let _ = writeln!(
        md,
        "RMS over the steps of the difference between the learned plan and the optimizer's. In \
         flight, where our IK follows the centroidal dynamics, our learned plan is the \
         ballistic continuation of the state the IK reached, with a zero contact wrench; the \
         paper variant's is the network's prediction.\n"
    );
    let _ = writeln!(
        md,
        "| family | planner | CoM (mm) | linear momentum (kg·m/s) | angular momentum (kg·m²/s) | force (N) | moment (N·m) |"
    );
    let _ = writeln!(md, "|---|---|---:|---:|---:|---:|---:|");
    for f in &summary.families {
        for (planner, p) in [
            (Planner::Network, &f.prediction),
            (Planner::NetworkPaper, &f.prediction_paper),
        ] {
            let _ = writeln!(
                md,
                "| {} | {} | {:.2} | {:.4} | {:.5} | {:.3} | {:.4} |",
                f.family.name(),
                planner.label(),
                p.com_mm,
                p.linear_momentum,
                p.angular_momentum,
                p.force,
                p.moment
            );
        }
    }
    let _ = writeln!(md);
}

fn optimality_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "## Optimality of the optimizer\n");
    let _ = writeln!(
        md,
        "The default schedule stops at the first exactly feasible iterate (one subproblem with \
         the CoM free, one with it frozen); the local-optimum variant continues with \
         trust-region steps until no step decreases the objective by more than a relative 1e-4, \
         or 20 steps (the step cap: the objective may still decrease there). Means over the test motions; the gap is `(J_default − J_local) / \
         |J_default|`. Its plans' tracking is in the tracking table (*optimizer, local optimum*).\n"
    );
    let _ = writeln!(
        md,
        "| family | motions | objective default | objective local optimum | gap mean / max | stopped at the step cap | subproblems default / local | time default / local (s) |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|");
    for f in &summary.families {
        if let Some(o) = &f.optimality {
            let _ = writeln!(
                md,
                "| {} | {} | {:.4} | {:.4} | {:.1} % / {:.1} % | {} | {:.1} / {:.1} | {:.3} / {:.3} |",
                f.family.name(),
                o.tasks,
                o.default_objective,
                o.local_objective,
                100.0 * o.relative_gap_mean,
                100.0 * o.relative_gap_max,
                o.reached_step_cap,
                o.default_subproblems,
                o.local_subproblems,
                o.timing.default_s,
                o.timing.local_optimum_s
            );
        }
    }
    let _ = writeln!(md);
}

fn task_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "## Every test motion\n");
    let _ = writeln!(
        md,
        "Headline runs (both plans against the centroidal motion their whole-body plan \
         realizes); every other run is in `summary.json`.\n"
    );
    let _ = writeln!(
        md,
        "| motion | cycles | duration (s) | optimizer status | CoM mean / max, original (mm) | CoM mean / max, network (mm) | orientation mean / max, original (°) | orientation mean / max, network (°) | degraded ticks (o / n) | fell (o / n) | optimizer (s) | network (s) |"
    );
    let _ = writeln!(
        md,
        "|---|---:|---:|---|---:|---:|---:|---:|---:|---|---:|---:|"
    );
    for family in Family::ALL {
        for t in summary.tasks.iter().filter(|t| t.family == family) {
            task_row(md, t);
        }
    }
    let _ = writeln!(md);
}

fn task_row(md: &mut String, t: &TaskSummary) {
    let o = t.run(Planner::Optimizer, HEADLINE_REFERENCE);
    let n = t.run(Planner::Network, HEADLINE_REFERENCE);
    let pair =
        |f: fn(&TrackingSummary) -> String| (o.map_or("–".into(), f), n.map_or("–".into(), f));
    let com = pair(|r| format!("{:.2} / {:.2}", r.com_mean_mm, r.com_max_mm));
    let ori = pair(|r| {
        format!(
            "{:.2} / {:.2}",
            r.orientation_mean_deg, r.orientation_max_deg
        )
    });
    let degraded = pair(|r| r.degraded.total.to_string());
    let fell = pair(|r| yes_no(r.fell()).to_owned());
    let _ = writeln!(
        md,
        "| {} | {} | {:.1} | {} | {} | {} | {} | {} | {} / {} | {} / {} | {:.3} | {:.4} |",
        t.name,
        t.cycles,
        t.duration_s,
        t.optimizer.status,
        com.0,
        com.1,
        ori.0,
        ori.1,
        degraded.0,
        degraded.1,
        fell.0,
        fell.1,
        t.timing.optimizer_s,
        t.timing.network_s
    );
}

fn training_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "## Training\n");
    let _ = writeln!(
        md,
        "| family | motions (failed optimizations) | pushed starts recorded / tried (samples) | train / validation samples | hidden widths | epochs | input noise σ | train L1 (first → last) | validation L1 (first → last) |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for t in &summary.training {
        let widths: Vec<String> = t.widths.iter().map(usize::to_string).collect();
        let pushed = t.recovery.map_or_else(
            || "none".to_owned(),
            |r| format!("{} / {} ({})", r.recorded, r.starts, r.samples),
        );
        let _ = writeln!(
            md,
            "| {} | {} ({}) | {pushed} | {} / {} | {} | {} | {} | {:.4} → {:.4} | {:.4} → {:.4} |",
            t.family.name(),
            t.motions,
            t.failed_optimizations,
            t.train_samples,
            t.validation_samples,
            widths.join(", "),
            t.epochs,
            t.input_noise_std,
            t.train_loss.0,
            t.train_loss.1,
            t.validation_loss.0,
            t.validation_loss.1
        );
    }
    let _ = writeln!(md);
    if summary.training.iter().any(|t| t.recovery.is_some()) {
        let _ = writeln!(
            md,
            "Pushed starts: the optimizer's plans from pushed states along the training motions \
             (`experiments::recovery`, `--recovery-data`).\n"
        );
    }
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}
