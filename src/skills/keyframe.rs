//! Keyframe motions: a TOML file format (`motions/*.toml`), its checker and
//! a player that turns a motion into joint targets cycle by cycle.
//!
//! # File format
//!
//! ```toml
//! name = "getup_front"            # required
//! description = "..."             # optional
//! interpolation = "smooth"        # default for frames: "linear" | "smooth"
//! time_scale = 1.0                # every duration is multiplied by it
//! mirror = false                  # play left and right swapped
//!
//! [[abort]]                       # any number; the motion stops when one holds
//! when = "tilt_above"             # "tilt_above" | "tilt_below" (deg from upright)
//!                                 # | "angular_speed_above" (deg/s)
//! value = 70.0
//! from_frame = 2                  # active from this frame on (default 0)
//! until_frame = 4                 # ... up to and including this one (default: last)
//!
//! [[frame]]
//! name = "tuck"                   # optional, for messages and logs
//! duration = 0.2                  # s to go from the previous frame to this one
//! interpolation = "linear"        # optional, overrides the default
//! saturate = false                # true: the joints may not keep up (see below)
//! joints = { hip_pitch = 90.0, left_knee_pitch = -120.0 }   # degrees
//!
//! [[frame.override]]              # per robot type
//! types = [1, 3]
//! duration = 0.25                 # optional
//! joints = { knee_pitch = -110.0 }  # merged over the frame's joints
//! ```
//!
//! Joint names are [`joint_name`]s: `head_yaw`, `left_hip_pitch`,
//! `right_ankle_roll`, ... A name without its side (`hip_pitch`) sets both
//! sides: the left one as written, the right one mirrored (roll and yaw
//! angles change sign, [`JointId::mirror_flips_sign`]). A joint a frame does
//! not name keeps the target it had; before its first mention it holds the
//! angle it had when the motion started. Joints no frame names are not
//! controlled by the motion.
//!
//! # Why a speed check
//!
//! A frame asks each joint for `|Δ| / duration` (linear) or `π/2 · |Δ| /
//! duration` (smooth, at its peak). More than the type's maximum speed
//! (protocol.md §3) cannot be followed: the motion runs late and its timing
//! — which is what get-ups are tuned for — is not what the file says. The
//! checker reports such frames for every type, unless the frame says
//! `saturate = true` (a deliberate "as fast as the motor goes"). The first
//! frame starts from wherever the body is, so only later frames are checked.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::joint_control::CYCLE;
use crate::data_file::line_of;
use crate::protocol::{JointId, Joints, RobotType};

/// The file name of a joint in motion files.
pub const fn joint_name(joint: JointId) -> &'static str {
    JOINT_NAMES[joint as usize]
}

const JOINT_NAMES: [&str; 24] = [
    "head_yaw",
    "head_pitch",
    "left_shoulder_pitch",
    "left_shoulder_roll",
    "left_elbow_yaw",
    "left_elbow_roll",
    "right_shoulder_pitch",
    "right_shoulder_roll",
    "right_elbow_yaw",
    "right_elbow_roll",
    "left_hip_yaw_pitch",
    "left_hip_roll",
    "left_hip_pitch",
    "left_knee_pitch",
    "left_ankle_pitch",
    "left_ankle_roll",
    "left_toe_pitch",
    "right_hip_yaw_pitch",
    "right_hip_roll",
    "right_hip_pitch",
    "right_knee_pitch",
    "right_ankle_pitch",
    "right_ankle_roll",
    "right_toe_pitch",
];

/// The joints a file name sets: one, or both sides for a name without side.
fn joints_named(name: &str) -> Option<Vec<JointId>> {
    if let Some(i) = JOINT_NAMES.iter().position(|n| *n == name) {
        return Some(vec![JointId::ALL[i]]);
    }
    let left = format!("left_{name}");
    let i = JOINT_NAMES.iter().position(|n| *n == left)?;
    let j = JointId::ALL[i];
    Some(vec![j, j.mirrored()])
}

/// How a frame moves from the previous targets to its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    Linear,
    /// Half a cosine: zero speed at both ends, so consecutive frames join
    /// without a jerk.
    #[default]
    Smooth,
}

