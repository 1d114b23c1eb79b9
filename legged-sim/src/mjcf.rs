//! MJCF (MuJoCo's XML model format) generated from a parsed [`Model`], with no meshes.
//!
//! The text is pure data: generating it needs no MuJoCo library, so this module is in the default
//! build; `MujocoSim` (feature `mujoco`) compiles it. The generated model is:
//!
//! - one `<body>` per joint of the model, nested as the joint tree (depth-first, so MuJoCo's
//!   degrees of freedom come in the model's `v` order). A body's frame is its joint's frame: `pos`
//!   and `quat` are the joint placement in the parent joint's frame. Its `<inertial>` is the
//!   merged inertia the joint carries (every fixed link included): `mass`, `pos` = the centre of
//!   mass (the lever) and `fullinertia` = the rotational inertia about the centre of mass on the
//!   body axes;
//! - a `<freejoint>` on the root body (the floating base); `hinge` / `slide` joints with the model's
//!   axes for the others, unlimited, without damping, armature or friction loss;
//! - one sphere `<geom>` of the foot radius per foot frame, in the body of the frame's joint at
//!   the frame placement;
//! - one detection `<geom>` per primitive of [`crate::body_contact::body_colliders`] (the
//!   spheres at the non-foot link origins, the root link's inertia box), of the default class
//!   `body_contact`: `margin` −[`DETECTION_GAP`] and `gap` [`DETECTION_GAP`]. MuJoCo 3.17 lists
//!   a contact in `mjData.contact` when the geoms' distance is below `margin + gap` (here 0: the
//!   geom touches the ground) and makes it a constraint only below `margin`; so these contacts
//!   are listed as inactive (`exclude` 1, no constraint row: no force) down to a penetration of
//!   the gap. Named `<link>_body`. Their mass is none (`inertiafromgeom` false);
//! - the ground plane `z = 0`. The robot's geoms have `contype` 2 and `conaffinity` 1, the
//!   ground 1 and 1: each robot geom collides with the ground and with no other robot geom (no
//!   self-collision, as in [`crate::RustSim`]);
//! - one `<motor>` per actuated joint (gear 1, `ctrlrange` = ± the model's effort limit);
//! - `<option>`: the sub-step, gravity, integrator, friction cone, `impratio`, solver tolerance, and
//!   the contact parameters of [`MujocoSettings`] on the foot geoms (`condim` 3: normal force and
//!   two-dimensional Coulomb friction, no torsional or rolling friction, like [`crate::RustSim`]).
//!
//! Numbers are written in Rust's shortest round-trip form, which MuJoCo parses back exactly: the
//! mass matrix of the compiled model equals `solo12_model::crba` to rounding
//! (`tests/integration/mujoco_model.rs`).

use std::fmt::Write as _;

use centroidal_dynamics::validate::{check_positive, check_range};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use solo12_model::{FrameId, JointKind, Model, Placement};

use crate::body_contact::{BodyCollider, BodyGeometry, BodyShape, body_colliders};
use crate::error::SimError;

/// The `gap` (m) of the detection geoms, and minus their `margin`: their contacts with the
/// ground are listed from a zero distance on and become active (a constraint with a force) only
/// beyond this penetration, which no simulated fall reaches.
pub const DETECTION_GAP: f64 = 10.0;

/// MuJoCo's friction cone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cone {
    /// The exact (elliptic) cone ‖F_t‖ ≤ μ F_n, the cone of [`crate::RustSim`].
    Elliptic,
    /// MuJoCo's default pyramidal approximation (4 edges for `condim` 3).
    Pyramidal,
}

/// MuJoCo's numerical integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Integrator {
    /// Semi-implicit Euler (`v⁺ = v + h v̇`, then `q⁺ = q ⊕ h v⁺`), the integrator of
    /// [`crate::RustSim`]; first order.
    Euler,
    /// Euler with the velocity derivatives of the smooth forces taken implicitly (MuJoCo's
    /// `implicitfast`). With no joint damping and motor actuators, nearly identical to `Euler`.
    ImplicitFast,
    /// Fourth-order Runge–Kutta (four force evaluations per sub-step).
    Rk4,
}

