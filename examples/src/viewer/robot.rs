//! The robot as the page draws it: the kinematic tree of its model (joints in depth-first
//! order, each link's frame on its joint), the visual geometry of its URDF, and its meshes.
//!
//! The page places link `l` at `oM_l = oM_j(l) · jM_l` with `oM_j = oM_parent(j) · pM_j · M_j(q)`,
//! the model's forward kinematics: `pM_j` is the joint's placement in its parent joint's frame
//! and `M_j(q)` its motion (a free flyer's `q[iq..iq+7]` = position and unit quaternion
//! `[x, y, z, w]`, a revolute joint's rotation by `q[iq]` about its axis, a prismatic joint's
//! translation by `q[iq]` along it). A visual sits at its URDF origin in its link's frame.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use serde::Serialize;
use solo12_model::{BaseKind, JointKind, Model, Placement};

use super::encode::deflate_base64;
use crate::error::ExperimentError;

/// A robot for the viewer: its model (for the CoM of runs) and what the page needs to draw it.
#[derive(Clone, Debug)]
pub struct RobotView {
    /// The rigid-body model built from the URDF.
    pub model: Model,
    /// The kinematic tree, visuals and meshes, as the page reads them.
    pub(super) page: RobotPage,
    /// Licence texts found beside the meshes: (file name, text).
    pub(super) licences: Vec<(String, String)>,
    /// The URDF's mesh files the page cannot draw (missing under the folder, or not STL); a
    /// link whose visuals name one is drawn with its collision geometry instead.
    pub missing_meshes: Vec<String>,
}

/// The page's robot description.
#[derive(Clone, Debug, Serialize)]
pub(super) struct RobotPage {
    name: String,
    nq: usize,
    mass: f64,
    joints: Vec<JointPage>,
    links: Vec<LinkPage>,
    /// Deflated mesh files (STL), base64, referenced by index.
    meshes: Vec<MeshPage>,
}

#[derive(Clone, Debug, Serialize)]
struct JointPage {
    name: String,
    kind: &'static str,
    axis: [f64; 3],
    parent: i64,
    iq: usize,
    position: [f64; 3],
    quaternion: [f64; 4],
}

#[derive(Clone, Debug, Serialize)]
struct LinkPage {
    name: String,
    joint: i64,
    position: [f64; 3],
    quaternion: [f64; 4],
    visuals: Vec<VisualPage>,
}

#[derive(Clone, Debug, Serialize)]
struct VisualPage {
    shape: Shape,
    position: [f64; 3],
    quaternion: [f64; 4],
    color: [f64; 4],
}

/// A visual's geometry, in the URDF's terms (cylinders and capsules along the z axis).
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum Shape {
    Mesh { mesh: usize, scale: [f64; 3] },
    Box { size: [f64; 3] },
    Cylinder { radius: f64, length: f64 },
    Capsule { radius: f64, length: f64 },
    Sphere { radius: f64 },
}

#[derive(Clone, Debug, Serialize)]
struct MeshPage {
    name: String,
    data: String,
}

/// Grey, for visuals without a colour.
const DEFAULT_COLOR: [f64; 4] = [0.7, 0.7, 0.72, 1.0];

impl RobotView {
    /// The robot of the URDF text `urdf`; mesh file names resolve against `folder` (the URDF's
    /// folder): a relative name as is, a `package://` or `file://` name by the longest tail
    /// of its path that exists under `folder`.
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] for a URDF the model or the parser rejects;
    /// [`ExperimentError::Io`] for a mesh that exists but cannot be read. A mesh that is missing
    /// (or not STL) is listed in [`RobotView::missing_meshes`] and its link drawn with its
    /// collision geometry.
    pub fn from_urdf(urdf: &str, base: BaseKind, folder: &Path) -> Result<Self, ExperimentError> {
        let model = solo12_model::model_from_str(urdf, base)
            .map_err(|e| ExperimentError::stage("viewer", "robot model", e))?;
        let robot = urdf_rs::read_from_string(urdf)
            .map_err(|e| ExperimentError::stage("viewer", "robot visuals", e))?;
        let mut meshes = MeshFiles::default();
        let mut links = Vec::with_capacity(model.frames().len());
        for frame in model.frames() {
            let visuals = match robot.links.iter().find(|l| l.name == frame.name) {
                Some(link) => link_visuals(link, &robot.materials, folder, &mut meshes)?,
                None => Vec::new(),
            };
            let (position, quaternion) = pose(&frame.placement);
            links.push(LinkPage {
                name: frame.name.clone(),
                joint: frame.joint.map_or(-1, |j| j as i64),
                position,
                quaternion,
                visuals,
            });
        }
        let joints = model.joints().iter().map(joint).collect();
        let licences = meshes.licences(folder);
        let page = RobotPage {
            name: model.name().to_owned(),
            nq: model.nq(),
            mass: model.total_mass(),
            joints,
            links,
            meshes: meshes.pages,
        };
        Ok(Self {
            model,
            page,
            licences,
            missing_meshes: meshes.missing,
        })
    }
}

