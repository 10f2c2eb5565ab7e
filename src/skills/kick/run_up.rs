//! The long kick's run-up (issue 7, session 8, lead R): the body's forward
//! speed at the contact adds to the kicking foot's one for one, and the
//! standing keyframe kicks meet the ball with the torso at about 0 m/s
//! (the kick bench's trace, docs/BENCHMARKS.md). So, with a positive
//! `run_up_time` (params/kick.toml; 0 = off, the default), once the approach has
//! settled in the kick pose — which for a run-up lies farther back, the
//! type's `long_dist_to_ball` — the robot walks straight on at
//! `run_up_speed` for `run_up_time` and the keyframe kick starts at the
//! first step after that in which `run_up_swing`'s foot begins its swing:
//! `support` for a motion that begins with a step of the support foot
//! (the kicking foot is then planted, as the step-in's `lift` wants: it
//! puts the weight onto it and swings the support foot forward),
//! `kicking` for one that begins with the kicking leg's windup (the walk
//! has just planted the support foot and the body moves on over it). The
//! ball's place at the kick is held by the settled place
//! (the precise place of the standing kick, within millimetres) and the
//! walk's repeatable start from a standstill: the same command from the
//! same stance gives the same steps, so the run-up's length is a constant
//! that the place's distance absorbs.
//!
//! Free of the agent loop and of the walk engine (which knows nothing of
//! the kick): it turns time and the walk's swing foot into a walk command
//! or the go.

use super::parameters::{KickParameters, RunUpSwing};
use crate::skills::leg_geometry::Side;
use crate::skills::walk::{Foot, WalkCommand};

/// The run-up's answer for one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunUpStep {
    /// Walk on with this command.
    Walk(WalkCommand),
    /// Start the kick now.
    Kick,
}

/// A run-up under way, for a kick with `side`'s foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunUp {
    since: f64,
    side: Side,
    /// The walk's swing foot in the previous cycle.
    last_swing: Option<Foot>,
}

/// After `run_up_time`, the kick starts at the latest this much later even
/// without a support-foot swing start (a walk that stopped stepping), s.
pub const MAX_WAIT: f64 = 1.0;

impl RunUp {
    pub fn new(now: f64, side: Side) -> RunUp {
        RunUp {
            since: now,
            side,
            last_swing: None,
        }
    }

    /// The kicking foot's side.
    pub fn side(&self) -> Side {
        self.side
    }

    /// The foot that supports the kick (the other one's).
    pub fn support(&self) -> Foot {
        match self.side {
            Side::Left => Foot::Right,
            Side::Right => Foot::Left,
        }
    }

    /// One cycle at game time `now` with the walk's swing foot `swing`
    /// (`None` in double support): walk straight on at `run_up_speed`
    /// until `run_up_time` has passed, then kick as `run_up_swing`'s
    /// foot's swing begins (or after [`MAX_WAIT`] more).
    pub fn step(&mut self, p: &KickParameters, now: f64, swing: Option<Foot>) -> RunUpStep {
        let trigger = match p.run_up_swing {
            RunUpSwing::Support => self.support(),
            RunUpSwing::Kicking => self.support().other(),
        };
        let swing_starts = swing == Some(trigger) && self.last_swing != Some(trigger);
        self.last_swing = swing;
        let elapsed = now - self.since;
        if elapsed >= p.run_up_time && swing_starts || elapsed >= p.run_up_time + MAX_WAIT {
            return RunUpStep::Kick;
        }
        RunUpStep::Walk(WalkCommand {
            forward: p.run_up_speed,
            left: 0.0,
            turn: 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use crate::skills::kick::parameters::KickParameterSet;

    fn params(time: f64, speed: f64) -> KickParameters {
        let mut p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        p.run_up_time = time;
        p.run_up_speed = speed;
        p
    }

    /// The swing foot of a walk that alternates every 0.25 s, right first.
    fn swing_at(t: f64) -> Option<Foot> {
        let k = (t / 0.25).floor() as i64;
        if (t / 0.25).fract() > 0.9 {
            return None; // a short double support between the steps
        }
        Some(if k % 2 == 0 { Foot::Right } else { Foot::Left })
    }

    /// Runs a run-up from t = 10 s in 0.02 s cycles: the commands walked
    /// and the time of the kick.
    fn run(p: &KickParameters, side: Side) -> (Vec<WalkCommand>, Option<f64>) {
        let mut r = RunUp::new(10.0, side);
        let mut walked = Vec::new();
        for i in 0..200 {
            let t = 10.0 + f64::from(i) * 0.02;
            match r.step(p, t, swing_at(t - 10.0)) {
                RunUpStep::Walk(c) => walked.push(c),
                RunUpStep::Kick => return (walked, Some(t)),
            }
        }
        (walked, None)
    }

    #[test]
    fn walks_straight_at_the_run_up_speed_then_kicks_as_the_support_foot_swings() {
        let p = params(0.6, 0.35);
        let (walked, kick) = run(&p, Side::Left);
        assert!(walked
            .iter()
            .all(|c| c.forward == 0.35 && c.left == 0.0 && c.turn == 0.0));
        // a left-foot kick: the right foot supports; its swings start at
        // 0, 0.5, 1.0 s: the first after 0.6 s is 1.0 s
        let kick = kick.expect("kicks");
        assert!((kick - 11.0).abs() < 1e-9, "{kick}");
        // a right-foot kick: the left foot's swings start at 0.25, 0.75 s
        let (_, kick) = run(&p, Side::Right);
        assert!((kick.expect("kicks") - 10.76).abs() < 1e-9, "{kick:?}");
        // on the kicking foot's swing: a left kick at the left foot's
        // swing start (0.75 s), a right kick at the right foot's (1.0 s)
        let mut p = p;
        p.run_up_swing = RunUpSwing::Kicking;
        let (_, kick) = run(&p, Side::Left);
        assert!((kick.expect("kicks") - 10.76).abs() < 1e-9, "{kick:?}");
        let (_, kick) = run(&p, Side::Right);
        assert!((kick.expect("kicks") - 11.0).abs() < 1e-9, "{kick:?}");
    }

    #[test]
    fn a_swing_under_way_at_the_time_is_not_a_start() {
        // at 0.5 s the right foot's swing starts: with run_up_time 0.52
        // it is under way, so the kick waits for the next start (1.0 s)
        let (_, kick) = run(&params(0.52, 0.3), Side::Left);
        assert!((kick.expect("kicks") - 11.0).abs() < 1e-9, "{kick:?}");
    }

    #[test]
    fn a_walk_that_stops_stepping_still_kicks_after_the_longest_wait() {
        let p = params(0.3, 0.3);
        let mut r = RunUp::new(0.0, Side::Left);
        let mut kicked = None;
        for i in 0..200 {
            let t = f64::from(i) * 0.02;
            if r.step(&p, t, None) == RunUpStep::Kick {
                kicked = Some(t);
                break;
            }
        }
        let t = kicked.expect("kicks");
        assert!((t - (0.3 + MAX_WAIT)).abs() < 0.021, "{t}");
    }

    #[test]
    fn the_built_in_run_up_is_off_for_the_types_that_do_not_use_it() {
        let set = KickParameterSet::builtin();
        for t in &RobotType::ALL[1..] {
            assert_eq!(set.for_type(*t).run_up_time, 0.0, "type {}", t.id());
        }
    }
}