impl Integrator {
    fn mjcf(self) -> &'static str {
        match self {
            Integrator::Euler => "Euler",
            Integrator::ImplicitFast => "implicitfast",
            Integrator::Rk4 => "RK4",
        }
    }
}

/// Parameters of the MuJoCo backend, written into the generated MJCF. Plain data; checked by
/// [`MujocoSettings::validate`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MujocoSettings {
    /// Control period (s), the time one `step` advances. Default 1e-3 (1 kHz).
    pub period: f64,
    /// MuJoCo steps per control period (MJCF `timestep` = `period / substeps`). Default 1, as in
    /// [`crate::RustSim`]; more shrink the first-order integration error proportionally.
    /// In `[1, MAX_SUBSTEPS]` ([`crate::simulator::MAX_SUBSTEPS`] = 1000); outside it,
    /// validation returns [`SimError::OutOfRange`].
    pub substeps: usize,
    /// Coulomb friction coefficient μ of the feet (the ground's is the same; MuJoCo takes the
    /// larger of the two). Default 0.8, as in [`crate::RustSettings`].
    pub friction: f64,
    /// Contact `solref` = (time constant (s), damping ratio) of MuJoCo's soft contact: a
    /// penetration is removed like a damped spring of that time constant. Default (0.002 s, 1):
    /// critically damped, at the floor MuJoCo enforces at a 1 ms step (time constant ≥ 2 h; MuJoCo
    /// raises smaller values). MuJoCo's default 0.02 s lets Solo12 sink 1.6 mm and its feet creep
    /// 6 mm/s under the standing PD.
    pub solref: [f64; 2],
    /// Contact `solimp` = (d0, dwidth, width, midpoint, power): the constraint impedance grows
    /// from d0 to dwidth over `width` (m) of penetration. Default (0.99, 0.999, 0.001, 0.5, 2),
    /// harder than MuJoCo's (0.9, 0.95, …): the regularisation `R ∝ (1 − d)/d` that makes MuJoCo's
    /// contact soft is about 20× smaller, which brings the resting penetration of Solo12 to a few
    /// µm and its settled height within 0.1 mm of the rigid contact of [`crate::RustSim`].
    pub solimp: [f64; 5],
    /// Ratio of frictional to normal constraint impedance (`impratio`, elliptic cones only).
    /// Default 100: static friction much harder than with MuJoCo's default 1, so that planted feet
    /// creep ~3 µm/s instead of millimetres per second (MuJoCo's soft friction always lets them
    /// creep a little; the Rust backend's static friction is exact).
    pub impratio: f64,
    /// The friction cone. Default [`Cone::Elliptic`], the exact cone of [`crate::RustSim`].
    pub cone: Cone,
    /// The integrator. Default [`Integrator::Euler`] (semi-implicit), as in [`crate::RustSim`].
    pub integrator: Integrator,
    /// Iteration cap of MuJoCo's (Newton) constraint solver. Default 100 (MuJoCo's).
    pub solver_iterations: usize,
    /// Tolerance of the constraint solver. Default 1e-10 (MuJoCo's is 1e-8): the contact forces
    /// are compared with the Rust backend's to far below 1 %.
    pub solver_tolerance: f64,
    /// Divergence bound on every velocity coordinate (m/s or rad/s): a step that exceeds it, yields
    /// a non-finite state or makes MuJoCo report a bad qpos/qvel/qacc is undone and reported as
    /// [`crate::StepStatus::Diverged`]. Default 1e3, as in [`crate::RustSettings`].
    pub max_speed: f64,
    /// The bodies other than the feet checked for ground contact (the detection geoms, no
    /// force). Default [`BodyGeometry::default`], as in [`crate::RustSettings`].
    pub body_geometry: BodyGeometry,
}

impl Default for MujocoSettings {
    fn default() -> Self {
        Self {
            period: 1e-3,
            substeps: 1,
            friction: 0.8,
            solref: [0.002, 1.0],
            solimp: [0.99, 0.999, 0.001, 0.5, 2.0],
            impratio: 100.0,
            cone: Cone::Elliptic,
            integrator: Integrator::Euler,
            solver_iterations: 100,
            solver_tolerance: 1e-10,
            max_speed: 1e3,
            body_geometry: BodyGeometry::default(),
        }
    }
}