impl RobotView {
    /// The kinds of shape the page draws for link `name` (`mesh`, `box`, `cylinder`,
    /// `capsule`, `sphere`), in its URDF order; empty for an unknown link.
    pub fn link_shapes(&self, name: &str) -> Vec<&'static str> {
        let Some(link) = self.page.links.iter().find(|l| l.name == name) else {
            return Vec::new();
        };
        link.visuals
            .iter()
            .map(|v| match v.shape {
                Shape::Mesh { .. } => "mesh",
                Shape::Box { .. } => "box",
                Shape::Cylinder { .. } => "cylinder",
                Shape::Capsule { .. } => "capsule",
                Shape::Sphere { .. } => "sphere",
            })
            .collect()
    }
}

fn joint(j: &solo12_model::Joint) -> JointPage {
    let (kind, axis) = match j.kind {
        JointKind::FreeFlyer => ("free", [0.0; 3]),
        JointKind::Revolute { axis } => ("revolute", [axis.x, axis.y, axis.z]),
        JointKind::Prismatic { axis } => ("prismatic", [axis.x, axis.y, axis.z]),
    };
    let (position, quaternion) = pose(&j.placement);
    JointPage {
        name: j.name.clone(),
        kind,
        axis,
        parent: j.parent.map_or(-1, |p| p as i64),
        iq: j.idx_q,
        position,
        quaternion,
    }
}

/// Translation and unit quaternion `[x, y, z, w]` of a placement.
fn pose(p: &Placement) -> ([f64; 3], [f64; 4]) {
    (
        [p.translation.x, p.translation.y, p.translation.z],
        quaternion(&p.rotation),
    )
}

fn quaternion(r: &Matrix3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    [q.i, q.j, q.k, q.w]
}

/// What the page draws of `link`: its visuals; or, when one of them is a mesh the page cannot
/// draw (a file missing under `folder`, or not STL), its collision geometry, with its own
/// undrawable meshes left out. Robot descriptions often ship their collision meshes (or
/// primitives) without their visual meshes. Every undrawable mesh is listed in
/// `meshes.missing`.
fn link_visuals(
    link: &urdf_rs::Link,
    materials: &[urdf_rs::Material],
    folder: &Path,
    meshes: &mut MeshFiles,
) -> Result<Vec<VisualPage>, ExperimentError> {
    let visuals_drawable = link.visual.iter().all(|v| drawable(&v.geometry, folder));
    let geometries = link.visual.iter().map(|v| &v.geometry);
    for g in geometries.chain(link.collision.iter().map(|c| &c.geometry)) {
        if let urdf_rs::Geometry::Mesh { filename, .. } = g
            && !drawable(g, folder)
            && !meshes.missing.contains(filename)
        {
            meshes.missing.push(filename.clone());
        }
    }
    if visuals_drawable {
        return link
            .visual
            .iter()
            .map(|v| {
                let color = visual_color(v, materials);
                visual(&v.geometry, &v.origin, color, folder, meshes)
            })
            .collect();
    }
    link.collision
        .iter()
        .filter(|c| drawable(&c.geometry, folder))
        .map(|c| visual(&c.geometry, &c.origin, DEFAULT_COLOR, folder, meshes))
        .collect()
}

/// Whether the page can draw `geometry`: a primitive, or an STL mesh found under `folder`.
fn drawable(geometry: &urdf_rs::Geometry, folder: &Path) -> bool {
    match geometry {
        urdf_rs::Geometry::Mesh { filename, .. } => {
            let path = resolve(filename, folder);
            let stl = path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
            stl && path.is_file()
        }
        _ => true,
    }
}

