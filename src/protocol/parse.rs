//! The S-expression parser: one server message (without its length prefix)
//! into a [`Perception`], with nom over bytes, zero-copy.
//!
//! Predicates are matched by name, never by position (protocol.md §2).
//! Unknown predicates and unknown sub-entries are skipped and counted. A
//! message that breaks the grammar of a known predicate (a missing number, a
//! non-finite value, unbalanced parentheses, non-UTF-8 where text is
//! expected) is refused whole with a [`ParseError`] naming the byte offset:
//! the caller counts it, logs it and goes on with the next message.
//!
//! Recursion depth is bounded by the grammar (at most four levels, in
//! `See`), never by the input: skipping an unknown predicate counts
//! parentheses in a loop, so 10,000 nested parentheses cost no stack.

use nalgebra::Vector3;
use nom::bytes::complete::take_while1;
use nom::{IResult, Parser};

use super::joints::JointId;
use super::number::{parse_f64, parse_u32};
use super::perception::{
    BodyPart, FootPressure, FootSensor, GameStateInfo, Heard, HeardFrom, Landmark, Perception,
    Polar, SeenLine, SeenPlayer, Side, Vision,
};

/// Why a message was refused, and where.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("byte {offset}: {what}")]
pub struct ParseError {
    /// Byte offset into the message.
    pub offset: usize,
    pub what: &'static str,
}

/// nom's error type here: the place and a static description.
#[derive(Debug)]
struct Fault<'a> {
    at: &'a [u8],
    what: &'static str,
}

impl<'a> nom::error::ParseError<&'a [u8]> for Fault<'a> {
    fn from_error_kind(input: &'a [u8], _kind: nom::error::ErrorKind) -> Self {
        Fault {
            at: input,
            what: "unexpected input",
        }
    }
    fn append(_: &'a [u8], _: nom::error::ErrorKind, other: Self) -> Self {
        other
    }
}

type Res<'a, T> = IResult<&'a [u8], T, Fault<'a>>;

fn fail<'a, T>(at: &'a [u8], what: &'static str) -> Res<'a, T> {
    Err(nom::Err::Error(Fault { at, what }))
}

/// Parses one server message.
pub fn parse(message: &[u8]) -> Result<Perception<'_>, ParseError> {
    let mut perception = Perception::default();
    let mut rest = ws(message);
    while !rest.is_empty() {
        match predicate(rest, &mut perception) {
            Ok((r, ())) => rest = ws(r),
            Err(nom::Err::Error(f) | nom::Err::Failure(f)) => {
                return Err(ParseError {
                    offset: message.len() - f.at.len(),
                    what: f.what,
                })
            }
            Err(nom::Err::Incomplete(_)) => {
                return Err(ParseError {
                    offset: message.len(),
                    what: "message ends inside an expression",
                })
            }
        }
    }
    Ok(perception)
}

#[inline]
fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | b'\r' | 0)
}

#[inline]
fn ws(i: &[u8]) -> &[u8] {
    let n = i.iter().position(|&c| !is_space(c)).unwrap_or(i.len());
    &i[n..]
}

#[inline]
fn open(i: &[u8]) -> Res<'_, ()> {
    let i = ws(i);
    match i.first() {
        Some(b'(') => Ok((&i[1..], ())),
        _ => fail(i, "expected '('"),
    }
}

#[inline]
fn close(i: &[u8]) -> Res<'_, ()> {
    let i = ws(i);
    match i.first() {
        Some(b')') => Ok((&i[1..], ())),
        _ => fail(i, "expected ')'"),
    }
}

/// Whether the next token opens a sub-expression.
#[inline]
fn next_is_open(i: &[u8]) -> bool {
    ws(i).first() == Some(&b'(')
}

/// A bare token: anything up to whitespace or a parenthesis.
#[inline]
fn atom(i: &[u8]) -> Res<'_, &[u8]> {
    let i = ws(i);
    match take_while1::<_, _, Fault>(|c: u8| c != b'(' && c != b')' && !is_space(c)).parse(i) {
        Ok(r) => Ok(r),
        Err(_) => fail(i, "expected a name or a number"),
    }
}

fn text(i: &[u8]) -> Res<'_, &str> {
    let (r, a) = atom(i)?;
    match std::str::from_utf8(a) {
        Ok(s) => Ok((r, s)),
        Err(_) => fail(i, "text is not UTF-8"),
    }
}

#[inline]
fn is_delimiter(c: u8) -> bool {
    c == b'(' || c == b')' || is_space(c)
}

