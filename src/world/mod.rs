//! What the team knows: body state, self-localization, ball, other players
//! and the game, built from [`crate::protocol::Perception`]s. Never sees
//! bytes or sockets.
//!
//! One concept a file: [`robot_model`] (the five bodies as data),
//! [`kinematics`] (full-body forward kinematics), [`body`] (joints, IMU
//! orientation filter, feet, fallen state), [`localization`] (camera and
//! torso pose in the team frame), [`vision_offset`] (the server's fixed
//! error on every seen point, from the own limbs), [`ball`] and
//! [`ball_sighting`] (a ground ball's distance), [`players`], [`game`] (play
//! modes in our terms, side, score, heard messages) and [`field`]
//! (geometry). [`World::update`] runs them in that order once a message.
//!
//! Frames: the team frame has the own goal at -x (protocol.md §6); the
//! torso frame is x forward, y left, z up.
//!
//! The training-only `mypos`/`myorien`/`ballpos` entries
//! ([`crate::protocol::TrainingTruth`]) are never read here.

pub mod angle;
pub mod ball;
pub mod ball_sighting;
pub mod body;
pub mod field;
pub mod game;
pub mod kinematics;
pub mod localization;
pub mod players;
pub mod robot_model;
pub mod vision_offset;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use smallvec::SmallVec;

use self::ball::{Ball, BallMeasurement};
use self::body::{Body, FALLEN_HEAD_HEIGHT, GRAVITY};
use self::field::BALL_RADIUS;
use self::game::Game;
use self::kinematics::Pose;
use self::localization::{heading, Localizer, Observations};
use self::players::Players;
use self::robot_model::{Body as BodyId, RobotModel};
use self::vision_offset::VisionOffset;
use crate::protocol::{BodyPart, JointId, Perception, RobotType, SeenPlayer, Side};

/// Torso centre height right after a beam or init, m (protocol.md §3).
pub const BEAM_TORSO_HEIGHT: f64 = 0.4;

/// What the world is told up front (a live player knows all of it; replay
/// reads it from `meta.json` when there is one).
#[derive(Debug, Clone, Default)]
pub struct WorldConfig {
    pub robot_type: Option<RobotType>,
    pub team_name: Option<String>,
    pub unum: Option<u8>,
    /// Used until the server's GS says the side.
    pub side: Option<Side>,
}

/// Everything the team knows after the last perception.
#[derive(Debug, Clone)]
pub struct World {
    pub body: Body,
    pub localizer: Localizer,
    pub ball: Ball,
    pub players: Players,
    pub game: Game,
    /// The server's fixed error on every seen point, from the own limbs.
    pub vision_offset: VisionOffset,
    /// Simulator time of the last perception, s.
    pub time: Option<f64>,
    /// Whether the last perception carried vision.
    pub had_vision: bool,
    /// Marks (landmarks + lines) in the last vision message.
    pub marks: usize,
    /// Foot positions of the last cycle in the torso frame, for odometry.
    last_feet: [Vector3<f64>; 2],
    last_torso_rot: Matrix3<f64>,
    /// Head centre over the ground, m (vision when fresh, else kinematics).
    pub head_height: f64,
    pub fallen: bool,
    /// A beam the agent sent: (x, y, heading rad, messages until it shows).
    pending_beam: Option<(f64, f64, f64, u8)>,
    /// The team frame the estimates are in (see [`Game::frame_side`]).
    frame: Side,
    /// Whether the robot type was given (else it is guessed: type 4 shows
    /// toe joints, the others read as type 0).
    type_known: bool,
}

impl World {
    pub fn new(config: WorldConfig) -> World {
        let t = config.robot_type.unwrap_or(RobotType::ALL[0]);
        let body = Body::new(RobotModel::new(t));
        let mut game = Game {
            side: config.side,
            unum: config.unum,
            team_name: config.team_name,
            ..Game::default()
        };
        game.heard.clear();
        let feet = [
            body.part(BodyId::LeftFoot).pos,
            body.part(BodyId::RightFoot).pos,
        ];
        let head_height = body.head_height;
        World {
            body,
            localizer: Localizer::default(),
            ball: Ball::default(),
            players: Players::default(),
            game,
            vision_offset: VisionOffset::default(),
            time: None,
            had_vision: false,
            marks: 0,
            last_feet: feet,
            last_torso_rot: Matrix3::identity(),
            head_height,
            fallen: false,
            pending_beam: None,
            frame: Side::Left,
            type_known: config.robot_type.is_some(),
        }
    }

