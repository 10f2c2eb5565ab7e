//! A kick order carried out: approach with the walk until the ball is in
//! the kick pose's tolerances, stop, kick once, stand. What the Brain runs
//! for `Order::Kick`; it owns the kick skill and drives the walk skill it
//! is given, so the Brain needs one call. The kick is the IK kick
//! ([`KickSkill`]) or, for the long kick and passes beyond the IK kick's
//! reach, the keyframe motion ([`LongKickMotion`]), each approached with
//! its own wanted ball place.

use nalgebra::{Vector2, Vector3};

use super::approach::{approach_side, approach_with_side, place_offsets, ApproachStep, Tolerances};
use super::contact_speed;
use super::long_kick::LongKickMotion;
use super::parameters::{KickParameters, PlaceWindow};
use super::run_up::{RunUp, RunUpStep};
use super::skill::{KickKind, KickSkill};
use crate::protocol::{Joints, RobotType};
use crate::skills::joint_control::CYCLE;
use crate::skills::keyframe::{BodyState, KeyframePlayer, Progress};
use crate::skills::leg_geometry::Side;
use crate::skills::walk::{WalkMode, WalkRequest, WalkSkill};
use crate::world::angle::wrap_angle as wrap;
use crate::world::World;

/// What to kick, where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickOrder {
    pub kind: KickKind,
    /// Kick direction in the team frame, rad (0 = toward the opponent
    /// goal); relative to the robot's heading while it is unknown.
    pub direction: f64,
    /// Deltas on the approach tolerances, thesis §4.4 order (distance to
    /// the ball, min/max x, min/max y, wanted y, kick angle error, angle
    /// region error; m and deg): a setplay definition's optimized values.
    /// Zeros keep the kick's own (`params/kick.toml`).
    pub approach: [f64; 8],
}

impl KickOrder {
    /// Parses `long` or `pass:DIST`, then optionally `@DEG` (the kick
    /// direction, team frame): the command line's kick orders.
    pub fn parse(text: &str) -> Result<KickOrder, String> {
        let (kind, deg) = match text.split_once('@') {
            Some((k, d)) => (
                k,
                d.trim().parse::<f64>().map_err(|e| format!("{d:?}: {e}"))?,
            ),
            None => (text, 0.0),
        };
        let kind = match kind.trim().split_once(':') {
            None if kind.trim() == "long" => KickKind::Long,
            Some(("pass", d)) => {
                let distance = d.trim().parse::<f64>().map_err(|e| format!("{d:?}: {e}"))?;
                if !(distance.is_finite() && distance > 0.0) {
                    return Err("pass distance: a positive number of metres".to_owned());
                }
                KickKind::Pass { distance }
            }
            _ => return Err("expected long or pass:DIST, then optionally @DEG".to_owned()),
        };
        if !deg.is_finite() {
            return Err("direction: a finite number of degrees".to_owned());
        }
        Ok(KickOrder {
            kind,
            direction: deg.to_radians(),
            approach: [0.0; 8],
        })
    }
}

/// One cycle of a keyframe kick ([`KeyframePlayer`]). Returned once a
/// cycle and matched at once, so its size does not matter; boxing the
/// targets would allocate every cycle.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum KeyframeCycle {
    /// Under way: its joint targets and feed-forward speeds.
    Run(Joints<Option<f64>>, Joints<f64>),
    /// It started late ([`late_start`]) and stopped in the stand.
    Late,
    /// Finished, aborted, or the robot fell.
    Over,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Approach,
    /// The long kick's run-up ([`super::run_up`]), from the settled pose.
    RunUp(RunUp),
    Kicking,
    Done {
        since: f64,
    },
}

/// Approach + kick state machine.
#[derive(Debug, Clone)]
pub struct KickBehaviour {
    skill: KickSkill,
    tolerances: Tolerances,
    /// The keyframe kick's motion and the type it plays for, and its
    /// approach tolerances (the IK kick's with its own wanted ball place).
    long: Option<(LongKickMotion, RobotType)>,
    long_tolerances: Tolerances,
    /// The keyframe passes' tolerances: the long kick's, from
    /// `keyframe_pass_place` when a type's long kick has its own place.
    pass_tolerances: Tolerances,
    /// The approach deltas both tolerances were made with.
    deltas: [f64; 8],
    /// The keyframe kick under way.
    keyframe: Option<KeyframePlayer>,
    /// The joint angles when the keyframe kick under way began, and its
    /// cycles since ([`late_start`]).
    keyframe_start: Option<(Joints<f64>, u32)>,
    state: State,
    /// Since when the walk has been standing (the body settles before a
    /// kick starts).
    standing_since: Option<f64>,
    /// The foot the approach is working for (kept near the centre line,
    /// [`approach_side`]); cleared after each kick.
    side: Option<Side>,
    /// The last approach step was the kick pose: the hold box applies.
    in_pose: bool,
    /// Settled kick poses whose ball lay outside the precise place
    /// (`place_x_error`) since the last kick: from the first, entering the
    /// pose wants the precise place too; from `place_retries` on, the hold
    /// box suffices again (no endless re-placing).
    misplaced: u32,
    /// The keyframe kick under way started late and stood again
    /// ([`late_start`]): the next start waits `restart_settle_time` more and
    /// plays the motion as written, without the step fit (live, type 1: 2 of
    /// 5 fitted kicks after a late start fell, none of 4 unfitted ones;
    /// docs/BENCHMARKS.md, issue 7, sessions 21 and 22).
    restarted: bool,
    /// The step fit of the last long kick started, m ([`super::step_fit`]).
    last_step_fit: f64,
}