/// A finite number. The server's `[-]digits.digits` is read in one pass
/// (see [`super::number`]); anything else goes through the general path.
#[inline]
fn number(i: &[u8]) -> Res<'_, f64> {
    let i = ws(i);
    if let Some((v, used)) = fast_decimal(i) {
        if i.get(used).is_none_or(|&c| is_delimiter(c)) {
            return Ok((&i[used..], v));
        }
    }
    let (r, a) = atom(i)?;
    match parse_f64(a) {
        Some(v) => Ok((r, v)),
        None if is_non_finite_literal(a) => fail(i, NOT_FINITE),
        None => fail(i, "expected a finite number"),
    }
}

/// The fault of a well-formed number that is not finite (`nan`, `-nan`,
/// `inf`, `1e999`). The server prints such values when a robot's physics
/// blows up; [`sensor`] drops the one predicate that holds it.
const NOT_FINITE: &str = "a number that is not finite";

/// Whether a token is a number literal whose value is NaN or infinite.
fn is_non_finite_literal(a: &[u8]) -> bool {
    std::str::from_utf8(a)
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .is_some_and(|v| !v.is_finite())
}

/// Parses the body of a body-sensor predicate (gyro, accelerometer, joint
/// angle, foot pressure) whose name `i` follows. When one of its values is
/// not finite, the predicate alone is dropped and counted in
/// [`Perception::non_finite_predicates`], so the cycle's other percepts
/// (joints, vision, game state) are kept; any other fault is the message's.
fn sensor<'a>(
    i: &'a [u8],
    p: &mut Perception<'a>,
    body: impl FnOnce(&'a [u8], &mut Perception<'a>) -> Res<'a, ()>,
) -> Res<'a, ()> {
    match body(i, p) {
        Err(nom::Err::Error(f)) if f.what == NOT_FINITE => {
            p.non_finite_predicates += 1;
            skip_rest(i)
        }
        other => other,
    }
}

/// `[-]d+[.d*]` with at most 15 significant digits, exactly rounded
/// (Clinger's fast path), and how many bytes it took.
#[inline]
fn fast_decimal(i: &[u8]) -> Option<(f64, usize)> {
    const POW10: [f64; 16] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
    ];
    let negative = i.first() == Some(&b'-');
    let mut k = usize::from(negative);
    let mut mantissa: u64 = 0;
    let start = k;
    while let Some(&c) = i.get(k) {
        if !c.is_ascii_digit() {
            break;
        }
        if k - start == 15 {
            // more digits than the fast path holds exactly
            return None;
        }
        mantissa = mantissa * 10 + u64::from(c - b'0');
        k += 1;
    }
    let int_digits = k - start;
    if int_digits == 0 || int_digits > 15 {
        return None;
    }
    let mut frac_digits = 0;
    if i.get(k) == Some(&b'.') {
        k += 1;
        while let Some(&c) = i.get(k) {
            if !c.is_ascii_digit() || int_digits + frac_digits >= 15 {
                break;
            }
            mantissa = mantissa * 10 + u64::from(c - b'0');
            k += 1;
            frac_digits += 1;
        }
    }
    let v = mantissa as f64 / POW10[frac_digits];
    Some((if negative { -v } else { v }, k))
}

fn integer(i: &[u8]) -> Res<'_, u32> {
    let (r, a) = atom(i)?;
    match parse_u32(a) {
        Some(v) => Ok((r, v)),
        None => fail(ws(i), "expected a non-negative integer"),
    }
}

fn vector3(i: &[u8]) -> Res<'_, Vector3<f64>> {
    let (i, x) = number(i)?;
    let (i, y) = number(i)?;
    let (i, z) = number(i)?;
    Ok((i, Vector3::new(x, y, z)))
}

/// `(KEY body)`, where the key must match.
#[inline]
fn keyed<'a, T>(
    i: &'a [u8],
    key: &'static [u8],
    what: &'static str,
    body: impl FnOnce(&'a [u8]) -> Res<'a, T>,
) -> Res<'a, T> {
    let i = ws(i);
    let n = key.len();
    let matches = i.len() > n + 1
        && i[0] == b'('
        && i[1..=n].iter().zip(key).all(|(a, b)| a == b)
        && is_delimiter(i[n + 1]);
    if !matches {
        return fail(i, what);
    }
    let (r, v) = body(&i[n + 1..])?;
    let (r, ()) = close(r)?;
    Ok((r, v))
}