impl Interpolation {
    /// Fraction of the way at `u` in 0..1.
    fn at(self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match self {
            Interpolation::Linear => u,
            Interpolation::Smooth => 0.5 - 0.5 * (std::f64::consts::PI * u).cos(),
        }
    }

    /// Peak speed over the frame as a multiple of `|Δ| / duration`.
    fn peak_factor(self) -> f64 {
        match self {
            Interpolation::Linear => 1.0,
            Interpolation::Smooth => std::f64::consts::FRAC_PI_2,
        }
    }
}

/// When a motion gives up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AbortWhen {
    /// Torso tilt from upright above `value` degrees.
    TiltAbove,
    /// Torso tilt from upright below `value` degrees.
    TiltBelow,
    /// Torso angular speed above `value` deg/s.
    AngularSpeedAbove,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AbortFile {
    when: AbortWhen,
    value: f64,
    #[serde(default)]
    from_frame: usize,
    until_frame: Option<usize>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OverrideFile {
    types: Vec<u8>,
    duration: Option<f64>,
    #[serde(default)]
    joints: BTreeMap<String, Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameFile {
    name: Option<String>,
    duration: f64,
    interpolation: Option<Interpolation>,
    #[serde(default)]
    saturate: bool,
    #[serde(default)]
    joints: BTreeMap<String, Spanned<f64>>,
    #[serde(default, rename = "override")]
    overrides: Vec<Spanned<OverrideFile>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotionFile {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    interpolation: Interpolation,
    #[serde(default = "one")]
    time_scale: f64,
    #[serde(default)]
    mirror: bool,
    #[serde(default)]
    abort: Vec<Spanned<AbortFile>>,
    frame: Vec<Spanned<FrameFile>>,
}

fn one() -> f64 {
    1.0
}

/// An abort condition of a motion, angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Abort {
    pub when: AbortWhen,
    /// rad or rad/s
    pub value: f64,
    pub from_frame: usize,
    pub until_frame: usize,
}

/// A per-type variant of a frame.
#[derive(Debug, Clone, PartialEq)]
struct Override {
    types: [bool; 5],
    duration: Option<f64>,
    joints: Joints<Option<f64>>,
}

/// One keyframe: targets in radians for the joints it names.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub name: Option<String>,
    pub duration: f64,
    pub interpolation: Interpolation,
    pub saturate: bool,
    pub joints: Joints<Option<f64>>,
    overrides: Vec<Override>,
}

impl Frame {
    /// A frame without per-type overrides (for motions built in code, such
    /// as a transition into a pose).
    pub fn new(
        name: Option<String>,
        duration: f64,
        interpolation: Interpolation,
        joints: Joints<Option<f64>>,
    ) -> Frame {
        Frame {
            name,
            duration,
            interpolation,
            saturate: false,
            joints,
            overrides: Vec::new(),
        }
    }

    /// Duration and targets for one type (overrides applied).
    fn for_type(&self, robot_type: RobotType) -> (f64, Joints<Option<f64>>) {
        let mut duration = self.duration;
        let mut joints = self.joints;
        for o in &self.overrides {
            if o.types[usize::from(robot_type.id())] {
                duration = o.duration.unwrap_or(duration);
                for (j, v) in o.joints.iter() {
                    if v.is_some() {
                        joints[j] = *v;
                    }
                }
            }
        }
        (duration, joints)
    }
}

/// A checked motion, ready to play.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub name: String,
    pub description: String,
    pub time_scale: f64,
    pub mirror: bool,
    pub frames: Vec<Frame>,
    pub aborts: Vec<Abort>,
}

/// Collects `file:line: message` strings.
struct Problems<'a> {
    path: &'a Path,
    text: &'a str,
    list: Vec<String>,
}

impl Problems<'_> {
    fn at(&mut self, offset: usize, message: impl std::fmt::Display) {
        let line = line_of(self.text, offset);
        self.list
            .push(format!("{}:{line}: {message}", self.path.display()));
    }
}

