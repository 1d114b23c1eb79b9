//! The Solo12 preset of the gait generators: Solo12's feet, standing footholds, CoM height and
//! foot radius, and the walk and jump settings of the paper's Solo12 experiments.
//!
//! Solo12 standing (SRDF `standing`, base 0.235 m up, legs at ±0.8 / ∓1.6 rad) has its CoM
//! 0.2125 m above the ground and its foot balls (radius 0.016 m) on the ground at
//! `(±0.1946, ±0.16891, 0)` around the CoM's ground projection. Its legs (2.7 N·m motors,
//! 2.5 kg robot) reach about 0.22 m horizontally from under the hips at standing height (leg
//! length limit 0.3 m, hips 0.2 m up), so steps of up to [`MAX_STEP_LENGTH`](super::MAX_STEP_LENGTH) keep a margin, and
//! they push the body to 1.5 m/s horizontally in a few tenths of a second, so a 0.2 s flight
//! covers up to [`MAX_JUMP_DISTANCE`](super::MAX_JUMP_DISTANCE).
//!
//! ```
//! use centroidal_dynamics::gait::{StaticWalk, solo12};
//!
//! let walk = StaticWalk::new(solo12::walk_settings(), solo12::footholds())?;
//! assert_eq!(walk.footholds().names()[0], solo12::FOOT_NAMES[0]);
//! # Ok::<(), centroidal_dynamics::CentroidalError>(())
//! ```

use nalgebra::Vector3;

use super::{
    FootPairing, Footholds, JumpSettings, MAX_STRIDE_LENGTH, PLAN_DT, TwoBeatSettings, WalkSettings,
};

/// Solo12's foot frames, in the workspace's foot order (the order of the contact plans built
/// from [`footholds`]).
pub const FOOT_NAMES: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];

/// `|x|`, `|y|` of Solo12's standing footholds relative to the CoM's ground projection (m).
pub const FOOTHOLD: [f64; 2] = [0.1946, 0.16891];

/// Solo12's CoM height above the ground when standing (m).
pub const COM_HEIGHT: f64 = 0.2125;

/// Solo12's foot ball radius (m): the foot frame (ball centre) is this far above the ground
/// contact point. Equal to `solo12_model::solo12::FOOT_RADIUS`.
pub const FOOT_RADIUS: f64 = 0.016;

/// Solo12 standing: [`FOOT_NAMES`] at `(±0.1946, ±0.16891, 0)` (front +x, left +y, ground
/// points), swinging front left, hind right, front right, hind left.
#[must_use]
pub fn footholds() -> Footholds {
    let [x, y] = FOOTHOLD;
    let signs = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];
    let names = FOOT_NAMES.iter().map(|n| (*n).to_owned()).collect();
    let positions = signs
        .iter()
        .map(|(sx, sy)| Vector3::new(sx * x, sy * y, 0.0))
        .collect();
    // FL, HR, FR, HL in the order FL FR HL HR.
    Footholds::from_parts_unchecked(names, positions, vec![0, 3, 1, 2])
}

/// The static walk of the paper's Solo12 experiments: steps of 0.06 m, swing apex 0.05 m,
/// stance 0.1 s, swing 0.25 s, final stance 0.1 s (14.1 s for 10 cycles), at
/// [`COM_HEIGHT`], friction 0.5 (momentumopt's Solo12 setting), on the 0.01 s grid.
#[must_use]
pub fn walk_settings() -> WalkSettings {
    WalkSettings {
        step_length: 0.06,
        swing_height: 0.05,
        stance_duration: 0.1,
        swing_duration: 0.25,
        final_stance: 0.1,
        com_height: COM_HEIGHT,
        friction: 0.5,
        dt: PLAN_DT,
    }
}

