//! Every tunable of the walk, one typed struct, read from
//! `params/walk.toml` (with per-robot-type overrides) so that an optimizer
//! can rewrite it. Unknown fields are errors.

use std::borrow::Cow;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::data_file::{parse_per_type, ConfigError};

/// The walk's parameters for one robot type. Lengths in metres, times in
/// seconds, angles in degrees in the file and radians in code where a name
/// says `_rad`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkParameters {
    /// Duration of one step (single plus double support).
    pub step_duration: f64,
    /// Duration of the weight shift onto the first support foot before the
    /// first step from standing, and back to the middle after the last,
    /// at least `step_duration` (absent or shorter: `step_duration`). A
    /// shift as short as a fast step must throw the CoM sideways from a
    /// standstill with no preview of it, and the ZMP swings out of the
    /// foot to do it.
    #[serde(default)]
    pub shift_duration: f64,
    /// Duration of the first weight shift alone (from standing), s, at
    /// least `step_duration`; absent or 0: `shift_duration`. A forward walk
    /// "from standing" counts its start: the 0.22 s shift the stop wants
    /// (a calm CoM before a kick) cost 0.1 s of every 10 m sprint, and a
    /// shift of one step walked the 10 m 1 % faster with no fall (live,
    /// 2026-12-13, types 0, 2).
    #[serde(default)]
    pub start_shift_duration: f64,
    /// Fraction of a step with both feet on the ground, at its end.
    pub double_support_ratio: f64,
    /// Height of the pendulum (the CoM over the ground) for the dynamics.
    pub com_height: f64,
    /// Height of the torso centre over the soles, kinematics.
    pub torso_height: f64,
    /// Torso centre ahead of the CoM, metres (the legs and arms sit behind).
    pub torso_offset_x: f64,
    /// Forward lean of the torso, degrees.
    pub torso_pitch_deg: f64,
    /// Extra forward lean per m/s of forward walking speed, deg/(m/s)
    /// (the lean a fast forward walk wants tipped a sideways walk backward:
    /// 1-3 m of backward drift over 5 m live, 2026-12-13). Absent: 0.
    #[serde(default)]
    pub torso_pitch_deg_per_mps: f64,
    /// Lateral distance between the two soles' centres when standing.
    pub foot_separation: f64,
    /// Swing foot's speed profile: the fraction of the swing spent speeding
    /// up (and as much slowing down) of a trapezoidal profile, in (0, 0.5];
    /// absent or 0: the cosine profile.
    #[serde(default)]
    pub swing_ramp: f64,
    /// Swing foot's highest point over the ground.
    pub foot_lift: f64,
    /// ZMP reference ahead of the sole centre.
    pub zmp_offset_x: f64,
    /// ZMP reference toward the inside of the support foot.
    pub zmp_offset_y: f64,
    /// Largest forward speed, m/s.
    pub max_forward: f64,
    /// Largest backward speed, m/s (positive).
    pub max_backward: f64,
    /// Largest sideways speed, m/s.
    pub max_sideways: f64,
    /// Largest turning speed, degrees/s.
    pub max_turn_deg: f64,
    /// Added to the forward command, m/s, fading out linearly to nothing
    /// at the forward and backward limits: cancels the walk's own drift
    /// (see footsteps::trimmed_forward). Absent: 0.
    #[serde(default)]
    pub forward_trim: f64,
    /// Largest change of the forward step length between two steps, m.
    pub max_step_change: f64,
    /// Shoulder pitch swing per metre of the opposite foot's advance, deg/m.
    pub arm_swing_deg_per_m: f64,
    /// Ankle pitch correction per rad/s of torso pitch rate.
    pub gyro_ankle_pitch_gain: f64,
    /// Hip roll correction per rad/s of torso roll rate.
    pub gyro_hip_roll_gain: f64,
    /// Time constant of the torso tilt estimate, s: the gyro's pitch and
    /// roll rates integrated with this leak (a high-passed tilt: how far
    /// the torso has tipped from its mean of the last second or so, free
    /// of the integral's drift). Absent or 0: no tilt feedback.
    #[serde(default)]
    pub tilt_time_constant: f64,
    /// Ankle pitch correction per rad of that pitch tilt (the proportional
    /// term the gyro gains lack: the best walks feed the torso's tilt back
    /// to the ankles and hips). Absent: 0.
    #[serde(default)]
    pub tilt_ankle_pitch_gain: f64,
    /// Hip pitch correction per rad of pitch tilt. Absent: 0.
    #[serde(default)]
    pub tilt_hip_pitch_gain: f64,
    /// Hip roll correction per rad of roll tilt. Absent: 0.
    #[serde(default)]
    pub tilt_hip_roll_gain: f64,
    /// The leg joints' targets move at most this fraction of each joint's
    /// top speed for the robot type (6.14 rad/s; type 2's ankle 8.81 pitch,
    /// 3.47 roll; protocol.md §3), all joints of a leg slowed together so
    /// that the foot keeps to its planned path, only later: the server clips
    /// every joint on its own, which bends the foot off the path (a lagging
    /// ankle tips the sole into the ground). Absent or 0: no limit.
    #[serde(default)]
    pub leg_speed_fraction: f64,
    /// Torso raised by this much per m/s of forward step speed, m (straighter
    /// legs move the foot farther per radian of hip; the stance, at speed 0,
    /// is unchanged). Absent: 0.
    #[serde(default)]
    pub torso_height_per_mps: f64,
    /// Capture-step gains, m per rad: the swinging foot lands this much
    /// farther forward per rad of the torso's forward "capture tilt" (its
    /// high-passed pitch tilt plus the pitch rate times the pendulum's time
    /// constant sqrt(com_height / g): the tilt a point-foot pendulum reaches
    /// at rest, the capture point of Pratt et al. 2006 in angles) and this
    /// much farther toward the side it rolls to. Absent: 0 (no step
    /// adjustment; the tilt needs `tilt_time_constant` > 0).
    #[serde(default)]
    pub step_adjust_pitch_gain: f64,
    #[serde(default)]
    pub step_adjust_roll_gain: f64,
    /// Largest capture-step offset of a landing, m.
    #[serde(default)]
    pub max_step_adjust: f64,
    /// Preview horizon, seconds.
    pub preview_horizon: f64,
    /// Preview controller's jerk weight relative to the ZMP error weight.
    pub preview_jerk_weight: f64,
    /// The fast gait, blended in above a forward step speed
    /// ([`FastGait`]); absent: none.
    #[serde(default)]
    pub fast: FastGait,
}