impl KickBehaviour {
    pub fn new(skill: KickSkill) -> KickBehaviour {
        KickBehaviour {
            tolerances: Tolerances::from_parameters(skill.parameters()),
            long_tolerances: long_tolerances(skill.parameters(), [0.0; 8]),
            pass_tolerances: pass_tolerances(skill.parameters(), [0.0; 8]),
            deltas: [0.0; 8],
            long: None,
            keyframe: None,
            keyframe_start: None,
            skill,
            state: State::Approach,
            standing_since: None,
            side: None,
            in_pose: false,
            misplaced: 0,
            restarted: false,
            last_step_fit: 0.0,
        }
    }

    /// Plays `motion` for `robot_type` as the long kick (when
    /// `long_keyframe`) and for passes beyond the IK kick's reach.
    pub fn with_long_motion(mut self, motion: LongKickMotion, robot_type: RobotType) -> Self {
        self.long = Some((motion, robot_type));
        self
    }

    /// The keyframe kick's motion, if any.
    pub fn long_motion(&self) -> Option<&LongKickMotion> {
        self.long.as_ref().map(|(m, _)| m)
    }

    /// Uses a setplay's approach deltas (thesis §4.4 order).
    pub fn set_deltas(&mut self, deltas: [f64; 8]) {
        self.tolerances = Tolerances::from_parameters(self.skill.parameters()).with_deltas(deltas);
        self.long_tolerances = long_tolerances(self.skill.parameters(), deltas);
        self.pass_tolerances = pass_tolerances(self.skill.parameters(), deltas);
        self.deltas = deltas;
    }

    pub fn kicking(&self) -> bool {
        self.state == State::Kicking
    }

    /// The keyframe kick's strike stretch for `kind`, or `None` when the
    /// IK kick serves it.
    pub fn keyframe_stretch(&self, kind: KickKind) -> Option<f64> {
        self.long.as_ref()?;
        let p = self.skill.parameters();
        match kind {
            KickKind::Long => p.long_keyframe.then_some(1.0),
            KickKind::Pass { distance } => p.keyframe_pass_stretch(distance),
        }
    }

    /// One cycle of the keyframe kick under way.
    fn keyframe_step(&mut self, world: &World) -> KeyframeCycle {
        let Some(player) = self.keyframe.as_mut() else {
            return KeyframeCycle::Over;
        };
        if world.fallen {
            self.keyframe = None;
            self.keyframe_start = None;
            return KeyframeCycle::Over;
        }
        let (start, cycles) = self.keyframe_start.get_or_insert((world.body.joints, 0));
        *cycles += 1;
        // the server applied the first commands late: the legs are still
        // in the stand, so the kick stops there and starts over
        if *cycles == LATE_START_CYCLE && late_start(start, &world.body.joints) {
            tracing::info!(
                time = world.time.unwrap_or(0.0),
                "keyframe kick started late: standing and starting over"
            );
            self.keyframe = None;
            self.keyframe_start = None;
            return KeyframeCycle::Late;
        }
        let up = world.body.orientation.rotation().column(2).z;
        let body = BodyState {
            angles: world.body.joints.map(|_, v| Some(*v)),
            torso_tilt: up.clamp(-1.0, 1.0).acos(),
            angular_speed: world.body.gyro.norm(),
        };
        let s = player.step(CYCLE, &body);
        if tracing::enabled!(tracing::Level::DEBUG) {
            log_body(world, Some(&s.targets), self.side, "keyframe kick body");
            // feet and ball in the torso's ground-aligned frame, for tuning
            // the strike's contact (foot height, its place against the ball)
            let r = world.body.orientation.rotation();
            let at = |b| {
                let p = r * world.body.poses.get(b).pos;
                [p.x, p.y, p.z]
            };
            tracing::debug!(
                progress = ?s.progress,
                ball = ?world.ball.relative.map(|b| { let p = r * b; [p.x, p.y, p.z] }),
                left_foot = ?at(crate::world::robot_model::Body::LeftFoot),
                right_foot = ?at(crate::world::robot_model::Body::RightFoot),
                "keyframe kick"
            );
        }
        match s.progress {
            Progress::Running { .. } => KeyframeCycle::Run(s.targets, s.speeds),
            Progress::Finished | Progress::Aborted { .. } => {
                tracing::info!(progress = ?s.progress, tilt_deg = body.torso_tilt.to_degrees(), "keyframe kick over");
                self.keyframe = None;
                self.keyframe_start = None;
                KeyframeCycle::Over
            }
        }
    }

    fn track_standing(&mut self, now: f64, walk: &WalkSkill) {
        if walk.engine().mode() == WalkMode::Standing {
            self.standing_since.get_or_insert(now);
        } else {
            self.standing_since = None;
        }
    }

