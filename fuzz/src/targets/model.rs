//! Extreme states into the rigid-body algorithms of solo12-model.

use solo12_model::{Data, ReferenceFrame, Solo12};

use super::{InputKind, Target, setup_error};
use crate::failure::{Failure, check_finite};
use crate::states::decode;

fn solo12() -> Result<Solo12, String> {
    Solo12::new().map_err(|e| setup_error("Solo12", e))
}

/// The nominal `[q (19), then `tails` vectors of nv (18) zeros]`: the standing pose at rest.
fn nominal(solo: &Solo12, tails: usize) -> Vec<f64> {
    let mut x = solo.standing.as_slice().to_vec();
    x.extend(std::iter::repeat_n(0.0, tails * solo.model.nv()));
    x
}

/// The pieces of a decoded state: `q`, then vectors of `nv`.
fn split(solo: &Solo12, input: &[u8], tails: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    let (nq, nv) = (solo.model.nq(), solo.model.nv());
    let x = decode(input, nq + tails * nv);
    let q = x[..nq].to_vec();
    let rest = x[nq..].chunks(nv).map(<[f64]>::to_vec).collect();
    (q, rest)
}

/// RNEA, the nonlinear effects, gravity, ABA, CRBA, CCRBA, all terms, the CoM and its
/// Jacobian, the centroidal drift and momentum rate at a random `(q, v, a, τ)`.
pub(super) struct Dynamics {
    solo: Solo12,
    data: Data,
}

impl Dynamics {
    pub(super) fn new() -> Result<Self, String> {
        let solo = solo12()?;
        let data = Data::new(&solo.model);
        Ok(Self { solo, data })
    }
}

