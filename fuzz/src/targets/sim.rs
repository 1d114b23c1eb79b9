//! Extreme states, torques and pushes into the pure-Rust simulator.

use super::values::Values;
use super::{InputKind, Target, setup_error};
use crate::failure::{Failure, check_finite};
use crate::states::decode;
use legged_sim::{BaseWrench, RustSettings, RustSim, Simulator};

/// Steps taken from each random state.
const STEPS: usize = 3;

/// `set_state`, `set_joint_torques`, `apply_base_wrench`, then a few `step`s of Solo12 in the
/// pure-Rust simulator: the state and the contacts must stay finite.
pub(super) struct Sim {
    template: RustSim,
    standing: Vec<f64>,
}

impl Sim {
    pub(super) fn new() -> Result<Self, String> {
        let template =
            RustSim::solo12(RustSettings::default()).map_err(|e| setup_error("RustSim", e))?;
        let standing = template.q().to_vec();
        Ok(Self { template, standing })
    }
}

impl Target for Sim {
    fn kind(&self) -> InputKind {
        let mut x = self.standing.clone();
        let nv = self.template.nv();
        // At rest, no torque, no force or torque on the base for 10 ms.
        x.extend(std::iter::repeat_n(0.0, nv + (nv - 6) + 6));
        x.push(0.01);
        InputKind::State(x)
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let (nq, nv) = (self.template.nq(), self.template.nv());
        let x = decode(input, nq + nv + (nv - 6) + 7);
        let mut r = Values::new(&x);
        let (q, v, tau) = (r.take(nq), r.take(nv), r.take(nv - 6));
        let wrench = BaseWrench {
            force: r.vec3(),
            torque: r.vec3(),
            duration: r.scalar(),
        };
        let mut sim = self.template.clone();
        if sim.set_state(&q, &v).is_ok() {
            check_state("set_state", &sim)?;
        }
        if sim.set_joint_torques(&tau).is_ok() {
            check_finite("set_joint_torques", "applied torques", sim.joint_torques())?;
        }
        let _ = sim.apply_base_wrench(&wrench);
        for _ in 0..STEPS {
            sim.step();
            check_state("step", &sim)?;
        }
        Ok(())
    }
}

fn check_state(call: &str, sim: &RustSim) -> Result<(), Failure> {
    check_finite(call, "q", sim.q())?;
    check_finite(call, "v", sim.v())?;
    check_finite(call, "time", &[sim.time()])?;
    for c in sim.contacts() {
        check_finite(call, "contact force", c.force.as_slice())?;
        check_finite(call, "contact centre", c.center.as_slice())?;
        check_finite(call, "contact gap", &[c.gap])?;
    }
    Ok(())
}
