//! The agent's own body: joint angles and speeds, torso orientation, foot
//! contacts, and whether it has fallen.
//!
//! # Orientation filter
//!
//! rcssserver3d's gyro is exact (`GyroRatePerceptor` reports the torso's
//! angular velocity, no noise, 2 decimals of deg/s), while the accelerometer
//! is the finite difference of the torso velocity minus gravity
//! (`Accelerometer::PrePhysicsUpdateInternal`), noisy at every contact.
//! So the filter integrates the gyro and only leans gently on the
//! accelerometer when it reads about 1 g (a Mahony-style tilt correction).
//! Vision fixes the full orientation, heading included, whenever the
//! localization has a good camera pose ([`Body::correct_orientation`]).
//! Integrating angular rate through a fall or get-up stays right, which a
//! pure accelerometer tilt would not.
//!
//! Both perceptors report in the scene's body frame (+x right, +y forward,
//! +z up; the recordings show it, `../shared/docs/protocol.md` §4 does not
//! say so): [`from_rsg`] turns each reading into the torso frame (+x
//! forward, +y left) before anything else sees it.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::kinematics::{forward_kinematics, lowest_point, BodyPoses, Pose};
use super::robot_model::{from_rsg, Body as BodyId, RobotModel};
use crate::protocol::{FootSensor, JointId, Joints, Perception};

/// Standard gravity of the simulation, m/s².
pub const GRAVITY: f64 = 9.81;

/// Head height (head centre above the ground) below which the robot counts
/// as fallen: the eval's and the definition.
pub const FALLEN_HEAD_HEIGHT: f64 = 0.25;

/// How the robot lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FallState {
    Upright,
    FallenFront,
    FallenBack,
    FallenSide,
}

/// One foot's contact, torso-independent (foot frame).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FootContact {
    pub in_contact: bool,
    /// Centre of pressure in the foot frame (x forward, y left, z up), m.
    pub center: Vector3<f64>,
    /// Contact force in the foot frame, N.
    pub force: Vector3<f64>,
}

/// Torso orientation: gyro integration with an accelerometer tilt pull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientationFilter {
    /// Torso to team frame (heading included once vision has set it).
    pub q: UnitQuaternion<f64>,
    /// Gain of the accelerometer correction, 1/s.
    pub acc_gain: f64,
}

impl Default for OrientationFilter {
    fn default() -> Self {
        OrientationFilter {
            q: UnitQuaternion::identity(),
            acc_gain: 0.5,
        }
    }
}

impl OrientationFilter {
    /// One step: `gyro` (rad/s) and `acc` (m/s²) in the torso frame.
    pub fn update(&mut self, gyro: Vector3<f64>, acc: Option<Vector3<f64>>, dt: f64) {
        let mut w = gyro;
        if let Some(a) = acc {
            let n = a.norm();
            // Trust the accelerometer only near 1 g and while not spinning fast.
            if (n - GRAVITY).abs() < 1.0 && gyro.norm() < 1.0 {
                let measured = a / n;
                let predicted = self.q.inverse_transform_vector(&Vector3::z());
                w += measured.cross(&predicted) * self.acc_gain;
            }
        }
        let dq = UnitQuaternion::from_scaled_axis(w * dt);
        let q = UnitQuaternion::new_normalize(*(self.q * dq).quaternion());
        // A NaN would stay forever; keep the last good orientation instead.
        if q.coords.iter().all(|v| v.is_finite()) {
            self.q = q;
        }
    }

    /// World up in the torso frame.
    pub fn up_in_torso(&self) -> Vector3<f64> {
        self.q.inverse_transform_vector(&Vector3::z())
    }

    pub fn rotation(&self) -> Matrix3<f64> {
        *self.q.to_rotation_matrix().matrix()
    }
}