impl MujocoSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), SimError> {
        crate::simulator::validate_common(
            self.period,
            self.substeps,
            self.friction,
            self.max_speed,
        )?;
        let bad = |what: &str, reason: &str| {
            Err(SimError::InvalidSetting {
                what: what.to_owned(),
                reason: reason.to_owned(),
            })
        };
        if !(self.solref.iter().all(|x| x.is_finite() && *x > 0.0)) {
            return bad(
                "solref",
                "time constant and damping ratio must be finite and > 0",
            );
        }
        let [d0, dw, width, mid, power] = self.solimp;
        let solimp_ok = 0.0 < d0
            && d0 < 1.0
            && 0.0 < dw
            && dw < 1.0
            && width > 0.0
            && width.is_finite()
            && 0.0 < mid
            && mid < 1.0
            && power >= 1.0
            && power.is_finite();
        if !solimp_ok {
            return bad(
                "solimp",
                "d0, dwidth and midpoint in (0, 1), width > 0, power ≥ 1",
            );
        }
        check_range("impratio", self.impratio, 1.0, f64::INFINITY)?;
        let iterations = self.solver_iterations as f64;
        check_range("solver_iterations", iterations, 1.0, f64::from(i32::MAX))?;
        check_range(
            "solver_tolerance",
            self.solver_tolerance,
            0.0,
            f64::INFINITY,
        )?;
        self.body_geometry.validate()
    }
}

/// Name of the MJCF body of a joint: the URDF link it carries (the first frame on the joint at
/// the identity placement), else the joint's name.
pub fn body_name(model: &Model, joint: usize) -> String {
    model
        .frames()
        .iter()
        .find(|f| f.joint == Some(joint) && is_identity(&f.placement))
        .map(|f| f.name.clone())
        .unwrap_or_else(|| model.joints()[joint].name.clone())
}

/// Name of the MJCF foot geom of the `i`-th foot frame.
pub fn foot_geom_name(model: &Model, foot: FrameId) -> String {
    match model.frames().get(foot.0) {
        Some(f) => format!("{}_sphere", f.name),
        None => format!("foot{}_sphere", foot.0),
    }
}

/// Name of the MJCF detection geom of link `link` (an index in the model's frames).
pub fn body_geom_name(model: &Model, link: usize) -> String {
    match model.frames().get(link) {
        Some(f) => format!("{}_body", f.name),
        None => format!("link{link}_body"),
    }
}

fn is_identity(p: &Placement) -> bool {
    p.translation.norm() == 0.0 && p.rotation == Matrix3::identity()
}

/// The MJCF of a floating-base `model` with sphere feet of `foot_radius` centred on the frames
/// `feet`, on the ground plane `z = 0`, with the options and contact parameters of `settings`.
///
/// Errors: invalid settings or radius, a model without a free-flyer root (or with a non-identity
/// root placement), unknown foot frames, or feet fixed to the world.
pub fn mjcf(
    model: &Model,
    feet: &[FrameId],
    foot_radius: f64,
    settings: &MujocoSettings,
) -> Result<String, SimError> {
    settings.validate()?;
    check_positive("foot_radius", foot_radius)?;
    crate::rust_backend::check_floating(model)?;
    if !is_identity(&model.joints()[0].placement) {
        return Err(SimError::UnsupportedModel {
            reason: "the free-flyer's placement in the world must be the identity".into(),
        });
    }
    let (children, foot_of_joint) = joint_tree(model, feet)?;
    let colliders = body_colliders(model, feet, foot_radius, &settings.body_geometry)?;
    let tree = BodyTree {
        model,
        children: &children,
        feet: &foot_of_joint,
        colliders: &colliders,
        radius: foot_radius,
    };

    let mut s = String::with_capacity(16 * 1024);
    write_header(&mut s, model, settings);
    s.push_str("  <worldbody>\n");
    s.push_str(
        "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"1\" conaffinity=\"1\"/>\n",
    );
    tree.write_body(&mut s, 0, 2);
    s.push_str("  </worldbody>\n  <actuator>\n");
    write_motors(&mut s, model);
    s.push_str("  </actuator>\n</mujoco>\n");
    Ok(s)
}

/// Per joint: its children, and the foot frames it carries.
type JointTree = (Vec<Vec<usize>>, Vec<Vec<FrameId>>);