    /// One cycle of the order: joint targets and, while kicking, their
    /// feed-forward speeds for the joint controller.
    pub fn step(
        &mut self,
        order: &KickOrder,
        world: &World,
        walk: &mut WalkSkill,
        gyro: Option<Vector3<f64>>,
    ) -> (Joints<Option<f64>>, Option<Joints<f64>>) {
        let now = world.time.unwrap_or(0.0);
        if order.approach != self.deltas {
            self.set_deltas(order.approach);
        }
        self.track_standing(now, walk);
        let head = self.skill.parameters().head_pitch_deg.to_radians();
        let stand = |walk: &mut WalkSkill| {
            let mut t = walk.step(WalkRequest::Stand, gyro).targets;
            t[crate::protocol::JointId::HeadPitch] = Some(head);
            t
        };
        match self.state {
            State::Kicking => {
                if world.fallen {
                    self.skill.abort();
                }
                if self.keyframe.is_some() {
                    match self.keyframe_step(world) {
                        KeyframeCycle::Run(targets, speeds) => return (targets, Some(speeds)),
                        KeyframeCycle::Late => {
                            // back in the kick pose: it settles anew first
                            self.restarted = true;
                            self.state = State::Approach;
                            self.standing_since = Some(now);
                        }
                        KeyframeCycle::Over => {
                            tracing::info!(time = now, "keyframe kick done");
                            self.state = State::Done { since: now };
                        }
                    }
                    return (stand(walk), None);
                }
                match self.skill.step(gyro) {
                    Some(out) => return (out.targets, Some(out.speeds)),
                    None => {
                        tracing::info!(time = now, "kick done");
                        self.state = State::Done { since: now };
                    }
                }
                (stand(walk), None)
            }
            State::RunUp(mut run) => {
                if world.fallen {
                    self.state = State::Done { since: now };
                    return (stand(walk), None);
                }
                let swing = walk.engine().swing_pose().map(|(foot, _)| foot);
                match run.step(self.skill.parameters(), now, swing) {
                    RunUpStep::Walk(c) => {
                        self.state = State::RunUp(run);
                        let mut t = walk.step(WalkRequest::Walk(c), gyro).targets;
                        t[crate::protocol::JointId::HeadPitch] = Some(head);
                        (t, None)
                    }
                    RunUpStep::Kick => {
                        tracing::info!(time = now, side = ?run.side(), "kick start after the run-up");
                        let Some((motion, robot_type)) = self.long.as_ref() else {
                            self.state = State::Done { since: now };
                            return (stand(walk), None);
                        };
                        self.keyframe = Some(motion.long_player(*robot_type, run.side()));
                        self.state = State::Kicking;
                        // its first cycle: it cannot have started late yet
                        match self.keyframe_step(world) {
                            KeyframeCycle::Run(targets, speeds) => (targets, Some(speeds)),
                            KeyframeCycle::Late | KeyframeCycle::Over => (stand(walk), None),
                        }
                    }
                }
            }
            State::Done { since } => {
                if now - since > self.skill.parameters().rearm_after && !world.fallen {
                    self.state = State::Approach;
                    self.side = None;
                    self.in_pose = false;
                    self.misplaced = 0;
                    self.restarted = false;
                }
                (stand(walk), None)
            }
            State::Approach => {
                let ball = world
                    .ball
                    .relative
                    .filter(|_| {
                        world
                            .ball
                            .time_since_seen(now)
                            .is_some_and(|a| a <= self.skill.parameters().ball_max_age)
                    })
                    .map(|b| Vector2::new(b.x, b.y));
                let (Some(ball), false) = (ball, world.fallen) else {
                    tracing::debug!(
                        seen = ?world.ball.time_since_seen(now),
                        fallen = world.fallen,
                        "kick approach: no recent ball"
                    );
                    return (stand(walk), None);
                };
                let heading = world.torso_heading().unwrap_or(0.0);
                let relative = wrap(order.direction - heading);
                let stretch = self.keyframe_stretch(order.kind);
                let p = self.skill.parameters();
                let (mut tolerances, retries) = match (stretch, order.kind) {
                    (Some(_), KickKind::Long) => (self.long_tolerances, p.place_retries),
                    (Some(_), KickKind::Pass { .. }) => {
                        (self.pass_tolerances, p.pass_place().retries)
                    }
                    (None, _) => (self.tolerances, p.place_retries),
                };
                // the precise place, checked once settled
                let precise = tolerances;
                if self.misplaced == 0 {
                    // the first approach aims at the wanted place and
                    // enters at the box: coming in from behind, the walk
                    // coasts about 4 cm on into the precise place (live,
                    // straight kicks of types 0-4)
                    tolerances.place_x = f64::INFINITY;
                    tolerances.place_dx = 0.0;
                }
                if self.in_pose {
                    // the hold box (Tolerances::widened)
                    tolerances = tolerances.widened(p.hold_margin, p.hold_angle_deg.to_radians());
                }
                let hint = self.side;
                self.side = Some(approach_side(p, ball, relative, hint));
                let step =
                    approach_with_side(p, &tolerances, self.skill.stance(), ball, relative, hint);
                self.in_pose = matches!(step, ApproachStep::Kick { .. });
                if tracing::enabled!(tracing::Level::DEBUG) {
                    log_body(world, None, None, "kick approach body");
                }
                tracing::debug!(
                    time = now,
                    ball_x = ball.x,
                    ball_y = ball.y,
                    relative,
                    ?step,
                    standing = ?self.standing_since,
                    "kick approach"
                );
                match step {
                    ApproachStep::Walk(c) => {
                        let mut t = walk.step(WalkRequest::Walk(c), gyro).targets;
                        t[crate::protocol::JointId::HeadPitch] = Some(head);
                        (t, None)
                    }
                    ApproachStep::Kick { side, direction } => {
                        let fresh = world.ball.time_since_seen(now).is_some_and(|a| a <= 0.1);
                        let settle = match order.kind {
                            KickKind::Long => p.settle_time,
                            KickKind::Pass { .. } => p.pass_settle(),
                        } + if self.restarted {
                            p.restart_settle_time
                        } else {
                            0.0
                        };
                        let settled = self.standing_since.is_some_and(|s| now - s >= settle);
                        let placed = self.misplaced >= retries
                            || matches!(
                                approach_with_side(
                                    p,
                                    &precise,
                                    self.skill.stance(),
                                    ball,
                                    relative,
                                    Some(side)
                                ),
                                ApproachStep::Kick { .. }
                            );
                        // for the two log lines below only
                        let offsets = || {
                            place_offsets(
                                p,
                                &precise,
                                self.skill.stance(),
                                ball,
                                relative,
                                Some(side),
                            )
                        };
                        if settled && fresh && !placed {
                            let off = offsets();
                            tracing::info!(
                                time = now,
                                ball_x = ball.x,
                                ball_y = ball.y,
                                along_m = off.along,
                                outward_m = off.outward,
                                turn_deg = off.turn.to_degrees(),
                                "kick pose settled off the precise place: placing again"
                            );
                            self.misplaced += 1;
                            self.in_pose = false;
                        } else if settled && fresh {
                            let off = offsets();
                            tracing::info!(
                                time = now,
                                ?side,
                                direction_deg = direction.to_degrees(),
                                ball_x = ball.x,
                                ball_y = ball.y,
                                along_m = off.along,
                                outward_m = off.outward,
                                turn_deg = off.turn.to_degrees(),
                                "kick start"
                            );
                            if let (Some(stretch), Some((motion, robot_type))) =
                                (stretch, self.long.as_ref())
                            {
                                if order.kind == KickKind::Long && p.run_up_time > 0.0 {
                                    tracing::info!(time = now, "kick run-up");
                                    self.state = State::RunUp(RunUp::new(now, side));
                                    return self.step(order, world, walk, gyro);
                                }
                                self.keyframe = Some(match order.kind {
                                    KickKind::Long => {
                                        let lengthening = p
                                            .step_fit()
                                            .filter(|_| !self.restarted)
                                            .map_or(0.0, |f| f.lengthening(off.along));
                                        self.last_step_fit = lengthening;
                                        if lengthening != 0.0 {
                                            tracing::info!(
                                                time = now,
                                                lengthening_m = lengthening,
                                                "long kick step fitted"
                                            );
                                        }
                                        motion.long_player_fitted(*robot_type, side, lengthening)
                                    }
                                    KickKind::Pass { .. } => {
                                        motion.player(*robot_type, side, stretch)
                                    }
                                });
                                self.state = State::Kicking;
                                if let KeyframeCycle::Run(targets, speeds) =
                                    self.keyframe_step(world)
                                {
                                    return (targets, Some(speeds));
                                }
                                return (stand(walk), None);
                            }
                            self.skill.start(order.kind, side, direction, ball);
                            self.state = State::Kicking;
                            if let Some(out) = self.skill.step(gyro) {
                                return (out.targets, Some(out.speeds));
                            }
                        }
                        (stand(walk), None)
                    }
                }
            }
        }
    }
}

