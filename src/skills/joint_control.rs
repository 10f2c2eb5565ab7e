//! Joint control: target angles to the velocity commands the server's hinge
//! effectors take (protocol.md §7: a target speed in rad/s, held until
//! changed, clipped to the joint's maximum speed).
//!
//! # Why a prediction
//!
//! The server applies an action one cycle after the percept it answers
//! (protocol.md §2): while the agent thinks about the angle `a_k` it saw, the
//! joint already moves for one more cycle at the speed commanded last time.
//! [`JointController`] therefore predicts the angle at the moment its command
//! starts to act, `a_k + latency · v_(k-1) · CYCLE`, and aims from there. With
//! that, the law
//!
//! `v = feed_forward · ff + proportional · e + derivative · de/dt`
//!
//! (`e` the error to the target from the predicted angle, `ff` the target's
//! own speed, `de/dt` over one cycle) tracks a moving target with nearly no
//! lag: the feed-forward carries the motion, the P term only corrects.
//!
//! # Why it never hits a limit nor over-speeds
//!
//! Targets are clamped `limit_margin` inside the joint's range; the command is
//! clipped to the type's maximum speed and then cut so that the predicted
//! angle after one cycle stays inside the range (a joint driven into its stop
//! by a motor of torque 10 bounces, ODE stop bounce 1 in hingejoint.rsg, and
//! a foot joint pushing against its stop tips the robot).
//!
//! All gains are data (`params/joint_control.toml`).

use crate::protocol::{JointId, Joints, RobotType};

/// One server cycle, seconds.
pub const CYCLE: f64 = 0.02;

/// Gains of the joint controller.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointControlGains {
    /// Proportional gain, 1/s. At 1/CYCLE (50) the predicted error vanishes
    /// in one cycle (dead-beat) if the motor follows exactly; lower values
    /// leave margin for the motor's torque limit.
    pub proportional: f64,
    /// Derivative gain on the error's change per second, dimensionless
    /// (seconds times 1/s).
    #[serde(default)]
    pub derivative: f64,
    /// Fraction of the target's own speed that is fed forward, 0..1.
    #[serde(default = "one")]
    pub feed_forward: f64,
    /// Cycles between the measured angle and the command taking effect
    /// (1 on the server, protocol.md §2); the stateless
    /// [`velocity_commands`] cannot predict and ignores it.
    #[serde(default = "one")]
    pub latency_cycles: f64,
    /// Targets are kept this far inside each joint's range, degrees.
    #[serde(default)]
    pub limit_margin_deg: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for JointControlGains {
    fn default() -> Self {
        JointControlGains {
            proportional: 20.0,
            derivative: 0.0,
            feed_forward: 1.0,
            latency_cycles: 1.0,
            limit_margin_deg: 0.0,
        }
    }
}

/// The built-in copy of `params/joint_control.toml`.
pub const DEFAULT_JOINT_CONTROL_TOML: &str = include_str!("../../params/joint_control.toml");

impl JointControlGains {
    /// Reads a gains file; errors name the file, line and field.
    pub fn load(path: &std::path::Path) -> Result<Self, crate::data_file::ConfigError> {
        crate::data_file::load_toml(path)
    }

    /// The tuned gains of the crate's data file (falls back to the
    /// defaults; a test keeps the file valid).
    pub fn builtin() -> Self {
        toml::from_str(DEFAULT_JOINT_CONTROL_TOML).unwrap_or_default()
    }
}

/// One joint's command: the law of the module docs from `from` (the
/// measured or predicted angle), clipped to speed and range.
fn command(
    robot_type: RobotType,
    gains: &JointControlGains,
    joint: JointId,
    from: f64,
    target: f64,
    ff: f64,
    error_rate: f64,
) -> f64 {
    let (lo, hi) = joint.range();
    let (lo, hi) = (lo.min(hi), hi.max(lo));
    let margin = gains
        .limit_margin_deg
        .to_radians()
        .clamp(0.0, 0.5 * (hi - lo));
    let target = target.clamp(lo + margin, hi - margin);
    let max = robot_type.max_joint_speed(joint);
    let mut v = (gains.feed_forward * ff
        + gains.proportional * (target - from)
        + gains.derivative * error_rate)
        .clamp(-max, max);
    if !v.is_finite() {
        v = 0.0;
    }
    // never command a motion that ends past a limit within a cycle
    if from + v * CYCLE > hi {
        v = ((hi - from) / CYCLE).min(v);
    }
    if from + v * CYCLE < lo {
        v = ((lo - from) / CYCLE).max(v);
    }
    v.clamp(-max, max)
}

