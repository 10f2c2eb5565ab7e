//! The walk as a skill: the engine's foot poses through the leg inverse
//! kinematics into joint targets, with the arm swing and gyro balance
//! feedback on top. Input: the request and the torso's angular velocity;
//! output: joint targets for the joint controller.

use nalgebra::{Isometry3, Translation3, Vector2, Vector3};

use super::engine::{WalkEngine, WalkOutput, WalkRequest};
use super::parameters::WalkParameters;
use crate::protocol::{JointId, Joints, RobotType};
use crate::skills::joint_control::CYCLE;
use crate::skills::leg_geometry::{LegGeometry, Side};
use crate::skills::leg_kinematics::{solve_legs, FootPose, YawPriority};
use crate::skills::stand::StandPose;
use crate::world::robot_model::RobotModel;

/// The joints of each leg, hip to ankle (the walk leaves the toes alone).
fn legs() -> [[JointId; 6]; 2] {
    [Side::Left.leg_joints(), Side::Right.leg_joints()]
}

/// Moves each leg's targets from `last` toward `next` by at most `limit(j)`
/// radians on every joint `j`, the whole leg by one common fraction of its
/// step, so the leg's joints keep their ratio (and the foot its path in
/// joint space) while slowed. Returns the smallest fraction taken (1: no
/// joint was over its limit). Joints without a target in both are left
/// alone.
pub(crate) fn limit_leg_speeds(
    last: &Joints<Option<f64>>,
    next: &mut Joints<Option<f64>>,
    limit: impl Fn(JointId) -> f64,
) -> f64 {
    let mut smallest = 1.0f64;
    for leg in legs() {
        let mut fraction = 1.0f64;
        for j in leg {
            if let (Some(a), Some(b)) = (last[j], next[j]) {
                let d = (b - a).abs();
                let m = limit(j).max(0.0);
                if d > m && d.is_finite() {
                    fraction = fraction.min(m / d);
                }
            }
        }
        if fraction < 1.0 {
            for j in leg {
                if let (Some(a), Some(b)) = (last[j], next[j]) {
                    next[j] = Some(a + fraction * (b - a));
                }
            }
        }
        smallest = smallest.min(fraction);
    }
    smallest
}

/// The walk's joint targets for one cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkTargets {
    pub targets: Joints<Option<f64>>,
    pub output: WalkOutput,
    /// Whether the leg IK had to clamp a pose it could not reach.
    pub clamped: bool,
}

/// Engine + IK + feedback.
#[derive(Debug, Clone)]
pub struct WalkSkill {
    engine: WalkEngine,
    geometry: LegGeometry,
    arms: Joints<Option<f64>>,
    last_legs: Option<Joints<Option<f64>>>,
    /// Each joint's top speed for the robot type, rad/s.
    max_speed: Joints<f64>,
    /// The torso's high-passed tilt from the gyro (roll, pitch), rad.
    tilt: Vector2<f64>,
}

/// One cycle of the leaky tilt integral: the gyro's roll and pitch rates
/// (`rate`, rad/s) integrated over `dt` with time constant `tau` (s); a
/// constant rate settles at `rate * tau`, a constant tilt decays away. With
/// `tau` 0 the estimate stays 0.
pub(crate) fn leaky_tilt(
    tilt: Vector2<f64>,
    rate: Vector2<f64>,
    dt: f64,
    tau: f64,
) -> Vector2<f64> {
    if tau.is_nan() || tau <= 0.0 || !rate.iter().all(|v| v.is_finite()) {
        return Vector2::zeros();
    }
    let decay = (-dt / tau).exp();
    tilt * decay + rate * tau * (1.0 - decay)
}

/// The capture-step offset of the landing (m, x forward, y left) from the
/// torso's high-passed tilt and its rates (roll, pitch; rad, rad/s): the
/// "capture tilt" `tilt + rate * sqrt(com_height / g)` (the pendulum's
/// capture point, Pratt et al. 2006, as an angle) times the gains, forward
/// for a forward (positive pitch) tip, right for a roll to the right
/// (positive roll lifts the left side).
pub(crate) fn capture_step(
    p: &WalkParameters,
    tilt: Vector2<f64>,
    rate: Vector2<f64>,
) -> Vector2<f64> {
    let time_constant = (p.com_height / super::preview::GRAVITY).sqrt();
    let capture = tilt + rate * time_constant;
    Vector2::new(
        p.step_adjust_pitch_gain * capture.y,
        -p.step_adjust_roll_gain * capture.x,
    )
}