/// The leg joints in [`log_body`]'s order: left then right, each hip to
/// ankle ([`Side::leg_joints`]).
fn leg_joints() -> impl Iterator<Item = crate::protocol::JointId> {
    [Side::Left, Side::Right]
        .into_iter()
        .flat_map(|s| s.leg_joints())
}

/// A debug line of the body's state for tracing the kick's start and its
/// strike (tilt, gyro, sole forces, each sole's lowest point under the
/// torso, the leg joints measured and, while a keyframe plays, targeted;
/// degrees): what decides whether a kick from the settled pose meets the
/// ball. Session 10 (type 0 at 45 deg, docs/BENCHMARKS.md): the kicks that
/// fell started from the same state as the others and stubbed the kicking
/// toe at the strike's start, the lowest points showed it. With the
/// kicking side, also the kicking toe edge's speed along its heading with
/// the support sole held ([`contact_speed`]): in all, by the kicking leg,
/// by the support leg, and the pose's ceiling (m/s); session 11 read the
/// strike's joints at the contact off it.
fn log_body(
    world: &World,
    targets: Option<&Joints<Option<f64>>>,
    kicking: Option<Side>,
    what: &'static str,
) {
    let r = world.body.orientation.rotation();
    let deg = |v: f64| (v.to_degrees() * 10.0).round() / 10.0;
    let measured: Vec<f64> = leg_joints().map(|j| deg(world.body.joints[j])).collect();
    let wanted: Option<Vec<f64>> =
        targets.map(|t| leg_joints().map(|j| t[j].map_or(f64::NAN, deg)).collect());
    let g = world.body.gyro;
    let forces: Vec<f64> = world
        .body
        .feet
        .iter()
        .map(|f| (f.force.z * 10.0).round() / 10.0)
        .collect();
    // each sole's lowest hull point under the torso, m (the kicking toe's
    // clearance over the support sole)
    let up_torso = r.transpose() * Vector3::z();
    let mut low = [f64::NEG_INFINITY; 2];
    crate::world::kinematics::for_each_hull_point(&world.body.model, &world.body.poses, |b, p| {
        let i = match b {
            crate::world::robot_model::Body::LeftFoot => 0,
            crate::world::robot_model::Body::RightFoot => 1,
            _ => return,
        };
        low[i] = low[i].max(-p.dot(&up_torso));
    });
    tracing::debug!(
        time = world.time.unwrap_or(0.0),
        low = ?[(low[0] * 1e4).round() / 1e4, (low[1] * 1e4).round() / 1e4],
        tilt_deg = deg(up_torso.z.clamp(-1.0, 1.0).acos()),
        gyro = ?[deg(g.x), deg(g.y), deg(g.z)],
        forces = ?forces,
        legs = ?measured,
        targets = ?wanted,
        "{what}"
    );
    if let Some(k) = kicking {
        let model = &world.body.model;
        let q = &world.body.joints;
        let support = k.other();
        let point = contact_speed::toe_edge(model, k);
        let body = contact_speed::OnSupport::new(model, q, support);
        let heading = body.toe_heading();
        let jacobian = contact_speed::point_jacobian(model, q, support, &point);
        let l = jacobian.along(&contact_speed::ground_direction(heading));
        let parts = l.contributions(&world.body.joint_speeds);
        // the toe edge's vertical speed (support sole frame): a rising toe
        // lofts the ball without the glancing contact's loss
        let rise = jacobian
            .along(&Vector3::z())
            .contributions(&world.body.joint_speeds);
        let round = |v: f64| (v * 100.0).round() / 100.0;
        let toe = body.kicking_point(&point);
        tracing::debug!(
            time = world.time.unwrap_or(0.0),
            toe_m = ?[round(toe.x), round(toe.y), (toe.z * 1000.0).round() / 1000.0],
            heading_deg = deg(heading),
            speed = round(parts.iter().sum()),
            support_leg = round(parts[..6].iter().sum()),
            kicking_leg = round(parts[6..].iter().sum()),
            rise = round(rise.iter().sum()),
            rise_support_leg = round(rise[..6].iter().sum()),
            ceiling = round(l.ceiling(model)),
            by_joint = ?parts.map(round),
            "kicking toe"
        );
    }
}