/// Everything about the own body after a perception.
#[derive(Debug, Clone)]
pub struct Body {
    pub model: RobotModel,
    /// Radians; joints not reported keep their last value.
    pub joints: Joints<f64>,
    /// rad/s, from consecutive angles.
    pub joint_speeds: Joints<f64>,
    /// Torso angular velocity, torso frame (x forward, y left, z up), rad/s.
    pub gyro: Vector3<f64>,
    /// Proper acceleration, torso frame, m/s².
    pub acc: Vector3<f64>,
    pub orientation: OrientationFilter,
    /// Indexed by [`FootSensor::index`].
    pub feet: [FootContact; 4],
    /// Pose of every body in the torso frame, for the current joints.
    pub poses: BodyPoses,
    /// Head centre above the lowest body point, from the orientation and
    /// the kinematics, m.
    pub head_height: f64,
    /// Torso centre above the lowest body point, m.
    pub torso_height: f64,
    pub fall_state: FallState,
    /// Whether the head is below [`FALLEN_HEAD_HEIGHT`] (with a little
    /// hysteresis).
    pub fallen: bool,
    /// Simulator time of the last update, s.
    pub time: Option<f64>,
    /// Rotation of the torso during the last update (gyro), torso frame.
    pub last_rotation: UnitQuaternion<f64>,
}

impl Body {
    pub fn new(model: RobotModel) -> Body {
        let joints = Joints::default();
        let poses = forward_kinematics(&model, &joints);
        let mut b = Body {
            model,
            joints,
            joint_speeds: Joints::default(),
            gyro: Vector3::zeros(),
            acc: Vector3::new(0.0, 0.0, GRAVITY),
            orientation: OrientationFilter::default(),
            feet: [FootContact::default(); 4],
            poses,
            head_height: 0.0,
            torso_height: 0.0,
            fall_state: FallState::Upright,
            fallen: false,
            time: None,
            last_rotation: UnitQuaternion::identity(),
        };
        b.update_heights();
        b
    }

    /// The step between two messages, s (0.02 when unknown or implausible).
    fn dt(&self, now: Option<f64>) -> f64 {
        match (self.time, now) {
            (Some(a), Some(b)) if b > a && b - a < 0.5 => b - a,
            _ => 0.02,
        }
    }

    /// Takes in the body part of a perception.
    pub fn update(&mut self, p: &Perception) {
        let dt = self.dt(p.time);
        for j in JointId::ALL {
            if let Some(a) = p.joints[j] {
                if a.is_finite() {
                    self.joint_speeds[j] = (a - self.joints[j]) / dt;
                    self.joints[j] = a;
                }
            }
        }
        if let Some(g) = p.gyro.filter(|g| g.iter().all(|v| v.is_finite())) {
            self.gyro = from_rsg(g.x, g.y, g.z);
        }
        let acc = p
            .accelerometer
            .filter(|a| a.iter().all(|v| v.is_finite()))
            .map(|a| from_rsg(a.x, a.y, a.z));
        if let Some(a) = acc {
            self.acc = a;
        }
        let before = self.orientation.q;
        self.orientation.update(self.gyro, acc, dt);
        self.last_rotation = before.inverse() * self.orientation.q;
        for s in [
            FootSensor::LeftFoot,
            FootSensor::RightFoot,
            FootSensor::LeftToe,
            FootSensor::RightToe,
        ] {
            let fp = p.foot_pressure[s.index()].filter(|fp| {
                fp.center
                    .iter()
                    .chain(fp.force.iter())
                    .all(|v| v.is_finite())
            });
            self.feet[s.index()] = match fp {
                Some(fp) => FootContact {
                    in_contact: true,
                    center: from_rsg(fp.center.x, fp.center.y, fp.center.z),
                    force: from_rsg(fp.force.x, fp.force.y, fp.force.z),
                },
                None => FootContact::default(),
            };
        }
        self.poses = forward_kinematics(&self.model, &self.joints);
        self.update_heights();
        if p.time.is_some() {
            self.time = p.time;
        }
    }

