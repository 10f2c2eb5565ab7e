//! The footstep planner: a walk command (forward, sideways, turning speed)
//! into the next footholds, each relative to the foot that supports the
//! step. Omnidirectional in the manner of most humanoid walks (e.g. Graf
//! and Röfer, B-Human's walk, 2010): sideways and turning steps are taken
//! by the leading foot — the one on the side of the motion — while the other
//! foot only closes up, so the legs never cross.

use nalgebra::{Isometry2, Vector2};

use super::parameters::WalkParameters;

/// A foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Foot {
    Left,
    Right,
}

impl Foot {
    pub fn other(self) -> Foot {
        match self {
            Foot::Left => Foot::Right,
            Foot::Right => Foot::Left,
        }
    }

    /// +1 for the left foot, -1 for the right: the sign of its lateral
    /// offset from the body's centre.
    pub fn sign(self) -> f64 {
        match self {
            Foot::Left => 1.0,
            Foot::Right => -1.0,
        }
    }
}

/// A walk command in the robot's frame: x forward, y left, counter-clockwise
/// turning positive.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WalkCommand {
    /// m/s.
    pub forward: f64,
    /// m/s.
    pub left: f64,
    /// rad/s.
    pub turn: f64,
}

impl WalkCommand {
    /// The command within the parameters' speed limits: each axis clipped
    /// to its own limit first, then an elliptic limit, so that combined
    /// motions do not exceed what each axis allows. Clipping first keeps
    /// an oversized axis (a "full speed" request of 10 m/s) from crushing
    /// the others: scaling alone shrank a heading correction riding on it
    /// twentyfold, and the robot turned 180 degrees in a sideways walk
    /// (live, 2026-12-13).
    pub fn clamped(&self, p: &WalkParameters) -> WalkCommand {
        let f = |v: f64| if v.is_finite() { v } else { 0.0 };
        let max_x = if f(self.forward) >= 0.0 {
            p.max_forward
        } else {
            p.max_backward
        };
        let max_t = p.max_turn_deg.to_radians();
        let clip = |v: f64, m: f64| v.clamp(-m.max(0.0), m.max(0.0));
        let fw = clip(f(self.forward), max_x);
        let l = clip(f(self.left), p.max_sideways);
        let t = clip(f(self.turn), max_t);
        let nx = if max_x > 0.0 { fw / max_x } else { 0.0 };
        let ny = if p.max_sideways > 0.0 {
            l / p.max_sideways
        } else {
            0.0
        };
        let nt = if max_t > 0.0 { t / max_t } else { 0.0 };
        let norm = (nx * nx + ny * ny + nt * nt).sqrt();
        let scale = if norm > 1.0 { 1.0 / norm } else { 1.0 };
        WalkCommand {
            forward: if max_x > 0.0 { fw * scale } else { 0.0 },
            left: if p.max_sideways > 0.0 { l * scale } else { 0.0 },
            turn: if max_t > 0.0 { t * scale } else { 0.0 },
        }
    }

    pub fn is_zero(&self) -> bool {
        self.forward == 0.0 && self.left == 0.0 && self.turn == 0.0
    }
}

/// The forward speed the steps are planned for: the clamped command plus
/// `forward_trim`, which fades out linearly toward the forward and backward
/// limits (so full speed stays full speed). The trim cancels the walk's own
/// drift: with the tuned set a zero forward command drifted backward at
/// 0.066 m/s and 0.1 m/s made 0.011 m/s (live, 2026-12-13), so the last
/// centimetres of a walk to a pose never came and sideways walks drifted.
pub fn trimmed_forward(p: &WalkParameters, forward: f64) -> f64 {
    let limit = if forward >= 0.0 {
        p.max_forward
    } else {
        p.max_backward
    };
    if limit <= 0.0 {
        return forward;
    }
    forward + p.forward_trim * (1.0 - (forward / limit).abs()).clamp(0.0, 1.0)
}

/// Where the swinging foot lands relative to the supporting foot's sole
/// frame, for a step of duration `T` and a command. `previous_forward` is
/// the last step's forward length, for the acceleration limit.
pub fn step_target(
    p: &WalkParameters,
    swing: Foot,
    command: &WalkCommand,
    previous_forward: f64,
) -> (Isometry2<f64>, f64) {
    let t = p.step_duration;
    let c = command.clamped(p);
    // no trim when closing up to stop: the stop must end with still feet
    let planned = if c.is_zero() {
        0.0
    } else {
        trimmed_forward(p, c.forward)
    };
    let forward = (planned * t).clamp(
        previous_forward - p.max_step_change,
        previous_forward + p.max_step_change,
    );
    let s = swing.sign();
    // the leading foot takes the whole sideways/turning step (twice the
    // mean per step), the trailing foot closes up
    let leads_side = c.left * s > 0.0;
    let leads_turn = c.turn * s > 0.0;
    let lateral = if leads_side { 2.0 * c.left * t } else { 0.0 };
    let yaw = if leads_turn { 2.0 * c.turn * t } else { 0.0 };
    let offset = Vector2::new(forward, s * p.foot_separation + lateral);
    let mut rotated = Isometry2::rotation(yaw / 2.0) * nalgebra::Point2::from(offset);
    // turning while stepping backward swings the foot inward: keep the
    // soles apart
    let min_lateral = 0.9 * p.foot_separation;
    if rotated.y * s < min_lateral {
        rotated.y = s * min_lateral;
    }
    (Isometry2::new(rotated.coords, yaw), forward)
}

