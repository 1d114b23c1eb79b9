//! The page's files: `viewer.html`, and in `viewer/` three.js, the page's script and style,
//! the licences, and `data.js` (the robot and the motions, `window.VIEWER_DATA`).

use std::path::Path;

use serde::Serialize;
use solo12_model::Data;

use super::encode::{PackedChannels, pack_channels};
use super::robot::{RobotPage, link_position};
use super::{ContactView, MotionView, PushView, RobotView, TrackKind, TrackView, ViewerFiles};
use crate::error::ExperimentError;

/// The vendored files (three.js 0.147.0 from the npm registry) and the page's own, as
/// (file name in `viewer/`, text).
const ASSETS: [(&str, &str); 6] = [
    (
        "three.min.js",
        include_str!("../../assets/viewer/three/three.min.js"),
    ),
    (
        "OrbitControls.js",
        include_str!("../../assets/viewer/three/OrbitControls.js"),
    ),
    (
        "STLLoader.js",
        include_str!("../../assets/viewer/three/STLLoader.js"),
    ),
    (
        "three-LICENSE.txt",
        include_str!("../../assets/viewer/three/LICENSE"),
    ),
    ("viewer.js", include_str!("../../assets/viewer/viewer.js")),
    ("viewer.css", include_str!("../../assets/viewer/viewer.css")),
];

/// The page, with `{{TITLE}}` for the robot's name.
const HTML: &str = include_str!("../../assets/viewer/viewer.html");

/// Fractions of a motion at which the data carry reference link positions for the tests.
const CHECK_FRACTIONS: [f64; 2] = [0.3, 0.7];

#[derive(Serialize)]
struct DataPage<'a> {
    robot: &'a RobotPage,
    motions: &'a [MotionPage],
}

/// A motion as `data.js` holds it.
#[derive(Clone, Debug, Serialize)]
pub(super) struct MotionPage {
    name: String,
    group: String,
    t0: f64,
    dt: f64,
    frames: usize,
    effectors: Vec<String>,
    contacts: Vec<Vec<ContactView>>,
    metrics: Vec<(String, String)>,
    tracks: Vec<TrackPage>,
    /// Every track's channels, packed.
    packed: PackedChannels,
    /// Link positions from solo12-model's kinematics of the unpacked configurations.
    checks: Vec<CheckPage>,
}

#[derive(Clone, Debug, Serialize)]
struct TrackPage {
    label: String,
    kind: TrackKind,
    color: String,
    visible: bool,
    frames: usize,
    /// First channel of each series (`None` when absent).
    q: usize,
    com: usize,
    net_force: Option<usize>,
    foot_forces: Option<usize>,
    errors: Option<usize>,
    pushes: Vec<PushView>,
    metrics: Vec<(String, String)>,
}

#[derive(Clone, Debug, Serialize)]
struct CheckPage {
    track: String,
    frame: usize,
    link: String,
    position: [f64; 3],
}

/// The page form of `motion`: every series cut into channels and packed.
pub(super) fn motion_page(
    robot: &RobotView,
    data: &mut Data,
    motion: &MotionView,
) -> Result<MotionPage, ExperimentError> {
    let mut channels: Vec<Vec<f64>> = Vec::new();
    let mut tracks = Vec::with_capacity(motion.tracks.len());
    for track in &motion.tracks {
        tracks.push(track_channels(robot, data, motion, track, &mut channels)?);
    }
    let frames = tracks.iter().map(|t| t.frames).max().unwrap_or(0);
    let checks = checks(robot, data, motion);
    Ok(MotionPage {
        name: motion.name.clone(),
        group: motion.group.clone(),
        t0: motion.t0,
        dt: motion.dt,
        frames,
        effectors: motion.effectors.clone(),
        contacts: motion.contacts.clone(),
        metrics: motion.metrics.clone(),
        tracks,
        packed: pack_channels(&channels, frames),
        checks,
    })
}

