//! Forward and inverse kinematics of one NAO leg: six joint angles to the
//! foot pose in the torso frame and back (frames and geometry:
//! [`super::leg_geometry`]).
//!
//! # The inverse, analytically
//!
//! The chain is `hip · R(a, yaw_pitch) · Rx(roll) · Ry(-pitch) · thigh ·
//! Ry(-knee) · shank · Ry(-ankle_pitch) · drop · Rx(ankle_roll) · sole`, with
//! `a` the tilted yaw-pitch axis. Every hip axis passes through the hip
//! centre, so the hip's position seen *from the foot* does not depend on the
//! hip joints. That gives, in order:
//!
//! 1. ankle roll: the hip, seen from the foot's roll axis, lies in the plane
//!    the roll turns; its angle in the foot's y-z plane is the roll;
//! 2. knee: the law of cosines over hip-knee-ankle (the thigh's 5 mm forward
//!    offset enters as a fixed angle);
//! 3. ankle pitch: the angle of the hip-ankle line against the shank-thigh
//!    triangle;
//! 4. hip yaw-pitch: the remaining rotation `R(a, y) · Rx(roll) · Ry(-pitch)`
//!    must keep the hip roll axis (x) perpendicular to the pitch axis, whose
//!    direction is now known: `cos y · n_x + sin y · ((a × x) · n) = 0`;
//! 5. hip roll and the sum of the pitches from that rotation; hip pitch is the
//!    sum minus knee and ankle pitch.
//!
//! Where the equations have two branches (ankle roll ± π, yaw-pitch ± π), the
//! branch inside the joint ranges wins. This is the classic NAO leg solution
//! (as HULKs' `kinematics` crate does it for the real robot); the simulated
//! body differs in the axis signs, the 5 mm knee offset and the 5 mm drop
//! between the ankle axes, all handled exactly here.
//!
//! # The shared hip yaw-pitch
//!
//! Both legs' yaw-pitch joints are one value in practice (the real NAO has
//! one motor; the walk keeps them equal so the hips stay symmetric). With the
//! value fixed a leg has five joints for a six-dimensional pose, so
//! [`solve_leg_with_hip_yaw_pitch`] keeps position and sole orientation
//! (roll and pitch of the sole) exact and gives up the yaw about the sole
//! normal, reporting the yaw it reached. [`solve_legs`] picks the shared
//! value ([`YawPriority`]) and solves both.

use nalgebra::{Rotation3, Unit, Vector3};

use super::leg_geometry::{LegGeometry, Side};
use crate::protocol::{JointId, Joints};

use crate::world::angle::wrap_angle as wrap;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Slack on joint ranges when judging a solution, rad.
const RANGE_SLACK: f64 = 1e-9;

/// The foot frame (see [`super::leg_geometry`]) in the torso frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPose {
    /// Foot frame origin (sole, below the ankle), torso frame, m.
    pub position: Vector3<f64>,
    /// Foot axes in the torso frame.
    pub rotation: Rotation3<f64>,
}

impl FootPose {
    /// A flat foot (axes parallel to the torso's) at `position`, turned by
    /// `yaw` about the vertical.
    pub fn flat(position: Vector3<f64>, yaw: f64) -> FootPose {
        FootPose {
            position,
            rotation: Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
        }
    }
}

/// The six angles of one leg, radians, as the server measures that side's
/// joints (not mirrored: a right hip roll of -0.1 spreads the right leg).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegAngles {
    pub hip_yaw_pitch: f64,
    pub hip_roll: f64,
    pub hip_pitch: f64,
    pub knee_pitch: f64,
    pub ankle_pitch: f64,
    pub ankle_roll: f64,
}

impl LegAngles {
    /// In [`Side::leg_joints`] order.
    pub fn to_array(self) -> [f64; 6] {
        [
            self.hip_yaw_pitch,
            self.hip_roll,
            self.hip_pitch,
            self.knee_pitch,
            self.ankle_pitch,
            self.ankle_roll,
        ]
    }