/// Per joint, its children and the foot frames it carries; the joints must be in depth-first
/// order (MuJoCo's dofs are then in `v` order) and no foot fixed to the world.
fn joint_tree(model: &Model, feet: &[FrameId]) -> Result<JointTree, SimError> {
    let joints = model.joints();
    // Foot geoms per joint.
    let mut foot_of_joint: Vec<Vec<FrameId>> = vec![Vec::new(); joints.len()];
    for &f in feet {
        let frame = model.frame(f)?;
        match frame.joint {
            Some(j) => foot_of_joint[j].push(f),
            None => {
                return Err(SimError::UnsupportedModel {
                    reason: format!("foot frame `{}` is fixed to the world", frame.name),
                });
            }
        }
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); joints.len()];
    for (j, joint) in joints.iter().enumerate().skip(1) {
        if let Some(p) = joint.parent {
            children[p].push(j);
        }
    }
    // Depth-first order must be the model's joint order, so that MuJoCo's dofs are in `v` order.
    let mut order = Vec::with_capacity(joints.len());
    let mut stack = vec![0usize];
    while let Some(j) = stack.pop() {
        order.push(j);
        stack.extend(children[j].iter().rev());
    }
    if order.iter().enumerate().any(|(i, &j)| i != j) {
        return Err(SimError::UnsupportedModel {
            reason: "the joints are not in depth-first order".into(),
        });
    }

    Ok((children, foot_of_joint))
}

/// The model line, the compiler and option elements and the geom defaults.
fn write_header(s: &mut String, model: &Model, settings: &MujocoSettings) {
    let g = model.gravity();
    let h = settings.period / settings.substeps as f64;
    // `write!` into a String cannot fail.
    let _ = writeln!(s, "<mujoco model=\"{}\">", xml(model.name()));
    s.push_str(
        "  <!-- Generated by legged_sim::mjcf from the parsed rigid-body model (no meshes). -->\n",
    );
    s.push_str("  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"false\"/>\n");
    let _ = writeln!(
        s,
        "  <option timestep=\"{}\" gravity=\"{} {} {}\" integrator=\"{}\" cone=\"{}\" impratio=\"{}\" solver=\"Newton\" iterations=\"{}\" tolerance=\"{}\"/>",
        num(h),
        num(g.x),
        num(g.y),
        num(g.z),
        settings.integrator.mjcf(),
        match settings.cone {
            Cone::Elliptic => "elliptic",
            Cone::Pyramidal => "pyramidal",
        },
        num(settings.impratio),
        settings.solver_iterations,
        num(settings.solver_tolerance),
    );
    let [tc, dr] = settings.solref;
    let [i0, i1, i2, i3, i4] = settings.solimp;
    let _ = writeln!(
        s,
        "  <default>\n    <geom condim=\"3\" contype=\"2\" conaffinity=\"1\" friction=\"{} 0 0\" solref=\"{} {}\" solimp=\"{} {} {} {} {}\"/>\n    <default class=\"body_contact\">\n      <geom margin=\"-{}\" gap=\"{}\"/>\n    </default>\n  </default>",
        num(settings.friction),
        num(tc),
        num(dr),
        num(i0),
        num(i1),
        num(i2),
        num(i3),
        num(i4),
        num(DETECTION_GAP),
        num(DETECTION_GAP)
    );
}

/// One motor per joint, limited to ± its effort limit when that is finite.
fn write_motors(s: &mut String, model: &Model) {
    let limits = model.effort_limit();
    for joint in model.joints().iter().skip(1) {
        let limit = limits[joint.idx_v];
        if limit.is_finite() {
            let _ = writeln!(
                s,
                "    <motor name=\"{0}\" joint=\"{0}\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"{1} {2}\"/>",
                xml(&joint.name),
                num(-limit),
                num(limit)
            );
        } else {
            let _ = writeln!(
                s,
                "    <motor name=\"{0}\" joint=\"{0}\" gear=\"1\" ctrllimited=\"false\"/>",
                xml(&joint.name)
            );
        }
    }
}

/// What the bodies of the MJCF are written from: the model, its joint tree, the foot frames
/// and detection primitives per joint, the foot radius.
struct BodyTree<'a> {
    model: &'a Model,
    children: &'a [Vec<usize>],
    feet: &'a [Vec<FrameId>],
    colliders: &'a [BodyCollider],
    radius: f64,
}

