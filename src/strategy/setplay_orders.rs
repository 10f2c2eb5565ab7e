//! A setplay's order (`setplay::view::Order`) as strategy's: a beam, a
//! walk to a pose, the crouch, or a ball behaviour (docs/setplays.md,
//! "Steps and actions").
//!
//! - `MoveTo { beam: true }` in a beam mode (protocol.md §7: BeforeKickOff
//!   and after a goal) is a beam, the robot then stands; any other
//!   `MoveTo` is a walk to the pose (in a beam mode walking is not allowed:
//!   the robot stands).
//! - `Wait` stands facing the point: a turn on the spot, by walking to the
//!   pose where the robot is, facing the point.
//! - `Crouch` is [`Order::Crouch`]; `Mark` walks to `stand_at` facing the
//!   opponent.
//! - `PassTo` is a pass of its distance toward its target and
//!   `KickAtGoal` the long kick toward its target
//!   ([`Order::Kick`]: the kick behaviour approaches, then kicks), each with
//!   the setplay's approach deltas (thesis §4.4); `Dribble` walks through
//!   the ball ([`behaviour::dribble_by_walking_through`]).

use nalgebra::Point2;

use super::behaviour::{self, BehaviourParams};
use super::Order;
use crate::protocol::Beam;
use crate::setplay::view::{ApproachDeltas, Order as SetplayOrder};
use crate::skills::kick::{KickKind, KickOrder};
use crate::skills::walk::Pose2;

/// What the order needs to know of this cycle.
#[derive(Debug, Clone, Copy)]
pub struct OrderContext {
    /// Beaming is allowed now.
    pub beam_mode: bool,
    /// The robot's pose, when known.
    pub own: Option<Pose2>,
    /// The ball as the setplay sees it.
    pub ball: Point2<f64>,
}

/// Strategy's order and beam for a setplay order.
pub fn from_setplay(
    order: &SetplayOrder,
    ctx: &OrderContext,
    params: &BehaviourParams,
) -> (Order, Option<Beam>) {
    match *order {
        SetplayOrder::MoveTo {
            target,
            heading,
            beam,
        } => {
            if ctx.beam_mode {
                let b = beam.then_some(Beam {
                    x: target.x,
                    y: target.y,
                    rotation_deg: heading.to_degrees(),
                });
                (Order::Stand, b)
            } else {
                (walk_to(target, heading), None)
            }
        }
        SetplayOrder::Wait { face } => match ctx.own {
            Some(p) => {
                let d = face - p.position();
                if d.norm() < 1e-6 {
                    (Order::Stand, None)
                } else {
                    (walk_to(p.position(), d.y.atan2(d.x)), None)
                }
            }
            None => (Order::Stand, None),
        },
        SetplayOrder::Crouch => (Order::Crouch, None),
        SetplayOrder::Mark {
            stand_at, heading, ..
        } => (walk_to(stand_at, heading), None),
        SetplayOrder::PassTo {
            target,
            distance,
            approach,
        } => (
            kick_toward(KickKind::Pass { distance }, ctx.ball, target, &approach),
            None,
        ),
        SetplayOrder::KickAtGoal { target, approach } => (
            kick_toward(KickKind::Long, ctx.ball, target, &approach),
            None,
        ),
        SetplayOrder::Dribble { target } => (
            behaviour::dribble_by_walking_through(ctx.ball, target, ctx.own, params),
            None,
        ),
    }
}

/// A kick of `kind` from `ball` toward `target` (team frame).
fn kick_toward(
    kind: KickKind,
    ball: Point2<f64>,
    target: Point2<f64>,
    approach: &ApproachDeltas,
) -> Order {
    let d = target - ball;
    Order::Kick(KickOrder {
        kind,
        direction: d.y.atan2(d.x),
        approach: approach.to_array(),
    })
}

