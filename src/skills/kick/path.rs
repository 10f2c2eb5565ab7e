//! The kick as a planned path in Cartesian space (thesis §2.3.1.1: "a
//! Path Planning module, which handles the trajectory"): the torso and the
//! kicking sole as keyframes in the support frame, interpolated each cycle.
//!
//! Support frame: origin at the support sole's centre on the ground, x the
//! robot's forward, y left, z up. The phases: shift the weight over the
//! support foot, lift, wind up behind the ball, strike through it along the
//! kick direction, retract, put down, shift back. Nothing here knows joints.

use nalgebra::{Vector2, Vector3};

use super::parameters::KickParameters;

/// Ball radius, m (rcssserver3d's soccer ball).
pub const BALL_RADIUS: f64 = 0.042;
/// Half the sole's length and width (0.16 x 0.08 foot box), m.
pub const SOLE_HALF_LENGTH: f64 = 0.08;
pub const SOLE_HALF_WIDTH: f64 = 0.04;

/// The phases of a kick, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    Shift,
    Lift,
    WindUp,
    Strike,
    Retract,
    PutDown,
    ShiftBack,
}

/// Where the torso and kicking sole centre are at the end of a phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    pub phase: Phase,
    pub duration: f64,
    /// Torso centre, support frame.
    pub torso: Vector3<f64>,
    /// Kicking sole centre, support frame.
    pub foot: Vector3<f64>,
    /// Torso lean back, rad.
    pub lean: f64,
    /// Linear in time (the strike, for its speed at the ball) rather than
    /// smooth at both ends.
    pub linear: bool,
}

/// The stance a kick starts from: what the walk stands in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stance {
    /// Lateral distance between the two sole centres, m.
    pub foot_separation: f64,
    /// Torso centre height over the soles, m.
    pub torso_height: f64,
    /// Torso centre ahead of the soles' middle, m.
    pub torso_x: f64,
    /// The walk stand's torso lean back, rad (its `torso_pitch_deg`, sign
    /// flipped): the kick starts and ends in it. Its own leans are
    /// absolute, as tuned live.
    pub lean: f64,
}

/// One kick's plan.
#[derive(Debug, Clone, PartialEq)]
pub struct KickPath {
    /// +1 if the left foot kicks (support on the right), -1 otherwise.
    pub sign: f64,
    /// The stance's torso lean back, rad.
    pub start_lean: f64,
    pub start_torso: Vector3<f64>,
    pub start_foot: Vector3<f64>,
    pub keys: Vec<Key>,
    /// Ball centre in the support frame.
    pub ball: Vector3<f64>,
    /// Unit kick direction in the support frame.
    pub direction: Vector2<f64>,
    /// Offset from the kicking sole centre to the point that meets the ball.
    pub contact_offset: Vector2<f64>,
}

/// The sample of a path at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    pub phase: Phase,
    pub torso: Vector3<f64>,
    pub foot: Vector3<f64>,
    pub lean: f64,
}

/// The point of the sole's outline that leads when the foot moves along
/// `d` (unit): where the foot box meets the ball.
pub fn contact_offset(d: Vector2<f64>) -> Vector2<f64> {
    let sx = if d.x.abs() < 1e-9 {
        f64::INFINITY
    } else {
        SOLE_HALF_LENGTH / d.x.abs()
    };
    let sy = if d.y.abs() < 1e-9 {
        f64::INFINITY
    } else {
        SOLE_HALF_WIDTH / d.y.abs()
    };
    d * sx.min(sy)
}

/// Where the kicking sole rests in the support frame.
pub fn rest_foot(stance: &Stance, sign: f64) -> Vector3<f64> {
    Vector3::new(0.0, sign * stance.foot_separation, 0.0)
}

/// The ball position (support frame) the approach aims at for a kick along
/// `direction` (unit, support frame) by the foot on side `sign`.
pub fn wanted_ball(
    p: &KickParameters,
    stance: &Stance,
    sign: f64,
    direction: Vector2<f64>,
) -> Vector2<f64> {
    let rest = rest_foot(stance, sign).xy();
    let side = Vector2::new(-direction.y, direction.x);
    rest + contact_offset(direction)
        + direction * p.dist_to_ball
        + side * p.rel_desired_pos_y * sign
}