/// A speed-scheduled fast gait: fields that take other values at a high
/// forward step speed, blended in linearly from `from_speed` (the blend's
/// weight 0) to `to_speed` (weight 1) of the forward step speed (the
/// engine's `step_speed`: a step's forward length over its duration). At
/// or below `from_speed` the walk is the base gait's bit for bit, so a
/// set tuned for sprinting does not change standing, the slow approach to
/// a ball or the stop before a kick (a fast set for type 4 walked 0.84 m/s
/// but made its kicks fall 1-12 in 20 from its slow walking, live
/// 2026-12-13). Absent fields keep the base value at every speed.
///
/// Per-step fields (`max_forward`, `max_step_change` from the previous
/// step's speed; `foot_lift`, `swing_ramp` from the step's own) are fixed
/// when a step is planned, the others follow the step speed every cycle.
/// None of them moves the ZMP reference (the footholds and ZMP offsets
/// do), so the planned CoM obeys the LIPM across the blend.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FastGait {
    /// Forward step speed where the blend starts, m/s.
    #[serde(default)]
    pub from_speed: f64,
    /// Forward step speed where the fast values hold fully, m/s (above
    /// `from_speed`; 0 or absent: no fast gait).
    #[serde(default)]
    pub to_speed: f64,
    pub max_forward: Option<f64>,
    pub max_step_change: Option<f64>,
    pub foot_lift: Option<f64>,
    pub swing_ramp: Option<f64>,
    pub leg_speed_fraction: Option<f64>,
    pub torso_pitch_deg_per_mps: Option<f64>,
    pub torso_height_per_mps: Option<f64>,
    pub tilt_ankle_pitch_gain: Option<f64>,
    pub tilt_hip_pitch_gain: Option<f64>,
    pub gyro_ankle_pitch_gain: Option<f64>,
    pub arm_swing_deg_per_m: Option<f64>,
    /// The first weight shift from standing, s, when the command's forward
    /// speed (within the base limits) is above `from_speed`: a sprint's
    /// start ([`WalkParameters::start_shift_duration`]); slower starts (the
    /// kick's approach) keep the base gait's shift.
    pub start_shift_duration: Option<f64>,
}

