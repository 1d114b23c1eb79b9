//! The online stage's section of `report.md`.

use std::fmt::Write as _;

use crate::online::benchmark::Subject;
use crate::online::summary::{Latency, OnlineSummary, OnlineTaskSummary};
use crate::summary::Family;

/// The blends of the families: one number if they agree, else each family's.
fn blends(blend: &[(Family, f64)]) -> String {
    match blend.split_first() {
        Some(((_, first), rest)) if rest.iter().all(|(_, b)| b == first) => format!("{first:.2}"),
        _ => blend
            .iter()
            .map(|(f, b)| format!("{:.2} for the {}s", b, f.name()))
            .collect::<Vec<_>>()
            .join(" and "),
    }
}

/// Renders the section.
pub fn render(md: &mut String, online: &OnlineSummary) {
    let _ = writeln!(md, "## Online: replanning from the measured state\n");
    let _ = writeln!(
        md,
        "The learned planner runs inside the 1 kHz loop: every 10 ms it plans the next step \
         from the measured state (the network's history takes it; the IK starts from the \
         blend {} of its own state, 0, and the measured one, 1), footholds {}. The deviation is \
         the realized motion's from the optimizer's nominal plan; the offline optimizer's CoM \
         error is its plan's, tracked offline, against the same nominal, with the exact state \
         and with the online run's state estimate (the same controller fed the same noise); \
         the controller's error is against the online reference. Foothold errors are \
         horizontal, each touchdown against the planned and against the adapted foothold.\n",
        blends(&online.blend),
        if online.adaptive_footholds {
            "adapt by the capture-point rule"
        } else {
            "as planned"
        }
    );
    let _ = writeln!(
        md,
        "| motion | noise | fall | CoM dev. mean / max (mm) | offline optimizer (mm) | ratio \
         | offline optimizer, same estimate (mm) | ratio | orient. dev. mean / max (°) \
         | controller CoM / orient. | footholds: landings, error \
         planned / adapted (mm), moved | degraded |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for t in &online.tasks {
        task_row(md, t);
    }
    let _ = writeln!(md);
    latency_lines(md, "planner step", &online.timing.planner_step);
    if online.timing.planner_step_cpu.samples > 0 {
        latency_lines(
            md,
            "planner step, thread CPU time",
            &online.timing.planner_step_cpu,
        );
    }
    latency_lines(md, "controller tick", &online.timing.controller_tick);
    let _ = writeln!(md);
    for family in &online.pushes {
        let s = &family.settings;
        let _ = writeln!(
            md,
            "### Pushes during the test {}s\n\n{} directions × {} seeds, {:.1} s pushes growing \
             ×{:.1} from {:.0} N; per direction the median over seeds of the largest survived \
             impulse (N·s).\n",
            family.family.name(),
            s.directions,
            s.seeds,
            s.duration,
            s.growth,
            s.first_force
        );
        let _ = writeln!(md, "| subject | median over directions | worst direction |");
        let _ = writeln!(md, "|---|---|---|");
        for subject in &family.subjects {
            let _ = writeln!(
                md,
                "| {} | {:.2} | {:.2} |",
                subject.subject.name(),
                subject.median,
                subject.worst
            );
        }
        let online = family
            .subjects
            .iter()
            .find(|s| s.subject == Subject::NetworkOnline);
        let offline = family
            .subjects
            .iter()
            .find(|s| s.subject == Subject::OptimizerOffline);
        if let (Some(a), Some(c)) = (offline, online) {
            let _ = writeln!(
                md,
                "\nOnline over the optimizer's offline plan: median {:.2}×, worst direction \
                 {:.2}×.\n",
                c.median / a.median,
                c.worst / a.worst
            );
        }
    }
}

fn task_row(md: &mut String, t: &OnlineTaskSummary) {
    let _ = writeln!(
        md,
        "| {} | {} | {} | {:.1} / {:.1} | {:.2} | {:.2} | {:.2}{} | {:.2} | {:.2} / {:.2} | \
         {:.1} mm / {:.2}° | {}, {:.1} / {:.1}, {} | {} |",
        t.name,
        if t.noisy { "yes" } else { "no" },
        t.fall.as_ref().map_or("no".to_owned(), |f| format!(
            "{:.2} s: {}",
            f.time_s, f.cause
        )),
        t.com_deviation_mean_mm,
        t.com_deviation_max_mm,
        t.offline_optimizer_com_mean_mm,
        t.com_ratio,
        t.offline_same_estimate_com_mean_mm,
        if t.offline_same_estimate_fell {
            " (fell)"
        } else {
            ""
        },
        t.com_ratio_same_estimate,
        t.orientation_deviation_mean_deg,
        t.orientation_deviation_max_deg,
        t.controller_com_mean_mm,
        t.controller_orientation_mean_deg,
        t.landings,
        t.foothold_error_planned_mm,
        t.foothold_error_adapted_mm,
        t.footholds_moved,
        t.degraded.total
    );
}

fn latency_lines(md: &mut String, name: &str, l: &Latency) {
    let _ = writeln!(
        md,
        "- {name} inside the loop: p50 {:.1} µs, p99 {:.1} µs, max {:.1} µs ({} samples)",
        l.p50_us, l.p99_us, l.max_us, l.samples
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_that_agree_share_one_blend() {
        let same = [(Family::Walk, 0.02), (Family::Jump, 0.02)];
        assert_eq!(blends(&same), "0.02");
        let apart = [(Family::Walk, 1.0), (Family::Jump, 0.02)];
        assert_eq!(blends(&apart), "1.00 for the walks and 0.02 for the jumps");
        assert_eq!(blends(&[]), "");
    }
}