/// Joint targets of a `joints` table, degrees to radians, with the names,
/// ranges and side conflicts checked.
fn joint_table(
    table: &BTreeMap<String, Spanned<f64>>,
    context: &str,
    problems: &mut Problems<'_>,
) -> Joints<Option<f64>> {
    let mut out = Joints::<Option<f64>>::default();
    let mut explicit = Joints::<bool>::default();
    // side names first, so that a both-sides name can see a conflict
    let mut entries: Vec<_> = table.iter().collect();
    entries.sort_by_key(|(name, _)| joints_named(name).map_or(0, |v| v.len()));
    for (name, value) in entries {
        let offset = value.span().start;
        let deg = *value.get_ref();
        let Some(joints) = joints_named(name) else {
            problems.at(offset, format!("{context}: unknown joint `{name}`"));
            continue;
        };
        if !deg.is_finite() {
            problems.at(offset, format!("{context}: {name} = {deg} is not a number"));
            continue;
        }
        for (k, j) in joints.iter().enumerate() {
            let v = if k == 1 && j.mirror_flips_sign() {
                -deg
            } else {
                deg
            };
            let (lo, hi) = j.range();
            let (lo, hi) = (lo.to_degrees(), hi.to_degrees());
            if v < lo - 1e-9 || v > hi + 1e-9 {
                problems.at(
                    offset,
                    format!(
                        "{context}: {} = {v} deg is outside its range {lo:.0}..{hi:.0}",
                        joint_name(*j)
                    ),
                );
                continue;
            }
            if explicit[*j] {
                problems.at(
                    offset,
                    format!("{context}: `{name}` sets {} a second time", joint_name(*j)),
                );
                continue;
            }
            if joints.len() == 1 {
                explicit[*j] = true;
            }
            out[*j] = Some(v.to_radians());
        }
    }
    out
}

