//! Footholds that adapt to the measured state: the capture-point step, bounded by the legs'
//! reach and the ground's friction.
//!
//! A foot in swing toward a foothold `p` of the contact plan (touchdown at `t_td`) steps instead
//! at `p + δ`, with the horizontal capture-point offset of the CoM velocity error (Raibert's
//! velocity term, in the form of Pratt et al.'s capture point, "Capture Point: A Step toward
//! Humanoid Push Recovery", 2006):
//!
//! ```text
//! δ = k (ċ − ċ_nom) / ω,    ω = √(g / h)
//! ```
//!
//! `ċ` the measured CoM velocity, `ċ_nom` the nominal one at the same instant, `h` the CoM's
//! height above the foothold, `k` the gain ([`FootholdRule::gain`]). The moved foothold is then
//! kept where the leg reaches and the ground holds, at the CoM predicted for touchdown: moved
//! horizontally by `ċ (t_td − t)`, at the nominal plan's height at touchdown (in flight the
//! CoM falls; the plan's height is where it lands), world axes:
//!
//! - **reach**: within the leg length `L` of the hip at touchdown, `c_td + R_z(ψ) o_hip` (the
//!   optimizer's reach ball, [`kinodynamic_opt::reach_limits`]), shrunk by
//!   [`FootholdRule::reach_margin`]: on the ground plane, a disc around the hip's projection;
//! - **friction**: a bound on the step's size from the friction cone, `|δ| ≤ μ_s h` (the
//!   inverted pendulum's horizontal force `m ω² δ` for an offset `δ` against the weight
//!   `m g`: the extra horizontal force the moved step asks of the ground), with `μ_s` the
//!   friction coefficient times [`FootholdRule::friction_margin`]: a disc around the plan's
//!   foothold. It is a heuristic: the force the ground gives depends on the CoM's offset from
//!   the foothold, which the plan sets.
//!
//! The foothold is the point of both discs nearest to `p + δ` (the Euclidean projection onto
//! their intersection, exact: inside both, on one circle, or at a corner where the circles
//! cross). When the discs do not meet, no foothold is reachable and holdable: the rule keeps
//! the plan's and says so ([`Foothold::Infeasible`]).

use nalgebra::{Rotation3, Vector2, Vector3};

/// The rule's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootholdRule {
    /// Gain `k` of the capture-point offset (1: the capture point itself).
    pub gain: f64,
    /// Gravity's magnitude `g` (m/s²).
    pub gravity: f64,
    /// The leg length `L` of the reach ball (m).
    pub leg_length: f64,
    /// The fraction of `L` the foothold keeps from the ball's edge, in (0, 1).
    pub reach_margin: f64,
    /// The ground's friction coefficient `μ`.
    pub friction: f64,
    /// The fraction of `μ` the foothold uses, in (0, 1].
    pub friction_margin: f64,
    /// A foot this close to touchdown (s) keeps its foothold: its swing can no longer reach
    /// another.
    pub freeze_before_touchdown: f64,
}

/// Where one foot steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Foothold {
    /// The moved foothold (world, m), reachable and holdable.
    Moved(Vector3<f64>),
    /// No foothold is both: the plan's is kept.
    Infeasible,
}

/// The measured and nominal motion of the CoM at one instant (world axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComMotion {
    /// Measured CoM position (m).
    pub position: Vector3<f64>,
    /// Measured CoM velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Nominal CoM velocity at the same instant (m/s).
    pub nominal_velocity: Vector3<f64>,
    /// The robot's heading `ψ` (rad), which turns the hip offsets onto world axes.
    pub yaw: f64,
    /// The nominal plan's CoM height at the touchdown (m, world z).
    pub touchdown_height: f64,
}

