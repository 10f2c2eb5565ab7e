//! The per-cycle decision of one player, between perception and action.
//!
//! For now: keep the last joint angles and the game state, beam to the
//! player's kick-off position when beaming is allowed, and hold the
//! standing pose through the joint controller. The world model, strategy and
//! skills replace these pieces as they land.

use nalgebra::Vector3;

use crate::protocol::{Action, Joints, Perception, RobotType, Side};
use crate::setplay::bind::BoundSetplay;
use crate::skills::getup::{GetUp, GetUpInput, GetUpMotions, GetUpParams, Posture};
use crate::skills::joint_control::{JointControlGains, JointController, CYCLE};
use crate::skills::keyframe::{BodyState, KeyframePlayer, Motion, PlayerStep};
use crate::skills::kick::{KickBehaviour, KickOrder, KickParameterSet, KickSkill, LongKickMotion};
use crate::skills::pose::LegPoseParams;
use crate::skills::stand::StandPose;
use crate::skills::walk::{
    Obstacle, WalkCommand, WalkParameterSet, WalkRequest, WalkSkill, WalkTo, WalkToParams,
};
use crate::strategy::behaviour::BehaviourParams;
use crate::strategy::formation::BeamFormation;
use crate::strategy::{own_pose, Decision, FallDirection, Order, Strategy};
use crate::world::{World, WorldConfig};