/// Velocity commands that move `angles` toward `targets` (radians), without
/// memory: proportional law with feed-forward, no latency prediction, no
/// derivative term. Joints without a measured angle or a target are left
/// unset.
pub fn velocity_commands(
    robot_type: RobotType,
    gains: JointControlGains,
    angles: &Joints<Option<f64>>,
    targets: &Joints<Option<f64>>,
    target_speeds: Option<&Joints<f64>>,
) -> Joints<Option<f64>> {
    Joints::from_fn(|joint| {
        if !robot_type.has_joint(joint) {
            return None;
        }
        let (angle, target) = (angles[joint]?, targets[joint]?);
        let ff = target_speeds.map_or(0.0, |s| s[joint]);
        Some(command(robot_type, &gains, joint, angle, target, ff, 0.0))
    })
}

/// The PD controller with feed-forward and latency prediction of the module
/// docs. Keeps the last command and error per joint; call [`Self::step`]
/// once per cycle.
#[derive(Debug, Clone)]
pub struct JointController {
    robot_type: RobotType,
    gains: JointControlGains,
    last_command: Joints<f64>,
    last_error: Joints<Option<f64>>,
}

impl JointController {
    pub fn new(robot_type: RobotType, gains: JointControlGains) -> Self {
        JointController {
            robot_type,
            gains,
            last_command: Joints::default(),
            last_error: Joints::default(),
        }
    }

    pub fn gains(&self) -> &JointControlGains {
        &self.gains
    }

    /// Forgets the history (after a beam or when the body was moved by
    /// others): the next step acts as if the joints were at rest.
    pub fn reset(&mut self) {
        self.last_command = Joints::default();
        self.last_error = Joints::default();
    }

    /// The angle at which this cycle's command starts to act.
    pub fn predicted(&self, joint: JointId, angle: f64) -> f64 {
        let (lo, hi) = joint.range();
        (angle + self.gains.latency_cycles * self.last_command[joint] * CYCLE).clamp(lo, hi)
    }

    /// This cycle's commands. `targets` are the trajectory's angles for the
    /// moment the command starts to act (one cycle after the percept,
    /// protocol.md §2), `target_speeds` its speed (rad/s) over the cycle
    /// that follows, the feed-forward; `None` for a held pose.
    /// Joints without an angle or a target get no command, and a joint
    /// without a command is taken to stop (the server holds the last
    /// command, so the caller sends 0 for those it releases).
    pub fn step(
        &mut self,
        angles: &Joints<Option<f64>>,
        targets: &Joints<Option<f64>>,
        target_speeds: Option<&Joints<f64>>,
    ) -> Joints<Option<f64>> {
        let out = Joints::from_fn(|joint| {
            if !self.robot_type.has_joint(joint) {
                return None;
            }
            let (angle, target) = (angles[joint]?, targets[joint]?);
            let from = self.predicted(joint, angle);
            let error = target - from;
            let rate = self.last_error[joint].map_or(0.0, |e| (error - e) / CYCLE);
            let ff = target_speeds.map_or(0.0, |s| s[joint]);
            Some((
                command(self.robot_type, &self.gains, joint, from, target, ff, rate),
                error,
            ))
        });
        for (j, c) in out.iter() {
            self.last_command[j] = c.map_or(0.0, |(v, _)| v);
            self.last_error[j] = c.map(|(_, e)| e);
        }
        out.map(|_, c| c.map(|(v, _)| v))
    }
}

