//! Joint-torque limits: clamping a torque vector to symmetric effort limits and the report of
//! what was clamped, shared by the controllers that produce torques and the simulators that
//! apply them.

use serde::{Deserialize, Serialize};

/// Which joint torques were clamped to their effort limit, and by how much.
///
/// ```
/// use centroidal_dynamics::TorqueClamp;
///
/// let mut tau = [1.0, -3.5, 2.0];
/// let clamp = TorqueClamp::apply(&mut tau, &[2.7, 2.7, 2.7]);
/// assert_eq!(tau, [1.0, -2.7, 2.0]);
/// assert_eq!((clamp.mask, clamp.count), (0b010, 1));
/// assert!((clamp.max_excess - 0.8).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TorqueClamp {
    /// Bit `j` is set when joint `j` (actuated-joint order, up to 64) was clamped.
    pub mask: u64,
    /// Number of clamped joints.
    pub count: usize,
    /// The largest `|τ_requested| − limit` among them (N·m), 0 when none.
    pub max_excess: f64,
}

impl TorqueClamp {
    /// Clamps each `torques[j]` to `[−limits[j], limits[j]]` in place and reports which were
    /// clamped. Pairs beyond the shorter slice are left alone; joints past the 64th are counted
    /// but have no bit in [`mask`](Self::mask).
    #[inline]
    pub fn apply(torques: &mut [f64], limits: &[f64]) -> Self {
        let mut report = Self::default();
        for (j, (t, &limit)) in torques.iter_mut().zip(limits).enumerate() {
            let clamped = t.clamp(-limit, limit);
            if clamped != *t {
                report.count += 1;
                if j < 64 {
                    report.mask |= 1 << j;
                }
                report.max_excess = report.max_excess.max(t.abs() - limit);
            }
            *t = clamped;
        }
        report
    }

    /// Whether any torque was clamped.
    #[must_use]
    pub fn any(&self) -> bool {
        self.count > 0
    }
}

#[cfg(test)]
mod tests {
    use super::TorqueClamp;

    #[test]
    fn within_limits_nothing_changes() {
        let mut tau = [0.5, -2.7, 2.7];
        let clamp = TorqueClamp::apply(&mut tau, &[2.7; 3]);
        assert_eq!(tau, [0.5, -2.7, 2.7]);
        assert_eq!(clamp, TorqueClamp::default());
        assert!(!clamp.any());
    }

    #[test]
    fn reports_every_clamped_joint_and_the_largest_excess() {
        let mut tau = [5.0, 0.0, -4.0, 1.0];
        let clamp = TorqueClamp::apply(&mut tau, &[2.0, 2.0, 3.0, 0.5]);
        assert_eq!(tau, [2.0, 0.0, -3.0, 0.5]);
        assert_eq!(clamp.mask, 0b1101);
        assert_eq!(clamp.count, 3);
        assert_eq!(clamp.max_excess, 3.0);
    }
}