/// Skips to just after the ')' that closes an expression whose '(' was
/// already consumed, counting parentheses in a loop.
fn skip_rest(i: &[u8]) -> Res<'_, ()> {
    let mut depth = 1usize;
    for (k, &c) in i.iter().enumerate() {
        match c {
            b'(' => depth += 1,
            b')' => {
                depth -= 1;
                if depth == 0 {
                    return Ok((&i[k + 1..], ()));
                }
            }
            _ => {}
        }
    }
    fail(&i[i.len()..], "unbalanced parentheses")
}

/// Runs `entry` on each `(NAME ...)` until the closing ')', which it eats.
fn entries<'a>(
    mut i: &'a [u8],
    mut entry: impl FnMut(&'a [u8], &'a [u8]) -> Res<'a, ()>,
) -> Res<'a, ()> {
    loop {
        if next_is_open(i) {
            let (r, ()) = open(i)?;
            let (r, name) = atom(r)?;
            let (r, ()) = entry(r, name)?;
            i = r;
        } else {
            return close(i);
        }
    }
}

fn predicate<'a>(i: &'a [u8], p: &mut Perception<'a>) -> Res<'a, ()> {
    let (i, ()) = open(i)?;
    let (i, name) = atom(i)?;
    match name {
        b"time" => {
            let (i, t) = keyed(i, b"now", "expected (now T)", number)?;
            p.time = Some(t);
            close(i)
        }
        b"GS" => game_state(i, p),
        b"GYR" => sensor(i, p, |i, p| {
            let (i, ()) = keyed(i, b"n", "expected (n torso)", |i| {
                atom(i).map(|(r, _)| (r, ()))
            })?;
            let (i, v) = keyed(i, b"rt", "expected (rt x y z)", vector3)?;
            p.gyro = Some(v.map(f64::to_radians));
            close(i)
        }),
        b"ACC" => sensor(i, p, |i, p| {
            let (i, ()) = keyed(i, b"n", "expected (n torso)", |i| {
                atom(i).map(|(r, _)| (r, ()))
            })?;
            let (i, v) = keyed(i, b"a", "expected (a x y z)", vector3)?;
            p.accelerometer = Some(v);
            close(i)
        }),
        b"HJ" => sensor(i, p, |i, p| {
            let (i, joint) = keyed(i, b"n", "expected (n JOINT)", atom)?;
            let (i, deg) = keyed(i, b"ax", "expected (ax DEG)", number)?;
            match JointId::from_perceptor_name(joint) {
                Some(j) => p.joints[j] = Some(deg.to_radians()),
                None => p.unknown_predicates += 1,
            }
            close(i)
        }),
        b"FRP" => sensor(i, p, |i, p| {
            let (i, sensor) = keyed(i, b"n", "expected (n FOOT)", atom)?;
            let (i, center) = keyed(i, b"c", "expected (c x y z)", vector3)?;
            let (i, force) = keyed(i, b"f", "expected (f x y z)", vector3)?;
            match FootSensor::from_name(sensor) {
                Some(s) => p.foot_pressure[s.index()] = Some(FootPressure { center, force }),
                None => p.unknown_predicates += 1,
            }
            close(i)
        }),
        b"See" => see(i, p),
        b"hear" => hear(i, p),
        _ => {
            p.unknown_predicates += 1;
            skip_rest(i)
        }
    }
}

fn game_state<'a>(i: &'a [u8], p: &mut Perception<'a>) -> Res<'a, ()> {
    let mut gs = GameStateInfo::default();
    let mut unknown = 0;
    let (r, ()) = entries(i, |i, name| {
        let (i, ()) = match name {
            b"unum" => {
                let (i, n) = integer(i)?;
                if !(1..=11).contains(&n) {
                    return fail(i, "unum outside 1..11");
                }
                gs.unum = Some(n as u8);
                (i, ())
            }
            b"team" => {
                let (r, t) = atom(i)?;
                gs.side = Some(match t {
                    b"left" => Side::Left,
                    b"right" => Side::Right,
                    _ => return fail(ws(i), "team is neither left nor right"),
                });
                (r, ())
            }
            b"sl" => integer(i).map(|(r, v)| {
                gs.score_left = Some(v);
                (r, ())
            })?,
            b"sr" => integer(i).map(|(r, v)| {
                gs.score_right = Some(v);
                (r, ())
            })?,
            b"t" => number(i).map(|(r, v)| {
                gs.game_time = Some(v);
                (r, ())
            })?,
            b"pm" => text(i).map(|(r, v)| {
                gs.play_mode = Some(v);
                (r, ())
            })?,
            _ => {
                unknown += 1;
                return skip_rest(i);
            }
        };
        close(i)
    })?;
    p.unknown_predicates += unknown;
    p.game_state = Some(gs);
    Ok((r, ()))
}