    pub fn from_array(a: [f64; 6]) -> LegAngles {
        LegAngles {
            hip_yaw_pitch: a[0],
            hip_roll: a[1],
            hip_pitch: a[2],
            knee_pitch: a[3],
            ankle_pitch: a[4],
            ankle_roll: a[5],
        }
    }

    /// The leg's angles read from a joint container.
    pub fn from_joints(side: Side, joints: &Joints<f64>) -> LegAngles {
        LegAngles::from_array(side.leg_joints().map(|j| joints[j]))
    }

    /// Writes the angles into the container's joints of `side`.
    pub fn write_to(self, side: Side, joints: &mut Joints<Option<f64>>) {
        for (j, v) in side.leg_joints().iter().zip(self.to_array()) {
            joints[*j] = Some(v);
        }
    }

    /// Each angle clamped into its joint's range.
    pub fn clamped(self, side: Side) -> LegAngles {
        let mut a = self.to_array();
        for (v, j) in a.iter_mut().zip(side.leg_joints()) {
            let (lo, hi) = j.range();
            *v = v.clamp(lo, hi);
        }
        LegAngles::from_array(a)
    }

    /// The joint furthest outside its range, with its angle, if any.
    pub fn worst_violation(self, side: Side) -> Option<(JointId, f64, f64)> {
        let mut worst: Option<(JointId, f64, f64)> = None;
        for (v, j) in self.to_array().into_iter().zip(side.leg_joints()) {
            let (lo, hi) = j.range();
            let excess = (lo - v).max(v - hi);
            if excess > RANGE_SLACK && worst.is_none_or(|(_, _, e)| excess > e) {
                worst = Some((j, v, excess));
            }
        }
        worst
    }
}

/// Why a foot pose has no solution. Each case carries the nearest solution
/// with every joint clamped into its range, for a caller that prefers a
/// close pose to none (the walk near the edge of its workspace).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum IkError {
    #[error("{side:?} foot out of reach: hip to ankle {distance:.4} m, the leg spans {min:.4}..{max:.4} m")]
    OutOfReach {
        side: Side,
        distance: f64,
        min: f64,
        max: f64,
        clamped: LegAngles,
    },
    #[error("{side:?} foot needs {joint:?} at {angle:.4} rad, outside its range")]
    JointLimit {
        side: Side,
        joint: JointId,
        angle: f64,
        clamped: LegAngles,
    },
    #[error("{side:?} foot: the hip yaw-pitch search did not converge")]
    NoConvergence { side: Side },
}

impl IkError {
    /// The clamped nearest solution, where there is one.
    pub fn clamped(&self) -> Option<LegAngles> {
        match self {
            IkError::OutOfReach { clamped, .. } | IkError::JointLimit { clamped, .. } => {
                Some(*clamped)
            }
            IkError::NoConvergence { .. } => None,
        }
    }
}

/// The hip yaw-pitch axis of `side` in the torso frame (protocol.md §7,
/// scene axis (-0.7071, 0, ∓0.7071) converted).
pub fn hip_yaw_pitch_axis(side: Side) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(
        0.0,
        FRAC_1_SQRT_2,
        -side.sign() * FRAC_1_SQRT_2,
    ))
}

fn rot_x(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), a)
}

fn rot_y(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), a)
}

/// The joint centres of one leg in the torso frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegPoints {
    /// Where the three hip axes meet.
    pub hip: Vector3<f64>,
    /// On the knee axis.
    pub knee: Vector3<f64>,
    /// On the ankle pitch axis.
    pub ankle: Vector3<f64>,
    /// The foot frame.
    pub foot: FootPose,
}

