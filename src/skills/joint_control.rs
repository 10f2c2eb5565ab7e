//! Joint control: target angles to the velocity commands the server's hinge
//! effectors take (protocol.md §7: a target speed in rad/s, held until
//! changed, clipped to the joint's maximum speed).
//!
//! A proportional law with feed-forward: `v = ff + gain * (target - angle)`,
//! where `ff` is the target's own speed (zero for a held pose). The result is
//! clipped to the type's maximum speed, and a command that would drive a
//! joint past its range within one cycle is cut so that it stops at the
//! limit.

use crate::protocol::{JointId, Joints, RobotType};

/// One server cycle, seconds.
pub const CYCLE: f64 = 0.02;

/// Gains of the joint controller.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointControlGains {
    /// Proportional gain, 1/s. Near 1/CYCLE the joint reaches its target in
    /// one cycle in theory; lower values avoid overshoot from the one-cycle
    /// delay between command and effect.
    pub proportional: f64,
}

impl Default for JointControlGains {
    fn default() -> Self {
        JointControlGains { proportional: 20.0 }
    }
}

/// Velocity commands that move `angles` toward `targets` (radians).
/// Joints without a measured angle or a target are left unset.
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
        let (lo, hi) = joint.range();
        let target = target.clamp(lo, hi);
        let ff = target_speeds.map_or(0.0, |s| s[joint]);
        let max = robot_type.max_joint_speed(joint);
        let mut v = (ff + gains.proportional * (target - angle)).clamp(-max, max);
        // never command a motion that ends past a limit within a cycle
        if angle + v * CYCLE > hi {
            v = ((hi - angle) / CYCLE).min(v);
        }
        if angle + v * CYCLE < lo {
            v = ((lo - angle) / CYCLE).max(v);
        }
        Some(v.clamp(-max, max))
    })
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