/// The jumps of the paper's Solo12 experiments: 0.1 m each, flight 0.2 s (a ballistic rise of
/// `g T²/8 ≈ 0.05` m, lift-off at `g T/2 ≈ 1` m/s: about 36 N of total push over 0.1 m of leg
/// extension, well within Solo12's torques), ground phase 0.8 s, final stance 1.0 s (11.0 s
/// for 10 jumps), foot apex 0.05 m, at [`COM_HEIGHT`], friction 0.5, on the 0.01 s grid.
#[must_use]
pub fn jump_settings() -> JumpSettings {
    JumpSettings {
        distance: 0.1,
        flight_duration: 0.2,
        ground_duration: 0.8,
        final_stance: 1.0,
        swing_height: 0.05,
        com_height: COM_HEIGHT,
        friction: 0.5,
        dt: PLAN_DT,
    }
}

/// Solo12's trot at 0.5 m/s: strides of 0.2 m in cycles of 0.4 s (a 0.1 s four-feet stance,
/// then a 0.1 s swing of one diagonal pair, twice), swing apex 0.05 m, 0.2 s of stance
/// before the first cycle and 0.3 s after the last, at [`COM_HEIGHT`], friction 0.5, on the
/// 0.01 s grid. Ten cycles last 4.5 s.
#[must_use]
pub fn trot_settings() -> TwoBeatSettings {
    TwoBeatSettings {
        pairing: FootPairing::Trot,
        stride_length: 0.2,
        swing_height: 0.05,
        stance_duration: 0.1,
        swing_duration: 0.1,
        initial_stance: 0.2,
        final_stance: 0.3,
        com_height: COM_HEIGHT,
        friction: 0.5,
        dt: PLAN_DT,
    }
}

/// Solo12's pace at 0.375 m/s: lateral pairs, strides of 0.12 m in cycles of 0.32 s (0.1 s
/// stance, 0.06 s swing): a pair balances on a side's support line only briefly.
#[must_use]
pub fn pace_settings() -> TwoBeatSettings {
    TwoBeatSettings {
        pairing: FootPairing::Pace,
        stride_length: 0.12,
        swing_duration: 0.06,
        ..trot_settings()
    }
}

/// Solo12's bound at 0.375 m/s: fore and aft pairs, strides of 0.12 m in cycles of 0.32 s
/// (0.1 s stance, 0.06 s swing).
#[must_use]
pub fn bound_settings() -> TwoBeatSettings {
    TwoBeatSettings {
        pairing: FootPairing::Bound,
        stride_length: 0.12,
        swing_duration: 0.06,
        ..trot_settings()
    }
}

/// The two-beat preset of `pairing`: [`trot_settings`], [`pace_settings`] or
/// [`bound_settings`].
#[must_use]
pub fn two_beat_settings(pairing: FootPairing) -> TwoBeatSettings {
    match pairing {
        FootPairing::Trot => trot_settings(),
        FootPairing::Pace => pace_settings(),
        FootPairing::Bound => bound_settings(),
    }
}

/// The two-beat preset of `pairing` for a robot of standing CoM height `com_height` (m),
/// scaled by dynamic similarity (equal Froude numbers, Alexander's scaling of legged gaits):
/// lengths by `λ = com_height / COM_HEIGHT`, durations by `√λ` on the grid `dt` (at least one
/// step), strides at most [`MAX_STRIDE_LENGTH`], swing apexes at most 0.2 m. Solo12
/// (`λ = 1`) gets its presets.
#[must_use]
pub fn scaled_two_beat_settings(pairing: FootPairing, com_height: f64) -> TwoBeatSettings {
    let preset = two_beat_settings(pairing);
    let scale = com_height / COM_HEIGHT;
    if scale == 1.0 {
        return preset;
    }
    let time = |t: f64| {
        let steps = (t * scale.sqrt() / preset.dt).round();
        if t == 0.0 {
            0.0
        } else {
            steps.max(1.0) * preset.dt
        }
    };
    TwoBeatSettings {
        stride_length: (preset.stride_length * scale).min(MAX_STRIDE_LENGTH),
        swing_height: (preset.swing_height * scale).min(0.2),
        stance_duration: time(preset.stance_duration),
        swing_duration: time(preset.swing_duration),
        initial_stance: time(preset.initial_stance),
        final_stance: time(preset.final_stance),
        com_height,
        ..preset
    }
}
