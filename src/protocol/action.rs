//! Effector commands (protocol.md §3, §7) and their S-expression text.
//!
//! Encoding writes into a caller-owned `String` that is reused every cycle,
//! with a fixed-point number writer, so a reply costs no allocation.

use std::fmt::Write;

#[cfg(test)]
use super::joints::JointId;
use super::joints::Joints;
use super::robot_type::RobotType;

/// Why a `say` message was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SayError {
    #[error("say message is {0} characters, at most 20 are heard")]
    TooLong(usize),
    #[error("say message is empty")]
    Empty,
    #[error("say message has {0:?} at {1}: only ASCII 0x21-0x7E without parentheses is heard")]
    BadCharacter(char, usize),
}

/// A message the server will deliver: 1-20 characters of ASCII 0x21-0x7E
/// other than `(` and `)` (protocol.md §7; longer ones are dropped silently
/// by the server, so we refuse them here, loudly).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SayMessage {
    bytes: [u8; 20],
    len: u8,
}

impl SayMessage {
    pub fn new(text: &str) -> Result<SayMessage, SayError> {
        if text.is_empty() {
            return Err(SayError::Empty);
        }
        for (k, c) in text.chars().enumerate() {
            if !(('\x21'..='\x7e').contains(&c)) || c == '(' || c == ')' {
                return Err(SayError::BadCharacter(c, k));
            }
        }
        if text.len() > 20 {
            return Err(SayError::TooLong(text.len()));
        }
        let mut bytes = [0u8; 20];
        bytes[..text.len()].copy_from_slice(text.as_bytes());
        Ok(SayMessage {
            bytes,
            len: text.len() as u8,
        })
    }

    pub fn as_str(&self) -> &str {
        // Only ASCII was ever stored.
        std::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or("")
    }
}

/// A beam request: own-team frame, metres and degrees (0 = facing the
/// opponent goal, counter-clockwise positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beam {
    pub x: f64,
    pub y: f64,
    pub rotation_deg: f64,
}

/// Everything an agent sends in one reply.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Action {
    /// Target joint speeds, rad/s; `None` leaves the joint's last command in
    /// force (the server holds it).
    pub joint_speeds: Joints<Option<f64>>,
    pub beam: Option<Beam>,
    pub say: Option<SayMessage>,
    pub pass_request: bool,
}

/// Writes `v` with four decimals, without `fmt`'s float machinery.
/// Non-finite values are written as 0 (they must never reach the server).
pub fn write_fixed4(out: &mut String, v: f64) {
    if !v.is_finite() {
        out.push('0');
        return;
    }
    let scaled = (v * 10_000.0).round();
    if scaled.abs() >= 9.0e15 {
        let _ = write!(out, "{v:.4}");
        return;
    }
    let scaled = scaled as i64;
    if scaled < 0 {
        out.push('-');
    }
    let a = scaled.unsigned_abs();
    let (int, frac) = (a / 10_000, a % 10_000);
    let _ = write!(out, "{int}");
    if frac != 0 {
        out.push('.');
        let digits = [
            (frac / 1000) as u8,
            (frac / 100 % 10) as u8,
            (frac / 10 % 10) as u8,
            (frac % 10) as u8,
        ];
        let last = digits.iter().rposition(|&d| d != 0).unwrap_or(0);
        for d in &digits[..=last] {
            out.push((b'0' + d) as char);
        }
    }
}

/// `(scene rsg/agent/nao/nao_hetero.rsg T)`.
pub fn encode_scene(out: &mut String, robot_type: RobotType) {
    let _ = write!(
        out,
        "(scene rsg/agent/nao/nao_hetero.rsg {})",
        robot_type.id()
    );
}

/// `(init (unum N)(teamname NAME))`.
pub fn encode_init(out: &mut String, unum: u8, team: &str) {
    let _ = write!(out, "(init (unum {unum})(teamname {team}))");
}

/// `(syn)`: the sync-mode token, last in a reply.
pub fn encode_syn(out: &mut String) {
    out.push_str("(syn)");
}