impl Motion {
    /// Parses and checks motion text that came from `path`.
    pub fn parse(path: &Path, text: &str) -> Result<Motion, Vec<String>> {
        let file: MotionFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(1, |s| line_of(text, s.start));
            vec![format!("{}:{line}: {}", path.display(), e.message())]
        })?;
        let mut problems = Problems {
            path,
            text,
            list: Vec::new(),
        };
        if file.name.trim().is_empty() {
            problems.at(0, "name is empty");
        }
        if !(file.time_scale.is_finite() && file.time_scale > 0.0) {
            problems.at(
                0,
                format!("time_scale = {} must be positive", file.time_scale),
            );
        }
        if file.frame.is_empty() {
            problems.at(text.len(), "a motion needs at least one [[frame]]");
        }
        let mut frames = Vec::with_capacity(file.frame.len());
        for (i, spanned) in file.frame.iter().enumerate() {
            let offset = spanned.span().start;
            let f = spanned.get_ref();
            let context = match &f.name {
                Some(n) => format!("frame {i} ({n})"),
                None => format!("frame {i}"),
            };
            if !(f.duration.is_finite() && f.duration > 0.0) {
                problems.at(
                    offset,
                    format!("{context}: duration = {} must be positive", f.duration),
                );
            }
            let joints = joint_table(&f.joints, &context, &mut problems);
            let mut overrides = Vec::new();
            for o in &f.overrides {
                let o_offset = o.span().start;
                let o = o.get_ref();
                let mut types = [false; 5];
                if o.types.is_empty() {
                    problems.at(o_offset, format!("{context}: override without types"));
                }
                for &t in &o.types {
                    match RobotType::new(t) {
                        Some(_) => types[usize::from(t)] = true,
                        None => problems.at(
                            o_offset,
                            format!("{context}: override for type {t}, types are 0..4"),
                        ),
                    }
                }
                if let Some(d) = o.duration {
                    if !(d.is_finite() && d > 0.0) {
                        problems.at(
                            o_offset,
                            format!("{context}: override duration = {d} must be positive"),
                        );
                    }
                }
                let joints = joint_table(&o.joints, &format!("{context} override"), &mut problems);
                overrides.push(Override {
                    types,
                    duration: o.duration,
                    joints,
                });
            }
            frames.push((
                offset,
                Frame {
                    name: f.name.clone(),
                    duration: f.duration,
                    interpolation: f.interpolation.unwrap_or(file.interpolation),
                    saturate: f.saturate,
                    joints,
                    overrides,
                },
            ));
        }
        let last = frames.len().saturating_sub(1);
        let mut aborts = Vec::new();
        for a in &file.abort {
            let offset = a.span().start;
            let a = a.get_ref();
            let until = a.until_frame.unwrap_or(last);
            if a.from_frame > last || until > last || a.from_frame > until {
                problems.at(
                    offset,
                    format!(
                        "abort: frames {}..={until} not within the motion's 0..={last}",
                        a.from_frame
                    ),
                );
            }
            if !(a.value.is_finite() && a.value >= 0.0) {
                problems.at(offset, format!("abort: value = {} must be >= 0", a.value));
            }
            aborts.push(Abort {
                when: a.when,
                value: a.value.to_radians(),
                from_frame: a.from_frame,
                until_frame: until,
            });
        }
        check_speeds(&frames, file.time_scale, &mut problems);
        if !problems.list.is_empty() {
            return Err(problems.list);
        }
        Ok(Motion {
            name: file.name,
            description: file.description,
            time_scale: file.time_scale,
            mirror: file.mirror,
            frames: frames.into_iter().map(|(_, f)| f).collect(),
            aborts,
        })
    }

    /// Reads and checks a motion file.
    pub fn load(path: &Path) -> Result<Motion, Vec<String>> {
        let text =
            std::fs::read_to_string(path).map_err(|e| vec![format!("{}: {e}", path.display())])?;
        Motion::parse(path, &text)
    }

    /// This motion with the durations of the frames named `name` (their
    /// per-type overrides too) multiplied by `factor` (> 0): a kick's power
    /// from one file, a slower strike for a shorter pass.
    pub fn with_frames_scaled(&self, name: &str, factor: f64) -> Motion {
        let mut m = self.clone();
        if !(factor.is_finite() && factor > 0.0) {
            return m;
        }
        for f in m
            .frames
            .iter_mut()
            .filter(|f| f.name.as_deref() == Some(name))
        {
            f.duration *= factor;
            for o in &mut f.overrides {
                o.duration = o.duration.map(|d| d * factor);
            }
        }
        m
    }

    /// This motion with the joints of the first frame named `name` changed
    /// by `edit` (radians, as the file's frame names them before per-type
    /// overrides, which stay as they are); unchanged when `edit` returns
    /// false or no frame has the name.
    pub fn with_frame_edited(
        &self,
        name: &str,
        edit: impl FnOnce(&mut Joints<Option<f64>>) -> bool,
    ) -> Motion {
        let mut m = self.clone();
        if let Some(f) = m
            .frames
            .iter_mut()
            .find(|f| f.name.as_deref() == Some(name))
        {
            let mut joints = f.joints;
            if edit(&mut joints) {
                f.joints = joints;
            }
        }
        m
    }

    /// Total duration for a type, s.
    pub fn duration(&self, robot_type: RobotType) -> f64 {
        self.frames
            .iter()
            .map(|f| f.for_type(robot_type).0 * self.time_scale)
            .sum()
    }
}

/// The speed check of the module docs, for every type.
fn check_speeds(frames: &[(usize, Frame)], time_scale: f64, problems: &mut Problems<'_>) {
    if !(time_scale.is_finite() && time_scale > 0.0) {
        return;
    }
    for robot_type in RobotType::ALL {
        let mut previous = Joints::<Option<f64>>::default();
        for (i, (offset, frame)) in frames.iter().enumerate() {
            let (duration, joints) = frame.for_type(robot_type);
            let duration = duration * time_scale;
            for (j, target) in joints.iter() {
                let (Some(t), Some(p)) = (*target, previous[j]) else {
                    continue;
                };
                if i == 0 || frame.saturate || !robot_type.has_joint(j) || duration <= 0.0 {
                    continue;
                }
                let speed = (t - p).abs() / duration * frame.interpolation.peak_factor();
                let max = robot_type.max_joint_speed(j);
                if speed > max + 1e-9 {
                    problems.at(
                        *offset,
                        format!(
                            "frame {i}: type {} {} needs {speed:.2} rad/s, more than its {max:.2} \
                             (lengthen the frame or set saturate = true)",
                            robot_type.id(),
                            joint_name(j)
                        ),
                    );
                }
            }
            for (j, target) in joints.iter() {
                if target.is_some() {
                    previous[j] = *target;
                }
            }
        }
    }
}

