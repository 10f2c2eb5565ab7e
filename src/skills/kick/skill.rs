//! The kick as a skill: the planned path ([`super::path`]) through the leg
//! inverse kinematics into joint targets each cycle, with the stability
//! module on the support side (thesis §2.3.1.1: torso over the support
//! foot from the path, gyro feedback on the support ankle and hip).
//!
//! `start` plans one kick from the ball's place; `step` gives one cycle's
//! joint targets until the kick is over. Pure: no socket, no world.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};

use super::parameters::KickParameters;
use super::path::{KickPath, Phase, Stance};
use crate::protocol::{JointId, Joints, RobotType};
use crate::skills::joint_control::CYCLE;
use crate::skills::leg_geometry::{LegGeometry, Side};
use crate::skills::leg_kinematics::{solve_legs, YawPriority};
use crate::skills::stand::StandPose;
use crate::skills::walk::skill::foot_frame;
use crate::skills::walk::WalkParameters;

/// Which kick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KickKind {
    /// As far as the kick goes: shots at goal.
    Long,
    /// The ball should stop about this far away, m.
    Pass { distance: f64 },
}

/// One cycle's output of a running kick.
#[derive(Debug, Clone, PartialEq)]
pub struct KickTargets {
    pub targets: Joints<Option<f64>>,
    /// The path's joint speeds over the next cycle (feed-forward), rad/s.
    pub speeds: Joints<f64>,
    pub phase: Phase,
    /// Whether the leg IK had to hold a pose it could not reach.
    pub clamped: bool,
}

/// Path + IK + support-side balance.
#[derive(Debug, Clone)]
pub struct KickSkill {
    params: KickParameters,
    stance: Stance,
    geometry: LegGeometry,
    upper: Joints<Option<f64>>,
    running: Option<(KickPath, Side, f64)>,
    last_legs: Option<Joints<Option<f64>>>,
}

impl KickSkill {
    /// The kick starts from and ends in the walk's standing stance.
    pub fn new(
        params: KickParameters,
        walk: &WalkParameters,
        robot_type: RobotType,
        stand: &StandPose,
    ) -> KickSkill {
        let stand_targets = stand.targets();
        let head_pitch = params.head_pitch_deg.to_radians();
        let upper = Joints::from_fn(|j| {
            let name = j.effector_name();
            if j == JointId::HeadPitch {
                Some(head_pitch)
            } else if name.contains("ae") || name.starts_with("he") {
                stand_targets[j]
            } else {
                None
            }
        });
        KickSkill {
            params,
            stance: Stance {
                foot_separation: walk.foot_separation,
                torso_height: walk.torso_height,
                torso_x: walk.torso_offset_x,
                lean: -walk.torso_pitch_deg.to_radians(),
            },
            geometry: LegGeometry::for_type(robot_type),
            upper,
            running: None,
            last_legs: None,
        }
    }

    pub fn parameters(&self) -> &KickParameters {
        &self.params
    }

    pub fn stance(&self) -> &Stance {
        &self.stance
    }

    pub fn running(&self) -> bool {
        self.running.is_some()
    }

    /// The running kick's plan.
    pub fn path(&self) -> Option<&KickPath> {
        self.running.as_ref().map(|(p, _, _)| p)
    }

    /// The ball in the support frame of a kick by `side`, from the ball in
    /// the torso frame while standing.
    pub fn ball_in_support(&self, side: Side, ball_in_torso: Vector2<f64>) -> Vector2<f64> {
        ball_in_torso
            + Vector2::new(
                self.stance.torso_x,
                side.sign() * self.stance.foot_separation * 0.5,
            )
    }

    /// The foot power of a kick kind.
    pub fn power(&self, kind: KickKind) -> f64 {
        match kind {
            KickKind::Long => self.params.long_power,
            KickKind::Pass { distance } => self.params.pass_power(distance),
        }
    }

