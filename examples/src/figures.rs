//! The paper's figures from a run: Fig. 3 (tracking error over time, original against network),
//! Fig. 4 (the network's centroidal prediction against the optimizer over 2 s of a jump) and
//! Fig. 5 (the joint trajectories of both, after inverse kinematics).

use centroidal_dynamics::{CentroidalTrajectory, WholeBodyTrajectory};

use crate::plot::{Figure, Panel, Series, Stroke};
use crate::summary::Family;

/// Error series of one tracked plan: `(time s, CoM error m, orientation error rad)`.
pub type ErrorSeries = Vec<(f64, f64, f64)>;

/// Fig. 3 for one family: per time, the mean (solid) and the max (dashed) over the motions of
/// the CoM error (mm) and of the base orientation error (degrees), original and network.
pub fn tracking_figure(
    family: Family,
    original: &[&ErrorSeries],
    network: &[&ErrorSeries],
) -> Figure {
    let mut com = Panel {
        title: "CoM tracking error".into(),
        x_label: "time (s)".into(),
        y_label: "error (mm)".into(),
        series: Vec::new(),
    };
    let mut orientation = Panel {
        title: "base orientation tracking error".into(),
        x_label: "time (s)".into(),
        y_label: "error (deg)".into(),
        series: Vec::new(),
    };
    for (label, color, runs) in [("original", 0, original), ("network", 2, network)] {
        let (t, com_mean, com_max) = mean_and_max(runs, |s| s.1 * 1e3);
        let (_, ori_mean, ori_max) = mean_and_max(runs, |s| s.2.to_degrees());
        com.series.push(Series::new(
            format!("{label} mean"),
            &t,
            &com_mean,
            color,
            Stroke::Solid,
        ));
        com.series.push(Series::new(
            format!("{label} max"),
            &t,
            &com_max,
            color,
            Stroke::Dashed,
        ));
        orientation.series.push(Series::new(
            format!("{label} mean"),
            &t,
            &ori_mean,
            color,
            Stroke::Solid,
        ));
        orientation.series.push(Series::new(
            format!("{label} max"),
            &t,
            &ori_max,
            color,
            Stroke::Dashed,
        ));
    }
    Figure {
        caption: format!(
            "Tracking {} {}s in simulation: mean (solid) and max (dashed) over the motions",
            original.len(),
            family.name()
        ),
        columns: 1,
        panel_size: (900, 320),
        panels: vec![com, orientation],
    }
}

/// Per sample index over the runs (up to the shortest run): time, mean and max of `value`.
fn mean_and_max(
    runs: &[&ErrorSeries],
    value: impl Fn(&(f64, f64, f64)) -> f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = runs.iter().map(|r| r.len()).min().unwrap_or(0);
    let mut t = Vec::with_capacity(n);
    let mut mean = Vec::with_capacity(n);
    let mut max = Vec::with_capacity(n);
    for i in 0..n {
        let values = runs.iter().map(|r| value(&r[i]));
        t.push(runs[0][i].0);
        mean.push(values.clone().sum::<f64>() / runs.len() as f64);
        max.push(values.fold(f64::NEG_INFINITY, f64::max));
    }
    (t, mean, max)
}

/// Fig. 4: CoM, linear momentum, angular momentum and centroidal force over `[0, window)` s,
/// the optimizer's (solid) against the network's (dashed), x y z in three colours.
pub fn prediction_figure(
    optimizer: &CentroidalTrajectory,
    network: &CentroidalTrajectory,
    window: f64,
    motion: &str,
) -> Figure {
    type Pick = fn(&CentroidalTrajectory, usize) -> Option<[f64; 3]>;
    let quantities: [(&str, &str, Pick); 4] = [
        ("CoM", "m", |c, i| c.states().get(i).map(|s| s.com.into())),
        ("linear momentum", "kg·m/s", |c, i| {
            c.states().get(i).map(|s| s.linear_momentum.into())
        }),
        ("angular momentum", "kg·m²/s", |c, i| {
            c.states().get(i).map(|s| s.angular_momentum.into())
        }),
        ("centroidal force", "N", |c, i| {
            c.wrenches().get(i).map(|w| w.force.into())
        }),
    ];
    let panels = quantities
        .iter()
        .map(|(name, unit, pick)| {
            let mut series = Vec::new();
            for (source, stroke, c) in [
                ("optimizer", Stroke::Solid, optimizer),
                ("network", Stroke::Dashed, network),
            ] {
                let n = steps_in(c, window);
                let t: Vec<f64> = (0..n).map(|i| c.time(i)).collect();
                for (axis, label) in ["x", "y", "z"].iter().enumerate() {
                    let y: Vec<f64> = (0..n)
                        .map(|i| pick(c, i).map_or(f64::NAN, |v| v[axis]))
                        .collect();
                    series.push(Series::new(
                        format!("{label} {source}"),
                        &t,
                        &y,
                        axis,
                        stroke,
                    ));
                }
            }
            Panel {
                title: (*name).into(),
                x_label: "time (s)".into(),
                y_label: (*unit).into(),
                series,
            }
        })
        .collect();
    Figure {
        caption: format!("Network prediction (dashed) against the optimizer (solid), {motion}"),
        columns: 2,
        panel_size: (560, 340),
        panels,
    }
}

/// Fig. 5: the joint angles of each leg over `[0, window)` s, optimizer (solid) against
/// network plus inverse kinematics (dashed); HAA, HFE, KFE in three colours.
pub fn joint_figure(
    optimizer: &WholeBodyTrajectory,
    network: &WholeBodyTrajectory,
    dt: f64,
    window: f64,
    motion: &str,
) -> Figure {
    const LEGS: [&str; 4] = ["FL", "FR", "HL", "HR"];
    const JOINTS: [&str; 3] = ["HAA", "HFE", "KFE"];
    let panels = LEGS
        .iter()
        .enumerate()
        .map(|(leg, leg_name)| {
            let mut series = Vec::new();
            for (source, stroke, w) in [
                ("optimizer", Stroke::Solid, optimizer),
                ("network", Stroke::Dashed, network),
            ] {
                let n = w.len().min((window / dt).round() as usize);
                let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
                for (j, joint) in JOINTS.iter().enumerate() {
                    let column = 7 + 3 * leg + j;
                    let y: Vec<f64> = (0..n)
                        .map(|i| {
                            w.q(i)
                                .and_then(|q| q.get(column))
                                .copied()
                                .unwrap_or(f64::NAN)
                        })
                        .collect();
                    series.push(Series::new(format!("{joint} {source}"), &t, &y, j, stroke));
                }
            }
            Panel {
                title: format!("{leg_name} leg"),
                x_label: "time (s)".into(),
                y_label: "angle (rad)".into(),
                series,
            }
        })
        .collect();
    Figure {
        caption: format!(
            "Joint trajectories, network + IK (dashed) against the optimizer (solid), {motion}"
        ),
        columns: 2,
        panel_size: (560, 340),
        panels,
    }
}

fn steps_in(c: &CentroidalTrajectory, window: f64) -> usize {
    c.len().min((window / c.dt()).round() as usize)
}
