#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Figures are written as SVG and PNG, and a figure with nothing to draw is an error.

use experiments::plot::{Figure, Panel, Series, Stroke};

fn figure(series: Vec<Series>) -> Figure {
    Figure {
        caption: "CoM tracking error".into(),
        columns: 2,
        panel_size: (400, 300),
        panels: vec![Panel {
            title: "walk".into(),
            x_label: "time (s)".into(),
            y_label: "error (mm)".into(),
            series,
        }],
    }
}

#[test]
fn writes_svg_and_png_with_text() {
    let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
    let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    let dir = std::env::temp_dir().join(format!("experiments-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stem = dir.join("fig");
    figure(vec![
        Series::new("mean", &t, &y, 0, Stroke::Solid),
        Series::new("max", &t, &y, 1, Stroke::Dashed),
    ])
    .write(&stem)
    .unwrap();
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    assert!(svg.contains("CoM tracking error") && svg.contains("max"));
    let png = std::fs::read(stem.with_extension("png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn empty_or_non_finite_panel_is_an_error() {
    let dir = std::env::temp_dir().join(format!("experiments-plot-empty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let nan = Series::new("nan", &[0.0, 1.0], &[f64::NAN, f64::NAN], 0, Stroke::Solid);
    let err = figure(vec![nan]).write(&dir.join("fig")).unwrap_err();
    assert!(err.to_string().contains("no finite point"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