/// Checks a motion file for `nao3d check`: the motion, or every problem as
/// `file:line: message`.
pub fn check_motion_file(path: &Path) -> Result<Motion, Vec<String>> {
    Motion::load(path)
}

/// What the player needs to know about the body each cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Measured joint angles, rad.
    pub angles: Joints<Option<f64>>,
    /// Angle between the torso's up axis and the vertical, rad.
    pub torso_tilt: f64,
    /// Torso angular speed (gyro norm), rad/s.
    pub angular_speed: f64,
}

/// Where a played motion is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress {
    /// In frame `frame`.
    Running { frame: usize },
    /// Past the last frame; the targets hold its pose.
    Finished,
    /// An abort condition held in frame `frame`; the targets hold the
    /// measured angles.
    Aborted { frame: usize, when: AbortWhen },
}

/// One cycle of a played motion: the targets for when the command acts,
/// the speeds for the controller's feed-forward
/// ([`super::joint_control::JointController::step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayerStep {
    pub targets: Joints<Option<f64>>,
    pub speeds: Joints<f64>,
    pub progress: Progress,
}

/// One frame resolved for a type: absolute targets for every controlled
/// joint, duration scaled.
#[derive(Debug, Clone)]
struct Resolved {
    end: f64,
    duration: f64,
    interpolation: Interpolation,
    targets: Joints<Option<f64>>,
}

/// Plays a [`Motion`] for one robot type. Pure: no clock, no socket; the
/// caller passes the cycle's `dt` and the body.
#[derive(Debug, Clone)]
pub struct KeyframePlayer {
    name: String,
    frames: Vec<Resolved>,
    aborts: Vec<Abort>,
    controlled: Joints<bool>,
    mirrored: bool,
    start: Option<Joints<Option<f64>>>,
    elapsed: f64,
    outcome: Option<Progress>,
}

fn mirror_targets(t: &Joints<Option<f64>>) -> Joints<Option<f64>> {
    Joints::from_fn(|j| t[j.mirrored()].map(|v| if j.mirror_flips_sign() { -v } else { v }))
}

impl KeyframePlayer {
    /// Targets are sampled this far ahead of the motion's clock: the
    /// command sent now acts one cycle later (protocol.md §2).
    pub const LEAD: f64 = CYCLE;