/// Forward kinematics with the points along the leg.
pub fn leg_points(geometry: &LegGeometry, side: Side, angles: &LegAngles) -> LegPoints {
    let g = geometry;
    let hip_rot = Rotation3::from_axis_angle(&hip_yaw_pitch_axis(side), angles.hip_yaw_pitch)
        * rot_x(angles.hip_roll)
        * rot_y(-angles.hip_pitch);
    let knee_rot = hip_rot * rot_y(-angles.knee_pitch);
    let ankle_rot = knee_rot * rot_y(-angles.ankle_pitch);
    let foot_rot = ankle_rot * rot_x(angles.ankle_roll);
    let hip = g.hip(side);
    let knee = hip + hip_rot * g.hip_to_knee;
    let ankle = knee + knee_rot * Vector3::new(0.0, 0.0, -g.shank_length);
    let position = ankle
        + ankle_rot * Vector3::new(0.0, 0.0, -g.ankle_roll_drop)
        + foot_rot * Vector3::new(0.0, 0.0, -g.sole_drop);
    LegPoints {
        hip,
        knee,
        ankle,
        foot: FootPose {
            position,
            rotation: foot_rot,
        },
    }
}

/// Forward kinematics: the foot pose of `side` for the leg angles.
pub fn foot_pose(geometry: &LegGeometry, side: Side, angles: &LegAngles) -> FootPose {
    leg_points(geometry, side, angles).foot
}

/// Knee, ankle pitch and ankle roll of one branch, and how far the hip-ankle
/// distance lies outside what the leg spans (0 when reachable).
#[derive(Debug, Clone, Copy)]
struct Lower {
    ankle_roll: f64,
    knee: f64,
    ankle_pitch: f64,
    distance: f64,
    reach_excess: f64,
}

/// Steps 1-3 of the module docs for both ankle-roll branches.
fn lower_leg(g: &LegGeometry, side: Side, pose: &FootPose) -> [Lower; 2] {
    let hip_to_foot = pose.position - g.hip(side);
    // the hip seen from the roll axis point, foot frame, negated
    let w = pose.rotation.inverse() * hip_to_foot + Vector3::new(0.0, 0.0, g.sole_drop);
    let t = g.hip_to_knee;
    let lt = t.norm();
    let ls = g.shank_length;
    let alpha = t.x.atan2(-t.z);
    let first = (-w.y).atan2(-w.z);
    [first, wrap(first + PI)].map(|ankle_roll| {
        let (s, c) = ankle_roll.sin_cos();
        let vz = w.y * s + w.z * c;
        // hip to ankle pitch axis, in the frame after the ankle pitch
        let u = Vector3::new(w.x, 0.0, vz + g.ankle_roll_drop);
        let distance = u.norm();
        let cos_knee = (distance * distance - lt * lt - ls * ls) / (2.0 * ls * lt);
        let (min, max) = ((lt - ls).abs(), lt + ls);
        let reach_excess = (distance - max).max(min - distance).max(0.0);
        let knee = alpha - cos_knee.clamp(-1.0, 1.0).acos();
        let k = rot_y(knee) * t + Vector3::new(0.0, 0.0, -ls);
        let ankle_pitch = wrap(u.x.atan2(u.z) - k.x.atan2(k.z));
        Lower {
            ankle_roll,
            knee,
            ankle_pitch,
            distance,
            reach_excess,
        }
    })
}

/// Steps 4-5: the two yaw-pitch candidates for the rotation left to the hip.
fn yaw_pitch_candidates(side: Side, pose: &FootPose, lower: &Lower) -> [f64; 2] {
    let m0 = pose.rotation * rot_x(-lower.ankle_roll);
    let n = m0 * Vector3::y();
    let q = hip_yaw_pitch_axis(side).cross(&Vector3::x()).dot(&n);
    let first = if n.x.abs() < 1e-15 && q.abs() < 1e-15 {
        // pitch axis along the yaw-pitch axis: any value works
        0.0
    } else {
        (-n.x).atan2(q)
    };
    [first, wrap(first + PI)]
}

