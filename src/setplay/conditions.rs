//! Conditions as one agent sees the world (thesis §2.3.1: transitions
//! "triggered by user-defined conditions", abort and finish). Each agent
//! evaluates them on its own view; the sync message
//! ([`super::sync_message`]) keeps the participants in step when their
//! views differ.

use nalgebra::Point2;

use super::model::Condition;
use super::view::{PlayMode, Team, WorldView};

/// What a condition is judged on, besides the view.
pub struct Context<'a, 'v> {
    pub view: &'a WorldView<'v>,
    pub setplay_started: f64,
    pub step_started: f64,
    /// Where the ball was when the step began (for "ball kicked").
    pub ball_at_step_start: Point2<f64>,
    /// Position of the player holding a role.
    pub role_pos: &'a dyn Fn(&str) -> Option<Point2<f64>>,
    /// How long the player down longest among these roles (all
    /// participants if empty) has been down; `None` if none is down.
    pub longest_down: &'a dyn Fn(&[String]) -> Option<f64>,
}

/// Whether `c` holds now.
pub fn holds(c: &Condition, ctx: &Context<'_, '_>) -> bool {
    let v = ctx.view;
    let ball = v.ball.pos;
    let speed = v.ball.vel.norm();
    match c {
        Condition::BallKicked { speed: s, moved } => {
            speed > *s || (ball - ctx.ball_at_step_start).norm() > *moved
        }
        Condition::BallNear { role, distance } => {
            (ctx.role_pos)(role).is_some_and(|p| (p - ball).norm() <= *distance)
        }
        Condition::BallStopped { speed: s } => speed < *s,
        Condition::TimeInStep { seconds } => v.time - ctx.step_started >= *seconds,
        Condition::BallIn(r) => r.contains(ball.x, ball.y),
        Condition::BallOut(r) => !r.contains(ball.x, ball.y),
        Condition::PlayMode(m) => v.play_mode == *m,
        Condition::OpponentOnBall { distance } => v
            .opponents
            .iter()
            .any(|o| (o.pos - ball).norm() <= *distance),
        Condition::TimeOut { seconds } => v.time - ctx.setplay_started >= *seconds,
        Condition::ParticipantDown { seconds, roles } => {
            (ctx.longest_down)(roles).is_some_and(|d| d >= *seconds)
        }
        Condition::Goal => v.play_mode == PlayMode::Goal(Team::Us),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setplay::model::Region;
    use crate::setplay::view::{BallView, Opponent};
    use nalgebra::Vector2;

    fn view<'a>(
        opponents: &'a [Opponent],
        ball: (f64, f64),
        vel: (f64, f64),
        time: f64,
    ) -> WorldView<'a> {
        WorldView {
            time,
            play_mode: PlayMode::PlayOn,
            ball: BallView {
                pos: Point2::new(ball.0, ball.1),
                vel: Vector2::new(vel.0, vel.1),
            },
            teammates: &[],
            opponents,
            heard: &[],
        }
    }

    fn judge(c: &Condition, v: &WorldView<'_>, down: Option<f64>) -> bool {
        let kicker = |r: &str| (r == "kicker").then(|| Point2::new(-2.0, -1.0));
        let ctx = Context {
            view: v,
            setplay_started: 10.0,
            step_started: 12.0,
            ball_at_step_start: Point2::origin(),
            role_pos: &kicker,
            longest_down: &|roles: &[String]| {
                if roles.is_empty() || roles.iter().any(|r| r == "kicker") {
                    down
                } else {
                    None
                }
            },
        };
        holds(c, &ctx)
    }

    #[test]
    fn each_condition_can_hold_and_fail() {
        let opp = [Opponent {
            unum: Some(2),
            pos: Point2::new(1.0, 0.0),
        }];
        let still = view(&opp, (0.0, 0.0), (0.0, 0.0), 13.0);
        let rolling = view(&[], (0.1, 0.0), (2.0, 0.0), 30.0);
        let moved = view(&[], (-1.9, -0.9), (0.05, 0.0), 14.5);
        let kicked = Condition::BallKicked {
            speed: 0.5,
            moved: 0.3,
        };
        assert!(!judge(&kicked, &still, None));
        assert!(judge(&kicked, &rolling, None));
        assert!(judge(&kicked, &moved, None));
        let near = Condition::BallNear {
            role: "kicker".into(),
            distance: 0.5,
        };
        assert!(judge(&near, &moved, None) && !judge(&near, &still, None));
        assert!(!judge(
            &Condition::BallNear {
                role: "nobody".into(),
                distance: 9.0
            },
            &moved,
            None
        ));
        let stopped = Condition::BallStopped { speed: 0.1 };
        assert!(judge(&stopped, &moved, None) && !judge(&stopped, &rolling, None));
        let t = Condition::TimeInStep { seconds: 2.0 };
        assert!(judge(&t, &moved, None) && !judge(&t, &still, None));
        let circle = Region::Circle {
            x: 0.0,
            y: 0.0,
            radius: 2.0,
        };
        assert!(judge(&Condition::BallIn(circle), &still, None));
        assert!(judge(&Condition::BallOut(circle), &moved, None));
        assert!(judge(&Condition::PlayMode(PlayMode::PlayOn), &still, None));
        assert!(!judge(&Condition::Goal, &still, None));
        let on_ball = Condition::OpponentOnBall { distance: 1.0 };
        assert!(judge(&on_ball, &still, None) && !judge(&on_ball, &rolling, None));
        let out = Condition::TimeOut { seconds: 20.0 };
        assert!(judge(&out, &rolling, None) && !judge(&out, &still, None));
        let down = Condition::ParticipantDown {
            seconds: 1.0,
            roles: vec![],
        };
        assert!(
            judge(&down, &still, Some(1.5))
                && !judge(&down, &still, Some(0.5))
                && !judge(&down, &still, None)
        );
        let wall_down = Condition::ParticipantDown {
            seconds: 1.0,
            roles: vec!["wall1".into()],
        };
        assert!(!judge(&wall_down, &still, Some(1.5)));
    }
}
