//! What one server message says, typed: the output of [`super::parse()`].
//!
//! Units are converted at the border: angles in radians, angular velocities
//! in rad/s, distances in metres. Strings (team names, heard messages) borrow
//! from the message text, so a perception costs no heap allocation unless a
//! list outgrows its inline capacity.

use nalgebra::Vector3;
use smallvec::SmallVec;

use super::joints::Joints;

/// A point seen by the camera: distance, azimuth (positive left), elevation
/// (positive up), in the camera frame (protocol.md §5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polar {
    /// Metres.
    pub distance: f64,
    /// Radians, 0 ahead, positive to the left.
    pub azimuth: f64,
    /// Radians, positive up.
    pub elevation: f64,
}

impl Polar {
    /// The point in the camera's Cartesian frame (x ahead, y left, z up).
    pub fn to_camera_cartesian(&self) -> Vector3<f64> {
        let (sa, ca) = self.azimuth.sin_cos();
        let (se, ce) = self.elevation.sin_cos();
        Vector3::new(
            self.distance * ce * ca,
            self.distance * ce * sa,
            self.distance * se,
        )
    }
}

/// The fixed landmarks, by their absolute names (never flipped for the
/// right team; protocol.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Landmark {
    G1L,
    G2L,
    G1R,
    G2R,
    F1L,
    F2L,
    F1R,
    F2R,
}

impl Landmark {
    pub const ALL: [Landmark; 8] = [
        Landmark::G1L,
        Landmark::G2L,
        Landmark::G1R,
        Landmark::G2R,
        Landmark::F1L,
        Landmark::F2L,
        Landmark::F1R,
        Landmark::F2R,
    ];

    pub fn from_name(name: &[u8]) -> Option<Landmark> {
        Some(match name {
            b"G1L" => Landmark::G1L,
            b"G2L" => Landmark::G2L,
            b"G1R" => Landmark::G1R,
            b"G2R" => Landmark::G2R,
            b"F1L" => Landmark::F1L,
            b"F2L" => Landmark::F2L,
            b"F1R" => Landmark::F1R,
            b"F2R" => Landmark::F2R,
            _ => return None,
        })
    }

    pub const fn index(self) -> usize {
        self as usize
    }

    /// Position in the global (left team's) field frame, metres.
    pub fn global_position(self) -> Vector3<f64> {
        let (x, y, z) = match self {
            Landmark::G1L => (-15.0, 1.05, 0.8),
            Landmark::G2L => (-15.0, -1.05, 0.8),
            Landmark::G1R => (15.0, 1.05, 0.8),
            Landmark::G2R => (15.0, -1.05, 0.8),
            Landmark::F1L => (-15.0, 10.0, 0.0),
            Landmark::F2L => (-15.0, -10.0, 0.0),
            Landmark::F1R => (15.0, 10.0, 0.0),
            Landmark::F2R => (15.0, -10.0, 0.0),
        };
        Vector3::new(x, y, z)
    }
}

/// The body parts a `P` entry may show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodyPart {
    Head,
    RightLowerArm,
    LeftLowerArm,
    RightFoot,
    LeftFoot,
}

impl BodyPart {
    pub const ALL: [BodyPart; 5] = [
        BodyPart::Head,
        BodyPart::RightLowerArm,
        BodyPart::LeftLowerArm,
        BodyPart::RightFoot,
        BodyPart::LeftFoot,
    ];

    pub fn from_name(name: &[u8]) -> Option<BodyPart> {
        Some(match name {
            b"head" => BodyPart::Head,
            b"rlowerarm" => BodyPart::RightLowerArm,
            b"llowerarm" => BodyPart::LeftLowerArm,
            b"rfoot" => BodyPart::RightFoot,
            b"lfoot" => BodyPart::LeftFoot,
            _ => return None,
        })
    }

    pub const fn index(self) -> usize {
        self as usize
    }
}

/// A robot in view (possibly this agent itself: it sees its own arms/feet).
#[derive(Debug, Clone, PartialEq)]
pub struct SeenPlayer<'a> {
    pub team: &'a str,
    pub unum: u8,
    /// Indexed by [`BodyPart::index`].
    pub parts: [Option<Polar>; 5],
}