/// Hip roll and pitch for a given yaw-pitch (exact when the pose allows the
/// yaw-pitch, the nearest otherwise).
fn hip_angles(side: Side, pose: &FootPose, lower: &Lower, yaw_pitch: f64) -> LegAngles {
    let r1 = Rotation3::from_axis_angle(&hip_yaw_pitch_axis(side), yaw_pitch);
    let m = r1.inverse() * pose.rotation * rot_x(-lower.ankle_roll);
    let m = m.matrix();
    let hip_roll = m[(2, 1)].atan2(m[(1, 1)]);
    let pitch_sum = -m[(0, 2)].atan2(m[(0, 0)]);
    LegAngles {
        hip_yaw_pitch: yaw_pitch,
        hip_roll,
        hip_pitch: wrap(pitch_sum - lower.knee - lower.ankle_pitch),
        knee_pitch: lower.knee,
        ankle_pitch: lower.ankle_pitch,
        ankle_roll: lower.ankle_roll,
    }
}

/// Picks the candidate with the least range violation and turns it into a
/// result.
fn best(
    g: &LegGeometry,
    side: Side,
    candidates: impl Iterator<Item = (Lower, LegAngles)>,
) -> Result<LegAngles, IkError> {
    let score = |(l, a): &(Lower, LegAngles)| {
        let excess: f64 = a
            .to_array()
            .into_iter()
            .zip(side.leg_joints())
            .map(|(v, j)| {
                let (lo, hi) = j.range();
                (lo - v).max(v - hi).max(0.0)
            })
            .sum();
        (l.reach_excess, excess)
    };
    let (lower, angles) = candidates
        .min_by(|a, b| {
            let (sa, sb) = (score(a), score(b));
            sa.partial_cmp(&sb).unwrap_or(std::cmp::Ordering::Equal)
        })
        .ok_or(IkError::NoConvergence { side })?;
    if lower.reach_excess > 1e-12 {
        let lt = g.hip_to_knee.norm();
        return Err(IkError::OutOfReach {
            side,
            distance: lower.distance,
            min: (lt - g.shank_length).abs(),
            max: lt + g.shank_length,
            clamped: angles.clamped(side),
        });
    }
    match angles.worst_violation(side) {
        Some((joint, angle, _)) => Err(IkError::JointLimit {
            side,
            joint,
            angle,
            clamped: angles.clamped(side),
        }),
        None => Ok(angles),
    }
}

/// Inverse kinematics with all six joints free: the exact angles for the
/// foot pose, or why there are none.
pub fn solve_leg(
    geometry: &LegGeometry,
    side: Side,
    pose: &FootPose,
) -> Result<LegAngles, IkError> {
    let lowers = lower_leg(geometry, side, pose);
    let candidates = lowers.into_iter().flat_map(|l| {
        yaw_pitch_candidates(side, pose, &l)
            .map(|y| (l, hip_angles(side, pose, &l, wrap(y))))
            .into_iter()
    });
    best(geometry, side, candidates)
}

/// The hip yaw-pitch a leg would need for the pose, ignoring its range
/// (the branch with the other joints in range).
pub fn required_hip_yaw_pitch(
    geometry: &LegGeometry,
    side: Side,
    pose: &FootPose,
) -> Result<f64, IkError> {
    match solve_leg(geometry, side, pose) {
        Ok(a) => Ok(a.hip_yaw_pitch),
        Err(IkError::JointLimit { joint, angle, .. }) if joint == side.leg_joints()[0] => Ok(angle),
        Err(e) => Err(e),
    }
}

/// A leg solved with a given hip yaw-pitch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegSolution {
    pub angles: LegAngles,
    /// Yaw about the sole normal from the requested to the reached foot
    /// orientation, rad (0 when the yaw-pitch suited the pose).
    pub yaw_error: f64,
}

/// The foot pose turned by `yaw` about its own z axis (the sole normal).
fn yawed(pose: &FootPose, yaw: f64) -> FootPose {
    FootPose {
        position: pose.position,
        rotation: pose.rotation * Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
    }
}