fn polar(i: &[u8]) -> Res<'_, Polar> {
    keyed(i, b"pol", "expected (pol d azimuth elevation)", |i| {
        let (i, v) = vector3(i)?;
        Ok((
            i,
            Polar {
                distance: v.x,
                azimuth: v.y.to_radians(),
                elevation: v.z.to_radians(),
            },
        ))
    })
}

fn see<'a>(i: &'a [u8], p: &mut Perception<'a>) -> Res<'a, ()> {
    let mut vision = Vision::default();
    let mut unknown = 0;
    let training = &mut p.training;
    let (r, ()) = entries(i, |i, name| {
        if name == b"B" {
            let (i, pol) = polar(i)?;
            vision.ball = Some(pol);
            return close(i);
        }
        if let Some(l) = Landmark::from_name(name) {
            let (i, pol) = polar(i)?;
            vision.landmarks[l.index()] = Some(pol);
            return close(i);
        }
        match name {
            b"L" => {
                let (i, start) = polar(i)?;
                let (i, end) = polar(i)?;
                vision.lines.push(SeenLine { start, end });
                close(i)
            }
            b"P" => {
                let (i, player) = seen_player(i, &mut unknown)?;
                vision.players.push(player);
                Ok((i, ()))
            }
            b"mypos" => {
                let (i, v) = vector3(i)?;
                training.my_position = Some(v);
                close(i)
            }
            b"myorien" => {
                let (i, v) = number(i)?;
                training.my_orientation = Some(v.to_radians());
                close(i)
            }
            b"ballpos" => {
                let (i, v) = vector3(i)?;
                training.ball_position = Some(v);
                close(i)
            }
            _ => {
                unknown += 1;
                skip_rest(i)
            }
        }
    })?;
    p.unknown_predicates += unknown;
    p.vision = Some(vision);
    Ok((r, ()))
}

/// The inside of `(P (team T) (id N) (head (pol ..)) ...)`, with its ')'.
fn seen_player<'a>(i: &'a [u8], unknown: &mut u32) -> Res<'a, SeenPlayer<'a>> {
    let mut player = SeenPlayer {
        team: "",
        unum: 0,
        parts: [None; 5],
    };
    let (r, ()) = entries(i, |i, name| {
        let (i, ()) = match name {
            b"team" => text(i).map(|(r, t)| {
                player.team = t;
                (r, ())
            })?,
            b"id" => {
                let (r, n) = integer(i)?;
                player.unum = u8::try_from(n).unwrap_or(u8::MAX);
                (r, ())
            }
            _ => match BodyPart::from_name(name) {
                Some(part) => {
                    let (r, pol) = polar(i)?;
                    player.parts[part.index()] = Some(pol);
                    (r, ())
                }
                None => {
                    *unknown += 1;
                    return skip_rest(i);
                }
            },
        };
        close(i)
    })?;
    Ok((r, player))
}