impl SeenPlayer<'_> {
    pub fn part(&self, part: BodyPart) -> Option<Polar> {
        self.parts[part.index()]
    }
}

/// A field-line segment clipped to the view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenLine {
    pub start: Polar,
    pub end: Polar,
}

/// The `See` perceptor (every third message).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Vision<'a> {
    pub ball: Option<Polar>,
    /// Indexed by [`Landmark::index`].
    pub landmarks: [Option<Polar>; 8],
    pub lines: SmallVec<[SeenLine; 24]>,
    pub players: SmallVec<[SeenPlayer<'a>; 12]>,
}

impl Vision<'_> {
    pub fn landmark(&self, l: Landmark) -> Option<Polar> {
        self.landmarks[l.index()]
    }

    /// How many flags and posts are in view.
    pub fn landmark_count(&self) -> usize {
        self.landmarks.iter().filter(|l| l.is_some()).count()
    }
}

/// `(GS ...)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GameStateInfo<'a> {
    /// Only in the first GS after a successful init.
    pub unum: Option<u8>,
    pub side: Option<Side>,
    pub score_left: Option<u32>,
    pub score_right: Option<u32>,
    /// Game time, seconds.
    pub game_time: Option<f64>,
    /// The play mode's absolute name as sent (`KickOff_Left`, ...).
    pub play_mode: Option<&'a str>,
}

/// Which half of the field a team defends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Left,
    Right,
}

impl Side {
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
}

/// One foot's force-resistance perceptor `(FRP (n lf) (c ..) (f ..))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPressure {
    /// Centre of pressure in the foot frame, metres.
    pub center: Vector3<f64>,
    /// Force, newtons.
    pub force: Vector3<f64>,
}

/// Which contact sensor an FRP comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FootSensor {
    LeftFoot,
    RightFoot,
    LeftToe,
    RightToe,
}

impl FootSensor {
    pub fn from_name(name: &[u8]) -> Option<FootSensor> {
        Some(match name {
            b"lf" => FootSensor::LeftFoot,
            b"rf" => FootSensor::RightFoot,
            b"lf1" => FootSensor::LeftToe,
            b"rf1" => FootSensor::RightToe,
            _ => return None,
        })
    }
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Where a heard message came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeardFrom {
    /// This agent said it.
    Myself,
    /// Bearing to the speaker in the listener's team field frame, radians.
    Direction(f64),
}

/// `(hear TEAM TIME self|DIR MSG)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heard<'a> {
    pub team: &'a str,
    /// Game time, seconds.
    pub time: f64,
    pub from: HeardFrom,
    pub message: &'a str,
}

/// Training-only vision entries (off in competitions). Parsed so that replay
/// tools can compare against them; **never** used by play.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrainingTruth {
    pub my_position: Option<Vector3<f64>>,
    /// Heading of the head's forward axis, radians.
    pub my_orientation: Option<f64>,
    pub ball_position: Option<Vector3<f64>>,
}

/// Everything one server message says.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Perception<'a> {
    /// Simulator time, seconds (not game time).
    pub time: Option<f64>,
    pub game_state: Option<GameStateInfo<'a>>,
    /// Torso angular velocity, torso frame, rad/s.
    pub gyro: Option<Vector3<f64>>,
    /// Torso proper acceleration, torso frame, m/s².
    pub accelerometer: Option<Vector3<f64>>,
    /// Joint angles in radians, `None` where the message did not say.
    pub joints: Joints<Option<f64>>,
    /// Indexed by [`FootSensor::index`]; present only while in contact.
    pub foot_pressure: [Option<FootPressure>; 4],
    pub vision: Option<Vision<'a>>,
    pub heard: SmallVec<[Heard<'a>; 4]>,
    pub training: TrainingTruth,
    /// Predicates (or sub-entries) this parser does not know, skipped.
    pub unknown_predicates: u32,
    /// Body-sensor predicates dropped because a value was not finite (the
    /// server prints `nan` when a robot's physics blows up); the rest of the
    /// message is kept.
    pub non_finite_predicates: u32,
}
