//! The online stage's plots: per family, the largest survived impulse per push direction
//! (a polar plot: the impulse as the distance from the centre, in the push's direction from
//! the heading), and the histograms of the loop's planner step and controller tick times.

use std::path::Path;

use crate::error::ExperimentError;
use crate::online::summary::{Latency, OnlineSummary};
use crate::plot::{Figure, Panel, Series, Stroke};

/// Writes the plots of `online` into `out`; returns their (caption, file name).
///
/// # Errors
/// [`ExperimentError::Plot`] if a file cannot be written.
pub fn write(out: &Path, online: &OnlineSummary) -> Result<Vec<(String, String)>, ExperimentError> {
    let mut plots = Vec::new();
    let panels: Vec<Panel> = online.pushes.iter().map(polar_panel).collect();
    if panels.iter().any(|p| !p.series.is_empty()) {
        let stem = "pushes_polar";
        Figure {
            caption: "Largest survived push impulse per direction (N·s; x along the heading)"
                .into(),
            columns: panels.len().max(1),
            panel_size: (520, 520),
            panels,
        }
        .write(&out.join(stem))?;
        plots.push(("Push recovery".into(), format!("{stem}.png")));
    }
    let t = &online.timing;
    let latency = [
        ("planner step", &t.planner_step),
        ("planner step, thread CPU time", &t.planner_step_cpu),
        ("controller tick", &t.controller_tick),
    ];
    if t.planner_step.samples > 0 && t.controller_tick.samples > 0 {
        let stem = "loop_latency";
        let panels: Vec<Panel> = latency
            .iter()
            .filter(|(_, l)| l.samples > 0)
            .map(|(n, l)| histogram_panel(n, l))
            .collect();
        Figure {
            caption: "Time of the online loop's steps (wall clock, and the planner thread's CPU \
                      time)"
                .into(),
            columns: panels.len(),
            panel_size: (520, 360),
            panels,
        }
        .write(&out.join(stem))?;
        plots.push(("The online loop's latency".into(), format!("{stem}.png")));
    }
    Ok(plots)
}

fn polar_panel(summary: &crate::online::benchmark::PushSummary) -> Panel {
    let directions = summary.settings.directions;
    let series = summary
        .subjects
        .iter()
        .enumerate()
        .filter(|(_, s)| directions > 0 && s.per_direction.len() == directions)
        .map(|(k, s)| {
            let points: Vec<(f64, f64)> = (0..=directions)
                .map(|j| {
                    let impulse = s.per_direction[j % directions];
                    let angle = summary.settings.angle(j % directions);
                    (impulse * angle.cos(), impulse * angle.sin())
                })
                .collect();
            Series {
                label: s.subject.name().into(),
                points,
                color: k,
                stroke: if k == 2 {
                    Stroke::Solid
                } else {
                    Stroke::Dashed
                },
            }
        })
        .collect();
    Panel {
        title: format!("{}s", summary.family.name()),
        x_label: "impulse along the heading (N·s)".into(),
        y_label: "impulse to the left (N·s)".into(),
        series,
    }
}

fn histogram_panel(name: &str, latency: &Latency) -> Panel {
    let mut points = Vec::with_capacity(2 * latency.histogram.len());
    let mut lower = 0.0_f64;
    for [upper, count] in &latency.histogram {
        let share = count / latency.samples.max(1) as f64;
        points.push((lower.max(1.0).log10(), share));
        points.push((upper.log10(), share));
        lower = *upper;
    }
    Panel {
        title: format!(
            "{name}: p50 {:.1} µs, p99 {:.1} µs, max {:.0} µs",
            latency.p50_us, latency.p99_us, latency.max_us
        ),
        x_label: "log10 of the time (µs)".into(),
        y_label: "share of the steps".into(),
        series: vec![Series {
            label: String::new(),
            points,
            color: 0,
            stroke: Stroke::Solid,
        }],
    }
}