/// Inverse kinematics with the hip yaw-pitch given (the value the other leg
/// uses): foot position and sole orientation exact, the yaw about the sole
/// normal whatever the yaw-pitch allows, reported in
/// [`LegSolution::yaw_error`].
///
/// The yaw is found by a secant search on the yaw-pitch the exact solution
/// needs, which is smooth and nearly linear in the yaw (slope about √2: the
/// axis is tilted 45°), so a few iterations reach 1e-13 rad.
pub fn solve_leg_with_hip_yaw_pitch(
    geometry: &LegGeometry,
    side: Side,
    pose: &FootPose,
    hip_yaw_pitch: f64,
) -> Result<LegSolution, IkError> {
    // residual: the yaw-pitch needed at yaw psi, minus the given one; the
    // branch is the one nearest the given value (continuous in psi)
    let residual = |psi: f64| -> (f64, Lower) {
        let p = yawed(pose, psi);
        let lowers = lower_leg(geometry, side, &p);
        let (roll_lo, roll_hi) = side.leg_joints()[5].range();
        // prefer an ankle-roll branch near the range, then the yaw-pitch
        // branch nearest the given value
        let key = |r: f64, l: &Lower| {
            let off_range = l.ankle_roll < roll_lo - 0.5 || l.ankle_roll > roll_hi + 0.5;
            r.abs() + if off_range { 10.0 } else { 0.0 }
        };
        let mut best = (f64::INFINITY, 0.0, lowers[0]);
        for l in lowers {
            for y in yaw_pitch_candidates(side, &p, &l) {
                let r = wrap(y - hip_yaw_pitch);
                let k = key(r, &l);
                if k < best.0 {
                    best = (k, r, l);
                }
            }
        }
        (best.1, best.2)
    };
    // Secant iterations from the requested yaw; the best point seen is kept,
    // since near the singular pose (hip on the foot's roll axis) rounding
    // keeps the residual from reaching the strict tolerance.
    let (mut x0, mut x1) = (0.0, 0.05);
    let (mut f0, _) = residual(x0);
    let mut best_seen = (f0.abs(), x0);
    for _ in 0..60 {
        if best_seen.0 < 1e-13 {
            break;
        }
        let (f1, _) = residual(x1);
        if f1.abs() < best_seen.0 {
            best_seen = (f1.abs(), x1);
        }
        let denom = f1 - f0;
        if denom.abs() < 1e-300 {
            break;
        }
        let next = wrap(x1 - f1 * (x1 - x0) / denom);
        (x0, f0, x1) = (x1, f1, next);
    }
    let (residual_left, psi) = best_seen;
    if residual_left > 1e-9 {
        return Err(IkError::NoConvergence { side });
    }
    let p = yawed(pose, psi);
    let (_, lower) = residual(psi);
    let angles = hip_angles(side, &p, &lower, hip_yaw_pitch);
    best(geometry, side, std::iter::once((lower, angles))).map(|angles| LegSolution {
        angles,
        yaw_error: psi,
    })
}

/// How [`solve_legs`] chooses the shared hip yaw-pitch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum YawPriority {
    /// The left foot's yaw is exact, the right one follows.
    Left,
    /// The right foot's yaw is exact, the left one follows.
    Right,
    /// The mean of what both feet need: both yaw a little off.
    Mean,
}

/// Both legs with one shared hip yaw-pitch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegsSolution {
    pub left: LegSolution,
    pub right: LegSolution,
}

impl LegsSolution {
    /// All twelve leg joints as targets.
    pub fn targets(&self) -> Joints<Option<f64>> {
        let mut j = Joints::default();
        self.left.angles.write_to(Side::Left, &mut j);
        self.right.angles.write_to(Side::Right, &mut j);
        j
    }
}