/// The foot frame of the IK (below the ankle) from a sole-centre pose.
pub(crate) fn foot_frame(sole_centre: &Isometry3<f64>, geometry: &LegGeometry) -> FootPose {
    let origin = sole_centre * Translation3::new(-geometry.sole_centre_x, 0.0, 0.0);
    FootPose {
        position: origin.translation.vector,
        rotation: origin.rotation.to_rotation_matrix(),
    }
}

impl WalkSkill {
    pub fn new(params: WalkParameters, robot_type: RobotType, stand: &StandPose) -> WalkSkill {
        let stand_targets = stand.targets();
        let arms = Joints::from_fn(|j| {
            let name = j.effector_name();
            if name.contains("ae") || name.starts_with("he") {
                stand_targets[j]
            } else {
                None
            }
        });
        let model = RobotModel::new(robot_type);
        WalkSkill {
            engine: WalkEngine::new(params, CYCLE),
            geometry: LegGeometry::for_type(robot_type),
            arms,
            last_legs: None,
            max_speed: Joints::from_fn(|j| model.max_joint_speed(j)),
            tilt: Vector2::zeros(),
        }
    }

    pub fn engine(&self) -> &WalkEngine {
        &self.engine
    }

    /// One cycle: `gyro` is the torso's angular velocity (torso frame,
    /// rad/s), when known.
    pub fn step(&mut self, request: WalkRequest, gyro: Option<Vector3<f64>>) -> WalkTargets {
        let p = self.engine.parameters();
        if let Some(g) = gyro {
            self.tilt = leaky_tilt(
                self.tilt,
                Vector2::new(g.x, g.y),
                CYCLE,
                p.tilt_time_constant,
            );
        }
        let adjust = gyro.map_or(Vector2::zeros(), |g| {
            capture_step(p, self.tilt, Vector2::new(g.x, g.y))
        });
        self.engine.set_step_adjust(adjust);
        let output = self.engine.step(request);
        // the gains and the speed limit at the step speed now (the fast
        // gait blended in)
        let p = self.engine.gait();
        let left = foot_frame(&output.left_foot_in_torso, &self.geometry);
        let right = foot_frame(&output.right_foot_in_torso, &self.geometry);
        let (mut legs, clamped) = match solve_legs(&self.geometry, &left, &right, YawPriority::Mean)
        {
            Ok(s) => (s.targets(), false),
            // out of reach: hold the last reachable legs (the plan stays
            // within reach in normal use; a test checks it for every type)
            Err(e) => {
                tracing::debug!("walk IK: {e}");
                (self.last_legs.unwrap_or_default(), true)
            }
        };
        // gyro feedback: lean against the measured rotation on the support
        // side (ankle pitch against pitching, hip roll against rolling)
        // and, with a tilt time constant, against the tilt the rates add
        // up to (proportional on top of the derivative feedback)
        if let Some(g) = gyro {
            let ankle = p.gyro_ankle_pitch_gain * g.y + p.tilt_ankle_pitch_gain * self.tilt.y;
            let hip_pitch = p.tilt_hip_pitch_gain * self.tilt.y;
            let roll = p.gyro_hip_roll_gain * g.x + p.tilt_hip_roll_gain * self.tilt.x;
            for j in [JointId::LeftAnklePitch, JointId::RightAnklePitch] {
                legs[j] = legs[j].map(|a| a - ankle);
            }
            for j in [JointId::LeftHipPitch, JointId::RightHipPitch] {
                legs[j] = legs[j].map(|a| a - hip_pitch);
            }
            for j in [JointId::LeftHipRoll, JointId::RightHipRoll] {
                legs[j] = legs[j].map(|a| a - roll);
            }
        }
        if p.leg_speed_fraction > 0.0 {
            if let Some(last) = &self.last_legs {
                let per_cycle = p.leg_speed_fraction * CYCLE;
                limit_leg_speeds(last, &mut legs, |j| per_cycle * self.max_speed[j]);
            }
        }
        self.last_legs = Some(legs);
        let mut targets = Joints::from_fn(|j| legs[j].or(self.arms[j]));
        targets[JointId::LeftShoulderPitch] =
            self.arms[JointId::LeftShoulderPitch].map(|a| a + output.left_arm_swing);
        targets[JointId::RightShoulderPitch] =
            self.arms[JointId::RightShoulderPitch].map(|a| a + output.right_arm_swing);
        WalkTargets {
            targets,
            output,
            clamped,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skills::leg_kinematics::foot_pose;
    use crate::skills::leg_kinematics::LegAngles;
    use crate::skills::walk::footsteps::WalkCommand;
    use crate::skills::walk::parameters::WalkParameterSet;

    #[test]
    fn the_tilt_estimate_is_a_leaky_integral_of_the_rates() {
        let dt = 0.02;
        let tau = 0.5;
        // a constant rate settles at rate x tau
        let mut tilt = Vector2::zeros();
        for _ in 0..500 {
            tilt = leaky_tilt(tilt, Vector2::new(0.2, -0.4), dt, tau);
        }
        assert!((tilt - Vector2::new(0.1, -0.2)).norm() < 1e-6, "{tilt:?}");
        // a short burst integrates nearly like the plain integral (0.1 rad),
        // exactly like the continuous leaky one
        let mut tilt = Vector2::zeros();
        for _ in 0..5 {
            tilt = leaky_tilt(tilt, Vector2::new(0.0, 1.0), dt, tau);
        }
        let exact = tau * (1.0 - (-0.1f64 / tau).exp());
        assert!((tilt.y - exact).abs() < 1e-9 && tilt.y > 0.09, "{tilt:?}");
        // and then leaks away
        for _ in 0..100 {
            tilt = leaky_tilt(tilt, Vector2::zeros(), dt, tau);
        }
        assert!(
            tilt.y.abs() < 0.1 * (-2.0f64 / tau).exp() * 1.01,
            "{tilt:?}"
        );
        // off, and bad rates, give nothing
        assert_eq!(
            leaky_tilt(tilt, Vector2::new(1.0, 1.0), dt, 0.0),
            Vector2::zeros()
        );
        assert_eq!(
            leaky_tilt(tilt, Vector2::new(f64::NAN, 1.0), dt, tau),
            Vector2::zeros()
        );
    }

    #[test]
    fn tilt_feedback_bends_ankles_and_hips_against_a_forward_tip() {
        let t = RobotType::new(0).unwrap();
        let mut p = WalkParameterSet::builtin().for_type(t).clone();
        p.gyro_ankle_pitch_gain = 0.0;
        p.gyro_hip_roll_gain = 0.0;
        p.tilt_time_constant = 0.5;
        p.tilt_ankle_pitch_gain = 0.3;
        p.tilt_hip_pitch_gain = 0.2;
        let run = |p: &WalkParameters, gyro: Vector3<f64>| {
            let mut skill = WalkSkill::new(p.clone(), t, &StandPose::builtin());
            let mut out = None;
            for _ in 0..10 {
                out = Some(skill.step(WalkRequest::Stand, Some(gyro)));
            }
            (out.unwrap().targets, skill.tilt)
        };
        let (still, _) = run(&p, Vector3::zeros());
        let (tipping, tilt) = run(&p, Vector3::new(0.0, 0.5, 0.0));
        assert!(tilt.y > 0.05, "{tilt:?}");
        for (j, gain) in [
            (JointId::LeftAnklePitch, 0.3),
            (JointId::RightAnklePitch, 0.3),
            (JointId::LeftHipPitch, 0.2),
            (JointId::RightHipPitch, 0.2),
        ] {
            let d = still[j].unwrap() - tipping[j].unwrap();
            assert!((d - gain * tilt.y).abs() < 1e-9, "{j:?}: {d}");
        }
        let d = still[JointId::LeftHipRoll].unwrap() - tipping[JointId::LeftHipRoll].unwrap();
        assert!(d.abs() < 1e-12, "no roll correction for pitching");
        // without a time constant, nothing changes
        p.tilt_time_constant = 0.0;
        let (tipping, _) = run(&p, Vector3::new(0.0, 0.5, 0.0));
        assert_eq!(still, tipping);
    }

    #[test]
    fn the_capture_step_goes_where_the_torso_falls() {
        let mut p = WalkParameterSet::builtin()
            .for_type(RobotType::new(0).unwrap())
            .clone();
        p.step_adjust_pitch_gain = 0.2;
        p.step_adjust_roll_gain = 0.1;
        let tc = (p.com_height / crate::skills::walk::preview::GRAVITY).sqrt();
        // tipped forward 0.1 rad and still tipping at 0.5 rad/s
        let s = capture_step(&p, Vector2::new(0.0, 0.1), Vector2::new(0.0, 0.5));
        assert!((s.x - 0.2 * (0.1 + 0.5 * tc)).abs() < 1e-12, "{s:?}");
        assert_eq!(s.y, 0.0);
        // rolling right (left side up): step to the right
        let s = capture_step(&p, Vector2::new(0.1, 0.0), Vector2::zeros());
        assert!((s.y + 0.01).abs() < 1e-12 && s.x == 0.0, "{s:?}");
        // off
        p.step_adjust_pitch_gain = 0.0;
        p.step_adjust_roll_gain = 0.0;
        let s = capture_step(&p, Vector2::new(0.1, 0.1), Vector2::new(1.0, 1.0));
        assert_eq!(s, Vector2::zeros());
    }

    /// `p` with a fast gait from 0.7 m/s that changes every field it can.
    fn with_a_fast_gait(p: &WalkParameters) -> WalkParameters {
        let mut q = p.clone();
        q.fast = crate::skills::walk::parameters::FastGait {
            from_speed: 0.7,
            to_speed: 1.0,
            max_forward: Some(p.max_forward + 0.3),
            max_step_change: Some(p.max_step_change + 0.005),
            foot_lift: Some(p.foot_lift - 0.008),
            swing_ramp: Some(0.4),
            leg_speed_fraction: Some(1.2),
            torso_pitch_deg_per_mps: Some(p.torso_pitch_deg_per_mps + 2.0),
            torso_height_per_mps: Some(p.torso_height_per_mps + 0.01),
            tilt_ankle_pitch_gain: Some(p.tilt_ankle_pitch_gain + 0.2),
            tilt_hip_pitch_gain: Some(p.tilt_hip_pitch_gain - 0.2),
            gyro_ankle_pitch_gain: Some(p.gyro_ankle_pitch_gain + 0.05),
            arm_swing_deg_per_m: Some(p.arm_swing_deg_per_m + 50.0),
            start_shift_duration: Some(0.06),
        };
        q.validate().unwrap();
        q
    }

    /// The joint targets of a sequence of requests, with a gyro that
    /// rocks the torso (so the feedback gains act), and the engine's step
    /// speed after each.
    fn targets_of(
        p: &WalkParameters,
        t: RobotType,
        requests: &[(WalkRequest, usize)],
    ) -> Vec<(WalkTargets, f64)> {
        let mut skill = WalkSkill::new(p.clone(), t, &StandPose::builtin());
        let mut out = Vec::new();
        for (request, cycles) in requests {
            for _ in 0..*cycles {
                let k = out.len() as f64;
                let gyro = Vector3::new(0.3 * (0.7 * k).sin(), 0.4 * (0.45 * k).cos(), 0.0);
                let targets = skill.step(*request, Some(gyro));
                out.push((targets, skill.engine().step_speed()));
            }
        }
        out
    }

    #[test]
    fn below_its_speed_the_fast_gait_changes_nothing() {
        let walk = |forward: f64, left: f64, turn: f64| {
            WalkRequest::Walk(WalkCommand {
                forward,
                left,
                turn,
            })
        };
        // standing, the kick's slow approach speeds, sideways, backward,
        // turning, stops and starts: all below 0.7 m/s of step speed
        let slow = [
            (WalkRequest::Stand, 20),
            (walk(0.3, 0.0, 0.0), 150),
            (walk(0.2, 0.1, 0.5), 100),
            (WalkRequest::Stand, 60),
            (walk(0.0, 0.5, 0.0), 150),
            (walk(-0.5, 0.0, 0.0), 150),
            (walk(0.0, 0.0, 4.0), 100),
            (walk(0.5, 0.0, 0.0), 200),
            (WalkRequest::Stand, 80),
        ];
        let full = [(WalkRequest::Stand, 10), (walk(10.0, 0.0, 0.0), 400)];
        for t in RobotType::ALL {
            // the built-in gait without its own fast gait, if it has one
            let mut base = WalkParameterSet::builtin().for_type(t).clone();
            base.fast = Default::default();
            let fast = with_a_fast_gait(&base);
            let a = targets_of(&base, t, &slow);
            let b = targets_of(&fast, t, &slow);
            assert!(
                a.iter().all(|(_, v)| *v <= 0.7),
                "type {}: too fast",
                t.id()
            );
            assert!(a == b, "type {}: the slow walk changed", t.id());
            // at full speed another, faster walk (it changes as soon as the
            // preview sees planned steps past 0.7 m/s)
            let a = targets_of(&base, t, &full);
            let b = targets_of(&fast, t, &full);
            assert!(a != b, "type {}: no change", t.id());
            let top = |r: &[(WalkTargets, f64)]| r.iter().map(|(_, v)| *v).fold(0.0, f64::max);
            assert!(
                top(&b) > top(&a) + 0.2,
                "type {}: {} vs {}",
                t.id(),
                top(&b),
                top(&a)
            );
        }
    }

    #[test]
    fn a_leg_over_its_speed_limit_is_slowed_as_a_whole() {
        let mut last: Joints<Option<f64>> = Joints::default();
        let mut next: Joints<Option<f64>> = Joints::default();
        for leg in legs() {
            for j in leg {
                last[j] = Some(0.0);
                next[j] = Some(0.01);
            }
        }
        // the left knee asks for 0.2 rad against a limit of 0.1: the whole
        // left leg takes half its step, the right leg all of it
        next[JointId::LeftKneePitch] = Some(-0.2);
        next[JointId::LeftAnklePitch] = Some(0.08);
        let f = limit_leg_speeds(&last, &mut next, |_| 0.1);
        assert!((f - 0.5).abs() < 1e-12, "{f}");
        assert!((next[JointId::LeftKneePitch].unwrap() + 0.1).abs() < 1e-12);
        assert!((next[JointId::LeftAnklePitch].unwrap() - 0.04).abs() < 1e-12);
        assert!((next[JointId::LeftHipPitch].unwrap() - 0.005).abs() < 1e-12);
        assert_eq!(next[JointId::RightKneePitch], Some(0.01));
        // the arms are not the walk's to limit, a joint without a target
        // stays without one
        assert_eq!(next[JointId::LeftShoulderPitch], None);
        // within the limits nothing changes
        let before = next;
        let f = limit_leg_speeds(&before, &mut next, |_| 0.1);
        assert_eq!((f, &next), (1.0, &before));
    }

    /// Largest leg joint target change per cycle over its type's top
    /// speed, walking forward at 0.8 m/s (after the start).
    fn worst_speed_ratio(t: RobotType, fraction: f64) -> f64 {
        let mut p = WalkParameterSet::builtin().for_type(t).clone();
        p.leg_speed_fraction = fraction;
        p.fast.leg_speed_fraction = None;
        let mut skill = WalkSkill::new(p, t, &StandPose::builtin());
        let cmd = WalkCommand {
            forward: 0.8,
            ..Default::default()
        };
        let mut last: Option<Joints<Option<f64>>> = None;
        let mut worst = 0.0f64;
        for _ in 0..300 {
            let out = skill.step(WalkRequest::Walk(cmd), Some(Vector3::new(0.3, -0.2, 0.0)));
            if let Some(l) = &last {
                for j in legs().iter().flatten() {
                    let d = (out.targets[*j].unwrap() - l[*j].unwrap()).abs() / CYCLE;
                    worst = worst.max(d / skill.max_speed[*j]);
                }
            }
            last = Some(out.targets);
        }
        worst
    }

    #[test]
    fn the_leg_speed_limit_keeps_every_leg_joint_within_its_top_speed() {
        for t in RobotType::ALL {
            // the built-in fast walk asks for more than the motors give
            assert!(worst_speed_ratio(t, 0.0) > 1.2, "type {}", t.id());
            let limited = worst_speed_ratio(t, 0.9);
            assert!(limited <= 0.9 + 1e-9, "type {}: {limited}", t.id());
        }
    }

    #[test]
    fn ik_targets_reproduce_the_planned_feet_for_every_type() {
        let set = WalkParameterSet::builtin();
        for t in RobotType::ALL {
            // the plan itself: without the speed limit, which lets the
            // targets lag it (tested on its own above)
            let mut p = set.for_type(t).clone();
            p.leg_speed_fraction = 0.0;
            let mut skill = WalkSkill::new(p, t, &StandPose::builtin());
            let cmd = WalkCommand {
                forward: 0.3,
                left: 0.05,
                turn: 0.3,
            };
            for k in 0..200 {
                let out = skill.step(WalkRequest::Walk(cmd), None);
                assert!(
                    !out.clamped,
                    "type {} cycle {k}: a planned pose is out of reach",
                    t.id()
                );
                let angles = out.targets.map(|_, v| v.unwrap_or(0.0));
                for (side, planned) in [
                    (Side::Left, out.output.left_foot_in_torso),
                    (Side::Right, out.output.right_foot_in_torso),
                ] {
                    let reached = foot_pose(
                        &skill.geometry,
                        side,
                        &LegAngles::from_joints(side, &angles),
                    );
                    let want = foot_frame(&planned, &skill.geometry);
                    let err = (reached.position - want.position).norm();
                    assert!(
                        err < 1e-3,
                        "type {} cycle {k} {side:?}: {err} m off",
                        t.id()
                    );
                }
                for j in JointId::ALL {
                    if let Some(v) = out.targets[j] {
                        let (lo, hi) = j.range();
                        assert!(v >= lo - 1e-6 && v <= hi + 1e-6, "{j:?} = {v}");
                    }
                }
            }
        }
    }
}