    /// Starts a kick with the foot of `side` along `direction` (rad, robot
    /// frame) at the ball `ball_in_torso` (m, torso frame while standing).
    pub fn start(
        &mut self,
        kind: KickKind,
        side: Side,
        direction: f64,
        ball_in_torso: Vector2<f64>,
    ) {
        let ball = self.ball_in_support(side, ball_in_torso);
        let power = self.power(kind);
        // the whole path within the legs' reach: shorten the follow-through,
        // then the wind-up, until every cycle solves
        let mut p = self.params.clone();
        let mut path = KickPath::plan(&p, &self.stance, side.sign(), ball, direction, power);
        for k in 1..=8 {
            if self.reachable(side, &path) {
                break;
            }
            let f = 1.0 - f64::from(k) / 8.0;
            p.follow_through = self.params.follow_through * f;
            if k > 4 {
                p.wind_back = self.params.wind_back * (1.0 - f64::from(k - 4) / 8.0);
            }
            path = KickPath::plan(&p, &self.stance, side.sign(), ball, direction, power);
        }
        self.running = Some((path, side, 0.0));
    }

    /// Whether every cycle of `path` is within the legs' reach.
    pub fn reachable(&self, side: Side, path: &KickPath) -> bool {
        let mut t = 0.0;
        while let Some(s) = path.sample(t) {
            if self.legs_at(side, &s).is_err() {
                return false;
            }
            t += CYCLE;
        }
        true
    }

    /// Ends a running kick at once (a fall).
    pub fn abort(&mut self) {
        self.running = None;
    }

    /// One cycle: the targets for when this cycle's command acts (one cycle
    /// ahead); `None` once the kick is over. `gyro`: the torso's angular
    /// velocity, torso frame, rad/s.
    pub fn step(&mut self, gyro: Option<Vector3<f64>>) -> Option<KickTargets> {
        let (path, side, t) = self.running.as_mut()?;
        *t += CYCLE;
        let Some(sample) = path.sample(*t) else {
            self.running = None;
            return None;
        };
        let (side, next) = (*side, path.sample(*t + CYCLE));
        let support = side.other();
        let (mut legs, clamped) = match self.legs_at(side, &sample) {
            Ok(l) => (l, false),
            Err(e) => {
                tracing::debug!("kick IK: {e}");
                (self.last_legs.unwrap_or_default(), true)
            }
        };
        // feed-forward: the path's joint speed over the next cycle
        let next = next.and_then(|n| self.legs_at(side, &n).ok());
        let speeds = Joints::from_fn(|j| match (legs[j], next.as_ref().and_then(|n| n[j])) {
            (Some(a), Some(b)) => self.params.feed_forward * (b - a) / CYCLE,
            _ => 0.0,
        });
        if let Some(g) = gyro {
            let [_, roll_j, _, _, pitch_j, _] = support.leg_joints();
            legs[pitch_j] = legs[pitch_j].map(|a| a - self.params.gyro_ankle_pitch_gain * g.y);
            legs[roll_j] = legs[roll_j].map(|a| a - self.params.gyro_hip_roll_gain * g.x);
        }
        self.last_legs = Some(legs);
        Some(KickTargets {
            targets: Joints::from_fn(|j| legs[j].or(self.upper[j])),
            speeds,
            phase: sample.phase,
            clamped,
        })
    }