    /// Starts `motion` for `robot_type`; `mirrored` plays it with left and
    /// right swapped (on top of the file's own `mirror`).
    pub fn start(motion: &Motion, robot_type: RobotType, mirrored: bool) -> KeyframePlayer {
        let mirrored = mirrored != motion.mirror;
        let mut controlled = Joints::<bool>::default();
        let mut end = 0.0;
        let frames = motion
            .frames
            .iter()
            .map(|f| {
                let (duration, mut targets) = f.for_type(robot_type);
                if mirrored {
                    targets = mirror_targets(&targets);
                }
                for (j, t) in targets.iter() {
                    if t.is_some() && robot_type.has_joint(j) {
                        controlled[j] = true;
                    }
                }
                let duration = duration * motion.time_scale;
                end += duration;
                Resolved {
                    end,
                    duration,
                    interpolation: f.interpolation,
                    targets,
                }
            })
            .collect();
        KeyframePlayer {
            name: motion.name.clone(),
            frames,
            aborts: motion.aborts.clone(),
            controlled,
            mirrored,
            start: None,
            elapsed: 0.0,
            outcome: None,
        }
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn is_mirrored(&self) -> bool {
        self.mirrored
    }

    /// Seconds since the start.
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// Index of the frame playing now; `None` past the last one.
    pub fn frame(&self) -> Option<usize> {
        self.frame_at(self.elapsed)
    }

    /// Index of the frame playing at motion time `t`.
    fn frame_at(&self, t: f64) -> Option<usize> {
        // a hair of slack: a clock summed from 0.02 steps lands on a frame
        // boundary a rounding error early
        self.frames.iter().position(|f| t < f.end - 1e-9)
    }

    /// Targets at motion time `t`, from the start pose `start`.
    fn targets_at(&self, start: &Joints<Option<f64>>, t: f64) -> Joints<Option<f64>> {
        let mut from = *start;
        let mut begin = 0.0;
        for f in &self.frames {
            let mut to = from;
            for (j, v) in f.targets.iter() {
                if v.is_some() {
                    to[j] = *v;
                }
            }
            if t < f.end {
                let s = f.interpolation.at((t - begin) / f.duration);
                return Joints::from_fn(|j| match (from[j], to[j]) {
                    (Some(a), Some(b)) => Some(a + (b - a) * s),
                    (None, b) => b,
                    (a, None) => a,
                });
            }
            from = to;
            begin = f.end;
        }
        from
    }

    /// Advances the motion by `dt` and returns this cycle's targets.
    pub fn step(&mut self, dt: f64, body: &BodyState) -> PlayerStep {
        let start = *self.start.get_or_insert_with(|| {
            Joints::from_fn(|j| {
                if self.controlled[j] {
                    body.angles[j]
                } else {
                    None
                }
            })
        });
        let hold = |angles: &Joints<Option<f64>>, controlled: &Joints<bool>| {
            Joints::from_fn(|j| if controlled[j] { angles[j] } else { None })
        };
        if let Some(outcome) = self.outcome {
            let targets = match outcome {
                Progress::Aborted { .. } => hold(&body.angles, &self.controlled),
                _ => self.targets_at(&start, f64::INFINITY),
            };
            return PlayerStep {
                targets,
                speeds: Joints::default(),
                progress: outcome,
            };
        }
        let now = self.elapsed;
        self.elapsed += dt.max(0.0);
        let Some(frame) = self.frame_at(now) else {
            let outcome = Progress::Finished;
            self.outcome = Some(outcome);
            return PlayerStep {
                targets: self.targets_at(&start, f64::INFINITY),
                speeds: Joints::default(),
                progress: outcome,
            };
        };
        for a in &self.aborts {
            if frame < a.from_frame || frame > a.until_frame {
                continue;
            }
            let hit = match a.when {
                AbortWhen::TiltAbove => body.torso_tilt > a.value,
                AbortWhen::TiltBelow => body.torso_tilt < a.value,
                AbortWhen::AngularSpeedAbove => body.angular_speed > a.value,
            };
            if hit {
                let outcome = Progress::Aborted {
                    frame,
                    when: a.when,
                };
                self.outcome = Some(outcome);
                return PlayerStep {
                    targets: hold(&body.angles, &self.controlled),
                    speeds: Joints::default(),
                    progress: outcome,
                };
            }
        }
        let onset = now + Self::LEAD;
        let targets = self.targets_at(&start, onset);
        let after = self.targets_at(&start, onset + CYCLE);
        let speeds = Joints::from_fn(|j| match (targets[j], after[j]) {
            (Some(a), Some(b)) => (b - a) / CYCLE,
            _ => 0.0,
        });
        PlayerStep {
            targets,
            speeds,
            progress: Progress::Running { frame },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = r#"
name = "sample"
interpolation = "linear"

[[abort]]
when = "tilt_above"
value = 80.0
from_frame = 1

[[frame]]
name = "bend"
duration = 0.2
joints = { knee_pitch = -60.0, hip_roll = 10.0 }

[[frame]]
duration = 0.4
interpolation = "smooth"
joints = { left_knee_pitch = -100.0 }

  [[frame.override]]
  types = [1, 3]
  duration = 0.5
  joints = { right_knee_pitch = -90.0 }
"#;

    fn body(angles: Joints<Option<f64>>) -> BodyState {
        BodyState {
            angles,
            torso_tilt: 0.0,
            angular_speed: 0.0,
        }
    }

    fn ty(n: u8) -> RobotType {
        RobotType::new(n).unwrap()
    }

    fn motion() -> Motion {
        Motion::parse(Path::new("sample.toml"), SAMPLE).unwrap()
    }

    #[test]
    fn both_side_names_mirror_and_overrides_apply_per_type() {
        let m = motion();
        let f = &m.frames[0];
        assert_eq!(
            f.joints[JointId::LeftKneePitch],
            Some((-60.0f64).to_radians())
        );
        assert_eq!(
            f.joints[JointId::RightKneePitch],
            Some((-60.0f64).to_radians())
        );
        assert_eq!(f.joints[JointId::LeftHipRoll], Some(10.0f64.to_radians()));
        assert_eq!(
            f.joints[JointId::RightHipRoll],
            Some((-10.0f64).to_radians())
        );
        assert!((m.duration(ty(0)) - 0.6).abs() < 1e-12);
        assert!((m.duration(ty(3)) - 0.7).abs() < 1e-12);
        let (_, j1) = m.frames[1].for_type(ty(1));
        assert_eq!(j1[JointId::RightKneePitch], Some((-90.0f64).to_radians()));
        let (_, j0) = m.frames[1].for_type(ty(0));
        assert_eq!(j0[JointId::RightKneePitch], None);
    }

    #[test]
    fn scaling_named_frames_changes_only_them_and_their_overrides() {
        let m = motion();
        let s = m.with_frames_scaled("bend", 2.0);
        assert!((s.duration(ty(0)) - 0.8).abs() < 1e-12);
        assert!((s.duration(ty(3)) - 0.9).abs() < 1e-12);
        assert_eq!(s.frames[1], m.frames[1]);
        // a bad factor leaves the motion as it was
        assert_eq!(m.with_frames_scaled("bend", f64::NAN), m);
        assert_eq!(m.with_frames_scaled("none", 3.0), m);
    }

    #[test]
    fn plays_from_the_start_pose_through_the_frames() {
        let m = motion();
        let mut p = KeyframePlayer::start(&m, ty(0), false);
        let start = Joints::from_fn(|_| Some(0.0));
        let b = body(start);
        let knee = JointId::LeftKneePitch;
        let mut last = 0.0;
        let mut steps = 0;
        loop {
            let s = p.step(CYCLE, &b);
            steps += 1;
            // uncontrolled joints are left alone
            assert_eq!(s.targets[JointId::HeadYaw], None);
            let k = s.targets[knee].unwrap();
            assert!(k <= last + 1e-12, "the knee only bends");
            // the feed-forward is the targets' own rate
            if let Progress::Running { .. } = s.progress {
                let next = p.targets_at(&start, p.elapsed + KeyframePlayer::LEAD);
                assert!(((next[knee].unwrap() - k) / CYCLE - s.speeds[knee]).abs() < 1e-9);
            }
            last = k;
            if s.progress == Progress::Finished {
                break;
            }
            assert!(steps < 100);
        }
        assert!((last - (-100.0f64).to_radians()).abs() < 1e-12);
        // linear first frame: half way at half its time
        let mid = p.targets_at(&start, 0.1);
        assert!((mid[knee].unwrap() - (-30.0f64).to_radians()).abs() < 1e-12);
        // the right knee holds frame 0's value through frame 1 for type 0
        let end = p.targets_at(&start, 10.0);
        assert!((end[JointId::RightKneePitch].unwrap() - (-60.0f64).to_radians()).abs() < 1e-12);
        assert_eq!(steps, 31);
    }

    #[test]
    fn mirrored_play_swaps_sides() {
        let m = motion();
        let start = Joints::from_fn(|_| Some(0.0));
        let p = KeyframePlayer::start(&m, ty(0), true);
        let end = p.targets_at(&start, 10.0);
        assert!((end[JointId::RightKneePitch].unwrap() - (-100.0f64).to_radians()).abs() < 1e-12);
        assert!((end[JointId::LeftKneePitch].unwrap() - (-60.0f64).to_radians()).abs() < 1e-12);
        assert!((end[JointId::LeftHipRoll].unwrap() - 10.0f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn aborts_when_tilted_in_the_guarded_frames_only() {
        let m = motion();
        let mut p = KeyframePlayer::start(&m, ty(0), false);
        let mut b = body(Joints::from_fn(|_| Some(0.0)));
        b.torso_tilt = 1.5;
        // frame 0 is not guarded
        assert!(matches!(
            p.step(CYCLE, &b).progress,
            Progress::Running { frame: 0 }
        ));
        for _ in 0..9 {
            p.step(CYCLE, &b);
        }
        let s = p.step(CYCLE, &b);
        assert_eq!(
            s.progress,
            Progress::Aborted {
                frame: 1,
                when: AbortWhen::TiltAbove
            }
        );
        assert_eq!(s.targets[JointId::LeftKneePitch], Some(0.0));
        assert!(matches!(
            p.step(CYCLE, &b).progress,
            Progress::Aborted { .. }
        ));
    }

    #[test]
    fn checker_names_file_and_line() {
        let bad = r#"name = "bad"

[[frame]]
duration = 0.0
joints = { knee_pitch = 10.0, elbow = 3.0 }

[[frame]]
duration = 0.02
joints = { knee_pitch = -120.0 }

[[abort]]
when = "tilt_above"
value = 10.0
from_frame = 5
"#;
        let e = Motion::parse(Path::new("m/bad.toml"), bad).unwrap_err();
        let all = e.join("\n");
        assert!(
            all.contains("m/bad.toml:3: frame 0: duration = 0 must be positive"),
            "{all}"
        );
        assert!(
            all.contains("m/bad.toml:5: frame 0: unknown joint `elbow`"),
            "{all}"
        );
        assert!(
            all.contains("m/bad.toml:5: frame 0: left_knee_pitch = 10 deg is outside"),
            "{all}"
        );
        assert!(all.contains("m/bad.toml:11: abort: frames 5"), "{all}");
        let e = Motion::parse(
            Path::new("x.toml"),
            "name = \"x\"\n[[frame]]\nduration = 1.0\nwobble = 2\n",
        )
        .unwrap_err();
        assert!(e[0].starts_with("x.toml:4: "), "{e:?}");
    }

    #[test]
    fn checker_reports_frames_too_fast_for_a_type() {
        let fast = r#"name = "fast"
interpolation = "linear"
[[frame]]
duration = 0.5
joints = { ankle_roll = 0.0 }
[[frame]]
duration = 0.1
joints = { ankle_roll = 20.0 }
"#;
        // 0.349 rad in 0.1 s = 3.49 rad/s: over type 2's 3.47 only
        let e = Motion::parse(Path::new("f.toml"), fast).unwrap_err();
        assert_eq!(e.len(), 2, "{e:?}");
        assert!(
            e.iter()
                .all(|m| m.starts_with("f.toml:6: frame 1: type 2 ")),
            "{e:?}"
        );
        let ok = fast.replace("duration = 0.1", "duration = 0.1\nsaturate = true");
        assert!(Motion::parse(Path::new("f.toml"), &ok).is_ok());
    }

    #[test]
    fn every_file_in_motions_passes_the_checker() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("motions");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                if let Err(e) = check_motion_file(&path) {
                    panic!("{}", e.join("\n"));
                }
                n += 1;
            }
        }
        assert!(n >= 4, "{n} motion files");
        let e = check_motion_file(&dir.join("no_such_motion.toml")).unwrap_err();
        assert!(e[0].contains("no_such_motion.toml"), "{e:?}");
    }

    #[test]
    fn a_side_named_twice_is_an_error() {
        let twice = "name = \"t\"\n[[frame]]\nduration = 1.0\njoints = { knee_pitch = -10.0, left_knee_pitch = -20.0 }\n";
        let e = Motion::parse(Path::new("t.toml"), twice).unwrap_err();
        assert!(e[0].contains("sets left_knee_pitch a second time"), "{e:?}");
    }
}
