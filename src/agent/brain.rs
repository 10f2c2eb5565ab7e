//! The per-cycle decision of one player, between perception and action.
//!
//! For now: keep the last joint angles and the game state, beam to the
//! player's kick-off position when beaming is allowed, and hold the
//! standing pose through the joint controller. The world model, strategy and
//! skills replace these pieces as they land.

use nalgebra::Vector3;

use crate::protocol::{Action, Joints, Perception, RobotType, Side};
use crate::skills::getup::{GetUp, GetUpInput, GetUpMotions, GetUpParams, Posture};
use crate::skills::joint_control::{JointControlGains, JointController};
use crate::skills::keyframe::BodyState;
use crate::skills::stand::StandPose;
use crate::skills::walk::{WalkCommand, WalkParameterSet, WalkRequest, WalkSkill};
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
    strategy: Strategy,
    action: Action,
    /// A fixed order that replaces strategy's (scripted skill tests).
    scripted: Option<Order>,
    orders: Option<tokio::sync::watch::Receiver<Order>>,
    world: World,
    /// The heading a [`Order::WalkStraight`] holds, team frame, rad.
    held_heading: Option<f64>,
    /// Fall handling (skills::getup) and what it reads.
    fall: FallHandling,
}

/// Joint targets and feed-forward speeds (a keyframe motion's) that
/// override the skills' for a cycle.
type FallTargets = (Joints<Option<f64>>, Option<Joints<f64>>);

/// Fall handling's part of the brain: the state machine, its motions and
/// parameters, and the low-passed vertical it classifies the posture from.
struct FallHandling {
    state: GetUp,
    motions: GetUpMotions,
    params: GetUpParams,
    /// World up in the torso frame (x forward, y left, z up), low-passed
    /// accelerometer, m/s². The world's `Body::acc` is already turned from
    /// the scene's frame (x right, y forward) into the torso frame; the
    /// low pass keeps the vertical and drops the shaking (the same filter
    /// the get-ups were tuned with live, examples/motion_live).
    up: Vector3<f64>,
    /// An [`Order::Fall`] has made the robot fall (it falls once per order).
    fell_on_order: bool,
}

impl FallHandling {
    /// Weight of the newest accelerometer sample in [`Self::up`].
    const UP_SMOOTHING: f64 = 0.2;

    fn builtin() -> FallHandling {
        // the crate's own copies are checked by skills::getup's tests
        let motions = GetUpMotions::builtin().unwrap_or_else(|e| panic!("{e:?}"));
        let params = toml::from_str(crate::skills::getup::DEFAULT_GETUP_TOML)
            .unwrap_or_else(|e| panic!("params/getup.toml: {e}"));
        FallHandling::new(motions, params)
    }

    fn new(motions: GetUpMotions, params: GetUpParams) -> FallHandling {
        FallHandling {
            state: GetUp::Idle,
            motions,
            params,
            up: Vector3::new(0.0, 0.0, crate::world::body::GRAVITY),
            fell_on_order: false,
        }
    }
}