impl KickPath {
    /// Plans a kick: `ball` (support frame, ground point under the ball
    /// centre), `direction` (rad, support frame), `power` scales the swing.
    pub fn plan(
        p: &KickParameters,
        stance: &Stance,
        sign: f64,
        ball: Vector2<f64>,
        direction: f64,
        power: f64,
    ) -> KickPath {
        let d = Vector2::new(direction.cos(), direction.sin());
        let e = contact_offset(d);
        let rest = rest_foot(stance, sign);
        let start_torso = Vector3::new(
            stance.torso_x,
            sign * stance.foot_separation * 0.5,
            stance.torso_height,
        );
        let shifted = Vector3::new(
            stance.torso_x + p.torso_forward,
            sign * stance.foot_separation * 0.5 * (1.0 - p.com_shift),
            stance.torso_height - p.torso_dip,
        );
        let lifted = rest + Vector3::new(0.0, 0.0, p.lift_height);
        let at = |s: f64| {
            // sole centre when the contact point is s along d from the ball's
            // first touch
            let c = ball - d * BALL_RADIUS + d * s - e;
            Vector3::new(c.x, c.y, p.strike_height)
        };
        let mut windup = at(-p.wind_back * power);
        let follow = at(p.follow_through * power);
        // never wind up across the support foot: keep a foot's width between
        let min_gap = 2.0 * SOLE_HALF_WIDTH + 0.01;
        if sign * windup.y < min_gap {
            windup.y = sign * min_gap;
        }
        let lean = p.torso_lean_deg.to_radians();
        let key = |phase, duration, torso, foot, lean, linear| Key {
            phase,
            duration,
            torso,
            foot,
            lean,
            linear,
        };
        let keys = vec![
            key(Phase::Shift, p.shift_duration, shifted, rest, 0.0, false),
            key(Phase::Lift, p.lift_duration, shifted, lifted, lean, false),
            key(
                Phase::WindUp,
                p.windup_duration,
                shifted,
                windup,
                lean,
                false,
            ),
            key(
                Phase::Strike,
                p.strike_duration,
                shifted,
                follow,
                lean,
                true,
            ),
            key(
                Phase::Retract,
                p.retract_duration,
                shifted,
                lifted,
                0.0,
                false,
            ),
            key(
                Phase::PutDown,
                p.put_down_duration,
                shifted,
                rest,
                0.0,
                false,
            ),
            key(
                Phase::ShiftBack,
                p.shift_back_duration,
                start_torso,
                rest,
                stance.lean,
                false,
            ),
        ];
        KickPath {
            sign,
            start_lean: stance.lean,
            start_torso,
            start_foot: rest,
            keys,
            ball: Vector3::new(ball.x, ball.y, BALL_RADIUS),
            direction: d,
            contact_offset: e,
        }
    }

    pub fn duration(&self) -> f64 {
        self.keys.iter().map(|k| k.duration).sum()
    }

    /// Time from the start to the moment the contact point reaches the ball.
    pub fn time_to_contact(&self) -> f64 {
        let mut t = 0.0;
        for k in &self.keys {
            if k.phase == Phase::Strike {
                let (from, to) = (self.contact_at_strike(0.0), self.contact_at_strike(1.0));
                let total = (to - from).norm();
                let to_ball = (self.ball.xy() - self.direction * BALL_RADIUS - from).norm();
                return t + k.duration * (to_ball / total.max(1e-9)).min(1.0);
            }
            t += k.duration;
        }
        t
    }

    fn contact_at_strike(&self, f: f64) -> Vector2<f64> {
        let i = self
            .keys
            .iter()
            .position(|k| k.phase == Phase::Strike)
            .unwrap_or(0);
        let from = if i == 0 {
            self.start_foot
        } else {
            self.keys[i - 1].foot
        };
        let to = self.keys[i].foot;
        (from + (to - from) * f).xy() + self.contact_offset
    }