/// Appends the channels of `track` to `channels` and says where they are.
fn track_channels(
    robot: &RobotView,
    data: &mut Data,
    motion: &MotionView,
    track: &TrackView,
    channels: &mut Vec<Vec<f64>>,
) -> Result<TrackPage, ExperimentError> {
    let nq = robot.model.nq();
    let frames = track.q.len() / nq.max(1);
    let bad = |what: &str, expected: usize, actual: usize| ExperimentError::InvalidOption {
        name: "viewer track",
        reason: format!(
            "{} / {}: {what} has {actual} values, expected {expected}",
            motion.name, track.label
        ),
    };
    if frames == 0 || track.q.len() != frames * nq {
        return Err(bad("q", frames.max(1) * nq, track.q.len()));
    }
    let mut series = |values: &[f64], width: usize, what: &str| {
        if values.len() != frames * width {
            return Err(bad(what, frames * width, values.len()));
        }
        let first = channels.len();
        channels
            .extend((0..width).map(|k| values.iter().skip(k).step_by(width).copied().collect()));
        Ok(first)
    };
    let q = series(&track.q, nq, "q")?;
    let com = match &track.com {
        Some(com) => series(com, 3, "com")?,
        None => series(&model_com(robot, data, &track.q), 3, "com")?,
    };
    let effectors = 3 * motion.effectors.len();
    let mut optional = |values: &Option<Vec<f64>>, width: usize, what: &str| {
        values.as_ref().map(|v| series(v, width, what)).transpose()
    };
    Ok(TrackPage {
        label: track.label.clone(),
        kind: track.kind,
        color: track.color.clone(),
        visible: track.visible,
        frames,
        q,
        com,
        net_force: optional(&track.net_force, 3, "net_force")?,
        foot_forces: optional(&track.foot_forces, effectors, "foot_forces")?,
        errors: optional(&track.errors, 2, "errors")?,
        pushes: track.pushes.clone(),
        metrics: track.metrics.clone(),
    })
}

/// The model's CoM of each configuration of `q` (non-finite where the model rejects one).
fn model_com(robot: &RobotView, data: &mut Data, q: &[f64]) -> Vec<f64> {
    let nq = robot.model.nq();
    q.chunks(nq)
        .flat_map(|q| {
            solo12_model::center_of_mass(&robot.model, data, q)
                .map_or([f64::NAN; 3], |c| [c.x, c.y, c.z])
        })
        .collect()
}

/// Reference positions of the root link and the effectors of the first simulated track (or
/// the first track) at [`CHECK_FRACTIONS`] of the motion.
fn checks(robot: &RobotView, data: &mut Data, motion: &MotionView) -> Vec<CheckPage> {
    let nq = robot.model.nq();
    let Some(track) = motion
        .tracks
        .iter()
        .find(|t| t.kind == TrackKind::Simulated)
        .or(motion.tracks.first())
    else {
        return Vec::new();
    };
    let frames = track.q.len() / nq.max(1);
    let root = robot.model.frames().iter().find(|f| f.joint == Some(0));
    let links: Vec<&str> = root
        .map(|f| f.name.as_str())
        .into_iter()
        .chain(motion.effectors.iter().map(String::as_str))
        .collect();
    let mut out = Vec::new();
    for fraction in CHECK_FRACTIONS {
        let frame = ((frames as f64 * fraction) as usize).min(frames.saturating_sub(1));
        let q = &track.q[frame * nq..(frame + 1) * nq];
        for link in &links {
            if let Some(p) = link_position(&robot.model, data, link, q) {
                out.push(CheckPage {
                    track: track.label.clone(),
                    frame,
                    link: (*link).to_owned(),
                    position: [p.x, p.y, p.z],
                });
            }
        }
    }
    out
}

/// Writes the page, its assets and `data.js`.
pub(super) fn write_files(
    out: &Path,
    robot: &RobotView,
    motions: &[MotionPage],
) -> Result<ViewerFiles, ExperimentError> {
    let folder = out.join("viewer");
    std::fs::create_dir_all(&folder).map_err(|e| ExperimentError::io(&folder, e))?;
    let data = DataPage {
        robot: &robot.page,
        motions,
    };
    let json = serde_json::to_string(&data).map_err(|e| ExperimentError::InvalidOption {
        name: "viewer data",
        reason: e.to_string(),
    })?;
    let script = format!("window.VIEWER_DATA = {json};\n");
    let html = out.join("viewer.html");
    let page_html = HTML.replace("{{TITLE}}", &html_escape(robot.model.name()));
    let mut files: Vec<(std::path::PathBuf, &str)> = vec![
        (html.clone(), &page_html),
        (folder.join("data.js"), &script),
    ];
    files.extend(ASSETS.iter().map(|(name, text)| (folder.join(name), *text)));
    files.extend(
        robot
            .licences
            .iter()
            .map(|(name, text)| (folder.join(name), text.as_str())),
    );
    let mut bytes = 0;
    for (path, text) in &files {
        std::fs::write(path, text).map_err(|e| ExperimentError::io(path, e))?;
        bytes += text.len() as u64;
    }
    Ok(ViewerFiles { html, bytes })
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
