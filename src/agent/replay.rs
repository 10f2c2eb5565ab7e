//! `nao3d replay DIR`: feeds `DIR/server.sexp` (one server message a line)
//! through the same parsing a live player uses and prints one JSON object a
//! line, one per message, in order.

use std::io::{BufRead, Write};
use std::path::Path;

use serde::Serialize;

use crate::protocol::{parse, Side};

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
}

/// Totals of a replay.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReplaySummary {
    pub messages: usize,
    pub parse_errors: usize,
    pub unknown_predicates: u64,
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
            side,
            parse_error,
            unknown_predicates: unknown,
        };
        serde_json::to_writer(&mut *out, &record)?;
        out.write_all(b"\n")?;
    }
    Ok(summary)
}