    /// The path at `t` seconds after the start; `None` past its end.
    pub fn sample(&self, t: f64) -> Option<PathSample> {
        let mut start = 0.0;
        let (mut torso, mut foot, mut lean) = (self.start_torso, self.start_foot, self.start_lean);
        for k in &self.keys {
            if t < start + k.duration {
                let f = ((t - start) / k.duration).clamp(0.0, 1.0);
                let s = if k.linear { f } else { f * f * (3.0 - 2.0 * f) };
                return Some(PathSample {
                    phase: k.phase,
                    torso: torso + (k.torso - torso) * s,
                    foot: foot + (k.foot - foot) * s,
                    lean: lean + (k.lean - lean) * s,
                });
            }
            start += k.duration;
            (torso, foot, lean) = (k.torso, k.foot, k.lean);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use crate::skills::kick::parameters::KickParameterSet;

    fn stance() -> Stance {
        Stance {
            foot_separation: 0.1,
            torso_height: 0.36,
            torso_x: 0.03,
            lean: 0.0,
        }
    }

    #[test]
    fn the_contact_point_passes_through_the_ball_along_the_direction() {
        let p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        for (sign, dir_deg) in [(1.0, 0.0), (-1.0, 0.0), (1.0, -20.0), (-1.0, 20.0)] {
            let d = f64::to_radians(dir_deg);
            let dv = Vector2::new(d.cos(), d.sin());
            let ball = wanted_ball(&p, &stance(), sign, dv);
            let path = KickPath::plan(&p, &stance(), sign, ball, d, 1.0);
            let (a, b) = (path.contact_at_strike(0.0), path.contact_at_strike(1.0));
            let touch = ball - dv * BALL_RADIUS;
            // the strike segment runs along d and contains the first touch
            let along = (b - a).normalize();
            assert!((along - dv).norm() < 0.05, "{dir_deg}: {along:?} vs {dv:?}");
            let off = (touch - a).perp(&along).abs();
            assert!(off < 1e-6, "{dir_deg}: {off} m off the line");
            let s = (touch - a).dot(&along) / (b - a).norm();
            assert!(s > 0.0 && s < 1.0, "{dir_deg}: touch at {s} of the strike");
            let t = path.time_to_contact();
            assert!(t > 0.0 && t < path.duration());
        }
    }

    #[test]
    fn the_wind_up_never_crosses_the_support_foot() {
        let p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        for sign in [1.0, -1.0] {
            for deg in [-60.0, -30.0, 0.0, 30.0, 60.0] {
                let d = f64::to_radians(deg);
                let ball = wanted_ball(&p, &stance(), sign, Vector2::new(d.cos(), d.sin()));
                let path = KickPath::plan(&p, &stance(), sign, ball, d, 1.0);
                let mut t = 0.0;
                while let Some(s) = path.sample(t) {
                    if !matches!(s.phase, Phase::Lift | Phase::WindUp) {
                        t += 0.02;
                        continue;
                    }
                    assert!(
                        sign * s.foot.y >= 2.0 * SOLE_HALF_WIDTH - 1e-9,
                        "{sign} {deg}: {s:?}"
                    );
                    t += 0.02;
                }
            }
        }
    }

    #[test]
    fn phases_run_in_order_and_finish_where_they_began() {
        let p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        let path = KickPath::plan(&p, &stance(), 1.0, Vector2::new(0.15, 0.1), 0.0, 1.0);
        let mut seen = Vec::new();
        let mut t = 0.0;
        while let Some(s) = path.sample(t) {
            if seen.last() != Some(&s.phase) {
                seen.push(s.phase);
            }
            t += 0.02;
        }
        use Phase::*;
        assert_eq!(
            seen,
            [Shift, Lift, WindUp, Strike, Retract, PutDown, ShiftBack]
        );
        assert!(path.sample(path.duration() + 0.01).is_none());
        let end = path.sample(path.duration() - 1e-9).unwrap();
        assert!((end.torso - path.start_torso).norm() < 1e-6);
        assert!((end.foot - path.start_foot).norm() < 1e-6);
        // the swing never goes under the ground
        let mut t = 0.0;
        while let Some(s) = path.sample(t) {
            assert!(s.foot.z >= -1e-12);
            t += 0.01;
        }
    }
}