/// The foot to swing first for a command from standing: the one on the
/// side of the motion, so that the first step already leads.
pub fn first_swing(command: &WalkCommand) -> Foot {
    if command.left > 0.0 || (command.left == 0.0 && command.turn > 0.0) {
        Foot::Left
    } else {
        Foot::Right
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skills::walk::parameters::WalkParameterSet;
    use proptest::prelude::*;

    fn params() -> WalkParameters {
        WalkParameterSet::builtin()
            .for_type(crate::protocol::RobotType::new(0).unwrap())
            .clone()
    }

    #[test]
    fn forward_steps_advance_by_speed_times_duration() {
        let mut p = params();
        p.forward_trim = 0.0;
        let cmd = WalkCommand {
            forward: 0.3,
            ..Default::default()
        };
        let (target, fw) = step_target(&p, Foot::Left, &cmd, 0.3 * p.step_duration);
        assert!((target.translation.x - 0.3 * p.step_duration).abs() < 1e-12);
        assert!((target.translation.y - p.foot_separation).abs() < 1e-12);
        assert_eq!(fw, target.translation.x);
    }

    #[test]
    fn an_oversized_axis_does_not_crush_the_others() {
        let p = params();
        let cmd = WalkCommand {
            forward: 0.0,
            left: 10.0,
            turn: 0.1,
        };
        let c = cmd.clamped(&p);
        assert!(
            (c.left - p.max_sideways).abs() < 0.01 * p.max_sideways,
            "{c:?}"
        );
        assert!(c.turn > 0.09, "the heading correction survives: {c:?}");
        // within the limits, a combined command is scaled onto the ellipse
        let both = WalkCommand {
            forward: p.max_forward,
            left: p.max_sideways,
            turn: 0.0,
        }
        .clamped(&p);
        let n = (both.forward / p.max_forward).hypot(both.left / p.max_sideways);
        assert!((n - 1.0).abs() < 1e-9, "{both:?}");
    }

    #[test]
    fn the_forward_trim_fades_out_at_the_limits() {
        let mut p = params();
        p.forward_trim = 0.08;
        assert!((trimmed_forward(&p, 0.0) - 0.08).abs() < 1e-12);
        assert!((trimmed_forward(&p, p.max_forward) - p.max_forward).abs() < 1e-12);
        assert!((trimmed_forward(&p, -p.max_backward) + p.max_backward).abs() < 1e-12);
        let half = trimmed_forward(&p, p.max_forward / 2.0);
        assert!(
            (half - (p.max_forward / 2.0 + 0.04)).abs() < 1e-12,
            "{half}"
        );
        // a sideways step gets the trim too: it cancels the drift
        let cmd = WalkCommand {
            left: 0.2,
            ..Default::default()
        };
        let (target, fw) = step_target(&p, Foot::Left, &cmd, 0.08 * p.step_duration);
        assert!((fw - 0.08 * p.step_duration).abs() < 1e-12);
        assert!((target.translation.x - fw).abs() < 1e-12);
        // and a stop none
        let (_, fw) = step_target(&p, Foot::Left, &WalkCommand::default(), 0.0);
        assert_eq!(fw, 0.0);
    }

    #[test]
    fn acceleration_is_limited_per_step() {
        let p = params();
        let cmd = WalkCommand {
            forward: 10.0,
            ..Default::default()
        };
        let (_, fw) = step_target(&p, Foot::Right, &cmd, 0.0);
        assert!((fw - p.max_step_change).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn feet_never_cross_and_limits_hold(
            fw in -2.0f64..2.0, l in -2.0f64..2.0, t in -5.0f64..5.0, left_swing: bool,
        ) {
            let p = params();
            let cmd = WalkCommand { forward: fw, left: l, turn: t };
            let c = cmd.clamped(&p);
            prop_assert!(c.forward <= p.max_forward + 1e-12 && -c.forward <= p.max_backward + 1e-12);
            prop_assert!(c.left.abs() <= p.max_sideways + 1e-12);
            prop_assert!(c.turn.abs() <= p.max_turn_deg.to_radians() + 1e-12);
            let swing = if left_swing { Foot::Left } else { Foot::Right };
            let (target, _) = step_target(&p, swing, &cmd, c.forward * p.step_duration);
            // the swing foot stays on its own side of the support foot
            prop_assert!(target.translation.y * swing.sign() >= p.foot_separation * 0.7,
                "{:?} lands at y={}", swing, target.translation.y);
            // and never turns its toes in toward the support foot
            prop_assert!(target.rotation.angle() * swing.sign() >= -1e-12);
        }
    }
}