impl Brain {
    pub fn new(
        robot_type: RobotType,
        unum: u8,
        stand: StandPose,
        formation: BeamFormation,
    ) -> Brain {
        let walk = WalkSkill::new(
            WalkParameterSet::builtin().for_type(robot_type).clone(),
            robot_type,
            &stand,
        );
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
            held_heading: None,
            fall: FallHandling::builtin(),
        }
    }

    /// Uses these get-up motions and parameters (from the data folder)
    /// instead of the built-in copies.
    pub fn with_getup(mut self, motions: GetUpMotions, params: GetUpParams) -> Brain {
        self.fall = FallHandling::new(motions, params);
        self
    }

    /// Whether fall handling owns the joints this cycle.
    pub fn is_handling_a_fall(&self) -> bool {
        self.fall.state.is_active()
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
        if p.accelerometer.is_some() {
            let a = FallHandling::UP_SMOOTHING;
            self.fall.up = self.fall.up * (1.0 - a) + self.world.body.acc * a;
        }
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

    /// The command with a turn that holds the heading the torso had when
    /// the straight walk began (proportional, within the walk's limits).
    fn hold_heading(&mut self, c: WalkCommand) -> WalkCommand {
        /// Turn rate per radian of heading error, 1/s.
        const HEADING_GAIN: f64 = 1.5;
        let Some(now) = self.world.torso_heading() else {
            return WalkCommand { turn: 0.0, ..c };
        };
        let held = *self.held_heading.get_or_insert(now);
        let error = (held - now + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        WalkCommand {
            turn: HEADING_GAIN * error,
            ..c
        }
    }

    /// One cycle of fall handling: the targets (and feed-forward speeds)
    /// that override the skills', or `None` when the skills own the joints.
    fn fall_handling(&mut self, order: Order) -> Option<FallTargets> {
        let tilt = (self.fall.up.z / self.fall.up.norm().max(1e-9))
            .clamp(-1.0, 1.0)
            .acos();
        let body = BodyState {
            angles: self.joint_angles,
            torso_tilt: tilt,
            angular_speed: self.gyro.map_or(0.0, |g| g.norm()),
        };
        let posture = Posture::classify(self.fall.up, &self.fall.params);
        let input = GetUpInput {
            posture,
            body: &body,
            robot_type: self.robot_type,
            dt: crate::skills::joint_control::CYCLE,
        };
        let state = std::mem::replace(&mut self.fall.state, GetUp::Idle);
        let (next, out) = state.step(&input, &self.fall.motions, &self.fall.params);
        self.fall.state = next;
        if let Some(step) = out {
            self.fall.fell_on_order = true;
            return Some((step.targets, Some(step.speeds)));
        }
        match order {
            Order::Fall { forward } if !self.fall.fell_on_order && !self.beam_allowed() => {
                Some((fall_pose(&self.stand, forward), None))
            }
            _ => None,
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
        // Fall handling (skills::getup): while falling or lying, the
        // get-up's targets override every skill's; the walk stands meanwhile
        // so that it starts from standing afterwards. An Order::Fall (get-up
        // bench) first drives the joints into a fall, once.
        let fall = self.fall_handling(order);
        let order = if fall.is_some() { Order::Stand } else { order };
        let request = match order {
            Order::Walk(c) if !self.beam_allowed() => WalkRequest::Walk(c),
            Order::WalkStraight(c) if !self.beam_allowed() => {
                WalkRequest::Walk(self.hold_heading(c))
            }
            _ => WalkRequest::Stand,
        };
        if !matches!(order, Order::WalkStraight(_)) || self.beam_allowed() {
            self.held_heading = None;
        }
        let walk = self.walk.step(request, self.gyro);
        self.action.joint_speeds = match &fall {
            Some((targets, speeds)) => {
                self.controller
                    .step(&self.joint_angles, targets, speeds.as_ref())
            }
            None => self
                .controller
                .step(&self.joint_angles, &walk.targets, None),
        };
        self.action.beam = beam;
        if let Some(b) = beam {
            self.world.beamed(b.x, b.y, b.rotation_deg);
        }
        self.action.say = say;
        self.action.encode(self.robot_type, out);
    }
}

/// The stand pose with the ankles and hips driven so that the robot tips
/// over forward (`forward`) or backward: the get-up bench's deliberate
/// fall (the same push examples/motion_live used live).
fn fall_pose(stand: &StandPose, forward: bool) -> Joints<Option<f64>> {
    use crate::protocol::JointId;
    let (ankle, hip) = if forward {
        (60.0, 60.0)
    } else {
        (-45.0, -20.0)
    };
    let mut t = stand.targets();
    for (j, deg) in [
        (JointId::LeftAnklePitch, ankle),
        (JointId::LeftHipPitch, hip),
    ] {
        let v: f64 = deg;
        t[j] = Some(v.to_radians());
        t[j.mirrored()] = Some(v.to_radians());
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::parse;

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
    fn lying_face_down_hands_the_joints_to_fall_handling() {
        let mut b = brain();
        let mut out = String::new();
        // upright and still: the skills keep the joints
        for _ in 0..20 {
            b.perceive(&parse(b"(GS (unum 3) (team left) (t 1.00) (pm PlayOn))(GYR (n torso) (rt 0.00 0.00 0.00))(ACC (n torso) (a 0.00 0.00 9.81))(HJ (n llj4) (ax -40.00))").unwrap());
            out.clear();
            b.act(&mut out);
        }
        assert!(!b.is_handling_a_fall());
        // the scene-frame reading of lying face down (protocol.md §4 note)
        for _ in 0..40 {
            b.perceive(&parse(b"(GYR (n torso) (rt 0.00 0.00 0.00))(ACC (n torso) (a 0.00 -9.81 0.30))(HJ (n llj4) (ax 0.00))").unwrap());
            out.clear();
            b.act(&mut out);
        }
        assert!(b.is_handling_a_fall());
        assert!(
            matches!(
                b.fall.state,
                GetUp::Rising {
                    from: crate::skills::getup::RiseFrom::Front,
                    ..
                }
            ),
            "{:?}",
            b.fall.state
        );
    }

    #[test]
    fn a_fall_order_tips_the_robot_over_once() {
        let mut b = brain();
        b.set_order(Order::Fall { forward: true });
        b.perceive(
            &parse(b"(GS (unum 3) (team left) (t 1.00) (pm PlayOn))(HJ (n llj5) (ax 20.00))")
                .unwrap(),
        );
        let mut out = String::new();
        b.act(&mut out);
        // the ankle drives toward the fall pose's 60 deg
        assert!(out.contains("(lle5 ") && !out.contains("(lle5 0)"), "{out}");
        // once fall handling has had the joints, the order is spent
        b.fall.fell_on_order = true;
        assert!(b.fall_handling(Order::Fall { forward: true }).is_none());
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
}