impl Target for Dynamics {
    fn kind(&self) -> InputKind {
        InputKind::State(nominal(&self.solo, 3))
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let (q, rest) = split(&self.solo, input, 3);
        let (v, a, tau) = (&rest[0], &rest[1], &rest[2]);
        // A fresh workspace: what one input finds does not depend on the inputs before it.
        self.data = Data::new(&self.solo.model);
        let (m, d) = (&self.solo.model, &mut self.data);
        if let Ok(x) = solo12_model::rnea(m, d, &q, v, a) {
            check_finite("rnea", "tau", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::nonlinear_effects(m, d, &q, v) {
            check_finite("nonlinear_effects", "tau", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::generalized_gravity(m, d, &q) {
            check_finite("generalized_gravity", "tau", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::aba(m, d, &q, v, tau) {
            check_finite("aba", "ddq", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::crba(m, d, &q) {
            check_finite("crba", "mass matrix", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::ccrba(m, d, &q, v) {
            check_finite("ccrba", "centroidal map", x.as_slice())?;
            check_finite("ccrba", "momentum", d.centroidal_momentum().as_slice())?;
        }
        if solo12_model::compute_all_terms(m, d, &q, v).is_ok() {
            check_all_terms(d)?;
        }
        self.run_centroidal(&q, v, a)
    }
}

impl Dynamics {
    fn run_centroidal(&mut self, q: &[f64], v: &[f64], a: &[f64]) -> Result<(), Failure> {
        let (m, d) = (&self.solo.model, &mut self.data);
        if let Ok(x) = solo12_model::center_of_mass(m, d, q) {
            check_finite("center_of_mass", "com", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::jacobian_center_of_mass(m, d, q) {
            check_finite("jacobian_center_of_mass", "jacobian", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::centroidal_drift(m, d, q, v) {
            check_finite("centroidal_drift", "drift", x.as_slice())?;
        }
        if let Ok(x) = solo12_model::centroidal_momentum_rate(m, d, q, v, a) {
            check_finite("centroidal_momentum_rate", "rate", x.as_slice())?;
        }
        Ok(())
    }
}

/// The outputs `compute_all_terms` fills: placements, joint Jacobians, `M`, `b`.
fn check_all_terms(d: &Data) -> Result<(), Failure> {
    let call = "compute_all_terms";
    check_finite(call, "mass matrix", d.mass_matrix().as_slice())?;
    check_finite(call, "nonlinear effects", d.tau().as_slice())?;
    check_finite(call, "joint jacobians", d.joint_jacobians().as_slice())?;
    for p in d.joint_placements() {
        check_finite(call, "joint rotation", p.rotation.as_slice())?;
        check_finite(call, "joint translation", p.translation.as_slice())?;
    }
    Ok(())
}

/// `integrate`, `difference`, `normalize` and the roll-pitch-yaw conversions at random
/// `(q0, q1, v)`.
pub(super) struct Configuration {
    solo: Solo12,
}

impl Configuration {
    pub(super) fn new() -> Result<Self, String> {
        Ok(Self { solo: solo12()? })
    }
}

impl Target for Configuration {
    fn kind(&self) -> InputKind {
        let mut x = nominal(&self.solo, 1);
        x.extend_from_slice(self.solo.standing.as_slice());
        InputKind::State(x)
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let m = &self.solo.model;
        let (nq, nv) = (m.nq(), m.nv());
        let x = decode(input, 2 * nq + nv);
        let (q0, v, q1) = (&x[..nq], &x[nq..nq + nv], &x[nq + nv..]);
        let mut q_out = vec![0.0; nq];
        if solo12_model::integrate(m, q0, v, &mut q_out).is_ok() {
            check_finite("integrate", "q", &q_out)?;
        }
        let mut v_out = vec![0.0; nv];
        if solo12_model::difference(m, q0, q1, &mut v_out).is_ok() {
            check_finite("difference", "v", &v_out)?;
        }
        let mut q = q1.to_vec();
        if solo12_model::normalize(m, &mut q).is_ok() {
            check_finite("normalize", "q", &q)?;
        }
        let quaternion = [q0[3], q0[4], q0[5], q0[6]];
        if let Ok(rpy) = solo12_model::quaternion_to_rpy(quaternion) {
            check_finite("quaternion_to_rpy", "rpy", rpy.as_slice())?;
        }
        let rpy = nalgebra::Vector3::new(v[3], v[4], v[5]);
        if let Ok(quaternion) = solo12_model::rpy_to_quaternion(&rpy) {
            check_finite("rpy_to_quaternion", "quaternion", &quaternion)?;
        }
        Ok(())
    }
}

/// Forward kinematics, the feet's placements and their Jacobians in the three reference
/// frames at a random `q`.
pub(super) struct Kinematics {
    solo: Solo12,
    data: Data,
    jacobian: nalgebra::Matrix6xX<f64>,
}

impl Kinematics {
    pub(super) fn new() -> Result<Self, String> {
        let solo = solo12()?;
        let data = Data::new(&solo.model);
        let jacobian = nalgebra::Matrix6xX::zeros(solo.model.nv());
        Ok(Self {
            solo,
            data,
            jacobian,
        })
    }
}

impl Target for Kinematics {
    fn kind(&self) -> InputKind {
        InputKind::State(nominal(&self.solo, 0))
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let q = decode(input, self.solo.model.nq());
        self.data = Data::new(&self.solo.model);
        let Ok(kin) = solo12_model::forward_kinematics(&self.solo.model, &mut self.data, &q) else {
            return Ok(());
        };
        for &foot in &self.solo.feet {
            if let Ok(p) = kin.frame_placement(foot) {
                check_finite("frame_placement", "rotation", p.rotation.as_slice())?;
                check_finite("frame_placement", "translation", p.translation.as_slice())?;
            }
            for reference in [
                ReferenceFrame::World,
                ReferenceFrame::Local,
                ReferenceFrame::LocalWorldAligned,
            ] {
                if kin
                    .frame_jacobian(foot, reference, &mut self.jacobian)
                    .is_ok()
                {
                    check_finite("frame_jacobian", "jacobian", self.jacobian.as_slice())?;
                }
            }
        }
        Ok(())
    }
}