/// A visual's colour: its own, or its named material's, or grey.
fn visual_color(v: &urdf_rs::Visual, materials: &[urdf_rs::Material]) -> [f64; 4] {
    v.material
        .as_ref()
        .and_then(|m| {
            m.color.as_ref().map(|c| c.rgba.0).or_else(|| {
                let named = materials.iter().find(|n| n.name == m.name)?;
                named.color.as_ref().map(|c| c.rgba.0)
            })
        })
        .unwrap_or(DEFAULT_COLOR)
}

fn visual(
    geometry: &urdf_rs::Geometry,
    origin: &urdf_rs::Pose,
    color: [f64; 4],
    folder: &Path,
    meshes: &mut MeshFiles,
) -> Result<VisualPage, ExperimentError> {
    let shape = match geometry {
        urdf_rs::Geometry::Mesh { filename, scale } => Shape::Mesh {
            mesh: meshes.index(filename, folder)?,
            scale: scale.as_ref().map_or([1.0; 3], |s| s.0),
        },
        urdf_rs::Geometry::Box { size } => Shape::Box { size: size.0 },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
    };
    let [roll, pitch, yaw] = origin.rpy.0;
    // URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), as nalgebra's Euler angles.
    let rotation = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    Ok(VisualPage {
        shape,
        position: origin.xyz.0,
        quaternion: [rotation.i, rotation.j, rotation.k, rotation.w],
        color,
    })
}

/// The mesh files of a robot, each read and packed once.
#[derive(Default)]
struct MeshFiles {
    paths: Vec<PathBuf>,
    pages: Vec<MeshPage>,
    /// Mesh file names the page cannot draw.
    missing: Vec<String>,
}

impl MeshFiles {
    fn index(&mut self, filename: &str, folder: &Path) -> Result<usize, ExperimentError> {
        let path = resolve(filename, folder);
        if let Some(k) = self.paths.iter().position(|p| *p == path) {
            return Ok(k);
        }
        let bytes = std::fs::read(&path).map_err(|e| ExperimentError::io(&path, e))?;
        let name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        self.pages.push(MeshPage {
            name,
            data: deflate_base64(&bytes),
        });
        self.paths.push(path);
        Ok(self.paths.len() - 1)
    }

    /// The first `LICENSE*` file met walking up from each mesh towards `folder`.
    fn licences(&self, folder: &Path) -> Vec<(String, String)> {
        let mut found: Vec<(PathBuf, String)> = Vec::new();
        for path in &self.paths {
            let mut dir = path.parent();
            while let Some(d) = dir {
                if let Some(licence) = licence_in(d) {
                    if !found.iter().any(|(p, _)| *p == licence.0) {
                        found.push(licence);
                    }
                    break;
                }
                if d == folder {
                    break;
                }
                dir = d.parent();
            }
        }
        found
            .into_iter()
            .enumerate()
            .map(|(k, (_, text))| (format!("meshes-LICENSE-{k}.txt"), text))
            .collect()
    }
}

fn licence_in(dir: &Path) -> Option<(PathBuf, String)> {
    let entries = std::fs::read_dir(dir).ok()?;
    let mut names: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("LICENSE"))
        })
        .collect();
    names.sort();
    let path = names.into_iter().next()?;
    let text = std::fs::read_to_string(&path).ok()?;
    Some((path, text))
}

/// A mesh file name of a URDF as a path: relative names under `folder`; `package://` and
/// `file://` names by the longest tail of their path that exists under `folder` (the whole
/// path when none does, so that the error names it).
fn resolve(filename: &str, folder: &Path) -> PathBuf {
    let Some(rest) = filename
        .strip_prefix("package://")
        .or_else(|| filename.strip_prefix("file://"))
    else {
        return folder.join(filename);
    };
    let parts: Vec<&str> = rest.split('/').filter(|p| !p.is_empty()).collect();
    (0..parts.len())
        .map(|k| folder.join(parts[k..].join("/")))
        .find(|p| p.is_file())
        .unwrap_or_else(|| PathBuf::from(rest))
}

/// The world position of link `name` at configuration `q` (solo12-model's kinematics).
pub(super) fn link_position(
    model: &Model,
    data: &mut solo12_model::Data,
    name: &str,
    q: &[f64],
) -> Option<Vector3<f64>> {
    let frame = model.frame_id(name).ok()?;
    let kinematics = solo12_model::forward_kinematics(model, data, q).ok()?;
    kinematics
        .frame_placement(frame)
        .ok()
        .map(|p| p.translation)
}
