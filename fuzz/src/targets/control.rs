//! Extreme states and targets into the differential IK's step and the whole-body
//! controller's tick.

use centroidal_dynamics::{CentroidalTarget, FootReference, TrackingReference, Wrench};
use diff_ik::{DiffIk, FootTarget, IkSettings, StepTargets};
use solo12_model::Solo12;
use wbc::{Command, WholeBodyController};

use super::values::{Values, nominal_control};
use super::{InputKind, Target, setup_error};
use crate::failure::{Failure, check_finite};
use crate::states::decode;

/// Values in a control input: `q`, `v`, the reference (14, then 6 or 3), 7 per foot.
fn control_len(solo: &Solo12, extra: usize) -> usize {
    solo.model.nq() + solo.model.nv() + 14 + extra + 7 * solo.feet.len()
}

/// `DiffIk::step` (default settings) from a random state towards random targets, then the
/// linearization, the centroidal state and the foot positions of the state it wrote.
pub(super) struct Ik {
    solo: Solo12,
    template: DiffIk,
}

impl Ik {
    pub(super) fn new() -> Result<Self, String> {
        let solo = Solo12::new().map_err(|e| setup_error("Solo12", e))?;
        let template =
            DiffIk::solo12(IkSettings::default()).map_err(|e| setup_error("DiffIk", e))?;
        Ok(Self { solo, template })
    }
}

impl Target for Ik {
    fn kind(&self) -> InputKind {
        InputKind::State(nominal_control(&self.solo, 3))
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let x = decode(input, control_len(&self.solo, 3));
        let mut r = Values::new(&x);
        let mut q = r.take(self.solo.model.nq());
        let mut v = r.take(self.solo.model.nv());
        let centroidal = CentroidalTarget {
            time: r.scalar(),
            com: r.vec3(),
            linear_momentum: r.vec3(),
            angular_momentum: r.vec3(),
        };
        let base_orientation = r.quaternion();
        let base_angular_velocity = r.vec3();
        let feet: Vec<FootTarget> = (0..self.solo.feet.len())
            .map(|_| FootTarget {
                position: r.vec3(),
                velocity: r.vec3(),
                in_contact: r.flag(),
            })
            .collect();
        let targets = StepTargets {
            centroidal,
            base_orientation,
            base_angular_velocity,
            feet: &feet,
        };
        let mut ik = self.template.clone();
        if let Ok(report) = ik.step(&targets, &mut q, &mut v) {
            let call = "DiffIk::step";
            check_finite(call, "q", &q)?;
            check_finite(call, "v", &v)?;
            let scalars = [
                report.damping,
                report.max_foot_error,
                report.com_error,
                report.orientation_error,
            ];
            check_finite(call, "report", &scalars)?;
            check_finite(call, "report.start.com", report.start.com.as_slice())?;
            check_linearization(&mut ik, &q, &v)?;
        }
        Ok(())
    }
}

fn check_linearization(ik: &mut DiffIk, q: &[f64], v: &[f64]) -> Result<(), Failure> {
    if let Ok(state) = ik.centroidal_state(q, v) {
        let call = "DiffIk::centroidal_state";
        check_finite(call, "com", state.com.as_slice())?;
        check_finite(call, "linear momentum", state.linear_momentum.as_slice())?;
        check_finite(call, "angular momentum", state.angular_momentum.as_slice())?;
    }
    let mut feet = vec![nalgebra::Vector3::zeros(); ik.feet().len()];
    if ik.foot_positions(q, &mut feet).is_ok() {
        check_finite("DiffIk::foot_positions", "positions", feet.iter().flatten())?;
    }
    if let Ok(lin) = ik.linearize(q, v) {
        check_finite("DiffIk::linearize", "momentum", lin.momentum.as_slice())?;
        check_finite("DiffIk::linearize", "com", lin.com.as_slice())?;
    }
    Ok(())
}

/// `WholeBodyController::tick` (default settings) at a random measured state and reference,
/// after `hold_reference` of the measured `q`.
pub(super) struct Wbc {
    solo: Solo12,
    template: WholeBodyController,
}

impl Wbc {
    pub(super) fn new() -> Result<Self, String> {
        let solo = Solo12::new().map_err(|e| setup_error("Solo12", e))?;
        let template =
            WholeBodyController::solo12().map_err(|e| setup_error("WholeBodyController", e))?;
        Ok(Self { solo, template })
    }
}

impl Target for Wbc {
    fn kind(&self) -> InputKind {
        InputKind::State(nominal_control(&self.solo, 6))
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let x = decode(input, control_len(&self.solo, 6));
        let mut r = Values::new(&x);
        let q = r.take(self.solo.model.nq());
        let v = r.take(self.solo.model.nv());
        let reference = TrackingReference {
            time: r.scalar(),
            com: r.vec3(),
            linear_momentum: r.vec3(),
            angular_momentum: r.vec3(),
            base_orientation: r.quaternion(),
            wrench: Wrench {
                force: r.vec3(),
                moment: r.vec3(),
            },
            feet: (0..self.solo.feet.len())
                .map(|_| FootReference {
                    position: r.vec3(),
                    velocity: r.vec3(),
                    in_contact: r.flag(),
                })
                .collect(),
        };
        let mut wbc = self.template.clone();
        if let Ok(hold) = wbc.hold_reference(&q) {
            check_finite("hold_reference", "com", hold.com.as_slice())?;
            let feet = hold.feet.iter().flat_map(|f| f.position.iter());
            check_finite("hold_reference", "feet", feet)?;
        }
        match wbc.tick(&q, &v, &reference) {
            Ok(command) => check_command(command),
            Err(_) => Ok(()),
        }
    }
}

fn check_command(c: &Command) -> Result<(), Failure> {
    let call = "WholeBodyController::tick";
    check_finite(call, "torques", &c.torques)?;
    check_finite(
        call,
        "desired wrench force",
        c.desired_wrench.force.as_slice(),
    )?;
    check_finite(
        call,
        "desired wrench moment",
        c.desired_wrench.moment.as_slice(),
    )?;
    check_finite(call, "slack force", c.slack.force.as_slice())?;
    check_finite(call, "slack moment", c.slack.moment.as_slice())?;
    check_finite(call, "forces", c.forces.iter().flatten())?;
    check_finite(call, "com", c.com.as_slice())?;
    check_finite(call, "com error", c.com_error.as_slice())?;
    check_finite(call, "orientation error", c.orientation_error.as_slice())?;
    check_finite(call, "feet", c.feet.iter().flatten())
}