    /// The agent sent `(beam x y rot)` (team frame, rot in degrees, 0 = facing
    /// the opponent goal) after the last perception. The server applies it
    /// in the next cycle, so it shows in the second message from now; only
    /// in the play modes that allow beaming, clamped like the server does.
    pub fn beamed(&mut self, x: f64, y: f64, rot_deg: f64) {
        let allowed = self.game.play_mode().is_some_and(|m| m.allows_beam());
        if allowed && x.is_finite() && y.is_finite() && rot_deg.is_finite() {
            self.pending_beam = Some((
                x.clamp(-15.0, 0.0),
                y.clamp(-10.0, 10.0),
                rot_deg.to_radians(),
                2,
            ));
        }
    }

    /// Takes in one perception.
    pub fn update(&mut self, p: &Perception) {
        if p.time.is_some() {
            self.time = p.time;
        }
        self.game.update(p.game_state.as_ref(), &p.heard);
        if !self.type_known && p.joints[JointId::LeftToePitch].is_some() {
            if let Some(t4) = RobotType::new(4) {
                tracing::info!("toe joints reported: robot type 4");
                self.body = Body::new(RobotModel::new(t4));
                self.type_known = true;
            }
        }
        self.body.update(p);
        self.predict_pose();
        if let Some((x, y, yaw, n)) = self.pending_beam {
            if n <= 1 {
                self.pending_beam = None;
                // A beam sets the robot upright at torso height 0.4 m
                // (protocol.md §3), whatever it was doing.
                let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
                self.body.correct_orientation(&q, 1.0);
                let rot = self.body.orientation.rotation();
                self.last_torso_rot = rot;
                let cam_t = *self.body.camera_in_torso();
                self.localizer.torso_pos.z = BEAM_TORSO_HEIGHT;
                self.localizer.beamed(x, y, &rot, &cam_t);
            } else {
                self.pending_beam = Some((x, y, yaw, n - 1));
            }
        }
        self.ball.predict(self.time);
        self.had_vision = p.vision.is_some();
        let mut vision_height = None;
        if let Some(v) = &p.vision {
            let side = self.game.frame_side();
            if side != self.frame {
                self.change_frame(side);
            }
            let obs = Observations::from_vision(v, side);
            self.marks = obs.marks();
            let cam_t = *self.body.camera_in_torso();
            // Gravity as the accelerometer sees it, when the torso is quiet:
            // a tilt guess independent of the filter for a fresh start.
            let mut ups: SmallVec<[Vector3<f64>; 1]> = SmallVec::new();
            let a = self.body.acc;
            if (a.norm() - GRAVITY).abs() < 0.3 && self.body.gyro.norm() < 0.2 {
                ups.push(cam_t.rot.transpose() * a.normalize());
            }
            if let Some(sol) = self.localizer.correct(&obs, &cam_t, &ups, self.time) {
                if sol.rows >= 8 {
                    let torso_rot = sol.pose.rot * cam_t.rot.transpose();
                    let q = UnitQuaternion::from_rotation_matrix(
                        &Rotation3::from_matrix_unchecked(localization::orthonormalize(&torso_rot)),
                    );
                    self.body.correct_orientation(&q, 1.0);
                    self.last_torso_rot = self.body.orientation.rotation();
                    vision_height = Some(sol.pose.pos.z);
                }
            }
            if self.localizer.valid {
                let camera = self.localizer.camera;
                // upright and quiet: the camera's rotation is trusted
                if !self.fallen && self.body.gyro.norm() < 1.0 {
                    self.observe_own_limbs(&v.players, &camera.rot);
                }
                if let Some(b) = v.ball.filter(localization::polar_ok) {
                    self.observe_ball(&camera, &b);
                }
                let now = self.time.unwrap_or(0.0);
                let unum = self.game.unum;
                let team = self.game.team_name.as_deref();
                self.players.observe(&v.players, &camera, team, unum, now);
            }
        }
        self.head_height = vision_height.unwrap_or(self.body.head_height);
        let margin = 0.01;
        self.fallen = if self.fallen {
            self.head_height < FALLEN_HEAD_HEIGHT + margin
        } else {
            self.head_height < FALLEN_HEAD_HEIGHT - margin
        };
    }