    /// Sets the torso orientation from vision (torso to team frame), blending
    /// by `weight` in 0..=1.
    pub fn correct_orientation(&mut self, torso_to_team: &UnitQuaternion<f64>, weight: f64) {
        self.orientation.q = self
            .orientation
            .q
            .slerp(torso_to_team, weight.clamp(0.0, 1.0));
        self.update_heights();
    }

    fn update_heights(&mut self) {
        let up = self.orientation.up_in_torso();
        let (below, _) = lowest_point(&self.model, &self.poses, &up);
        self.torso_height = below;
        self.head_height = below + self.poses.camera().pos.dot(&up);
        let margin = 0.01;
        self.fallen = if self.fallen {
            self.head_height < FALLEN_HEAD_HEIGHT + margin
        } else {
            self.head_height < FALLEN_HEAD_HEIGHT - margin
        };
        self.fall_state = self.fall_direction(self.fallen);
    }

    /// `Upright` unless `fallen`; else which way the torso lies: its forward
    /// axis pointing down is on the belly, up on the back, level on a side.
    pub fn fall_direction(&self, fallen: bool) -> FallState {
        if !fallen {
            return FallState::Upright;
        }
        let fwd_z = self.orientation.q.transform_vector(&Vector3::x()).z;
        if fwd_z < -0.5 {
            FallState::FallenFront
        } else if fwd_z > 0.5 {
            FallState::FallenBack
        } else {
            FallState::FallenSide
        }
    }

    /// The camera pose in the torso frame.
    pub fn camera_in_torso(&self) -> &Pose {
        self.poses.camera()
    }

    /// Pose of a body part in the torso frame.
    pub fn part(&self, b: BodyId) -> &Pose {
        self.poses.get(b)
    }

    /// Total vertical force on a foot (sole and toe), N.
    pub fn foot_load(&self, left: bool) -> f64 {
        let (s, t) = if left {
            (FootSensor::LeftFoot, FootSensor::LeftToe)
        } else {
            (FootSensor::RightFoot, FootSensor::RightToe)
        };
        self.feet[s.index()].force.z.max(0.0) + self.feet[t.index()].force.z.max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;

    #[test]
    fn accelerometer_pulls_tilt_back() {
        let mut f = OrientationFilter {
            q: UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0),
            acc_gain: 2.0,
        };
        for _ in 0..2000 {
            f.update(
                Vector3::zeros(),
                Some(Vector3::new(0.0, 0.0, GRAVITY)),
                0.02,
            );
        }
        assert!(
            (f.up_in_torso() - Vector3::z()).norm() < 1e-3,
            "{:?}",
            f.up_in_torso()
        );
        // Heading is not observable from gravity and must stay put.
        let (_, _, yaw) = f.q.euler_angles();
        assert!((yaw - 1.0).abs() < 0.1, "{yaw}");
    }

    #[test]
    fn gyro_integration_tracks_a_fall_forward() {
        let mut f = OrientationFilter::default();
        // Pitching forward about +y (torso y is left) at 90 deg/s for 1 s,
        // with the accelerometer saying nonsense: stays on the gyro.
        for _ in 0..50 {
            f.update(
                Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0),
                Some(Vector3::new(0.0, 0.0, 30.0)),
                0.02,
            );
        }
        let fwd = f.q.transform_vector(&Vector3::x());
        assert!(fwd.z < -0.99, "{fwd:?}");
    }

    #[test]
    fn standing_head_is_high_lying_head_is_low() {
        let mut b = Body::new(RobotModel::new(RobotType::new(0).unwrap()));
        assert!(!b.fallen);
        assert!((b.head_height - 0.54).abs() < 0.01, "{}", b.head_height);
        let lying = UnitQuaternion::from_euler_angles(0.0, -std::f64::consts::FRAC_PI_2, 0.0);
        b.correct_orientation(&lying, 1.0);
        assert!(b.fallen);
        assert!(b.head_height < 0.1);
        assert_eq!(b.fall_state, FallState::FallenBack);
    }
}
