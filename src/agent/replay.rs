//! `nao3d replay DIR`: feeds `DIR/server.sexp` (one server message a line)
//! through the same parsing a live player uses and prints one JSON object a
//! line, one per message, in order.
//!
//! Each line carries the parse result and what the world model knows after
//! the message (schema of the world-model issue: camera, camera_yaw_deg,
//! torso, yaw_deg, fallen, ball, ball_vel, teammates, opponents, in the
//! team frame). `DIR/meta.json`, when present, tells the world what a live
//! player knows up front: robot type, team name, unum and side.

use std::io::{BufRead, Write};
use std::path::Path;

use serde::Serialize;

use crate::protocol::{parse, RobotType, Side};
use crate::world::{World, WorldConfig};

/// One output line.
#[derive(Debug, Serialize)]
pub struct ReplayLine<'a> {
    pub i: usize,
    pub time: Option<f64>,
    pub game_time: Option<f64>,
    pub play_mode: Option<&'a str>,
    pub side: Option<Side>,
    /// Why the message was refused, or null.
    pub parse_error: Option<String>,
    pub unknown_predicates: u32,
    /// Head-centre (camera) position, team frame, m.
    pub camera: Option<[f64; 3]>,
    /// Heading of the head's forward axis, team frame, degrees.
    pub camera_yaw_deg: Option<f64>,
    /// Torso centre, team frame, m.
    pub torso: Option<[f64; 3]>,
    /// Heading of the torso's forward axis, degrees.
    pub yaw_deg: Option<f64>,
    pub fallen: bool,
    /// upright, fallen_front, fallen_back, fallen_side.
    pub fall_state: crate::world::body::FallState,
    /// Head centre over the ground, m.
    pub head_height: f64,
    pub ball: Option<[f64; 3]>,
    pub ball_vel: Option<[f64; 2]>,
    /// Where the rolling ball stops, and in how many seconds.
    pub ball_stop: Option<[f64; 3]>,
    pub ball_age: Option<f64>,
    pub teammates: Vec<PlayerOut>,
    pub opponents: Vec<PlayerOut>,
    /// The play mode in our terms (`our_kick_off`, ...).
    pub our_play_mode: Option<&'static str>,
    /// Whether this message had vision and how many landmarks + lines.
    pub vision: bool,
    pub marks: usize,
    /// Distance (m) and angle (deg) the last vision solve moved the camera
    /// from its prediction.
    pub innovation: Option<[f64; 2]>,
    /// The vision's calibration offset estimated so far (team frame, m)
    /// and the own-limb sightings behind it (`world::vision_offset`).
    pub vision_offset: [f64; 3],
    pub vision_offset_sightings: usize,
}

/// A player in a replay line.
#[derive(Debug, Serialize)]
pub struct PlayerOut {
    pub unum: u8,
    pub pos: [f64; 2],
    pub vel: [f64; 2],
    pub fallen: bool,
}

/// What a replay folder's `meta.json` says (all optional).
#[derive(Debug, Default, serde::Deserialize)]
struct Meta {
    robot_type: Option<u8>,
    team: Option<String>,
    unum: Option<u8>,
    side: Option<Side>,
}

fn world_config(dir: &Path) -> WorldConfig {
    let meta: Meta = std::fs::read_to_string(dir.join("meta.json"))
        .ok()
        .and_then(|t| match serde_json::from_str(&t) {
            Ok(m) => Some(m),
            Err(e) => {
                tracing::warn!("{}: meta.json: {e}", dir.display());
                None
            }
        })
        .unwrap_or_default();
    WorldConfig {
        robot_type: meta.robot_type.and_then(RobotType::new),
        team_name: meta.team,
        unum: meta.unum,
        side: meta.side,
    }
}

fn round(x: f64, digits: i32) -> f64 {
    let m = 10f64.powi(digits);
    (x * m).round() / m
}

fn v3(v: nalgebra::Vector3<f64>) -> [f64; 3] {
    [round(v.x, 4), round(v.y, 4), round(v.z, 4)]
}

/// Totals of a replay.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReplaySummary {
    pub messages: usize,
    pub parse_errors: usize,
    pub unknown_predicates: u64,
    /// Body-sensor predicates dropped for a non-finite value.
    pub non_finite_predicates: u64,
}