impl FastGait {
    /// Whether a fast gait is given.
    pub fn is_on(&self) -> bool {
        self.to_speed > 0.0
    }

    /// The fast values, in [`WalkParameters::fast_fields_mut`]' order.
    fn values(&self) -> [Option<f64>; 11] {
        [
            self.max_forward,
            self.max_step_change,
            self.foot_lift,
            self.swing_ramp,
            self.leg_speed_fraction,
            self.torso_pitch_deg_per_mps,
            self.torso_height_per_mps,
            self.tilt_ankle_pitch_gain,
            self.tilt_hip_pitch_gain,
            self.gyro_ankle_pitch_gain,
            self.arm_swing_deg_per_m,
        ]
    }

    /// The blend's weight at forward step speed `speed`, m/s: 0 at or
    /// below `from_speed` (and for a bad speed), 1 at or above `to_speed`,
    /// linear between.
    pub fn weight(&self, speed: f64) -> f64 {
        if !self.is_on() || speed.is_nan() || speed <= self.from_speed {
            0.0
        } else if speed >= self.to_speed {
            1.0
        } else {
            (speed - self.from_speed) / (self.to_speed - self.from_speed)
        }
    }
}

/// `base` moved toward `fast` by `w` in [0, 1]; exactly `fast` at 1.
fn blend(base: f64, fast: Option<f64>, w: f64) -> f64 {
    match fast {
        Some(f) if w >= 1.0 => f,
        Some(f) => base + w * (f - base),
        None => base,
    }
}

/// The walk parameters of all five types.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkParameterSet {
    per_type: [WalkParameters; 5],
}

/// The built-in copy of `params/walk.toml`.
pub const DEFAULT_WALK_TOML: &str = include_str!("../../../params/walk.toml");

impl WalkParameterSet {
    pub fn load(path: &Path) -> Result<WalkParameterSet, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_owned(),
            source,
        })?;
        WalkParameterSet::parse(path, &text)
    }

    /// Parses the file's text; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<WalkParameterSet, ConfigError> {
        let per_type = parse_per_type(path, text, WalkParameters::validate)?;
        Ok(WalkParameterSet { per_type })
    }

    pub fn builtin() -> WalkParameterSet {
        // covered by a test; an unreadable built-in copy is a build error
        WalkParameterSet::parse(Path::new("params/walk.toml"), DEFAULT_WALK_TOML)
            .unwrap_or_else(|e| panic!("built-in params/walk.toml: {e}"))
    }

    pub fn for_type(&self, robot_type: crate::protocol::RobotType) -> &WalkParameters {
        &self.per_type[usize::from(robot_type.id())]
    }
}

