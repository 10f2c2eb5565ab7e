//! The per-cycle decision of one player, between perception and action.
//!
//! For now: keep the last joint angles and the game state, beam to the
//! player's kick-off position when beaming is allowed, and hold the
//! standing pose through the joint controller. The world model, strategy and
//! skills replace these pieces as they land.

use nalgebra::Vector3;

use crate::protocol::{Action, Joints, Perception, RobotType, Side};
use crate::skills::joint_control::{JointControlGains, JointController};
use crate::skills::kick::{KickBehaviour, KickParameterSet, KickSkill};
use crate::skills::stand::StandPose;
use crate::skills::walk::{WalkParameterSet, WalkRequest, WalkSkill};
use crate::strategy::formation::BeamFormation;
use crate::strategy::{Decision, Order, Strategy};
use crate::world::{World, WorldConfig};

/// One player's state and decisions.
pub struct Brain {
    robot_type: RobotType,
    requested_unum: u8,
    unum: Option<u8>,
    side: Option<Side>,
    play_mode: String,
    joint_angles: Joints<Option<f64>>,
    gyro: Option<Vector3<f64>>,
    stand: StandPose,
    controller: JointController,
    walk: WalkSkill,
    kick: KickBehaviour,
    strategy: Strategy,
    action: Action,
    /// A fixed order that replaces strategy's (scripted skill tests).
    scripted: Option<Order>,
    orders: Option<tokio::sync::watch::Receiver<Order>>,
    world: World,
}

impl Brain {
    pub fn new(
        robot_type: RobotType,
        unum: u8,
        stand: StandPose,
        formation: BeamFormation,
    ) -> Brain {
        let walk_set = WalkParameterSet::builtin();
        let walk = WalkSkill::new(walk_set.for_type(robot_type).clone(), robot_type, &stand);
        let kick = kick_behaviour(&KickParameterSet::builtin(), &walk_set, robot_type, &stand);
        Brain {
            robot_type,
            requested_unum: unum,
            unum: None,
            side: None,
            play_mode: String::new(),
            joint_angles: Joints::default(),
            gyro: None,
            stand,
            controller: JointController::new(robot_type, JointControlGains::builtin()),
            walk,
            kick,
            strategy: Strategy::new(formation),
            action: Action::default(),
            scripted: None,
            orders: None,
            world: World::new(WorldConfig {
                robot_type: Some(robot_type),
                team_name: None,
                unum: Some(unum),
                side: None,
            }),
        }
    }

    /// Names our team, so that the world model tells teammates from
    /// opponents (and recognises the agent's own limbs in view).
    pub fn with_team(mut self, team: &str) -> Brain {
        self.world = World::new(WorldConfig {
            robot_type: Some(self.robot_type),
            team_name: Some(team.to_owned()),
            unum: Some(self.requested_unum),
            side: None,
        });
        self
    }

    /// What the player knows.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Uses these walk parameters (from the data folder) instead of the
    /// built-in copy.
    pub fn with_walk_parameters(mut self, set: &WalkParameterSet) -> Brain {
        self.walk = WalkSkill::new(
            set.for_type(self.robot_type).clone(),
            self.robot_type,
            &self.stand,
        );
        self
    }

    /// Uses these kick parameters (from the data folder); call after
    /// [`Self::with_walk_parameters`], the kick starts from the walk's stance.
    pub fn with_kick_parameters(
        mut self,
        kick: &KickParameterSet,
        walk: &WalkParameterSet,
    ) -> Brain {
        self.kick = kick_behaviour(kick, walk, self.robot_type, &self.stand);
        self
    }

    /// Uses these joint-controller gains.
    pub fn with_joint_control(mut self, gains: JointControlGains) -> Brain {
        self.controller = JointController::new(self.robot_type, gains);
        self
    }

    /// Takes orders from a channel (benches, trials) instead of strategy.
    pub fn with_orders(mut self, orders: tokio::sync::watch::Receiver<Order>) -> Brain {
        self.orders = Some(orders);
        self
    }

    /// Sets a fixed order in place of strategy's (tests, scripted players);
    /// beaming stays with strategy.
    pub fn set_order(&mut self, order: Order) {
        self.scripted = Some(order);
    }

    /// Our unum and side, once the server has told them.
    pub fn identity(&self) -> Option<(u8, Side)> {
        Some((self.unum?, self.side?))
    }

    pub fn play_mode(&self) -> &str {
        &self.play_mode
    }

    pub fn perceive(&mut self, p: &Perception<'_>) {
        self.world.update(p);
        if p.gyro.is_some() {
            self.gyro = p.gyro;
        }
        for (j, a) in p.joints.iter() {
            if a.is_some() {
                self.joint_angles[j] = *a;
            }
        }
        if let Some(gs) = &p.game_state {
            if let Some(u) = gs.unum {
                self.unum = Some(u);
            }
            if let Some(s) = gs.side {
                self.side = Some(s);
            }
            if let Some(pm) = gs.play_mode {
                if pm != self.play_mode {
                    self.play_mode.clear();
                    self.play_mode.push_str(pm);
                }
            }
        }
    }

    fn beam_allowed(&self) -> bool {
        self.world.game.play_mode().is_some_and(|m| m.allows_beam())
    }