    /// The server's frame turned by 180 degrees (the agent joined the right
    /// team): turn the pose estimates with it, forget ball and players.
    fn change_frame(&mut self, side: Side) {
        self.frame = side;
        let half = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
        let q = half * self.body.orientation.q;
        self.body.correct_orientation(&q, 1.0);
        let r = *half.to_rotation_matrix().matrix();
        let loc = &mut self.localizer;
        loc.camera = Pose::new(r * loc.camera.rot, r * loc.camera.pos);
        loc.torso_pos = r * loc.torso_pos;
        self.last_torso_rot = self.body.orientation.rotation();
        self.ball = Ball::default();
        self.players = Players::default();
        // estimated in the old frame: measured again in the new one
        self.vision_offset = VisionOffset::default();
    }

    /// Leg odometry and IMU: carries the torso pose one cycle.
    fn predict_pose(&mut self) {
        let rot = self.body.orientation.rotation();
        let feet = [
            self.body.part(BodyId::LeftFoot).pos,
            self.body.part(BodyId::RightFoot).pos,
        ];
        let loads = [self.body.foot_load(true), self.body.foot_load(false)];
        let support = if loads[0] >= loads[1] { 0 } else { 1 };
        let step = (loads[support] > 1.0)
            .then(|| self.last_torso_rot * self.last_feet[support] - rot * feet[support]);
        let turn = self.body.last_rotation.angle();
        let cam_t = *self.body.camera_in_torso();
        self.localizer.predict(&rot, step, turn, &cam_t);
        // Feet on the ground: the kinematic height is the torso's z.
        if loads[0] + loads[1] > 5.0 {
            self.localizer
                .set_torso_height(self.body.torso_height, &rot, &cam_t);
        }
        self.last_feet = feet;
        self.last_torso_rot = rot;
    }