impl FootholdRule {
    /// The foothold of a foot whose hip sits at `hip_offset` from the CoM (robot frame),
    /// swinging toward the plan's foothold `planned` (world) with touchdown in
    /// `time_until_touchdown` seconds.
    #[must_use]
    pub fn foothold(
        &self,
        com: &ComMotion,
        hip_offset: &Vector3<f64>,
        planned: &Vector3<f64>,
        time_until_touchdown: f64,
    ) -> Foothold {
        let mut c_td = com.position + com.velocity * time_until_touchdown.max(0.0);
        c_td.z = com.touchdown_height;
        let height = c_td.z - planned.z;
        if height.is_nan() || height <= 0.0 {
            return Foothold::Infeasible;
        }
        let omega = (self.gravity / height).sqrt();
        let error = com.velocity - com.nominal_velocity;
        let wanted = planned.xy() + self.gain * error.xy() / omega;
        let hip = c_td + Rotation3::from_axis_angle(&Vector3::z_axis(), com.yaw) * hip_offset;
        let reach = self.leg_length * (1.0 - self.reach_margin);
        let reach_sq = reach * reach - (hip.z - planned.z).powi(2);
        let friction = Disc {
            center: planned.xy(),
            radius: self.friction * self.friction_margin * height,
        };
        if reach_sq <= 0.0 {
            return Foothold::Infeasible;
        }
        let reach = Disc {
            center: hip.xy(),
            radius: reach_sq.sqrt(),
        };
        match project_onto_both(&wanted, &reach, &friction) {
            Some(p) => Foothold::Moved(Vector3::new(p.x, p.y, planned.z)),
            None => Foothold::Infeasible,
        }
    }
}

/// A closed disc of the ground plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Disc {
    pub(crate) center: Vector2<f64>,
    pub(crate) radius: f64,
}

impl Disc {
    /// Whether `p` lies in the disc, to `1e-12` m.
    pub(crate) fn contains(&self, p: &Vector2<f64>) -> bool {
        (p - self.center).norm() <= self.radius + 1e-12
    }

    /// The point of the disc nearest to `p`.
    fn project(&self, p: &Vector2<f64>) -> Vector2<f64> {
        let d = p - self.center;
        let n = d.norm();
        if n <= self.radius {
            *p
        } else {
            self.center + d * (self.radius / n)
        }
    }

    /// The points where this disc's circle crosses `other`'s (none, or two, possibly equal).
    fn crossings(&self, other: &Disc) -> Option<[Vector2<f64>; 2]> {
        let d = other.center - self.center;
        let dist = d.norm();
        if dist == 0.0 || dist > self.radius + other.radius {
            return None;
        }
        let along =
            (dist * dist + self.radius * self.radius - other.radius * other.radius) / (2.0 * dist);
        let across_sq = self.radius * self.radius - along * along;
        if across_sq < 0.0 {
            return None;
        }
        let (u, across) = (d / dist, across_sq.sqrt());
        let normal = Vector2::new(-u.y, u.x);
        let base = self.center + u * along;
        Some([base + normal * across, base - normal * across])
    }
}