    /// The leg joints that put the feet where `sample` wants them.
    fn legs_at(
        &self,
        side: Side,
        sample: &super::path::PathSample,
    ) -> Result<Joints<Option<f64>>, crate::skills::leg_kinematics::IkError> {
        let torso = Isometry3::from_parts(
            Translation3::from(sample.torso),
            UnitQuaternion::from_euler_angles(0.0, -sample.lean, 0.0),
        );
        let inv = torso.inverse();
        let support_foot = inv * Isometry3::identity();
        let f = sample.foot;
        let kick_foot = inv * Isometry3::translation(f.x, f.y, f.z);
        let (left, right) = match side {
            Side::Left => (kick_foot, support_foot),
            Side::Right => (support_foot, kick_foot),
        };
        let left = foot_frame(&left, &self.geometry);
        let right = foot_frame(&right, &self.geometry);
        solve_legs(&self.geometry, &left, &right, YawPriority::Mean).map(|s| s.targets())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skills::kick::parameters::KickParameterSet;
    use crate::skills::kick::path::wanted_ball;
    use crate::skills::leg_kinematics::{foot_pose, LegAngles};
    use crate::skills::walk::WalkParameterSet;

    fn skill(t: RobotType) -> KickSkill {
        KickSkill::new(
            KickParameterSet::builtin().for_type(t).clone(),
            WalkParameterSet::builtin().for_type(t),
            t,
            &StandPose::builtin(),
        )
    }

    /// Every cycle of every kick (both feet, long and short, straight and
    /// at the widest angle) is reachable for every type, within the joint
    /// ranges, and the IK's feet are where the path wants them.
    #[test]
    fn kicks_are_reachable_and_in_range_for_every_type() {
        for t in RobotType::ALL {
            let mut s = skill(t);
            let max = s.parameters().max_kick_angle_deg.to_radians();
            for side in [Side::Left, Side::Right] {
                for dir in [0.0, side.sign() * max, -side.sign() * 0.3] {
                    for kind in [KickKind::Long, KickKind::Pass { distance: 3.0 }] {
                        let dv = Vector2::new(f64::cos(dir), f64::sin(dir));
                        let ball_s = wanted_ball(s.parameters(), s.stance(), side.sign(), dv);
                        let ball_t = ball_s
                            - Vector2::new(
                                s.stance().torso_x,
                                side.sign() * s.stance().foot_separation * 0.5,
                            );
                        s.start(kind, side, dir, ball_t);
                        let mut cycles = 0;
                        while let Some(out) = s.step(None) {
                            cycles += 1;
                            assert!(
                                !out.clamped,
                                "type {} {side:?} {dir} {kind:?} {:?}: out of reach",
                                t.id(),
                                out.phase
                            );
                            for j in JointId::ALL {
                                if let Some(v) = out.targets[j] {
                                    let (lo, hi) = j.range();
                                    assert!(v >= lo - 1e-6 && v <= hi + 1e-6, "{j:?} = {v}");
                                }
                            }
                            let angles = out.targets.map(|_, v| v.unwrap_or(0.0));
                            let reached = foot_pose(
                                &s.geometry,
                                side,
                                &LegAngles::from_joints(side, &angles),
                            );
                            let sup = foot_pose(
                                &s.geometry,
                                side.other(),
                                &LegAngles::from_joints(side.other(), &angles),
                            );
                            // kicking foot relative to the support foot, vs the plan
                            let rel = sup.rotation.inverse() * (reached.position - sup.position);
                            let (path, _, tt) = s.running.as_ref().unwrap();
                            let want = path.sample(*tt).unwrap().foot;
                            assert!(
                                (rel - want).norm() < 2e-3,
                                "type {} {:?}: {rel:?} vs {want:?}",
                                t.id(),
                                out.phase
                            );
                        }
                        assert!(cycles > 20 && cycles < 200, "{cycles} cycles");
                        assert!(!s.running());
                    }
                }
            }
        }
    }

    #[test]
    fn gyro_feedback_moves_only_the_support_leg() {
        let t = RobotType::ALL[0];
        let mut p = KickParameterSet::builtin().for_type(t).clone();
        p.gyro_ankle_pitch_gain = 0.05;
        p.gyro_hip_roll_gain = 0.05;
        let walk = WalkParameterSet::builtin();
        let mut a = KickSkill::new(p.clone(), walk.for_type(t), t, &StandPose::builtin());
        let mut b = KickSkill::new(p, walk.for_type(t), t, &StandPose::builtin());
        let ball = Vector2::new(0.2, 0.05);
        a.start(KickKind::Long, Side::Left, 0.0, ball);
        b.start(KickKind::Long, Side::Left, 0.0, ball);
        let oa = a.step(None).unwrap();
        let ob = b.step(Some(Vector3::new(1.0, 1.0, 0.0))).unwrap();
        assert_ne!(
            oa.targets[JointId::RightAnklePitch],
            ob.targets[JointId::RightAnklePitch]
        );
        assert_ne!(
            oa.targets[JointId::RightHipRoll],
            ob.targets[JointId::RightHipRoll]
        );
        assert_eq!(
            oa.targets[JointId::LeftAnklePitch],
            ob.targets[JointId::LeftAnklePitch]
        );
    }

    #[test]
    fn a_pass_swings_less_than_a_long_kick() {
        let s = skill(RobotType::ALL[0]);
        assert!(s.power(KickKind::Pass { distance: 1.0 }) < s.power(KickKind::Long));
        assert!(
            s.power(KickKind::Pass { distance: 1.0 }) < s.power(KickKind::Pass { distance: 2.0 })
        );
    }
}