/// `(hear TEAM TIME self|DIRECTION MESSAGE)`; servers before 0.7 left out
/// TEAM, which is read as an empty name.
fn hear<'a>(i: &'a [u8], p: &mut Perception<'a>) -> Res<'a, ()> {
    let (i, a) = text(i)?;
    let (i, b) = text(i)?;
    let (i, c) = text(i)?;
    let (team, time, from, message, i) = if next_is_open(i) || ws(i).first() == Some(&b')') {
        ("", a, b, c, i)
    } else {
        let (i, d) = text(i)?;
        (a, b, c, d, i)
    };
    let time = match parse_f64(time.as_bytes()) {
        Some(t) => t,
        None => return fail(i, "hear: time is not a number"),
    };
    let from = if from == "self" {
        HeardFrom::Myself
    } else {
        match parse_f64(from.as_bytes()) {
            Some(d) => HeardFrom::Direction(d.to_radians()),
            None => return fail(i, "hear: direction is neither self nor a number"),
        }
    };
    p.heard.push(Heard {
        team,
        time,
        from,
        message,
    });
    close(i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    const FIRST: &str = "(time (now 1234.84))(GS (unum 1) (team left) (sl 0) (sr 2) (t 0.00) (pm BeforeKickOff))(GYR (n torso) (rt -0.00 -0.00 90.00))(ACC (n torso) (a -0.00 -0.00 9.81))(HJ (n hj1) (ax 45.00))(HJ (n llj7) (ax -1.00))(FRP (n lf) (c 0.01 -0.02 -0.01) (f 0.10 0.20 22.50))";

    #[test]
    fn basic_predicates() {
        let p = parse(FIRST.as_bytes()).unwrap();
        assert_eq!(p.time, Some(1234.84));
        let gs = p.game_state.unwrap();
        assert_eq!(gs.unum, Some(1));
        assert_eq!(gs.side, Some(Side::Left));
        assert_eq!((gs.score_left, gs.score_right), (Some(0), Some(2)));
        assert_eq!(gs.play_mode, Some("BeforeKickOff"));
        assert_abs_diff_eq!(
            p.gyro.unwrap().z,
            std::f64::consts::FRAC_PI_2,
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(p.accelerometer.unwrap().z, 9.81);
        assert_abs_diff_eq!(
            p.joints[JointId::HeadYaw].unwrap(),
            std::f64::consts::FRAC_PI_4,
            epsilon = 1e-12
        );
        assert!(p.joints[JointId::LeftToePitch].is_some());
        assert!(p.joints[JointId::RightToePitch].is_none());
        let lf = p.foot_pressure[FootSensor::LeftFoot.index()].unwrap();
        assert_abs_diff_eq!(lf.force.z, 22.5);
        assert!(p.vision.is_none());
        assert_eq!(p.unknown_predicates, 0);
    }

    #[test]
    fn game_state_without_unum() {
        let p = parse(b"(GS (sl 0) (sr 0) (t 12.50) (pm PlayOn))").unwrap();
        let gs = p.game_state.unwrap();
        assert_eq!(gs.unum, None);
        assert_eq!(gs.side, None);
        assert_eq!(gs.game_time, Some(12.5));
        assert_eq!(gs.play_mode, Some("PlayOn"));
    }

    #[test]
    fn vision_entries() {
        let msg = b"(See (G2R (pol 30.92 -24.64 -0.99)) (F1L (pol 18.67 53.97 -5.09)) (B (pol 1.89 0.08 -57.84)) (P (team Scan) (id 1) (rlowerarm (pol 0.19 -40.18 -24.02)) (llowerarm (pol 0.19 31.43 -23.73))) (P (team Other) (id 11) (head (pol 5.00 10.00 2.00)) (lfoot (pol 5.10 9.00 -4.00))) (L (pol 1.90 0.14 -60.07) (pol 11.11 -0.05 -8.40)) (mypos -14.20 9.20 0.54) (myorien 5.15) (ballpos 0.00 0.00 0.04))";
        let p = parse(msg).unwrap();
        let v = p.vision.as_ref().unwrap();
        assert_abs_diff_eq!(v.ball.unwrap().distance, 1.89);
        assert_abs_diff_eq!(
            v.ball.unwrap().elevation,
            (-57.84f64).to_radians(),
            epsilon = 1e-12
        );
        assert!(v.landmark(Landmark::G2R).is_some());
        assert!(v.landmark(Landmark::F1L).is_some());
        assert_eq!(v.landmark_count(), 2);
        assert_eq!(v.lines.len(), 1);
        assert_eq!(v.players.len(), 2);
        assert_eq!(v.players[0].team, "Scan");
        assert_eq!(v.players[0].unum, 1);
        assert!(v.players[0].part(BodyPart::RightLowerArm).is_some());
        assert!(v.players[0].part(BodyPart::Head).is_none());
        assert_eq!(v.players[1].unum, 11);
        assert!(v.players[1].part(BodyPart::Head).is_some());
        assert_eq!(p.training.my_position, Some(Vector3::new(-14.2, 9.2, 0.54)));
        assert!(p.training.ball_position.is_some());
        assert_abs_diff_eq!(
            p.training.my_orientation.unwrap(),
            5.15f64.to_radians(),
            epsilon = 1e-12
        );
    }

    #[test]
    fn hear_self_and_direction() {
        let p = parse(b"(hear Home 12.34 self hello)(hear Away 12.36 -35.20 x1y2)").unwrap();
        assert_eq!(p.heard.len(), 2);
        assert_eq!(p.heard[0].team, "Home");
        assert_eq!(p.heard[0].from, HeardFrom::Myself);
        assert_eq!(p.heard[0].message, "hello");
        assert_eq!(p.heard[1].message, "x1y2");
        match p.heard[1].from {
            HeardFrom::Direction(d) => assert_abs_diff_eq!(d, (-35.2f64).to_radians()),
            HeardFrom::Myself => panic!("expected a direction"),
        }
        let old = parse(b"(hear 12.34 -10 msg)").unwrap();
        assert_eq!(old.heard[0].team, "");
        assert_eq!(old.heard[0].message, "msg");
    }

    #[test]
    fn unknown_predicates_are_counted_and_skipped() {
        let p = parse(b"(time (now 1.00))(XYZ (a (b (c))) 1 2)(GS (foo 1) (t 2.00) (pm PlayOn))(HJ (n zz9) (ax 1.0))").unwrap();
        assert_eq!(p.time, Some(1.0));
        assert_eq!(p.game_state.unwrap().game_time, Some(2.0));
        assert_eq!(p.unknown_predicates, 3);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let deep = "(".repeat(10_000);
        let deep_balanced = format!("(X {}{})", "(".repeat(10_000), ")".repeat(10_000));
        let cases: Vec<&[u8]> = vec![
            b"garbage ) ( (",
            b"(time (now 1e999))",
            b"(GS (t nan) (pm PlayOn))",
            b"(HJ (n hj1) (ax",
            b"\xff\xfe\x00(time (now 3.0))",
            b"(See (B (pol 1 2)))",
            b"(time (now 1.0)",
            b"(hear \xff 1.0 self m)",
            b")",
            deep.as_bytes(),
            b"(GS (unum 12))",
            b"(GS (team middle))",
        ];
        for c in cases {
            let e = parse(c);
            assert!(e.is_err(), "{:?} parsed", String::from_utf8_lossy(c));
            let e = e.unwrap_err();
            assert!(e.offset <= c.len());
        }
        // deep but balanced unknown predicate: skipped, not an error
        let p = parse(deep_balanced.as_bytes()).unwrap();
        assert_eq!(p.unknown_predicates, 1);
    }

    #[test]
    fn a_sensor_with_a_non_finite_value_is_dropped_alone() {
        let p = parse(b"(time (now 5.00))(GYR (n torso) (rt nan -nan 1.00))(ACC (n torso) (a 0.00 inf 9.81))(HJ (n hj1) (ax 12.00))(HJ (n hj2) (ax 1e999))(FRP (n lf) (c 0 0 0) (f 0 0 nan))(GS (t 3.00) (pm PlayOn))").unwrap();
        assert_eq!(p.non_finite_predicates, 4);
        assert_eq!(p.time, Some(5.0));
        assert_eq!(p.gyro, None);
        assert_eq!(p.accelerometer, None);
        assert_eq!(p.joints[JointId::HeadYaw], Some(12f64.to_radians()));
        assert_eq!(p.joints[JointId::HeadPitch], None);
        assert!(p.foot_pressure.iter().all(Option::is_none));
        assert_eq!(p.game_state.unwrap().game_time, Some(3.0));
    }

    #[test]
    fn a_sensor_with_a_word_for_a_number_still_spoils_the_message() {
        // not a number at all: the message is malformed, not a physics blow-up
        assert!(parse(b"(GYR (n torso) (rt 1 2 x))(HJ (n hj1) (ax 1.00))").is_err());
        // and a non-finite value outside the body sensors stays an error
        assert!(parse(b"(GS (t nan) (pm PlayOn))").is_err());
        // a non-finite value in an unbalanced predicate is still truncation
        assert!(parse(b"(GYR (n torso) (rt nan 0 0)").is_err());
    }

    #[test]
    fn error_offsets_point_at_the_fault() {
        let e = parse(b"(time (now 1.0))(GYR (n torso) (rt 1 2 x))").unwrap_err();
        assert_eq!(e.offset, 39);
        assert_eq!(e.what, "expected a finite number");
    }

    #[test]
    fn long_numbers_take_the_general_path() {
        // found by cargo fuzz: 20+ digits overflowed the fast path's mantissa
        let p = parse(b"(time (now 123456789012345678901234567890))").unwrap();
        assert_eq!(p.time, Some(1.2345678901234568e29));
        let p = parse(b"(time (now 0.1234567890123456789))").unwrap();
        assert_eq!(p.time, Some(0.123_456_789_012_345_68));
        assert!(parse(b"(time (now 1234567890123456789012345678901234567890e300))").is_err());
    }

    #[test]
    fn empty_and_whitespace_messages_are_empty_perceptions() {
        assert_eq!(parse(b"").unwrap(), Perception::default());
        assert_eq!(parse(b"  \n").unwrap(), Perception::default());
    }
}