/// The Euclidean projection of `p` onto the intersection of two discs, `None` if they do not
/// meet. The projection onto an intersection of two convex sets lies inside both, on one
/// set's boundary inside the other, or at a crossing of both boundaries.
pub(crate) fn project_onto_both(p: &Vector2<f64>, a: &Disc, b: &Disc) -> Option<Vector2<f64>> {
    if a.contains(p) && b.contains(p) {
        return Some(*p);
    }
    let on_a = a.project(p);
    let on_b = b.project(p);
    let mut best: Option<Vector2<f64>> = None;
    let mut consider = |q: Vector2<f64>| {
        if a.contains(&q) && b.contains(&q) && best.is_none_or(|x| (x - p).norm() > (q - p).norm())
        {
            best = Some(q);
        }
    };
    consider(on_a);
    consider(on_b);
    if let Some(points) = a.crossings(b) {
        points.into_iter().for_each(&mut consider);
    }
    best
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn rule() -> FootholdRule {
        FootholdRule {
            gain: 1.0,
            gravity: 9.81,
            leg_length: 0.3,
            reach_margin: 0.05,
            friction: 0.8,
            friction_margin: 0.8,
            freeze_before_touchdown: 0.03,
        }
    }

    fn com(velocity: Vector3<f64>) -> ComMotion {
        ComMotion {
            position: Vector3::new(0.0, 0.0, 0.22),
            velocity,
            nominal_velocity: Vector3::zeros(),
            yaw: 0.0,
            touchdown_height: 0.22,
        }
    }

    #[test]
    fn no_velocity_error_keeps_the_plan() {
        let planned = Vector3::new(0.19, 0.14, 0.0);
        let hip = Vector3::new(0.19, 0.14, 0.0);
        let got = rule().foothold(&com(Vector3::zeros()), &hip, &planned, 0.1);
        assert_eq!(got, Foothold::Moved(planned));
    }

    #[test]
    fn a_small_error_moves_by_the_capture_point_offset() {
        let planned = Vector3::new(0.19, 0.14, 0.0);
        let hip = Vector3::new(0.19, 0.14, 0.0);
        let v = Vector3::new(0.05, 0.0, 0.0);
        let Foothold::Moved(p) = rule().foothold(&com(v), &hip, &planned, 0.0) else {
            panic!("feasible");
        };
        let omega = (9.81_f64 / 0.22).sqrt();
        assert!((p.x - (0.19 + 0.05 / omega)).abs() < 1e-12, "{p}");
        assert_eq!(p.y, 0.14);
    }

    #[test]
    fn random_pushes_give_reachable_holdable_footholds() {
        let r = rule();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut moved, mut infeasible) = (0, 0);
        for _ in 0..20_000 {
            let motion = ComMotion {
                position: Vector3::new(
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.1..0.1),
                    0.22,
                ),
                velocity: Vector3::new(
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-2.0..2.0),
                    0.0,
                ),
                nominal_velocity: Vector3::new(rng.random_range(-0.3..0.3), 0.0, 0.0),
                yaw: rng.random_range(-3.2..3.2),
                touchdown_height: 0.22,
            };
            let hip = Vector3::new(0.19 * [-1.0, 1.0][rng.random_range(0..2)], 0.14, 0.0);
            let planned = Vector3::new(
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.4..0.4),
                0.0,
            );
            let t = rng.random_range(0.0..0.2);
            match r.foothold(&motion, &hip, &planned, t) {
                Foothold::Moved(p) => {
                    moved += 1;
                    let mut c_td = motion.position + motion.velocity * t;
                    c_td.z = motion.touchdown_height;
                    let hip_td =
                        c_td + Rotation3::from_axis_angle(&Vector3::z_axis(), motion.yaw) * hip;
                    assert!((p - hip_td).norm() <= r.leg_length * (1.0 - r.reach_margin) + 1e-9);
                    let offset = (p.xy() - planned.xy()).norm();
                    assert!(offset <= r.friction * r.friction_margin * (c_td.z - p.z) + 1e-9);
                    assert_eq!(p.z, planned.z);
                }
                Foothold::Infeasible => infeasible += 1,
            }
        }
        assert!(
            moved > 1000 && infeasible > 100,
            "{moved} moved, {infeasible} infeasible"
        );
    }

    #[test]
    fn the_projection_is_the_nearest_point_of_both_discs() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..2000 {
            let disc = |rng: &mut ChaCha8Rng| Disc {
                center: Vector2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)),
                radius: rng.random_range(0.05..1.0),
            };
            let (a, b) = (disc(&mut rng), disc(&mut rng));
            let p = Vector2::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0));
            let got = project_onto_both(&p, &a, &b);
            // Brute force on a grid of the plane.
            let mut best: Option<(f64, Vector2<f64>)> = None;
            for i in 0..=400 {
                for j in 0..=400 {
                    let q = Vector2::new(-2.0 + i as f64 * 0.01, -2.0 + j as f64 * 0.01);
                    if a.contains(&q) && b.contains(&q) {
                        let d = (q - p).norm();
                        if best.is_none_or(|(e, _)| d < e) {
                            best = Some((d, q));
                        }
                    }
                }
            }
            match (got, best) {
                (Some(q), Some((d, _))) => {
                    assert!(a.contains(&q) && b.contains(&q));
                    assert!((q - p).norm() <= d + 1e-9, "{q} vs grid {d}");
                }
                (None, Some((d, q))) => panic!("missed {q} at {d}"),
                _ => {}
            }
        }
    }
}