/// The keyframe kick's approach tolerances: the IK kick's box depth and
/// angles around the keyframe kick's own wanted ball place, its own
/// lateral tolerance (`long_max_y_error`), with a setplay's deltas.
/// Live, the IK kick's +-3.5 cm let the orbit of a 45 deg kick end with the
/// ball 1.7-3 cm inward of its place, and type 4's ball went 3-29 deg off;
/// tighter, the last corrections pushed the ball (docs/BENCHMARKS.md,
/// issue 7).
fn long_tolerances(p: &KickParameters, deltas: [f64; 8]) -> Tolerances {
    keyframe_tolerances(p, long_place(p), p.place_window(), deltas)
}

/// The long kick's ball place `[distance to ball m, lateral place m, kick
/// angle deg]`.
fn long_place(p: &KickParameters) -> [f64; 3] {
    [
        p.long_dist_to_ball,
        p.long_rel_desired_pos_y,
        p.long_kick_angle_deg,
    ]
}

/// The keyframe passes' box: at the long kick's place or at
/// `keyframe_pass_place`, within the passes' own place window
/// (`pass_place_window`).
fn pass_tolerances(p: &KickParameters, deltas: [f64; 8]) -> Tolerances {
    let place = match p.keyframe_pass_place[..] {
        [d, y, a] => [d, y, a],
        _ => long_place(p),
    };
    keyframe_tolerances(p, place, p.pass_place(), deltas)
}

/// The keyframe kick's cycle (counting its first as 1) by which the legs
/// have moved when the server applies commands on time: live (2026-12-14,
/// type 1's long kick, debug log of targets and measured angles) the
/// measured angles follow the targets one cycle behind, so the third
/// cycle's differ from the start's; in 5 of 140 kicks they had not
/// (the first command applied a cycle late) and 4 of those 5 fell.
/// Holding the motion's clock a cycle then (session 15) kept them up, but
/// live (session 16, type 1, the bench's trace) 2 of 3 such kicks met the
/// ball with the support foot rolled back onto its heel, 7.4 m: so such a
/// kick stops in the stand, settles anew and starts over.
const LATE_START_CYCLE: u32 = 3;

/// Whether no leg joint has moved from `start` (more than 0.05 deg): the
/// kick's first commands are not applied yet.
fn late_start(start: &Joints<f64>, now: &Joints<f64>) -> bool {
    leg_joints().all(|j| (now[j] - start[j]).abs() < 0.05f64.to_radians())
}