/// Replays `dir/server.sexp`, writing JSON lines to `out`.
pub fn replay(dir: &Path, out: &mut impl Write) -> std::io::Result<ReplaySummary> {
    let path = dir.join("server.sexp");
    let file = std::fs::File::open(&path)
        .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display())))?;
    let mut reader = std::io::BufReader::new(file);
    let mut line = Vec::with_capacity(4096);
    let mut summary = ReplaySummary::default();
    let mut play_mode = String::new();
    let mut side = None;
    let mut game_time = None;
    let mut world = World::new(world_config(dir));
    // What the agent answered (the probes' recordings have it): a live
    // player knows its own beams, so replay tells the world about them.
    let answers: Vec<String> = std::fs::read_to_string(dir.join("agent.sexp"))
        .map(|t| t.lines().map(str::to_owned).collect())
        .unwrap_or_default();
    loop {
        line.clear();
        if reader.read_until(b'\n', &mut line)? == 0 {
            break;
        }
        let msg = line.strip_suffix(b"\n").unwrap_or(&line);
        let msg = msg.strip_suffix(b"\r").unwrap_or(msg);
        let i = summary.messages;
        summary.messages += 1;
        let (time, parse_error, unknown) = match parse(msg) {
            Ok(p) => {
                if let Some(gs) = &p.game_state {
                    if let Some(pm) = gs.play_mode {
                        play_mode.clear();
                        play_mode.push_str(pm);
                    }
                    side = gs.side.or(side);
                    game_time = gs.game_time.or(game_time);
                }
                summary.unknown_predicates += u64::from(p.unknown_predicates);
                summary.non_finite_predicates += u64::from(p.non_finite_predicates);
                world.update(&p);
                if let Some((x, y, r)) = answers.get(i).and_then(|a| beam_of(a)) {
                    world.beamed(x, y, r);
                }
                (p.time, None, p.unknown_predicates)
            }
            Err(e) => {
                summary.parse_errors += 1;
                (None, Some(e.to_string()), 0)
            }
        };
        let record = ReplayLine {
            i,
            time,
            game_time,
            play_mode: (!play_mode.is_empty()).then_some(play_mode.as_str()),
            side: side.or(world.game.side),
            parse_error,
            unknown_predicates: unknown,
            camera: world.camera_position().map(v3),
            camera_yaw_deg: world.camera_heading().map(|h| round(h.to_degrees(), 3)),
            torso: world.torso_position().map(v3),
            yaw_deg: world.torso_heading().map(|h| round(h.to_degrees(), 3)),
            fallen: world.fallen,
            fall_state: world.fall_state(),
            head_height: round(world.head_height, 4),
            ball: world.ball.position().map(v3),
            ball_vel: world
                .ball
                .velocity()
                .map(|v| [round(v.x, 3), round(v.y, 3)]),
            ball_stop: world
                .ball
                .stop()
                .map(|(p, t)| [round(p.x, 3), round(p.y, 3), round(t, 3)]),
            ball_age: world
                .time
                .and_then(|t| world.ball.time_since_seen(t))
                .map(|a| round(a, 3)),
            teammates: players(&world, true),
            opponents: players(&world, false),
            our_play_mode: world.game.play_mode().map(|m| m.name()),
            vision: world.had_vision,
            marks: world.marks,
            vision_offset: {
                let e = world.vision_offset.offset();
                [round(e.x, 5), round(e.y, 5), round(e.z, 5)]
            },
            vision_offset_sightings: world.vision_offset.sightings().0,
            innovation: world
                .localizer
                .innovation
                .filter(|_| world.had_vision && world.localizer.seen_this_cycle)
                .map(|(d, a)| [round(d, 4), round(a.to_degrees(), 3)]),
        };
        serde_json::to_writer(&mut *out, &record)?;
        out.write_all(b"\n")?;
    }
    Ok(summary)
}

fn players(world: &World, teammates: bool) -> Vec<PlayerOut> {
    world
        .players
        .list
        .iter()
        .filter(|p| p.teammate == teammates)
        .map(|p| PlayerOut {
            unum: p.unum,
            pos: [round(p.pos.x, 3), round(p.pos.y, 3)],
            vel: [round(p.vel.x, 3), round(p.vel.y, 3)],
            fallen: p.fallen,
        })
        .collect()
}

/// The `(beam x y rot)` in an agent's answer, if any.
fn beam_of(answer: &str) -> Option<(f64, f64, f64)> {
    let start = answer.find("(beam ")? + 6;
    let rest = &answer[start..];
    let body = &rest[..rest.find(')')?];
    let mut it = body.split_ascii_whitespace().map(str::parse::<f64>);
    match (it.next(), it.next(), it.next()) {
        (Some(Ok(x)), Some(Ok(y)), Some(Ok(r))) => Some((x, y, r)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn beams_in_answers() {
        assert_eq!(
            super::beam_of("(beam -10 5 45)(he1 1)(syn)"),
            Some((-10.0, 5.0, 45.0))
        );
        assert_eq!(super::beam_of("(he1 1)(syn)"), None);
        assert_eq!(super::beam_of("(beam 1 x 2)"), None);
        assert_eq!(super::beam_of("(beam 1 2"), None);
    }
}