fn walk_to(at: Point2<f64>, heading: f64) -> Order {
    Order::WalkTo {
        target: Pose2::new(at.x, at.y, heading),
        avoid_ball: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setplay::view::ApproachDeltas;

    fn ctx(beam_mode: bool) -> OrderContext {
        OrderContext {
            beam_mode,
            own: Some(Pose2::new(-1.0, -1.0, 0.0)),
            ball: Point2::origin(),
        }
    }

    #[test]
    fn move_to_beams_only_in_beam_modes() {
        let p = BehaviourParams::builtin();
        let o = SetplayOrder::MoveTo {
            target: Point2::new(-0.3, 0.0),
            heading: 0.5,
            beam: true,
        };
        let (order, beam) = from_setplay(&o, &ctx(true), &p);
        assert_eq!(order, Order::Stand);
        let b = beam.unwrap();
        assert!((b.x + 0.3).abs() < 1e-12 && (b.rotation_deg - 0.5f64.to_degrees()).abs() < 1e-9);
        let (order, beam) = from_setplay(&o, &ctx(false), &p);
        assert!(beam.is_none());
        assert_eq!(
            order,
            Order::WalkTo {
                target: Pose2::new(-0.3, 0.0, 0.5),
                avoid_ball: None
            }
        );
        // no beam flag: in a beam mode the robot just stands
        let o = SetplayOrder::MoveTo {
            target: Point2::new(-0.3, 0.0),
            heading: 0.5,
            beam: false,
        };
        assert_eq!(from_setplay(&o, &ctx(true), &p), (Order::Stand, None));
    }

    #[test]
    fn wait_turns_where_it_stands_to_face_the_point() {
        let p = BehaviourParams::builtin();
        let (order, _) = from_setplay(
            &SetplayOrder::Wait {
                face: Point2::origin(),
            },
            &ctx(false),
            &p,
        );
        let Order::WalkTo { target, .. } = order else {
            panic!("{order:?}")
        };
        assert_eq!(target.position(), Point2::new(-1.0, -1.0));
        assert!((target.heading - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        let unknown = OrderContext {
            own: None,
            ..ctx(false)
        };
        let wait = SetplayOrder::Wait {
            face: Point2::origin(),
        };
        assert_eq!(from_setplay(&wait, &unknown, &p).0, Order::Stand);
    }

    #[test]
    fn crouch_mark_and_ball_actions() {
        let p = BehaviourParams::builtin();
        assert_eq!(
            from_setplay(&SetplayOrder::Crouch, &ctx(false), &p),
            (Order::Crouch, None)
        );
        let mark = SetplayOrder::Mark {
            opponent: Some(9),
            opponent_pos: Point2::new(1.0, -3.0),
            stand_at: Point2::new(0.5, -2.5),
            heading: -0.7,
        };
        assert_eq!(
            from_setplay(&mark, &ctx(false), &p).0,
            Order::WalkTo {
                target: Pose2::new(0.5, -2.5, -0.7),
                avoid_ball: None
            }
        );
        let deltas = ApproachDeltas {
            dist_to_ball: 0.02,
            kick_ang_error: -3.0,
            ..Default::default()
        };
        let pass = SetplayOrder::PassTo {
            target: Point2::new(-2.3, -1.45),
            distance: 2.7,
            approach: deltas,
        };
        let (order, beam) = from_setplay(&pass, &ctx(false), &p);
        assert!(beam.is_none());
        // a pass of the asked distance, backwards toward the target, with
        // the definition's approach deltas
        let Order::Kick(k) = order else {
            panic!("{order:?}")
        };
        assert_eq!(k.kind, KickKind::Pass { distance: 2.7 });
        assert!(
            (k.direction - (-1.45f64).atan2(-2.3)).abs() < 1e-12,
            "{k:?}"
        );
        assert_eq!(k.approach, [0.02, 0.0, 0.0, 0.0, 0.0, 0.0, -3.0, 0.0]);
        // the ball as the setplay sees it is where the kick starts from
        let off = OrderContext {
            ball: Point2::new(1.0, 1.0),
            ..ctx(false)
        };
        let shot = SetplayOrder::KickAtGoal {
            target: Point2::new(15.0, 1.0),
            approach: ApproachDeltas::default(),
        };
        let Order::Kick(k) = from_setplay(&shot, &off, &p).0 else {
            panic!()
        };
        assert_eq!((k.kind, k.approach), (KickKind::Long, [0.0; 8]));
        assert!(k.direction.abs() < 1e-12, "{k:?}");
        let dribble = SetplayOrder::Dribble {
            target: Point2::new(-2.5, 0.0),
        };
        assert!(matches!(
            from_setplay(&dribble, &ctx(false), &p).0,
            Order::WalkTo { .. }
        ));
    }
}