/// A keyframe kick's box with its ball place `[distance to ball m, lateral
/// place m, kick angle deg]` and its place window.
fn keyframe_tolerances(
    p: &KickParameters,
    place: [f64; 3],
    window: PlaceWindow,
    deltas: [f64; 8],
) -> Tolerances {
    let [dist, y, angle_deg] = place;
    let base = Tolerances::from_parameters(p);
    Tolerances {
        dist_to_ball: dist,
        rel_desired_pos_y: y,
        min_x: base.min_x - p.dist_to_ball + dist,
        max_x: base.max_x - p.dist_to_ball + dist,
        min_y: -p.long_max_y_error,
        max_y: p.long_max_y_error,
        kick_ang_error: p.long_kick_ang_error_deg.to_radians(),
        kick_angle: angle_deg.to_radians(),
        place_x: window.x_error,
        place_y: window.y_error,
        place_dx: window.dx,
        place_dy: p.place_dy,
        ..base
    }
    .with_deltas(deltas)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Vector2, Vector3};

    use super::{long_tolerances, pass_tolerances, KickBehaviour, KickKind, KickOrder};
    use crate::protocol::RobotType;
    use crate::skills::kick::approach::{approach, precise_ball, ApproachStep};
    use crate::skills::kick::long_kick::LongKickMotion;
    use crate::skills::kick::parameters::{KickParameterSet, KickParameters};
    use crate::skills::kick::run_up::MAX_WAIT;
    use crate::skills::kick::skill::KickSkill;
    use crate::skills::stand::StandPose;
    use crate::skills::walk::{WalkMode, WalkParameterSet, WalkSkill};
    use crate::world::{World, WorldConfig};

    /// A kick whose legs have not moved by its third cycle started late;
    /// one whose legs moved, or whose arms alone moved, did not.
    #[test]
    fn a_kick_whose_legs_have_not_moved_started_late() {
        use crate::protocol::JointId;
        let start = crate::protocol::Joints::<f64>::default();
        assert!(super::late_start(&start, &start));
        let mut arms = start;
        arms[JointId::LeftShoulderPitch] = 0.3;
        assert!(super::late_start(&start, &arms));
        let mut moved = start;
        moved[JointId::RightHipPitch] = 0.7f64.to_radians();
        assert!(!super::late_start(&start, &moved));
    }

    /// The keyframe kicks take their own heading tolerance, the IK kick
    /// keeps `kick_ang_error_deg`.
    #[test]
    fn keyframe_kicks_take_their_own_heading_tolerance() {
        let mut p = type0_parameters();
        p.kick_ang_error_deg = 6.0;
        p.long_kick_ang_error_deg = 1.5;
        let long = long_tolerances(&p, [0.0; 8]);
        let pass = pass_tolerances(&p, [0.0; 8]);
        let ik = crate::skills::kick::approach::Tolerances::from_parameters(&p);
        assert!((long.kick_ang_error - 1.5f64.to_radians()).abs() < 1e-12);
        assert!((pass.kick_ang_error - 1.5f64.to_radians()).abs() < 1e-12);
        assert!((ik.kick_ang_error - 6.0f64.to_radians()).abs() < 1e-12);
        // a setplay's delta still widens it
        let mut d = [0.0; 8];
        d[6] = 1.0;
        let wider = long_tolerances(&p, d);
        assert!((wider.kick_ang_error - 2.5f64.to_radians()).abs() < 1e-12);
    }

    /// Type 0's built-in kick parameters.
    fn type0_parameters() -> KickParameters {
        KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone()
    }

    /// Type 0's parameters for a straight keyframe long kick from the
    /// stand (no run-up).
    fn straight_keyframe_parameters() -> KickParameters {
        let mut p = type0_parameters();
        p.long_kick_angle_deg = 0.0;
        p.long_keyframe = true;
        p.run_up_time = 0.0;
        p
    }

    /// When, from the first cycle with the ball lying still at the long
    /// kick's place (t = 10 s), the walk first left its stand and the
    /// keyframe kick began: type 0, the built-in data, `p` (straight kick).
    fn first_walk_and_kick(p: &KickParameters) -> (Option<f64>, Option<f64>) {
        let (mut behaviour, mut walk, mut world, ball) = in_the_long_kick_pose(p);
        let order = KickOrder::parse("long").expect("a valid order");
        let (mut walked, mut kicked) = (None, None);
        for i in 0..400 {
            let now = see_the_still_ball(&mut world, ball, i);
            behaviour.step(&order, &world, &mut walk, None);
            if walked.is_none() && walk.engine().mode() != WalkMode::Standing {
                walked = Some(now - 10.0);
            }
            if behaviour.kicking() {
                kicked = Some(now - 10.0);
                break;
            }
        }
        (walked, kicked)
    }

    /// Cycle `i` from t = 10 s (0.02 s a cycle): the world's time, and the
    /// ball seen at `ball` (torso frame) just now; returns the time.
    fn see_the_still_ball(world: &mut World, ball: Vector2<f64>, i: u32) -> f64 {
        let now = 10.0 + f64::from(i) * 0.02;
        world.time = Some(now);
        world.ball.relative = Some(Vector3::new(ball.x, ball.y, 0.0));
        world.ball.last_seen = Some(now);
        now
    }

    /// Type 0's behaviour with the built-in data and `p`, its walk, a world
    /// and the ball (torso frame) at the long kick's place (straight, right
    /// foot).
    fn in_the_long_kick_pose(
        p: &KickParameters,
    ) -> (KickBehaviour, WalkSkill, World, Vector2<f64>) {
        let t0 = RobotType::ALL[0];
        let walk_set = WalkParameterSet::builtin();
        let stand = StandPose::builtin();
        let walk = WalkSkill::new(walk_set.for_type(t0).clone(), t0, &stand);
        let skill = KickSkill::new(p.clone(), walk_set.for_type(t0), t0, &stand);
        let tolerances = long_tolerances(p, [0.0; 8]);
        // the ball where the long kick's pose wants it, right foot
        let stance = *skill.stance();
        let ball = precise_ball(p, &tolerances, &stance, -1.0, Vector2::new(1.0, 0.0));
        assert!(
            matches!(
                approach(p, &tolerances, &stance, ball, 0.0),
                ApproachStep::Kick { .. }
            ),
            "the test's ball {ball:?} is not in the kick pose"
        );
        let behaviour = KickBehaviour::new(skill).with_long_motion(LongKickMotion::builtin(), t0);
        let world = World::new(WorldConfig::default());
        (behaviour, walk, world, ball)
    }

    /// The cycles (from t = 10 s, 0.02 s each, 300 in all) at which a
    /// keyframe long kick began, in the long kick's pose, when the server
    /// applies the kick's commands (the legs move from the kick's second
    /// cycle on) or never does (the legs stay in the stand); and the
    /// longest a kick was under way, cycles; and the settle time, s; with
    /// `restart_settle_time` = `restart_settle`.
    fn keyframe_kick_starts(applied: bool, restart_settle: f64) -> (Vec<u32>, u32, f64) {
        let (starts, longest, settle, _) =
            keyframe_kick_starts_fitted(applied, vec![], restart_settle);
        (starts, longest, settle)
    }

    /// [`keyframe_kick_starts`] with `long_step_fit`, and the step fit of
    /// each start.
    fn keyframe_kick_starts_fitted(
        applied: bool,
        fit: Vec<f64>,
        restart_settle: f64,
    ) -> (Vec<u32>, u32, f64, Vec<f64>) {
        use crate::protocol::JointId;
        let mut p = straight_keyframe_parameters();
        p.long_step_fit = fit;
        p.restart_settle_time = restart_settle;
        let (mut behaviour, mut walk, mut world, ball) = in_the_long_kick_pose(&p);
        let order = KickOrder::parse("long").expect("a valid order");
        let (mut starts, mut kicking_for, mut longest) = (Vec::new(), 0, 0);
        let mut fits = Vec::new();
        for i in 0..300 {
            see_the_still_ball(&mut world, ball, i);
            if applied && kicking_for > 0 {
                world.body.joints[JointId::LeftKneePitch] -= 0.01;
            }
            behaviour.step(&order, &world, &mut walk, None);
            if behaviour.kicking() {
                if kicking_for == 0 {
                    starts.push(i);
                    fits.push(behaviour.last_step_fit);
                }
                kicking_for += 1;
                longest = longest.max(kicking_for);
            } else {
                kicking_for = 0;
            }
        }
        (starts, longest, p.settle_time, fits)
    }

    /// The long kick's step fit applies to a kick's first start, not to a
    /// start over after a late start.
    #[test]
    fn a_kick_started_over_plays_without_the_step_fit() {
        // the ball always farther than -0.05 m: the fit at its bound
        let (starts, _, _, fits) = keyframe_kick_starts_fitted(false, vec![-0.05, 1.0, 0.004], 0.0);
        assert!(starts.len() >= 2, "started {starts:?}");
        assert!((fits[0] - 0.004).abs() < 1e-12, "{fits:?}");
        assert!(fits[1..].iter().all(|f| *f == 0.0), "{fits:?}");
        let (_, _, _, fits) = keyframe_kick_starts_fitted(true, vec![-0.05, 1.0, 0.004], 0.0);
        assert_eq!(fits.len(), 1);
        assert!((fits[0] - 0.004).abs() < 1e-12, "{fits:?}");
    }

    /// A keyframe kick whose legs have not moved by its third cycle stops
    /// in the stand, settles anew (`restart_settle_time` longer) and starts
    /// over; one whose legs move plays on.
    #[test]
    fn a_keyframe_kick_that_started_late_settles_and_starts_over() {
        for extra in [0.0, 1.0] {
            let (starts, longest, settle) = keyframe_kick_starts(false, extra);
            assert!(starts.len() >= 2, "started {starts:?}");
            assert!(longest < 5, "a late kick played {longest} cycles");
            let gap = f64::from(starts[1] - starts[0]) * 0.02;
            let wait = settle + extra;
            assert!(
                gap >= wait && gap <= wait + 0.2,
                "started again {gap} s later (settle {settle} s, then {extra} s more)"
            );
        }
        let (starts, longest, _) = keyframe_kick_starts(true, 1.0);
        assert_eq!(starts.len(), 1, "a kick under way started over: {starts:?}");
        assert!(longest > 50, "the kick played only {longest} cycles");
    }

    /// The run-up in the behaviour (src/skills/kick/run_up.rs): settled in
    /// the long kick's pose, a positive `run_up_time` walks first and
    /// kicks only after it (at a swing start, at the latest `MAX_WAIT`
    /// later); with 0 the keyframe kick starts from the stand, the walk
    /// never stepping.
    #[test]
    fn a_long_kick_with_a_run_up_walks_first_and_kicks_after_it() {
        let mut p = straight_keyframe_parameters();
        let (walked, kicked) = first_walk_and_kick(&p);
        let standing = kicked.expect("no kick without a run-up");
        assert_eq!(walked, None, "walked before a kick without a run-up");
        assert!(standing >= p.settle_time, "kicked at {standing} s");

        p.run_up_time = 0.8;
        p.run_up_speed = 0.3;
        let (walked, kicked) = first_walk_and_kick(&p);
        let walked = walked.expect("the run-up never walked");
        let kicked = kicked.expect("the run-up never kicked");
        assert!(
            (walked - standing).abs() < 0.1,
            "the run-up began at {walked} s, the standing kick at {standing} s"
        );
        assert!(
            kicked >= walked + p.run_up_time - 0.05
                && kicked <= walked + p.run_up_time + MAX_WAIT + 0.05,
            "walked at {walked} s, kicked at {kicked} s"
        );
    }

    /// The cycle (from t = 10 s, 0.02 s each, 300 in all) at which `order`
    /// began its keyframe kick, with the ball `nearer` m nearer than the
    /// long kick's precise place (straight, type 0, `p`); `None`: no kick.
    fn keyframe_start_with_the_ball_nearer(
        p: &KickParameters,
        order: &str,
        nearer: f64,
    ) -> Option<u32> {
        let (mut behaviour, mut walk, mut world, ball) = in_the_long_kick_pose(p);
        let ball = ball - Vector2::new(nearer, 0.0);
        let order = KickOrder::parse(order).expect("a valid order");
        (0..300).find(|&i| {
            see_the_still_ball(&mut world, ball, i);
            behaviour.step(&order, &world, &mut walk, None);
            behaviour.kicking()
        })
    }

    /// A pass settled within its own wider place window
    /// (`pass_place_window`) kicks; the long kick with the ball as far off
    /// its own narrower window places again; without a window of its own
    /// the pass places again too.
    #[test]
    fn a_pass_keeps_its_own_place_window() {
        let mut p = straight_keyframe_parameters();
        p.keyframe_pass_place.clear();
        p.place_dx = 0.0;
        p.place_x_error = 0.005;
        p.place_retries = 3;
        p.pass_place_window = vec![0.0, 0.03, p.place_y_error, 1.0];
        let nearer = 0.01;
        let pass = keyframe_start_with_the_ball_nearer(&p, "pass:5", nearer);
        let start = pass.expect("the pass within its window never kicked");
        let settle = f64::from(start) * 0.02;
        assert!(
            settle >= p.pass_settle() && settle <= p.pass_settle() + 0.2,
            "the pass began {settle} s in (settle {} s)",
            p.pass_settle()
        );
        let long = keyframe_start_with_the_ball_nearer(&p, "long", nearer);
        assert_eq!(long, None, "the long kick off its window kicked");
        // no retries: the first settled pose kicks, however far off
        p.pass_place_window = vec![0.0, 0.005, p.place_y_error, 0.0];
        let no_retries = keyframe_start_with_the_ball_nearer(&p, "pass:5", nearer);
        assert!(no_retries.is_some(), "a pass with no retries placed again");
        p.pass_place_window.clear();
        let shared = keyframe_start_with_the_ball_nearer(&p, "pass:5", nearer);
        assert_eq!(shared, None, "the pass off the long kick's window kicked");
        // and within the long kick's window both kick
        assert!(keyframe_start_with_the_ball_nearer(&p, "long", 0.003).is_some());
        assert!(keyframe_start_with_the_ball_nearer(&p, "pass:5", 0.003).is_some());
    }

    /// The passes' box takes the passes' place window, the long kick's its
    /// own.
    #[test]
    fn the_passes_box_takes_their_own_place_window() {
        let mut p = type0_parameters();
        p.place_dx = -0.004;
        p.place_x_error = 0.009;
        p.pass_place_window = vec![0.01, 0.03, 0.02, 1.0];
        let (pass, long) = (pass_tolerances(&p, [0.0; 8]), long_tolerances(&p, [0.0; 8]));
        assert_eq!(
            (pass.place_dx, pass.place_x, pass.place_y),
            (0.01, 0.03, 0.02)
        );
        assert_eq!(
            (long.place_dx, long.place_x, long.place_y),
            (-0.004, 0.009, p.place_y_error)
        );
        p.pass_place_window.clear();
        let pass = pass_tolerances(&p, [0.0; 8]);
        assert_eq!((pass.place_dx, pass.place_x), (-0.004, 0.009));
    }

    /// The keyframe kick's box: its own ball place and lateral tolerance,
    /// the IK kick's depth moved to that place, a setplay's deltas on top.
    #[test]
    fn long_tolerances_use_the_keyframe_kicks_place_and_width() {
        let mut p = type0_parameters();
        // the place window is the test above's
        p.pass_place_window.clear();
        p.long_dist_to_ball = 0.11;
        p.long_max_y_error = 0.012;
        p.dist_to_ball = 0.06;
        p.dist_to_ball_min_x = 0.045;
        let t = long_tolerances(&p, [0.0; 8]);
        assert_eq!((t.min_y, t.max_y), (-0.012, 0.012));
        assert!((t.min_x - 0.095).abs() < 1e-12, "{}", t.min_x);
        assert_eq!(t.dist_to_ball, 0.11);
        let mut d = [0.0; 8];
        d[4] = 0.01;
        assert!((long_tolerances(&p, d).max_y - 0.022).abs() < 1e-12);
        // passes share the long kick's box unless a pass place is given
        p.keyframe_pass_place.clear();
        assert_eq!(pass_tolerances(&p, d), long_tolerances(&p, d));
        p.long_kick_angle_deg = 7.0;
        p.keyframe_pass_place = vec![0.09, -0.02, 12.0];
        let (pass, long) = (pass_tolerances(&p, d), long_tolerances(&p, d));
        assert_eq!((pass.dist_to_ball, pass.rel_desired_pos_y), (0.09, -0.02));
        assert!((pass.kick_angle - 12f64.to_radians()).abs() < 1e-12);
        assert!((long.kick_angle - 7f64.to_radians()).abs() < 1e-12);
        assert!(
            (pass.min_x - (long.min_x - 0.02)).abs() < 1e-12,
            "{}",
            pass.min_x
        );
        assert_eq!((pass.min_y, pass.max_y), (long.min_y, long.max_y));
    }

    #[test]
    fn kick_orders_parse_and_bad_ones_are_refused() {
        let k = KickOrder::parse("long").unwrap();
        assert_eq!(k.kind, KickKind::Long);
        assert_eq!(k.direction, 0.0);
        let k = KickOrder::parse("pass:5@45").unwrap();
        assert_eq!(k.kind, KickKind::Pass { distance: 5.0 });
        assert!((k.direction - 45f64.to_radians()).abs() < 1e-12);
        for bad in ["", "pass", "pass:-1", "pass:x", "long@", "long@nan", "shot"] {
            assert!(KickOrder::parse(bad).is_err(), "{bad:?}");
        }
    }
}