impl WalkParameters {
    /// The parameters at forward step speed `speed`, m/s: these, borrowed,
    /// at or below the fast gait's `from_speed`; else with the fast gait's
    /// fields blended in ([`FastGait`]).
    pub fn at_speed(&self, speed: f64) -> Cow<'_, WalkParameters> {
        let w = self.fast.weight(speed);
        if w <= 0.0 {
            return Cow::Borrowed(self);
        }
        let fast = self.fast.values();
        let mut p = self.clone();
        for (field, fast) in p.fast_fields_mut().into_iter().zip(fast) {
            *field = blend(*field, fast, w);
        }
        Cow::Owned(p)
    }

    /// The base fields a fast gait can set, in [`FastGait::values`]' order.
    fn fast_fields_mut(&mut self) -> [&mut f64; 11] {
        [
            &mut self.max_forward,
            &mut self.max_step_change,
            &mut self.foot_lift,
            &mut self.swing_ramp,
            &mut self.leg_speed_fraction,
            &mut self.torso_pitch_deg_per_mps,
            &mut self.torso_height_per_mps,
            &mut self.tilt_ankle_pitch_gain,
            &mut self.tilt_hip_pitch_gain,
            &mut self.gyro_ankle_pitch_gain,
            &mut self.arm_swing_deg_per_m,
        ]
    }

    /// Checks the fast gait: its speeds, and the fully blended parameters'
    /// ranges (a blend lies between two checked sets).
    fn validate_fast(&self) -> Result<(), String> {
        let f = &self.fast;
        if !(f.from_speed.is_finite() && f.to_speed.is_finite()) {
            return Err("fast: from_speed and to_speed must be finite numbers".to_owned());
        }
        if !f.is_on() {
            let none = f.values().iter().all(Option::is_none) && f.start_shift_duration.is_none();
            return if f.from_speed == 0.0 && none {
                Ok(())
            } else {
                Err("fast: fields given without to_speed (the fast gait is off)".to_owned())
            };
        }
        if !(f.from_speed >= 0.0 && f.to_speed > f.from_speed) {
            return Err(format!(
                "fast: from_speed = {}, to_speed = {}: need 0 <= from_speed < to_speed",
                f.from_speed, f.to_speed
            ));
        }
        if let Some(v) = f.start_shift_duration {
            if !(v > 0.0 && v <= 2.0) {
                return Err(format!(
                    "fast: start_shift_duration = {v}: must be in (0, 2] s"
                ));
            }
        }
        let top = self.at_speed(f.to_speed);
        top.validate_base().map_err(|m| format!("fast: {m}"))
    }

    /// Checks ranges the engine relies on.
    pub fn validate(&self) -> Result<(), String> {
        self.validate_base()?;
        self.validate_fast()
    }

    /// Checks ranges of the base gait.
    fn validate_base(&self) -> Result<(), String> {
        let positive = [
            ("step_duration", self.step_duration),
            ("com_height", self.com_height),
            ("torso_height", self.torso_height),
            ("foot_separation", self.foot_separation),
            ("preview_horizon", self.preview_horizon),
            ("preview_jerk_weight", self.preview_jerk_weight),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: must be a positive number"));
            }
        }
        if !(0.0..0.9).contains(&self.double_support_ratio) {
            return Err(format!(
                "double_support_ratio = {}: must be in [0, 0.9)",
                self.double_support_ratio
            ));
        }
        // (name, value, lowest, highest, unit): closed ranges
        for (name, v, lo, hi, unit) in [
            ("swing_ramp", self.swing_ramp, 0.0, 0.5, ""),
            (
                "shift_duration",
                self.shift_duration,
                f64::NEG_INFINITY,
                2.0,
                " s",
            ),
            (
                "start_shift_duration",
                self.start_shift_duration,
                f64::NEG_INFINITY,
                2.0,
                " s",
            ),
            (
                "tilt_time_constant",
                self.tilt_time_constant,
                0.0,
                5.0,
                " s",
            ),
            ("leg_speed_fraction", self.leg_speed_fraction, 0.0, 2.0, ""),
            (
                "torso_height_per_mps",
                self.torso_height_per_mps,
                -0.1,
                0.1,
                " m per m/s",
            ),
            ("max_step_adjust", self.max_step_adjust, 0.0, 0.1, " m"),
        ] {
            if !(lo..=hi).contains(&v) {
                return Err(if lo == f64::NEG_INFINITY {
                    format!("{name} = {v}: at most {hi}{unit}")
                } else {
                    format!("{name} = {v}: must be in [{lo}, {hi}]{unit}")
                });
            }
        }
        if self.step_duration < 0.06 {
            return Err("step_duration: at least three cycles (0.06 s)".to_owned());
        }
        let all = [
            self.torso_offset_x,
            self.torso_pitch_deg,
            self.torso_pitch_deg_per_mps,
            self.shift_duration,
            self.start_shift_duration,
            self.swing_ramp,
            self.forward_trim,
            self.foot_lift,
            self.zmp_offset_x,
            self.zmp_offset_y,
            self.max_forward,
            self.max_backward,
            self.max_sideways,
            self.max_turn_deg,
            self.max_step_change,
            self.arm_swing_deg_per_m,
            self.gyro_ankle_pitch_gain,
            self.gyro_hip_roll_gain,
            self.tilt_ankle_pitch_gain,
            self.tilt_hip_pitch_gain,
            self.tilt_hip_roll_gain,
            self.step_adjust_pitch_gain,
            self.step_adjust_roll_gain,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err("every parameter must be a finite number".to_owned());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;

    #[test]
    fn builtin_file_loads_with_overrides() {
        let set =
            WalkParameterSet::parse(Path::new("params/walk.toml"), DEFAULT_WALK_TOML).unwrap();
        for t in RobotType::ALL {
            set.for_type(t).validate().unwrap();
        }
    }

    /// The built-in file with `line` in its `[type.2]` block.
    fn with_type_2(line: &str) -> String {
        crate::data_file::with_type_line(DEFAULT_WALK_TOML, 2, line)
    }

    #[test]
    fn overrides_apply_to_one_type_only() {
        let text = with_type_2("double_support_ratio = 0.123");
        let set = WalkParameterSet::parse(Path::new("w.toml"), &text).unwrap();
        let ratio = |t| {
            set.for_type(RobotType::new(t).unwrap())
                .double_support_ratio
        };
        assert_eq!(ratio(2), 0.123);
        assert_ne!(ratio(1), 0.123);
    }

    #[test]
    fn unknown_fields_and_types_are_errors() {
        let text = with_type_2("wobble = 1.0");
        let e = WalkParameterSet::parse(Path::new("w.toml"), &text).unwrap_err();
        assert!(e.to_string().contains("unknown field `wobble`"), "{e}");
        let text = format!("{DEFAULT_WALK_TOML}\n[type.7]\nfoot_lift = 0.1\n");
        assert!(WalkParameterSet::parse(Path::new("w.toml"), &text).is_err());
        let text = DEFAULT_WALK_TOML.replace("step_duration = ", "step_durations = ");
        let e = WalkParameterSet::parse(Path::new("w.toml"), &text).unwrap_err();
        assert!(e.to_string().starts_with("w.toml:"), "{e}");
    }

    #[test]
    fn a_fast_gait_blends_in_above_its_speed_only() {
        let text = format!(
            "{DEFAULT_WALK_TOML}\n[type.3.fast]\nfrom_speed = 0.6\nto_speed = 1.0\n\
             max_forward = 1.5\nfoot_lift = 0.02\n"
        );
        let set = WalkParameterSet::parse(Path::new("w.toml"), &text).unwrap();
        let p = set.for_type(RobotType::new(3).unwrap());
        let f = &p.fast;
        assert_eq!(
            (f.from_speed, f.to_speed, f.max_forward),
            (0.6, 1.0, Some(1.5))
        );
        // the other types have none: their walk is the base at any speed
        let q = set.for_type(RobotType::new(0).unwrap());
        assert!(!q.fast.is_on() && *q.at_speed(5.0) == *q);
        for (speed, w) in [
            (-1.0, 0.0),
            (0.6, 0.0),
            (0.7, 0.25),
            (0.9, 0.75),
            (1.0, 1.0),
            (3.0, 1.0),
        ] {
            assert!(
                (f.weight(speed) - w).abs() < 1e-12,
                "{speed}: {}",
                f.weight(speed)
            );
        }
        assert_eq!(f.weight(f64::NAN), 0.0);
        // at or below from_speed: the same parameters, not a copy
        assert!(matches!(p.at_speed(0.6), Cow::Borrowed(_)));
        assert!(matches!(p.at_speed(-0.4), Cow::Borrowed(_)));
        let mid = p.at_speed(0.8);
        assert!((mid.max_forward - (p.max_forward + 0.5 * (1.5 - p.max_forward))).abs() < 1e-12);
        assert!((mid.foot_lift - (p.foot_lift + 0.5 * (0.02 - p.foot_lift))).abs() < 1e-12);
        // fields the fast gait leaves out keep their value
        assert_eq!(mid.swing_ramp, p.swing_ramp);
        assert_eq!(mid.tilt_hip_pitch_gain, p.tilt_hip_pitch_gain);
        let top = p.at_speed(1.2);
        assert_eq!((top.max_forward, top.foot_lift), (1.5, 0.02));
    }

    #[test]
    fn a_bad_fast_gait_is_an_error() {
        for (block, says) in [
            (
                "from_speed = 0.8\nto_speed = 0.5",
                "need 0 <= from_speed < to_speed",
            ),
            (
                "from_speed = -0.1\nto_speed = 0.5",
                "need 0 <= from_speed < to_speed",
            ),
            ("foot_lift = 0.02", "fields given without to_speed"),
            (
                "to_speed = 1.0\nswing_ramp = 0.7",
                "fast: swing_ramp = 0.7: must be in [0, 0.5]",
            ),
            (
                "to_speed = 1.0\nfoot_lift = inf",
                "every parameter must be a finite number",
            ),
            ("to_speed = nan", "must be finite numbers"),
            (
                "start_shift_duration = 0.12",
                "fields given without to_speed",
            ),
            (
                "to_speed = 1.0\nstart_shift_duration = 0.0",
                "fast: start_shift_duration = 0: must be in (0, 2] s",
            ),
            (
                "to_speed = 1.0\nstep_duration = 0.2",
                "unknown field `step_duration`",
            ),
        ] {
            let text = format!("{DEFAULT_WALK_TOML}\n[type.3.fast]\n{block}\n");
            let e = WalkParameterSet::parse(Path::new("w.toml"), &text).unwrap_err();
            assert!(e.to_string().contains(says), "{block}: {e}");
            // at the block's header, or at a misspelt field's line
            let header = DEFAULT_WALK_TOML.lines().count() + 2;
            let line = header + 2 * usize::from(block.contains("step_duration"));
            let at = format!("w.toml:{line}:");
            assert!(e.to_string().starts_with(&at), "{at} {e}");
        }
    }

    #[test]
    fn out_of_range_values_are_errors() {
        let text = with_type_2("com_height = -1.0");
        let e = WalkParameterSet::parse(Path::new("w.toml"), &text).unwrap_err();
        assert!(e.to_string().contains("com_height"), "{e}");
        // the ranged fields name themselves and their bounds, NaN included
        for (line, says) in [
            ("swing_ramp = 0.6", "swing_ramp = 0.6: must be in [0, 0.5]"),
            ("shift_duration = 2.5", "shift_duration = 2.5: at most 2 s"),
            (
                "start_shift_duration = nan",
                "start_shift_duration = NaN: at most 2 s",
            ),
            ("tilt_time_constant = -1.0", "must be in [0, 5] s"),
            (
                "torso_height_per_mps = 0.2",
                "must be in [-0.1, 0.1] m per m/s",
            ),
            (
                "max_step_adjust = 0.2",
                "max_step_adjust = 0.2: must be in [0, 0.1] m",
            ),
        ] {
            let text = with_type_2(line);
            let e = WalkParameterSet::parse(Path::new("w.toml"), &text).unwrap_err();
            assert!(e.to_string().contains(says), "{line}: {e}");
        }
        let text = with_type_2("shift_duration = 2.0");
        assert!(WalkParameterSet::parse(Path::new("w.toml"), &text).is_ok());
    }
}