impl Action {
    /// Appends this action's effector commands. Joint speeds are clipped to
    /// the robot type's limits, and joints the body lacks are left out.
    pub fn encode(&self, robot_type: RobotType, out: &mut String) {
        for (joint, speed) in self.joint_speeds.iter() {
            let Some(speed) = *speed else { continue };
            if !robot_type.has_joint(joint) {
                continue;
            }
            let max = robot_type.max_joint_speed(joint);
            let v = if speed.is_finite() {
                speed.clamp(-max, max)
            } else {
                0.0
            };
            out.push('(');
            out.push_str(joint.effector_name());
            out.push(' ');
            write_fixed4(out, v);
            out.push(')');
        }
        if let Some(b) = self.beam {
            out.push_str("(beam ");
            write_fixed4(out, b.x);
            out.push(' ');
            write_fixed4(out, b.y);
            out.push(' ');
            write_fixed4(out, b.rotation_deg);
            out.push(')');
        }
        if let Some(s) = &self.say {
            out.push_str("(say ");
            out.push_str(s.as_str());
            out.push(')');
        }
        if self.pass_request {
            out.push_str("(pass)");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn say_validation() {
        assert!(SayMessage::new("abc123").is_ok());
        assert_eq!(
            SayMessage::new("a".repeat(21).as_str()),
            Err(SayError::TooLong(21))
        );
        assert!(SayMessage::new(&"b".repeat(20)).is_ok());
        assert_eq!(SayMessage::new("a b"), Err(SayError::BadCharacter(' ', 1)));
        assert!(matches!(
            SayMessage::new("(x"),
            Err(SayError::BadCharacter('(', 0))
        ));
        assert!(matches!(
            SayMessage::new("é"),
            Err(SayError::BadCharacter('é', 0))
        ));
        assert_eq!(SayMessage::new(""), Err(SayError::Empty));
    }

    #[test]
    fn encodes_effectors() {
        let mut a = Action::default();
        a.joint_speeds[JointId::HeadYaw] = Some(1.5);
        a.joint_speeds[JointId::LeftToePitch] = Some(1.0);
        a.joint_speeds[JointId::RightAnkleRoll] = Some(100.0);
        a.beam = Some(Beam {
            x: -3.0,
            y: 1.25,
            rotation_deg: 90.0,
        });
        a.say = Some(SayMessage::new("hi").unwrap());
        a.pass_request = true;
        let mut out = String::new();
        a.encode(RobotType::new(0).unwrap(), &mut out);
        assert_eq!(out, "(he1 1.5)(rle6 6.1395)(beam -3 1.25 90)(say hi)(pass)");
        out.clear();
        a.encode(RobotType::new(4).unwrap(), &mut out);
        assert!(out.contains("(lle7 1)"));
        out.clear();
        a.encode(RobotType::new(2).unwrap(), &mut out);
        assert!(out.contains("(rle6 3.4723)"));
    }

    #[test]
    fn scene_and_init() {
        let mut out = String::new();
        encode_scene(&mut out, RobotType::new(3).unwrap());
        encode_init(&mut out, 7, "nao3d");
        encode_syn(&mut out);
        assert_eq!(
            out,
            "(scene rsg/agent/nao/nao_hetero.rsg 3)(init (unum 7)(teamname nao3d))(syn)"
        );
    }

    #[test]
    fn fixed4_examples() {
        let cases = [
            (0.0, "0"),
            (-0.0, "0"),
            (1.0, "1"),
            (-1.25, "-1.25"),
            (0.00004, "0"),
            (0.00005, "0.0001"),
            (123.456789, "123.4568"),
            (f64::NAN, "0"),
        ];
        for (v, s) in cases {
            let mut out = String::new();
            write_fixed4(&mut out, v);
            assert_eq!(out, s, "{v}");
        }
    }

    proptest! {
        #[test]
        fn fixed4_round_trips(v in -1.0e6f64..1.0e6) {
            let mut out = String::new();
            write_fixed4(&mut out, v);
            let back: f64 = out.parse().unwrap();
            prop_assert!((back - v).abs() <= 0.00005 + 1e-9, "{} -> {}", v, out);
        }
    }
}