    /// Appends this cycle's effector commands.
    pub fn act(&mut self, out: &mut String) {
        let mut decision = self.strategy.decide(&self.world);
        if let Some(rx) = &self.orders {
            decision.order = *rx.borrow();
        } else if let Some(order) = self.scripted {
            decision.order = order;
        }
        let Decision { order, beam, say } = decision;
        let (targets, speeds) = match order {
            // the kick behaviour approaches with the walk, then kicks
            Order::Kick(k) if !self.beam_allowed() => {
                self.kick.step(&k, &self.world, &mut self.walk, self.gyro)
            }
            Order::Walk(c) if !self.beam_allowed() => (
                self.walk.step(WalkRequest::Walk(c), self.gyro).targets,
                None,
            ),
            _ => (self.walk.step(WalkRequest::Stand, self.gyro).targets, None),
        };
        self.action.joint_speeds =
            self.controller
                .step(&self.joint_angles, &targets, speeds.as_ref());
        self.action.beam = beam;
        if let Some(b) = beam {
            self.world.beamed(b.x, b.y, b.rotation_deg);
        }
        self.action.say = say;
        self.action.encode(self.robot_type, out);
    }
}

fn kick_behaviour(
    kick: &KickParameterSet,
    walk: &WalkParameterSet,
    robot_type: RobotType,
    stand: &StandPose,
) -> KickBehaviour {
    KickBehaviour::new(KickSkill::new(
        kick.for_type(robot_type).clone(),
        walk.for_type(robot_type),
        robot_type,
        stand,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::parse;
    use crate::skills::walk::WalkCommand;

    fn brain() -> Brain {
        Brain::new(
            RobotType::new(0).unwrap(),
            3,
            StandPose::builtin(),
            BeamFormation::builtin(),
        )
    }

    #[test]
    fn beams_once_per_beam_mode_and_only_then() {
        let mut b = brain();
        let mut out = String::new();
        b.perceive(
            &parse(b"(GS (unum 3) (team left) (t 0.00) (pm BeforeKickOff))(HJ (n hj1) (ax 0.00))")
                .unwrap(),
        );
        b.act(&mut out);
        assert!(out.contains("(beam "), "{out}");
        out.clear();
        b.act(&mut out);
        assert!(!out.contains("(beam "), "{out}");
        b.perceive(&parse(b"(GS (t 1.00) (pm PlayOn))").unwrap());
        out.clear();
        b.act(&mut out);
        assert!(!out.contains("(beam "));
        b.perceive(&parse(b"(GS (t 9.00) (pm Goal_Right))").unwrap());
        out.clear();
        b.act(&mut out);
        assert!(out.contains("(beam "));
    }

    #[test]
    fn no_beam_before_the_side_is_known() {
        let mut b = brain();
        let mut out = String::new();
        b.perceive(&parse(b"(GS (t 0.00) (pm BeforeKickOff))").unwrap());
        b.act(&mut out);
        assert!(!out.contains("(beam "));
    }

    #[test]
    fn drives_measured_joints_toward_the_stand_pose() {
        let mut b = brain();
        let mut out = String::new();
        b.perceive(&parse(b"(HJ (n llj4) (ax 0.00))(HJ (n hj1) (ax 0.00))").unwrap());
        b.act(&mut out);
        // the knee bends (negative), the head is already at its target
        assert!(out.contains("(lle4 -"), "{out}");
        assert!(out.contains("(he1 0)"), "{out}");
    }

    #[test]
    fn walks_only_outside_the_beam_modes() {
        let mut b = brain();
        b.set_order(Order::Walk(WalkCommand {
            forward: 0.3,
            left: 0.0,
            turn: 0.0,
        }));
        let angles = "(HJ (n llj1) (ax 0.00))(HJ (n llj2) (ax 0.00))(HJ (n llj3) (ax 0.00))(HJ (n llj4) (ax 0.00))(HJ (n llj5) (ax 0.00))(HJ (n llj6) (ax 0.00))(HJ (n rlj1) (ax 0.00))(HJ (n rlj2) (ax 0.00))(HJ (n rlj3) (ax 0.00))(HJ (n rlj4) (ax 0.00))(HJ (n rlj5) (ax 0.00))(HJ (n rlj6) (ax 0.00))";
        b.perceive(
            &parse(
                format!("(GS (unum 3) (team left) (t 0.00) (pm BeforeKickOff)){angles}").as_bytes(),
            )
            .unwrap(),
        );
        let mut out = String::new();
        for _ in 0..50 {
            out.clear();
            b.act(&mut out);
        }
        assert_eq!(
            b.walk.engine().mode(),
            crate::skills::walk::WalkMode::Standing
        );
        b.perceive(&parse(b"(GS (t 1.00) (pm PlayOn))").unwrap());
        for _ in 0..50 {
            out.clear();
            b.act(&mut out);
        }
        assert_eq!(
            b.walk.engine().mode(),
            crate::skills::walk::WalkMode::Walking
        );
    }

    #[test]
    fn a_kick_order_without_a_seen_ball_stands_and_does_not_kick() {
        use crate::skills::kick::{KickKind, KickOrder};
        let mut b = brain();
        b.set_order(Order::Kick(KickOrder {
            kind: KickKind::Long,
            direction: 0.0,
        }));
        b.perceive(&parse(b"(GS (unum 3) (team left) (t 1.00) (pm PlayOn))").unwrap());
        let mut out = String::new();
        for _ in 0..50 {
            out.clear();
            b.act(&mut out);
        }
        assert!(!b.kick.kicking());
        assert_eq!(
            b.walk.engine().mode(),
            crate::skills::walk::WalkMode::Standing
        );
    }
}
