//! A kick order carried out: approach with the walk until the ball is in
//! the kick pose's tolerances, stop, kick once, stand. What the Brain runs
//! for `Order::Kick`; it owns the kick skill and drives the walk skill it
//! is given, so the Brain needs one call.

use nalgebra::{Vector2, Vector3};

use super::approach::{approach, ApproachStep, Tolerances};
use super::skill::{KickKind, KickSkill};
use crate::protocol::Joints;
use crate::skills::walk::{WalkMode, WalkRequest, WalkSkill};
use crate::world::World;

/// What to kick, where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickOrder {
    pub kind: KickKind,
    /// Kick direction in the team frame, rad (0 = toward the opponent
    /// goal); relative to the robot's heading while it is unknown.
    pub direction: f64,
}

/// Seconds after a kick before the behaviour may kick again (the ball
/// must have come to rest or been placed anew).
const REARM_AFTER: f64 = 5.0;
/// A ball seen longer ago than this is not used for the approach, s.
const BALL_MAX_AGE: f64 = 0.5;
/// The walk stands this long before a kick starts, s.
const SETTLE: f64 = 0.4;

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Approach,
    Kicking,
    Done { since: f64 },
}

/// Approach + kick state machine.
#[derive(Debug, Clone)]
pub struct KickBehaviour {
    skill: KickSkill,
    tolerances: Tolerances,
    state: State,
    /// Since when the walk has been standing (the body settles before a
    /// kick starts).
    standing_since: Option<f64>,
}

impl KickBehaviour {
    pub fn new(skill: KickSkill) -> KickBehaviour {
        KickBehaviour {
            tolerances: Tolerances::from_parameters(skill.parameters()),
            skill,
            state: State::Approach,
            standing_since: None,
        }
    }

    /// Uses a setplay's approach deltas (thesis §4.4 order).
    pub fn set_deltas(&mut self, deltas: [f64; 8]) {
        self.tolerances = Tolerances::from_parameters(self.skill.parameters()).with_deltas(deltas);
    }

    pub fn kicking(&self) -> bool {
        self.state == State::Kicking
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
                match self.skill.step(gyro) {
                    Some(out) => return (out.targets, Some(out.speeds)),
                    None => {
                        tracing::info!(time = now, "kick done");
                        self.state = State::Done { since: now };
                    }
                }
                (stand(walk), None)
            }
            State::Done { since } => {
                if now - since > REARM_AFTER && !world.fallen {
                    self.state = State::Approach;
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
                            .is_some_and(|a| a <= BALL_MAX_AGE)
                    })
                    .map(|b| Vector2::new(b.x, b.y));
                let (Some(ball), false) = (ball, world.fallen) else {
                    return (stand(walk), None);
                };
                let heading = world.torso_heading().unwrap_or(0.0);
                let relative = wrap(order.direction - heading);
                match approach(
                    self.skill.parameters(),
                    &self.tolerances,
                    self.skill.stance(),
                    ball,
                    relative,
                ) {
                    ApproachStep::Walk(c) => {
                        let mut t = walk.step(WalkRequest::Walk(c), gyro).targets;
                        t[crate::protocol::JointId::HeadPitch] = Some(head);
                        (t, None)
                    }
                    ApproachStep::Kick { side, direction } => {
                        let fresh = world.ball.time_since_seen(now).is_some_and(|a| a <= 0.1);
                        let settled = self.standing_since.is_some_and(|s| now - s >= SETTLE);
                        if settled && fresh {
                            tracing::info!(
                                time = now,
                                ?side,
                                direction_deg = direction.to_degrees(),
                                ball_x = ball.x,
                                ball_y = ball.y,
                                "kick start"
                            );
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

/// An angle into (-pi, pi].
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn wrap_keeps_angles_in_range() {
        assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-12);
        assert!((wrap(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
    }
}