    /// The own lower arms and feet in view: each sighting against forward
    /// kinematics measures the vision's calibration offset
    /// ([`vision_offset`]). Only with the own team and number known.
    fn observe_own_limbs(&mut self, seen: &[SeenPlayer<'_>], camera_rot: &Matrix3<f64>) {
        let (Some(team), Some(unum)) = (self.game.team_name.as_deref(), self.game.unum) else {
            return;
        };
        let Some(own) = seen.iter().find(|s| s.team == team && s.unum == unum) else {
            return;
        };
        let cam_t = *self.body.camera_in_torso();
        for (part, body) in [
            (BodyPart::LeftLowerArm, BodyId::LeftLowerArm),
            (BodyPart::RightLowerArm, BodyId::RightLowerArm),
            (BodyPart::LeftFoot, BodyId::LeftFoot),
            (BodyPart::RightFoot, BodyId::RightFoot),
        ] {
            if let Some(polar) = own.part(part) {
                let in_camera = cam_t.rot.transpose() * (self.body.part(body).pos - cam_t.pos);
                self.vision_offset.observe(&polar, &in_camera, camera_rot);
            }
        }
    }

    fn observe_ball(&mut self, camera: &Pose, b: &crate::protocol::Polar) {
        let seen = b.to_camera_cartesian();
        // the server's calibration offset (vision_offset), camera frame
        let offset = camera.rot.transpose() * self.vision_offset.offset();
        let cam_t = *self.body.camera_in_torso();
        let on_feet = self.body.foot_load(true) + self.body.foot_load(false) > 5.0;
        let up = cam_t.rot.transpose() * self.body.orientation.up_in_torso();
        // on the feet, the ground decides the distance within its rounding
        // (ball_sighting); the seen point is the true one plus the offset
        let ranged = (on_feet && b.distance > 0.0)
            .then(|| {
                ball_sighting::ground_distance(
                    &(seen / b.distance),
                    &up,
                    self.body.head_height,
                    BALL_RADIUS + offset.dot(&up),
                    b.distance,
                )
            })
            .flatten()
            .map_or(seen, |d| seen * (d / b.distance));
        let c = ranged - offset;
        // the localized camera has taken the offset in already (every
        // landmark carries it: the pose fits them shifted by it), so the
        // team-frame point is the seen one from there
        let pos = camera.transform(&ranged);
        let d = b.distance;
        // Bearing noise plus what the pose is likely off by.
        let sigma = (0.0026 * d).hypot(0.01 + 0.004 * d);
        self.ball.observe(
            &BallMeasurement {
                pos,
                sigma,
                relative: cam_t.transform(&c),
            },
            self.time,
        );
    }

    /// Upright, or which way the robot lies, agreeing with [`World::fallen`].
    pub fn fall_state(&self) -> self::body::FallState {
        self.body.fall_direction(self.fallen)
    }

    /// The camera's position in the team frame, when known.
    pub fn camera_position(&self) -> Option<Vector3<f64>> {
        self.localizer
            .valid
            .then(|| self.localizer.camera.pos + self.ground_offset())
    }

    /// What the localized pose is off by on the ground: the landmarks all
    /// carry the vision's calibration offset, so the pose that fits them is
    /// shifted by minus it (the kinematic height holds z).
    fn ground_offset(&self) -> Vector3<f64> {
        let e = self.vision_offset.offset();
        Vector3::new(e.x, e.y, 0.0)
    }

    /// Heading of the camera's forward axis in the team frame, radians.
    pub fn camera_heading(&self) -> Option<f64> {
        self.localizer
            .valid
            .then(|| heading(&self.localizer.camera.rot))
    }

    /// Torso centre in the team frame, when known.
    pub fn torso_position(&self) -> Option<Vector3<f64>> {
        self.localizer
            .valid
            .then(|| self.localizer.torso_pos + self.ground_offset())
    }

    /// Heading of the torso's forward axis in the team frame, radians.
    pub fn torso_heading(&self) -> Option<f64> {
        self.localizer
            .valid
            .then(|| heading(&self.body.orientation.rotation()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{parse, FootPressure, Polar, SeenLine, Vision};
    use proptest::prelude::*;

    fn polar() -> impl Strategy<Value = Polar> {
        let num = prop_oneof![
            -100.0..100.0f64,
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(0.0),
            Just(1e300)
        ];
        (num.clone(), num.clone(), num).prop_map(|(d, a, e)| Polar {
            distance: d,
            azimuth: a,
            elevation: e,
        })
    }

    #[test]
    fn toe_joints_make_an_unknown_robot_type_4() {
        let text = include_str!("../../tests/fixtures/scan_5_t4/server.sexp");
        let mut w = World::new(WorldConfig::default());
        assert_eq!(w.body.model.robot_type.id(), 0);
        for line in text.lines().take(5) {
            if let Ok(p) = parse(line.as_bytes()) {
                w.update(&p);
            }
        }
        assert_eq!(w.body.model.robot_type.id(), 4);
        // A given type is kept.
        let mut w = World::new(WorldConfig {
            robot_type: RobotType::new(2),
            ..WorldConfig::default()
        });
        for line in text.lines().take(5) {
            if let Ok(p) = parse(line.as_bytes()) {
                w.update(&p);
            }
        }
        assert_eq!(w.body.model.robot_type.id(), 2);
    }

    proptest! {
        // Each case replays 30 messages first: 64 cases keep debug test
        // runs short.
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any numbers the parser could hand over (NaN, inf, nonsense)
        /// leave the world without a panic and without NaN outputs.
        #[test]
        fn garbage_never_panics_or_poisons(
            marks in proptest::collection::vec(polar(), 0..12),
            ball in proptest::option::of(polar()),
            gyro in proptest::array::uniform3(-1e4..1e4f64),
            acc in proptest::array::uniform3(-1e4..1e4f64),
            angle in -10.0..10.0f64,
            force in prop_oneof![-1e3..1e3f64, Just(f64::NAN)],
            time in prop_oneof![0.0..1e4f64, Just(f64::NAN)],
        ) {
            let text = include_str!("../../tests/fixtures/scan_1_t0/server.sexp");
            let mut w = World::new(WorldConfig::default());
            for line in text.lines().take(30) {
                if let Ok(p) = parse(line.as_bytes()) {
                    w.update(&p);
                }
            }
            let mut v = Vision { ball, ..Default::default() };
            for (k, m) in marks.iter().enumerate() {
                if k < 8 {
                    v.landmarks[k] = Some(*m);
                } else {
                    v.lines.push(SeenLine { start: *m, end: marks[0] });
                }
            }
            let mut p = Perception {
                time: Some(time),
                gyro: Some(Vector3::from(gyro)),
                accelerometer: Some(Vector3::from(acc)),
                vision: Some(v),
                ..Default::default()
            };
            p.joints[JointId::HeadYaw] = Some(angle);
            p.foot_pressure[0] = Some(FootPressure {
                center: Vector3::zeros(),
                force: Vector3::new(0.0, 0.0, force),
            });
            for _ in 0..3 {
                w.update(&p);
            }
            if let Some(c) = w.camera_position() {
                prop_assert!(c.iter().all(|v| v.is_finite()));
            }
            if let Some(b) = w.ball.position() {
                prop_assert!(b.iter().all(|v| v.is_finite()), "{:?}", b);
            }
            prop_assert!(w.head_height.is_finite());
        }
    }
}
