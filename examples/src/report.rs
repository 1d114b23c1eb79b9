//! The human-readable report (`report.md`): the tables of a [`Summary`] and its plots.

use std::fmt::Write as _;

use crate::summary::{Family, Summary};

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
        "# Learned centroidal motion planner on Solo12: results\n"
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
    task_table(&mut md, summary);
    training_table(&mut md, summary);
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
         (one thread each). Each motion was planned {} times by each planner, alternating, \
         and each planner's fastest run is counted. The optimizer's time includes building its \
         problem; the network's includes its motion's feature encoder and foot plan, the \
         rollout and the controller's reference (the network is arranged for planning once \
         per family, as loading it is). The paper's numbers are in the last columns.\n",
        summary.timing.runs
    );
    let _ = writeln!(
        md,
        "| task | duration (s) | optimizer (s) | network (s) | speedup | paper optimizer (s) | paper network (s) | paper speedup |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|");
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
            "| {} | {:.1} | {:.3} | {:.4} | {:.0}× | {po} | {pn} | {ps} |",
            row.task, row.duration_s, row.optimizer_s, row.network_s, row.speedup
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
        "Mean over the test motions of the per-motion mean error; the whole-body controller \
         tracks each plan at 1 kHz. The network plan's reference is the centroidal motion its \
         whole-body plan realizes, with the wrenches that move it. The network's whole-body \
         plan comes from differential IK with a CoM gain of {} /s, and in flight from the \
         centroidal dynamics (`diff_ik::IkSettings::learned_planner`).\n",
        diff_ik::IkSettings::LEARNED_PLANNER_K_COM
    );
    let _ = writeln!(
        md,
        "| family | motions | falls (original / network) | CoM error original (mm) | CoM error network (mm) | ratio | orientation original (°) | orientation network (°) |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|");
    for f in &summary.families {
        let _ = writeln!(
            md,
            "| {} | {} | {} / {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            f.family.name(),
            f.tasks,
            f.original_falls,
            f.network_falls,
            f.original_com_mean_mm,
            f.network_com_mean_mm,
            f.com_error_ratio,
            f.original_orientation_mean_deg,
            f.network_orientation_mean_deg
        );
    }
    let _ = writeln!(
        md,
        "\n### Network against the optimizer on held-out motions\n"
    );
    let _ = writeln!(
        md,
        "RMS over the steps of the difference between the network's plan and the optimizer's. In \
         flight, where the IK follows the centroidal dynamics, the network's plan is the \
         ballistic continuation of the state the IK reached, with a zero contact wrench.\n"
    );
    let _ = writeln!(
        md,
        "| family | CoM (mm) | linear momentum (kg·m/s) | angular momentum (kg·m²/s) | force (N) | moment (N·m) |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|");
    for f in &summary.families {
        let p = &f.prediction;
        let _ = writeln!(
            md,
            "| {} | {:.2} | {:.4} | {:.5} | {:.3} | {:.4} |",
            f.family.name(),
            p.com_mm,
            p.linear_momentum,
            p.angular_momentum,
            p.force,
            p.moment
        );
    }
    let _ = writeln!(md);
}

fn task_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "## Every test motion\n");
    let _ = writeln!(
        md,
        "| motion | cycles | duration (s) | CoM mean / max, original (mm) | CoM mean / max, network (mm) | orientation mean / max, original (°) | orientation mean / max, network (°) | fell (o / n) | optimizer (s) | network (s) |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---|---:|---:|");
    for family in Family::ALL {
        for t in summary.tasks.iter().filter(|t| t.family == family) {
            let (o, n) = (&t.original, &t.network);
            let _ = writeln!(
                md,
                "| {} | {} | {:.1} | {:.2} / {:.2} | {:.2} / {:.2} | {:.2} / {:.2} | {:.2} / {:.2} | {} / {} | {:.3} | {:.4} |",
                t.name,
                t.cycles,
                t.duration_s,
                o.com_mean_mm,
                o.com_max_mm,
                n.com_mean_mm,
                n.com_max_mm,
                o.orientation_mean_deg,
                o.orientation_max_deg,
                n.orientation_mean_deg,
                n.orientation_max_deg,
                yes_no(o.fell),
                yes_no(n.fell),
                t.timing.optimizer_s,
                t.timing.network_s
            );
        }
    }
    let _ = writeln!(md);
}

fn training_table(md: &mut String, summary: &Summary) {
    let _ = writeln!(md, "## Training\n");
    let _ = writeln!(
        md,
        "| family | motions | train / validation samples | epochs | input noise σ | train L1 (first → last) | validation L1 (first → last) |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|");
    for t in &summary.training {
        let _ = writeln!(
            md,
            "| {} | {} | {} / {} | {} | {} | {:.4} → {:.4} | {:.4} → {:.4} |",
            t.family.name(),
            t.motions,
            t.train_samples,
            t.validation_samples,
            t.epochs,
            t.input_noise_std,
            t.train_loss.0,
            t.train_loss.1,
            t.validation_loss.0,
            t.validation_loss.1
        );
    }
    let _ = writeln!(md);
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}