impl BodyTree<'_> {
    /// The `<body>` of joint `j` and, nested, its subtree.
    fn write_body(&self, s: &mut String, j: usize, depth: usize) {
        let pad = "  ".repeat(depth);
        let model = self.model;
        let joint = &model.joints()[j];
        let name = xml(&body_name(model, j));
        if j == 0 {
            let _ = writeln!(s, "{pad}<body name=\"{name}\">");
            let _ = writeln!(s, "{pad}  <freejoint name=\"{}\"/>", xml(&joint.name));
        } else {
            let (p, q) = pos_quat(&joint.placement);
            let _ = writeln!(s, "{pad}<body name=\"{name}\" pos=\"{p}\" quat=\"{q}\">");
            let (kind, axis) = match joint.kind {
                JointKind::Revolute { axis } => ("hinge", axis),
                JointKind::Prismatic { axis } => ("slide", axis),
                // Excluded by `check_floating`.
                JointKind::FreeFlyer => ("free", Vector3::z_axis()),
            };
            let _ = writeln!(
                s,
                "{pad}  <joint name=\"{}\" type=\"{kind}\" axis=\"{} {} {}\" limited=\"false\"/>",
                xml(&joint.name),
                num(axis.x),
                num(axis.y),
                num(axis.z)
            );
        }
        write_inertial(s, &pad, &joint.inertia);
        for &f in &self.feet[j] {
            if let Ok(frame) = model.frame(f) {
                let t = frame.placement.translation;
                let _ = writeln!(
                    s,
                    "{pad}  <geom name=\"{}\" type=\"sphere\" size=\"{}\" pos=\"{} {} {}\"/>",
                    xml(&foot_geom_name(model, f)),
                    num(self.radius),
                    num(t.x),
                    num(t.y),
                    num(t.z)
                );
            }
        }
        for c in self.colliders.iter().filter(|c| c.joint == j) {
            write_detection_geom(s, &pad, model, c);
        }
        for &c in &self.children[j] {
            self.write_body(s, c, depth + 1);
        }
        let _ = writeln!(s, "{pad}</body>");
    }
}

/// The `<inertial>` of a body: mass, centre of mass and the inertia about it on the body axes.
fn write_inertial(s: &mut String, pad: &str, inertia: &solo12_model::Inertia) {
    let c = inertia.lever;
    let i = inertia.rotational;
    let _ = writeln!(
        s,
        "{pad}  <inertial mass=\"{}\" pos=\"{} {} {}\" fullinertia=\"{} {} {} {} {} {}\"/>",
        num(inertia.mass),
        num(c.x),
        num(c.y),
        num(c.z),
        num(i[(0, 0)]),
        num(i[(1, 1)]),
        num(i[(2, 2)]),
        num(i[(0, 1)]),
        num(i[(0, 2)]),
        num(i[(1, 2)])
    );
}

/// The detection `<geom>` of a non-foot primitive (class `body_contact`).
fn write_detection_geom(s: &mut String, pad: &str, model: &Model, c: &BodyCollider) {
    let (p, q) = pos_quat(&c.placement);
    let (kind, size) = match c.shape {
        BodyShape::Sphere { radius } => ("sphere", num(radius)),
        BodyShape::Box { half_extents: h } => {
            ("box", format!("{} {} {}", num(h.x), num(h.y), num(h.z)))
        }
    };
    let _ = writeln!(
        s,
        "{pad}  <geom name=\"{}\" class=\"body_contact\" type=\"{kind}\" size=\"{size}\" pos=\"{p}\" quat=\"{q}\"/>",
        xml(&body_geom_name(model, c.link)),
    );
}

fn pos_quat(p: &Placement) -> (String, String) {
    let t = p.translation;
    let q = if p.rotation == Matrix3::identity() {
        UnitQuaternion::identity()
    } else {
        p.quaternion()
    };
    (
        format!("{} {} {}", num(t.x), num(t.y), num(t.z)),
        format!("{} {} {} {}", num(q.w), num(q.i), num(q.j), num(q.k)),
    )
}

/// Shortest round-trip decimal form (exact after parsing).
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:e}")
    }
}

/// Escapes the XML special characters of a name.
fn xml(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for ch in name.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}