/// Inverse kinematics of both legs sharing the hip yaw-pitch: the value
/// comes from the foot `priority` names (clamped into the joint's range),
/// and each foot reports the yaw it reached.
pub fn solve_legs(
    geometry: &LegGeometry,
    left: &FootPose,
    right: &FootPose,
    priority: YawPriority,
) -> Result<LegsSolution, IkError> {
    let need = |side, pose| required_hip_yaw_pitch(geometry, side, pose);
    let shared = match priority {
        YawPriority::Left => need(Side::Left, left)?,
        YawPriority::Right => need(Side::Right, right)?,
        YawPriority::Mean => 0.5 * (need(Side::Left, left)? + need(Side::Right, right)?),
    };
    let (lo, hi) = JointId::LeftHipYawPitch.range();
    let shared = shared.clamp(lo, hi);
    Ok(LegsSolution {
        left: solve_leg_with_hip_yaw_pitch(geometry, Side::Left, left, shared)?,
        right: solve_leg_with_hip_yaw_pitch(geometry, Side::Right, right, shared)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use proptest::prelude::*;

    fn angles_from_fractions(side: Side, f: [f64; 6]) -> LegAngles {
        let mut a = [0.0; 6];
        for ((v, j), fr) in a.iter_mut().zip(side.leg_joints()).zip(f) {
            let (lo, hi) = j.range();
            *v = lo + fr * (hi - lo);
        }
        LegAngles::from_array(a)
    }

    /// Position distance and rotation angle between two poses; the angle
    /// from atan2 of the rotation's sine and cosine parts, which keeps full
    /// precision near zero (acos of the trace does not).
    fn pose_error(a: &FootPose, b: &FootPose) -> (f64, f64) {
        let m = (a.rotation.inverse() * b.rotation).into_inner();
        let sin = 0.5
            * Vector3::new(
                m[(2, 1)] - m[(1, 2)],
                m[(0, 2)] - m[(2, 0)],
                m[(1, 0)] - m[(0, 1)],
            )
            .norm();
        let cos = 0.5 * (m.trace() - 1.0);
        ((a.position - b.position).norm(), sin.atan2(cos))
    }

    fn side_of(left: bool) -> Side {
        if left {
            Side::Left
        } else {
            Side::Right
        }
    }

    #[test]
    fn zero_pose_foot_straight_below_the_hip() {
        for t in RobotType::ALL {
            let g = LegGeometry::for_type(t);
            for side in [Side::Left, Side::Right] {
                let p = foot_pose(&g, side, &LegAngles::default());
                assert!((p.position.z + g.zero_pose_height()).abs() < 1e-12);
                assert!((p.position.y - g.hip(side).y).abs() < 1e-12);
                assert!(p.rotation.angle() < 1e-12);
            }
        }
    }

    #[test]
    fn joint_signs_follow_the_scene_axes() {
        let g = LegGeometry::for_type(RobotType::ALL[0]);
        let zero = foot_pose(&g, Side::Left, &LegAngles::default());
        let with = |f: fn(&mut LegAngles)| {
            let mut a = LegAngles::default();
            f(&mut a);
            foot_pose(&g, Side::Left, &a)
        };
        // positive hip pitch swings the leg forward
        assert!(with(|a| a.hip_pitch = 0.5).position.x > zero.position.x + 0.1);
        // negative knee folds the shank back: the foot goes behind and up
        let knee = with(|a| a.knee_pitch = -1.0);
        assert!(knee.position.x < zero.position.x - 0.05);
        assert!(knee.position.z > zero.position.z + 0.02);
        // positive ankle pitch lifts the toes: the foot's x axis points up
        assert!((with(|a| a.ankle_pitch = 0.3).rotation * Vector3::x()).z > 0.2);
        // positive left hip roll spreads the left leg outward (+y)
        assert!(with(|a| a.hip_roll = 0.3).position.y > zero.position.y + 0.05);
        // negative yaw-pitch turns the left toes outward (+y) and the foot
        // slightly back-and-out
        let yp = with(|a| a.hip_yaw_pitch = -0.5);
        assert!((yp.rotation * Vector3::x()).y > 0.2);
        // the right leg mirrors: negative yaw-pitch turns its toes to -y
        let a = LegAngles {
            hip_yaw_pitch: -0.5,
            ..LegAngles::default()
        };
        assert!((foot_pose(&g, Side::Right, &a).rotation * Vector3::x()).y < -0.2);
    }

    #[test]
    fn mirrored_angles_give_mirrored_poses() {
        let g = LegGeometry::for_type(RobotType::ALL[3]);
        let left = LegAngles {
            hip_yaw_pitch: -0.3,
            hip_roll: 0.2,
            hip_pitch: 0.4,
            knee_pitch: -0.9,
            ankle_pitch: 0.3,
            ankle_roll: -0.1,
        };
        let mut j = Joints::<f64>::default();
        for (jid, v) in Side::Left.leg_joints().iter().zip(left.to_array()) {
            j[*jid] = v;
        }
        let right = LegAngles::from_joints(Side::Right, &j.mirrored());
        let pl = foot_pose(&g, Side::Left, &left);
        let pr = foot_pose(&g, Side::Right, &right);
        assert!((pl.position.x - pr.position.x).abs() < 1e-12);
        assert!((pl.position.y + pr.position.y).abs() < 1e-12);
        assert!((pl.position.z - pr.position.z).abs() < 1e-12);
        // mirror in y: M R M with M = diag(1, -1, 1)
        let m = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        let mirrored = m * pl.rotation.matrix() * m;
        assert!((mirrored - pr.rotation.matrix()).norm() < 1e-12);
    }

    #[test]
    fn stand_pose_round_trips() {
        for t in RobotType::ALL {
            let g = LegGeometry::for_type(t);
            let stand = LegAngles {
                hip_pitch: 0.35,
                knee_pitch: -0.7,
                ankle_pitch: 0.35,
                ..LegAngles::default()
            };
            let pose = foot_pose(&g, Side::Left, &stand);
            let a = solve_leg(&g, Side::Left, &pose).unwrap();
            for (x, y) in a.to_array().into_iter().zip(stand.to_array()) {
                assert!((x - y).abs() < 1e-9, "{a:?}");
            }
        }
    }

    #[test]
    fn too_far_is_out_of_reach() {
        let g = LegGeometry::for_type(RobotType::ALL[0]);
        let pose = FootPose::flat(Vector3::new(0.0, 0.055, -0.6), 0.0);
        match solve_leg(&g, Side::Left, &pose) {
            Err(IkError::OutOfReach {
                distance,
                max,
                clamped,
                ..
            }) => {
                assert!(distance > max);
                assert!(clamped.worst_violation(Side::Left).is_none());
            }
            other => panic!("{other:?}"),
        }
        // a foot turned inward needs a positive yaw-pitch beyond its 1 deg
        let pose = FootPose::flat(Vector3::new(0.0, 0.055, -0.3), -0.5);
        match solve_leg(&g, Side::Left, &pose) {
            Err(IkError::JointLimit { joint, .. }) => {
                assert_eq!(joint, JointId::LeftHipYawPitch)
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn two_legs_report_the_yaw_they_could_not_reach() {
        let g = LegGeometry::for_type(RobotType::ALL[0]);
        let left = FootPose::flat(Vector3::new(0.02, 0.06, -0.3), 0.3);
        let right = FootPose::flat(Vector3::new(-0.02, -0.05, -0.31), 0.0);
        let s = solve_legs(&g, &left, &right, YawPriority::Left).unwrap();
        assert_eq!(s.left.angles.hip_yaw_pitch, s.right.angles.hip_yaw_pitch);
        assert!(s.left.yaw_error.abs() < 1e-9);
        // the right foot is turned outward by the shared value, by about the
        // left foot's yaw (its toes to -y: negative yaw)
        assert!((s.right.yaw_error + 0.3).abs() < 0.1, "{:?}", s.right);
        let reached = foot_pose(&g, Side::Right, &s.right.angles);
        let wanted = yawed(&right, s.right.yaw_error);
        let (dp, dr) = pose_error(&reached, &wanted);
        assert!(dp < 1e-9 && dr < 1e-9, "{dp} {dr}");
        // the mean splits the difference
        let m = solve_legs(&g, &left, &right, YawPriority::Mean).unwrap();
        assert!(m.left.yaw_error.abs() > 0.05 && m.right.yaw_error.abs() > 0.05);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// FK(IK(FK(q))) = FK(q) for joint angles all over their ranges,
        /// all five types, both legs; and with the yaw-pitch the pose was
        /// made with, the fixed-yaw-pitch solver reaches it with no yaw error.
        #[test]
        fn fk_ik_fk_round_trips(
            ty in 0u8..5,
            left in any::<bool>(),
            f in proptest::array::uniform6(0.0f64..=1.0),
        ) {
            let side = side_of(left);
            let g = LegGeometry::for_type(RobotType::new(ty).unwrap());
            let q = angles_from_fractions(side, f);
            let pose = foot_pose(&g, side, &q);
            let a = solve_leg(&g, side, &pose);
            prop_assert!(a.is_ok(), "{:?} -> {:?}", q, a);
            let a = a.unwrap();
            prop_assert!(a.worst_violation(side).is_none());
            let (dp, dr) = pose_error(&foot_pose(&g, side, &a), &pose);
            prop_assert!(dp < 1e-6 && dr < 1e-6, "{:?} -> {:?}: {} m {} rad", q, a, dp, dr);

            let s = solve_leg_with_hip_yaw_pitch(&g, side, &pose, q.hip_yaw_pitch);
            prop_assert!(s.is_ok(), "{:?} -> {:?}", q, s);
            let s = s.unwrap();
            prop_assert!(s.yaw_error.abs() < 1e-6, "{:?}", s);
            let (dp, dr) = pose_error(&foot_pose(&g, side, &s.angles), &pose);
            prop_assert!(dp < 1e-6 && dr < 1e-6, "{} m {} rad", dp, dr);
        }

        /// Random flat feet in the walking workspace: whatever the solver
        /// returns as a solution reaches the pose, within the ranges; with a
        /// shared yaw-pitch, position and sole normal are exact.
        #[test]
        fn walking_poses_round_trip(
            ty in 0u8..5,
            x in -0.05f64..0.05,
            dy in -0.02f64..0.04,
            height in 0.02f64..0.07,
            yaw_l in -0.6f64..0.1,
            yaw_r in -0.1f64..0.6,
        ) {
            let g = LegGeometry::for_type(RobotType::new(ty).unwrap());
            let z = -g.zero_pose_height() + 0.01 + height;
            let left = FootPose::flat(Vector3::new(x, g.hip(Side::Left).y + dy, z), yaw_l);
            let right = FootPose::flat(Vector3::new(-x, g.hip(Side::Right).y - dy, z), yaw_r);
            for (side, pose) in [(Side::Left, &left), (Side::Right, &right)] {
                if let Ok(a) = solve_leg(&g, side, pose) {
                    prop_assert!(a.worst_violation(side).is_none());
                    let (dp, dr) = pose_error(&foot_pose(&g, side, &a), pose);
                    prop_assert!(dp < 1e-6 && dr < 1e-6);
                }
            }
            let s = solve_legs(&g, &left, &right, YawPriority::Mean);
            prop_assert!(s.is_ok(), "{:?}", s);
            let s = s.unwrap();
            for (side, pose, sol) in [(Side::Left, &left, s.left), (Side::Right, &right, s.right)] {
                let reached = foot_pose(&g, side, &sol.angles);
                prop_assert!((reached.position - pose.position).norm() < 1e-6);
                let up = reached.rotation * Vector3::z();
                prop_assert!((up - Vector3::z()).norm() < 1e-6);
                let (dp, dr) = pose_error(&reached, &yawed(pose, sol.yaw_error));
                prop_assert!(dp < 1e-6 && dr < 1e-6);
            }
        }
    }
}
