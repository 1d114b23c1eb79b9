//! Line plots of time series, written as SVG and PNG with plotters.
//!
//! A [`Figure`] is a grid of [`Panel`]s, each a set of [`Series`] on shared axes. Text is drawn
//! with the vendored DejaVu Sans (see `assets/fonts/`), so no system font library is needed.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::error::ExperimentError;

const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Colour-blind-safe palette (Okabe–Ito), cycled by [`Series::color`].
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// How a series' line is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// A continuous line.
    Solid,
    /// A dashed line.
    Dashed,
}

/// One named line: `(x, y)` points in drawing order.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// Index into the palette (taken modulo its length).
    pub color: usize,
    /// Solid or dashed.
    pub stroke: Stroke,
}

impl Series {
    /// A series from parallel `x` and `y` slices (the shorter one sets the length).
    pub fn new(
        label: impl Into<String>,
        x: &[f64],
        y: &[f64],
        color: usize,
        stroke: Stroke,
    ) -> Self {
        Self {
            label: label.into(),
            points: x.iter().copied().zip(y.iter().copied()).collect(),
            color,
            stroke,
        }
    }
}

/// One set of axes.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Panel {
    /// Title above the axes.
    pub title: String,
    /// Label of the x axis.
    pub x_label: String,
    /// Label of the y axis.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// A grid of panels filled row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Caption across the top.
    pub caption: String,
    /// Number of panel columns (at least 1).
    pub columns: usize,
    /// Size of one panel in pixels (width, height).
    pub panel_size: (u32, u32),
    /// The panels.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// Writes the figure to `<stem>.svg` and `<stem>.png`.
    ///
    /// # Errors
    /// [`ExperimentError::Plot`] if a file cannot be written or a panel has no finite point.
    pub fn write(&self, stem: &Path) -> Result<(), ExperimentError> {
        register_vendored_font();
        let size = self.size();
        let svg = stem.with_extension("svg");
        let png = stem.with_extension("png");
        self.draw(SVGBackend::new(&svg, size).into_drawing_area())
            .map_err(|reason| plot_error(&svg, reason))?;
        self.draw(BitMapBackend::new(&png, size).into_drawing_area())
            .map_err(|reason| plot_error(&png, reason))
    }

    fn size(&self) -> (u32, u32) {
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        let (w, h) = self.panel_size;
        (w * columns as u32, h * rows as u32 + 40)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(&self.caption, (FAMILY, 22))
            .map_err(|e| e.to_string())?;
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        let cells = root.split_evenly((rows, columns));
        for (panel, area) in self.panels.iter().zip(cells.iter()) {
            draw_panel(panel, area)?;
        }
        root.present().map_err(|e| e.to_string())
    }
}

fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    area: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let (x_range, y_range) =
        bounds(panel).ok_or_else(|| format!("panel '{}' has no finite point", panel.title))?;
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FAMILY, 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range, y_range)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FAMILY, 12))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| e.to_string())?;
    for series in &panel.series {
        let color = PALETTE[series.color % PALETTE.len()];
        let style = ShapeStyle::from(&color).stroke_width(2);
        let points = series
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        let drawn = match series.stroke {
            Stroke::Solid => chart.draw_series(LineSeries::new(points, style)),
            Stroke::Dashed => chart.draw_series(DashedLineSeries::new(points, 6, 4, style)),
        }
        .map_err(|e| e.to_string())?;
        drawn
            .label(series.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    if panel.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font((FAMILY, 12))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The axes' ranges over every finite point, padded so lines do not sit on the frame.
fn bounds(panel: &Panel) -> Option<(std::ops::Range<f64>, std::ops::Range<f64>)> {
    let mut points = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .peekable();
    let (x0, y0) = *points.peek()?;
    let (mut x_min, mut x_max, mut y_min, mut y_max) = (x0, x0, y0, y0);
    for (x, y) in points {
        x_min = x_min.min(x);
        x_max = x_max.max(x);
        y_min = y_min.min(y);
        y_max = y_max.max(y);
    }
    let pad = |lo: f64, hi: f64, fraction: f64| {
        let span = (hi - lo).abs().max(1e-9 * (1.0 + lo.abs().max(hi.abs())));
        (lo - fraction * span)..(hi + fraction * span)
    };
    Some((pad(x_min, x_max, 0.0), pad(y_min, y_max, 0.05)))
}

fn register_vendored_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are compiled in and known to parse; a failure would only leave text blank.
        let _ = register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

fn plot_error(path: &Path, reason: String) -> ExperimentError {
    ExperimentError::Plot {
        path: path.display().to_string(),
        reason,
    }
}