/// Players farther than this are no obstacles to the walk-to path, m.
const OBSTACLE_RANGE: f64 = 4.0;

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
    walk_to: WalkTo,
    /// The move into the blocking crouch for this type (from
    /// `params/crouch.toml`, solved once at start; `None` if the IK could
    /// not reach it: the robot then stands instead).
    crouch_motion: Option<Motion>,
    /// Playing the crouch (started when an `Order::Crouch` begins).
    crouch: Option<KeyframePlayer>,
    /// Rising from the crouch into the walk's stand: the angles when the
    /// crouch ended and the seconds since.
    rise: Option<(Joints<Option<f64>>, f64)>,
    /// How long the rise takes: twice the crouch's own transition
    /// (`params/crouch.toml`). Live (2026-12-13) two of five wall players
    /// fell when switched straight from the crouch to the stand targets.
    rise_time: f64,
    kick: KickBehaviour,
    /// The kick order the kick behaviour last ran: a kick under way
    /// finishes with it whatever strategy orders meanwhile.
    last_kick: Option<KickOrder>,
    /// Last cycle's order (its kind's changes are logged at debug).
    last_order: Order,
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
        let walk_set = WalkParameterSet::builtin();
        let walk = WalkSkill::new(walk_set.for_type(robot_type).clone(), robot_type, &stand);
        let kick = kick_behaviour(&KickParameterSet::builtin(), &walk_set, robot_type, &stand)
            .with_long_motion(LongKickMotion::builtin(), robot_type);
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
            walk_to: WalkTo::new(WalkToParams::builtin()),
            crouch_motion: crouch_motion(robot_type),
            crouch: None,
            rise: None,
            rise_time: 2.0
                * LegPoseParams::builtin_crouch().map_or(0.5, |p| p.transition.max(CYCLE)),
            kick,
            last_kick: None,
            last_order: Order::Stand,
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
        self.set_team_name(team);
        self
    }

    /// Our team name, so that the world tells teammates from opponents.
    pub fn set_team_name(&mut self, name: &str) {
        self.world.game.team_name = Some(name.to_owned());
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

    /// Runs these setplays (`setplay::load_setplays`) as this unum.
    pub fn with_setplays(mut self, book: Vec<BoundSetplay>) -> Brain {
        self.strategy = self.strategy.with_setplays(book, self.requested_unum);
        self
    }

    /// Uses these walk-to controller parameters (`params/walk_to.toml`).
    pub fn with_walk_to(mut self, params: WalkToParams) -> Brain {
        self.walk_to = WalkTo::new(params);
        self
    }

    /// Uses these ball-behaviour parameters (`params/behaviour.toml`).
    pub fn with_behaviour(mut self, params: BehaviourParams) -> Brain {
        self.strategy = self.strategy.with_behaviour(params);
        self
    }

    /// The strategy (its setplay status, for logs and tests).
    pub fn strategy(&self) -> &Strategy {
        &self.strategy
    }

    /// Uses these kick parameters (from the data folder); call after
    /// [`Self::with_walk_parameters`], the kick starts from the walk's stance.
    pub fn with_kick_parameters(
        mut self,
        kick: &KickParameterSet,
        walk: &WalkParameterSet,
    ) -> Brain {
        let long = self.kick.long_motion().cloned();
        self.kick = kick_behaviour(kick, walk, self.robot_type, &self.stand);
        if let Some(m) = long {
            self.kick = self.kick.with_long_motion(m, self.robot_type);
        }
        self
    }

    /// Uses this long-kick motion (`motions/kick_long.toml` of the data
    /// folder) instead of the built-in copy.
    pub fn with_long_kick(mut self, motion: LongKickMotion) -> Brain {
        self.kick = self.kick.with_long_motion(motion, self.robot_type);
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
        // game time on skills::getup's debug lines (to line them up with a
        // bench's monitor trace)
        let _span = tracing::debug_span!("fall", t = self.world.game.game_time).entered();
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
            up_oriented: Some(self.world.body.orientation.up_in_torso()),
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
            Order::Fall { direction } if !self.fall.fell_on_order && !self.beam_allowed() => {
                Some((fall_pose(&self.stand, direction), None))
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
        let order = finishing_kick(order, self.kick.kicking(), self.last_kick);
        if std::mem::discriminant(&order) != std::mem::discriminant(&self.last_order) {
            tracing::debug!(time = self.world.time, ?order, "order");
        }
        self.last_order = order;
        if let Order::Kick(k) = order {
            self.last_kick = Some(k);
        }
        // Fall handling (skills::getup): while falling or lying, the
        // get-up's targets override every skill's; the walk stands meanwhile
        // so that it starts from standing afterwards. An Order::Fall (get-up
        // bench) first drives the joints into a fall, once.
        let fall = self.fall_handling(order);
        let (targets, speeds) = match (fall, order) {
            (Some((targets, speeds)), _) => {
                // the walk sees no rotation meanwhile: its balance feedback
                // integrates the gyro into a tilt (a leaky integral, 0.5 s),
                // which would hold the get-up's 90 deg turn and lean the
                // fresh stand over at the hand-over (live, 2026-12-13:
                // types 0, 2 and 4 stood up face down and fell again, 3-8
                // times a trial); zero rates let it decay instead
                self.walk.step(WalkRequest::Stand, Some(Vector3::zeros()));
                (targets, speeds)
            }
            // the kick behaviour approaches with the walk, then kicks
            (None, Order::Kick(k)) if !self.beam_allowed() => {
                self.kick.step(&k, &self.world, &mut self.walk, self.gyro)
            }
            (None, _) => {
                let (request, crouch) = self.dispatch(order);
                let walk = self.walk.step(request, self.gyro);
                match crouch {
                    Some(c) => (c.targets, Some(c.speeds)),
                    None => (self.rising(&walk.targets), None),
                }
            }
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

/// This cycle's order: `order`, unless a kick is under way (`kicking`) and
/// the order is no longer a kick: then the kick under way (`last`) goes on
/// to its end. A kick cut off mid-swing leaves the robot on one leg (the
/// nearest-player choice of normal play can flip at any cycle). Fall
/// handling still overrides it.
fn finishing_kick(order: Order, kicking: bool, last: Option<KickOrder>) -> Order {
    match (order, last) {
        (Order::Kick(_), _) => order,
        (_, Some(k)) if kicking => Order::Kick(k),
        _ => order,
    }
}

/// The crouch for `robot_type`, solved once.
fn crouch_motion(robot_type: RobotType) -> Option<Motion> {
    let params = LegPoseParams::builtin_crouch()
        .map_err(|e| tracing::warn!("crouch pose: {e}"))
        .ok()?;
    params
        .motion("crouch", robot_type)
        .map_err(|e| tracing::warn!("crouch pose for type {}: {e}", robot_type.id()))
        .ok()
}

impl Brain {
    /// The order dispatch, in one place: the order as this cycle's walk
    /// request, plus the crouch's joint targets when crouching (which then
    /// replace the walk's; the walk is held in Stand meanwhile, so it
    /// starts from a stand when the crouch ends). Walking of any kind only
    /// outside the beam modes; `WalkTo` runs the walk-to controller from
    /// the world's torso pose (and stands while that is unknown).
    fn dispatch(&mut self, order: Order) -> (WalkRequest, Option<PlayerStep>) {
        if order != Order::Crouch && self.crouch.take().is_some() {
            self.rise = Some((self.joint_angles, 0.0));
        }
        let walking = !self.beam_allowed() && self.rise.is_none();
        if !matches!(order, Order::WalkStraight(_)) || !walking {
            self.held_heading = None;
        }
        let request = match order {
            Order::Walk(c) if walking => WalkRequest::Walk(c),
            Order::WalkStraight(c) if walking => WalkRequest::Walk(self.hold_heading(c)),
            Order::WalkTo { target, avoid_ball } if walking => match own_pose(&self.world) {
                Some(me) => {
                    let p = *self.walk_to.params();
                    let mut obstacles: smallvec::SmallVec<[Obstacle; 24]> = self
                        .world
                        .players
                        .list
                        .iter()
                        .map(|o| nalgebra::Point2::new(o.pos.x, o.pos.y))
                        .filter(|o| (o - me.position()).norm() < OBSTACLE_RANGE)
                        .map(|pos| Obstacle {
                            pos,
                            clearance: p.player_clearance,
                            ignore_within: p.ignore_near_target,
                        })
                        .collect();
                    if let Some(ball) = avoid_ball {
                        obstacles.push(Obstacle {
                            pos: ball,
                            clearance: p.ball_clearance,
                            ignore_within: 0.0,
                        });
                    }
                    let c = self.walk_to.command(me, target, &obstacles);
                    if c.is_zero() {
                        WalkRequest::Stand
                    } else {
                        WalkRequest::Walk(c)
                    }
                }
                None => WalkRequest::Stand,
            },
            _ => WalkRequest::Stand,
        };
        let crouch = match (order, &self.crouch_motion) {
            (Order::Crouch, Some(motion)) => {
                let robot_type = self.robot_type;
                let player = self
                    .crouch
                    .get_or_insert_with(|| KeyframePlayer::start(motion, robot_type, false));
                let up = self.world.body.orientation.rotation().column(2).z;
                let body = BodyState {
                    angles: self.joint_angles,
                    torso_tilt: up.clamp(-1.0, 1.0).acos(),
                    angular_speed: self.gyro.map_or(0.0, |g| g.norm()),
                };
                Some(player.step(CYCLE, &body))
            }
            _ => None,
        };
        (request, crouch)
    }

    /// The stand's targets, or while rising from the crouch a smooth blend
    /// from the crouch's angles to them (the walk stands meanwhile).
    fn rising(&mut self, stand: &Joints<Option<f64>>) -> Joints<Option<f64>> {
        let Some((from, t)) = self.rise.as_mut() else {
            return *stand;
        };
        *t += CYCLE;
        let u = (*t / self.rise_time).clamp(0.0, 1.0);
        let s = 0.5 - 0.5 * (std::f64::consts::PI * u).cos();
        let out = Joints::from_fn(|j| match (from[j], stand[j]) {
            (Some(a), Some(b)) => Some(a + (b - a) * s),
            (_, b) => b,
        });
        if u >= 1.0 {
            self.rise = None;
        }
        out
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

/// The stand pose with the ankles and hips driven so that the robot tips
/// over forward (`forward`) or backward: the get-up bench's deliberate
/// fall (the same push examples/motion_live used live).
fn fall_pose(stand: &StandPose, direction: FallDirection) -> Joints<Option<f64>> {
    use crate::protocol::JointId;
    let mut t = stand.targets();
    let mut set = |j: JointId, deg: f64| t[j] = Some(deg.to_radians());
    match direction {
        // ankles and hips pitch the body over the toes or the heels
        FallDirection::Forward | FallDirection::Backward => {
            let (ankle, hip) = if direction == FallDirection::Forward {
                (60.0, 60.0)
            } else {
                (-45.0, -20.0)
            };
            for j in [JointId::LeftAnklePitch, JointId::LeftHipPitch] {
                let deg = if j == JointId::LeftAnklePitch {
                    ankle
                } else {
                    hip
                };
                set(j, deg);
                set(j.mirrored(), deg);
            }
        }
        // hips and ankles roll the body over one foot's outer edge (the
        // values examples/motion_live used live, in degrees)
        FallDirection::Left | FallDirection::Right => {
            let (near, far) = if direction == FallDirection::Left {
                (JointId::LeftHipRoll, JointId::RightHipRoll)
            } else {
                (JointId::RightHipRoll, JointId::LeftHipRoll)
            };
            let s = if direction == FallDirection::Left {
                1.0
            } else {
                -1.0
            };
            set(near, s * 34.4);
            set(far, s * 22.9);
            let (near_a, far_a) = if direction == FallDirection::Left {
                (JointId::LeftAnkleRoll, JointId::RightAnkleRoll)
            } else {
                (JointId::RightAnkleRoll, JointId::LeftAnkleRoll)
            };
            set(near_a, -s * 34.4);
            set(far_a, -s * 22.9);
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kick_under_way_outlasts_a_changed_order() {
        let k = KickOrder::parse("long@10").unwrap();
        let other = KickOrder::parse("pass:3").unwrap();
        // under way: the old kick goes on, whatever the new order
        assert_eq!(finishing_kick(Order::Stand, true, Some(k)), Order::Kick(k));
        assert_eq!(finishing_kick(Order::Crouch, true, Some(k)), Order::Kick(k));
        // a new kick order is taken as it is
        assert_eq!(
            finishing_kick(Order::Kick(other), true, Some(k)),
            Order::Kick(other)
        );
        // not kicking: the order as given
        assert_eq!(finishing_kick(Order::Stand, false, Some(k)), Order::Stand);
        assert_eq!(finishing_kick(Order::Stand, true, None), Order::Stand);
    }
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

    /// A fall and a rise with the torso turning at `rate` (deg/s, the
    /// scene's gyro axes) while fall handling has the joints; the left hip
    /// roll command (rad/s) just after it hands them back.
    fn commands_after_a_rise(rate: &str) -> f64 {
        let mut b = brain();
        let mut out = String::new();
        let play_on = "(GS (unum 3) (team left) (t 1.00) (pm PlayOn))";
        b.perceive(&parse(play_on.as_bytes()).unwrap());
        let perceive = |b: &mut Brain, acc: &str, out: &mut String| {
            // the torso turns only while fall handling has the joints
            let gyro = if b.is_handling_a_fall() {
                rate
            } else {
                "0.00 0.00 0.00"
            };
            let m = format!(
                "(GYR (n torso) (rt {gyro}))(ACC (n torso) (a {acc}))(HJ (n llj2) (ax 0.00))"
            );
            b.perceive(&parse(m.as_bytes()).unwrap());
            out.clear();
            b.act(out);
        };
        for _ in 0..40 {
            perceive(&mut b, "0.00 -9.81 0.30", &mut out);
        }
        assert!(b.is_handling_a_fall());
        for _ in 0..500 {
            perceive(&mut b, "0.00 0.00 9.81", &mut out);
            if !b.is_handling_a_fall() {
                // 0.2 s after the hand-over (whose cycle still feeds the
                // last turning rate to the walk's feedback, as it should)
                for _ in 0..10 {
                    perceive(&mut b, "0.00 0.00 9.81", &mut out);
                }
                let v = out
                    .strip_prefix("(lle2 ")
                    .and_then(|r| r.split(')').next())
                    .and_then(|v| v.parse().ok());
                return v.unwrap_or_else(|| panic!("no hip roll command: {out}"));
            }
        }
        panic!("fall handling never ended");
    }

    #[test]
    fn the_walk_does_not_integrate_the_turns_of_a_get_up() {
        // a rise that rolls the torso at 170 deg/s for its whole length
        // hands over to the same stand as one that does not turn at all
        let still = commands_after_a_rise("0.00 0.00 0.00");
        let turning = commands_after_a_rise("170.00 0.00 0.00");
        assert!((still - turning).abs() < 0.05, "{still} {turning}");
    }

    #[test]
    fn a_fall_order_tips_the_robot_over_once() {
        let mut b = brain();
        b.set_order(Order::Fall {
            direction: FallDirection::Forward,
        });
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
        assert!(b
            .fall_handling(Order::Fall {
                direction: FallDirection::Forward,
            })
            .is_none());
    }

    #[test]
    fn side_falls_roll_the_hips_over_one_foot_mirrored() {
        use crate::protocol::JointId;
        let stand = StandPose::builtin();
        let left = fall_pose(&stand, FallDirection::Left);
        let right = fall_pose(&stand, FallDirection::Right);
        let deg = |t: &Joints<Option<f64>>, j: JointId| t[j].unwrap().to_degrees();
        // the left hip rolls out (positive), the left ankle the other way
        assert!(deg(&left, JointId::LeftHipRoll) > 20.0);
        assert!(deg(&left, JointId::LeftAnkleRoll) < -20.0);
        for j in [JointId::LeftHipRoll, JointId::LeftAnkleRoll] {
            assert!(
                (deg(&left, j) + deg(&right, j.mirrored())).abs() < 1e-9,
                "{j:?}"
            );
        }
        // within the joints' ranges (the controller would clip otherwise)
        for t in [&left, &right] {
            for (j, v) in t.iter() {
                let (lo, hi) = j.range();
                assert!(v.is_none_or(|v| v >= lo && v <= hi), "{j:?}");
            }
        }
        // forward and backward still pitch the ankles opposite ways
        let f = fall_pose(&stand, FallDirection::Forward);
        let b = fall_pose(&stand, FallDirection::Backward);
        assert!(deg(&f, JointId::LeftAnklePitch) > 0.0 && deg(&b, JointId::LeftAnklePitch) < 0.0);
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

    fn all_leg_angles() -> &'static str {
        "(HJ (n llj1) (ax 0.00))(HJ (n llj2) (ax 0.00))(HJ (n llj3) (ax 0.00))(HJ (n llj4) (ax 0.00))(HJ (n llj5) (ax 0.00))(HJ (n llj6) (ax 0.00))(HJ (n rlj1) (ax 0.00))(HJ (n rlj2) (ax 0.00))(HJ (n rlj3) (ax 0.00))(HJ (n rlj4) (ax 0.00))(HJ (n rlj5) (ax 0.00))(HJ (n rlj6) (ax 0.00))(HJ (n laj1) (ax 0.00))(HJ (n laj2) (ax 0.00))(HJ (n raj1) (ax 0.00))(HJ (n raj2) (ax 0.00))"
    }

    /// `Order::Crouch` plays the crouch of `params/crouch.toml` for the
    /// type: after its transition the targets are the crouch's, the walk
    /// stands meanwhile, and any other order leaves it.
    #[test]
    fn crouch_order_yields_the_crouch_targets() {
        for t in [0u8, 3, 4] {
            let robot_type = RobotType::new(t).unwrap();
            let mut b = Brain::new(
                robot_type,
                5,
                StandPose::builtin(),
                BeamFormation::builtin(),
            );
            let want = LegPoseParams::builtin_crouch()
                .unwrap()
                .targets(robot_type)
                .unwrap();
            b.perceive(
                &parse(
                    format!(
                        "(GS (unum 5) (team left) (t 0.00) (pm PlayOn)){}",
                        all_leg_angles()
                    )
                    .as_bytes(),
                )
                .unwrap(),
            );
            b.set_order(Order::Crouch);
            let mut out = String::new();
            // the transition is under a second
            let mut last = None;
            for _ in 0..60 {
                out.clear();
                b.act(&mut out);
                let (request, crouch) = b.dispatch(Order::Crouch);
                assert_eq!(request, WalkRequest::Stand);
                last = crouch;
            }
            let step = last.expect("crouch targets");
            for j in [
                crate::protocol::JointId::LeftKneePitch,
                crate::protocol::JointId::RightHipPitch,
                crate::protocol::JointId::LeftShoulderRoll,
            ] {
                let (got, want) = (step.targets[j].unwrap(), want[j].unwrap());
                assert!((got - want).abs() < 1e-9, "type {t} {j:?}: {got} vs {want}");
            }
            assert_eq!(
                b.walk.engine().mode(),
                crate::skills::walk::WalkMode::Standing
            );
            // the knee is driven toward the deep crouch, not the stand
            assert!(out.contains("(lle4 -"), "{out}");
            // leaving it: a rise into the stand first, no walking meanwhile
            b.set_order(Order::Walk(crate::skills::walk::WalkCommand {
                forward: 0.2,
                left: 0.0,
                turn: 0.0,
            }));
            out.clear();
            b.act(&mut out);
            assert!(b.crouch.is_none() && b.rise.is_some());
            let rise_cycles = (b.rise_time / CYCLE).ceil() as usize;
            for _ in 1..rise_cycles {
                out.clear();
                b.act(&mut out);
                assert_eq!(
                    b.walk.engine().mode(),
                    crate::skills::walk::WalkMode::Standing
                );
            }
            out.clear();
            b.act(&mut out);
            assert!(b.rise.is_none(), "type {t}: still rising");
        }
    }

    #[test]
    fn walk_to_stands_until_localized_and_in_beam_modes() {
        let mut b = brain();
        let order = Order::WalkTo {
            target: crate::skills::walk::Pose2::new(-1.0, 0.0, 0.0),
            avoid_ball: None,
        };
        b.perceive(&parse(b"(GS (unum 3) (team left) (t 0.00) (pm PlayOn))").unwrap());
        // not localized yet
        assert_eq!(b.dispatch(order).0, WalkRequest::Stand);
        b.world.beamed(-3.0, 0.0, 0.0);
        b.perceive(&parse(b"(GS (unum 3) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        b.world.beamed(-3.0, 0.0, 0.0);
        for _ in 0..3 {
            b.perceive(&parse(b"(GS (t 0.00) (pm BeforeKickOff))").unwrap());
        }
        // beam mode: no walking
        assert_eq!(b.dispatch(order).0, WalkRequest::Stand);
        b.perceive(&parse(b"(GS (t 0.00) (pm PlayOn))").unwrap());
        // localized from the beam: 2 m ahead, walks forward
        assert!(own_pose(&b.world).is_some());
        match b.dispatch(order).0 {
            WalkRequest::Walk(c) => assert!(c.forward > 0.0, "{c:?}"),
            r => panic!("{r:?}"),
        }
    }

    #[test]
    fn a_kick_order_without_a_seen_ball_stands_and_does_not_kick() {
        use crate::skills::kick::{KickKind, KickOrder};
        let mut b = brain();
        b.set_order(Order::Kick(KickOrder {
            kind: KickKind::Long,
            direction: 0.0,
            approach: [0.0; 8],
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