/// Whether every listed joint is within `tolerance` radians of its target.
pub fn reached(
    angles: &Joints<Option<f64>>,
    targets: &Joints<Option<f64>>,
    tolerance: f64,
) -> bool {
    JointId::ALL.iter().all(|&j| match (angles[j], targets[j]) {
        (Some(a), Some(t)) => (a - t).abs() <= tolerance,
        _ => true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn t(n: u8) -> RobotType {
        RobotType::new(n).unwrap()
    }

    #[test]
    fn builtin_gains_file_parses() {
        let g: JointControlGains = toml::from_str(DEFAULT_JOINT_CONTROL_TOML).unwrap();
        assert!(g.proportional > 0.0 && g.proportional <= 1.0 / CYCLE);
        assert!(toml::from_str::<JointControlGains>("proportional = 1.0\nkp = 2.0\n").is_err());
    }

    #[test]
    fn drives_toward_target_and_stops_there() {
        let mut angles = Joints::<Option<f64>>::default();
        let mut targets = Joints::<Option<f64>>::default();
        angles[JointId::LeftKneePitch] = Some(0.0);
        targets[JointId::LeftKneePitch] = Some(-1.0);
        let gains = JointControlGains::default();
        let mut a = 0.0;
        for _ in 0..100 {
            angles[JointId::LeftKneePitch] = Some(a);
            let v = velocity_commands(t(0), gains, &angles, &targets, None);
            a += v[JointId::LeftKneePitch].unwrap() * CYCLE;
        }
        assert!((a + 1.0).abs() < 1e-3, "{a}");
    }

    /// The server's joint as the agent sees it: the command sent after
    /// percept k acts from cycle k+1 on, so the angle seen next already
    /// moved one cycle under the previous command (protocol.md §2). The
    /// motor follows the commanded speed exactly (no load).
    struct DelayedJoint {
        angle: f64,
        acting: f64,
    }

    impl DelayedJoint {
        /// One cycle: returns the angle the agent sees next.
        fn cycle(&mut self, command: f64) -> f64 {
            self.angle += self.acting * CYCLE;
            self.acting = command;
            self.angle
        }
    }

    /// Largest tracking error over the second half of a 2 s sine of
    /// amplitude 0.6 rad and 1 Hz (peak speed 3.8 rad/s, under the limit).
    fn sine_tracking_error(gains: JointControlGains, stateful: bool) -> f64 {
        let joint = JointId::LeftHipPitch;
        let centre = 0.6;
        let w = 2.0 * std::f64::consts::PI;
        let target_at = |time: f64| centre + 0.6 * (w * time).sin();
        let speed_at = |time: f64| 0.6 * w * (w * time).cos();
        let mut plant = DelayedJoint {
            angle: centre,
            acting: 0.0,
        };
        let mut ctl = JointController::new(t(0), gains);
        let mut seen = centre;
        let mut worst: f64 = 0.0;
        for k in 0..100 {
            let now = k as f64 * CYCLE;
            // the command starts to act one cycle from now: the target is
            // the trajectory's point then, the feed-forward its speed over
            // the cycle that follows (taken at its middle)
            let onset = now + CYCLE;
            let mut angles = Joints::default();
            let mut targets = Joints::default();
            let mut speeds = Joints::default();
            angles[joint] = Some(seen);
            targets[joint] = Some(target_at(onset));
            speeds[joint] = speed_at(onset + 0.5 * CYCLE);
            let v = if stateful {
                ctl.step(&angles, &targets, Some(&speeds))[joint]
            } else {
                velocity_commands(t(0), gains, &angles, &targets, Some(&speeds))[joint]
            };
            seen = plant.cycle(v.unwrap_or(0.0));
            if k >= 50 {
                worst = worst.max((seen - target_at(now + CYCLE)).abs());
            }
        }
        worst
    }

    #[test]
    fn prediction_and_feed_forward_track_with_little_lag() {
        let tuned = JointControlGains::builtin();
        let pd = sine_tracking_error(tuned, true);
        // no feed-forward, no prediction: the old P controller
        let p_only = JointControlGains {
            feed_forward: 0.0,
            ..JointControlGains::default()
        };
        let p = sine_tracking_error(p_only, false);
        assert!(pd < 0.02, "PD+FF tracks within 0.02 rad, got {pd}");
        assert!(pd < p / 5.0, "PD+FF {pd} vs P {p}");
    }

    #[test]
    fn held_target_settles_without_overshoot() {
        let joint = JointId::RightKneePitch;
        let mut plant = DelayedJoint {
            angle: 0.0,
            acting: 0.0,
        };
        let mut ctl = JointController::new(t(1), JointControlGains::builtin());
        let mut seen = 0.0;
        let target = -1.2;
        let mut lowest: f64 = 0.0;
        for _ in 0..60 {
            let mut angles = Joints::default();
            let mut targets = Joints::default();
            angles[joint] = Some(seen);
            targets[joint] = Some(target);
            let v = ctl.step(&angles, &targets, None)[joint].unwrap_or(0.0);
            assert!(v.abs() <= t(1).max_joint_speed(joint) + 1e-12);
            seen = plant.cycle(v);
            lowest = lowest.min(seen);
        }
        assert!((seen - target).abs() < 1e-3, "{seen}");
        assert!(lowest > target - 0.02, "overshoot to {lowest}");
    }

    proptest! {
        #[test]
        fn never_over_speed_nor_past_a_limit(
            ty in 0u8..5,
            angle_frac in 0.0f64..1.0,
            target in -4.0f64..4.0,
            ff in -20.0f64..20.0,
        ) {
            let robot = t(ty);
            for joint in JointId::ALL {
                if !robot.has_joint(joint) { continue; }
                let (lo, hi) = joint.range();
                let angle = lo + angle_frac * (hi - lo);
                let mut angles = Joints::<Option<f64>>::default();
                let mut targets = Joints::<Option<f64>>::default();
                angles[joint] = Some(angle);
                targets[joint] = Some(target);
                let speeds = Joints::from_fn(|_| ff);
                let v = velocity_commands(robot, JointControlGains::default(), &angles, &targets, Some(&speeds))[joint].unwrap();
                prop_assert!(v.abs() <= robot.max_joint_speed(joint) + 1e-12);
                let next = angle + v * CYCLE;
                prop_assert!(next <= hi + 1e-9 && next >= lo - 1e-9, "{:?} {} -> {}", joint, angle, next);
            }
        }

        /// The stateful controller under random gains and random target
        /// sequences: never over speed, and the joint (in the delayed plant)
        /// never leaves its range.
        #[test]
        fn controller_never_over_speed_nor_past_a_limit(
            ty in 0u8..5,
            kp in 0.0f64..60.0,
            kd in 0.0f64..0.5,
            start_frac in 0.0f64..1.0,
            steps in proptest::collection::vec((-4.0f64..4.0, -20.0f64..20.0), 1..40),
        ) {
            let robot = t(ty);
            let gains = JointControlGains { proportional: kp, derivative: kd, ..JointControlGains::builtin() };
            let mut ctl = JointController::new(robot, gains);
            let mut plants = Joints::from_fn(|j| {
                let (lo, hi) = j.range();
                DelayedJoint { angle: lo + start_frac * (hi - lo), acting: 0.0 }
            });
            let mut seen = Joints::from_fn(|j| plants[j].angle);
            for (target, ff) in steps {
                let angles = seen.map(|_, a| Some(*a));
                let targets = Joints::from_fn(|_| Some(target));
                let speeds = Joints::from_fn(|_| ff);
                let v = ctl.step(&angles, &targets, Some(&speeds));
                for joint in JointId::ALL {
                    if !robot.has_joint(joint) {
                        prop_assert!(v[joint].is_none());
                        continue;
                    }
                    let c = v[joint].unwrap();
                    prop_assert!(c.abs() <= robot.max_joint_speed(joint) + 1e-12);
                    seen[joint] = plants[joint].cycle(c);
                    let (lo, hi) = joint.range();
                    prop_assert!(seen[joint] <= hi + 1e-9 && seen[joint] >= lo - 1e-9,
                        "{:?} at {}", joint, seen[joint]);
                }
            }
        }
    }

    #[test]
    fn toes_only_for_type_4() {
        let angles = Joints::from_fn(|_| Some(0.0));
        let targets = Joints::from_fn(|_| Some(0.1));
        let v0 = velocity_commands(t(0), JointControlGains::default(), &angles, &targets, None);
        let v4 = velocity_commands(t(4), JointControlGains::default(), &angles, &targets, None);
        assert!(v0[JointId::LeftToePitch].is_none());
        assert!(v4[JointId::LeftToePitch].is_some());
    }
}
