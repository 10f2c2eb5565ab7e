//! `nao3d referee`: referees a match on a running server through the
//! monitor port. The server applies the rules itself (protocol.md §8) but
//! does not kick off on its own (`AutomaticKickOff` is false): the referee
//! sends `(kickOff Left)` once both teams are on the field, and
//! `(kickOff Right)` when the second half waits in `BeforeKickOff` (the
//! server switches to it at 300 s). Kick-offs after goals the server does
//! itself. At `GameOver` (600 s) it prints the score, the goals and the
//! fouls.
//!
//! The server repeats a foul while it holds the player (a new index each
//! cycle, protocol.md §9); repeats of one foul within a second are merged
//! into one event here.

use std::io::Write;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Args;
use serde::Serialize;
use tracing::{error, info};

use super::monitor::{Foul, FoulKind, Monitor, MonitorError, PlayMode, Score, TrainerCommand};
use crate::protocol::Side;

#[derive(Debug, Args)]
pub struct RefereeArgs {
    /// Server host.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// Monitor port.
    #[arg(long, default_value_t = 3200)]
    pub port: u16,
    /// Wall seconds the line-up must stay unchanged before a kick-off.
    #[arg(long, default_value_t = 3.0)]
    pub settle: f64,
    /// One JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

/// One foul event (repeats merged).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FoulEvent {
    pub kind: FoulKind,
    pub side: Option<Side>,
    pub unum: u8,
    /// Game time of its first report.
    pub time: f64,
    /// Reports merged into it.
    pub reports: u32,
}

/// Merges a foul into the log: a repeat of the same kind against the same
/// player within a second of its last report is the same event.
pub fn log_foul(log: &mut Vec<(FoulEvent, f64)>, f: &Foul) {
    if let Some((e, last)) = log
        .iter_mut()
        .rev()
        .find(|(e, _)| e.kind == f.kind && e.side == f.side && e.unum == f.unum)
    {
        if (f.time - *last).abs() <= 1.0 {
            e.reports += 1;
            *last = f.time;
            return;
        }
    }
    log.push((
        FoulEvent {
            kind: f.kind,
            side: f.side,
            unum: f.unum,
            time: f.time,
            reports: 1,
        },
        f.time,
    ));
}

/// A goal: who scored, when, the score after it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GoalEvent {
    pub side: Side,
    pub half: Option<u8>,
    pub time: f64,
    pub score: Score,
}

/// What the referee saw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatchReport {
    pub team_left: Option<String>,
    pub team_right: Option<String>,
    pub score: Score,
    pub goals: Vec<GoalEvent>,
    pub fouls: Vec<FoulEvent>,
    pub kick_offs_sent: u32,
    /// Whether the game reached GameOver (else the stream ended first).
    pub finished: bool,
}

/// Referees until GameOver or the end of the stream.
pub async fn referee(monitor: &mut Monitor, settle: Duration) -> Result<MatchReport, MonitorError> {
    let mut report = MatchReport {
        team_left: None,
        team_right: None,
        score: Score::default(),
        goals: Vec::new(),
        fouls: Vec::new(),
        kick_offs_sent: 0,
        finished: false,
    };
    let mut fouls: Vec<(FoulEvent, f64)> = Vec::new();
    let mut lineup = (0usize, 0usize);
    let mut lineup_since = Instant::now();
    // the half whose kick-off we sent
    let mut kicked_off_half: Option<u8> = None;
    loop {
        let s = match monitor.next().await {
            Ok(s) => s,
            Err(MonitorError::Closed) => break,
            Err(e) => return Err(e),
        };
        for f in &s.new_fouls {
            log_foul(&mut fouls, f);
        }
        report.team_left = s.team_left.clone();
        report.team_right = s.team_right.clone();
        if s.score.left > report.score.left {
            report.goals.push(GoalEvent {
                side: Side::Left,
                half: s.half,
                time: s.time,
                score: s.score,
            });
        }
        if s.score.right > report.score.right {
            report.goals.push(GoalEvent {
                side: Side::Right,
                half: s.half,
                time: s.time,
                score: s.score,
            });
        }
        report.score = s.score;
        let count = |side| s.agents.iter().filter(|a| a.side == Some(side)).count();
        let now = (count(Side::Left), count(Side::Right));
        if now != lineup {
            lineup = now;
            lineup_since = Instant::now();
        }
        match s.play_mode {
            Some(PlayMode::GameOver) => {
                report.finished = true;
                break;
            }
            Some(PlayMode::BeforeKickOff) => {
                let half = s.half.unwrap_or(1);
                let ready = lineup.0 > 0 && lineup.1 > 0 && lineup_since.elapsed() >= settle;
                if ready && kicked_off_half != Some(half) {
                    let side = if half >= 2 { Side::Right } else { Side::Left };
                    info!(half, ?side, left = lineup.0, right = lineup.1, "kick-off");
                    monitor.send(&[TrainerCommand::KickOff(Some(side))])?;
                    kicked_off_half = Some(half);
                    report.kick_offs_sent += 1;
                }
            }
            _ => {}
        }
    }
    report.fouls = fouls.into_iter().map(|(e, _)| e).collect();
    Ok(report)
}

fn side_name(s: Option<Side>) -> &'static str {
    match s {
        Some(Side::Left) => "left",
        Some(Side::Right) => "right",
        None => "?",
    }
}

pub fn write_report(out: &mut impl Write, r: &MatchReport) -> std::io::Result<()> {
    writeln!(
        out,
        "{} {} : {} {}{}",
        r.team_left.as_deref().unwrap_or("left"),
        r.score.left,
        r.score.right,
        r.team_right.as_deref().unwrap_or("right"),
        if r.finished {
            ""
        } else {
            "  (the stream ended before GameOver)"
        }
    )?;
    for g in &r.goals {
        writeln!(
            out,
            "  goal {:<5} half {} at {:>6.2} s  ({}:{})",
            side_name(Some(g.side)),
            g.half.unwrap_or(0),
            g.time,
            g.score.left,
            g.score.right
        )?;
    }
    writeln!(out, "fouls: {}", r.fouls.len())?;
    for f in &r.fouls {
        writeln!(
            out,
            "  {:>6.2} s  {:<6} {:>2}  {:?}",
            f.time,
            side_name(f.side),
            f.unum,
            f.kind
        )?;
    }
    Ok(())
}

pub fn run_referee(a: RefereeArgs) -> ExitCode {
    let Some(rt) = super::cli::runtime() else {
        return ExitCode::FAILURE;
    };
    let settle = Duration::from_secs_f64(a.settle.max(0.0));
    let result = rt.block_on(async {
        let mut m = Monitor::connect(&a.host, a.port).await?;
        referee(&mut m, settle).await
    });
    match result {
        Ok(r) => {
            let out = std::io::stdout();
            let mut out = out.lock();
            let w = if a.json {
                serde_json::to_writer(&mut out, &r)
                    .map_err(std::io::Error::other)
                    .and_then(|_| writeln!(out))
            } else {
                write_report(&mut out, &r)
            };
            if w.is_err() {
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            error!("{e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn foul(index: u32, time: f64, unum: u8) -> Foul {
        Foul {
            index,
            kind: FoulKind::Touching,
            side: Some(Side::Left),
            unum,
            time,
        }
    }

    #[test]
    fn repeats_of_a_foul_merge_into_one_event() {
        let mut log = Vec::new();
        for (i, t) in [2.24, 2.26, 2.28, 2.30].iter().enumerate() {
            log_foul(&mut log, &foul(i as u32, *t, 7));
        }
        log_foul(&mut log, &foul(9, 2.30, 8));
        log_foul(&mut log, &foul(10, 40.0, 7));
        let events: Vec<_> = log
            .iter()
            .map(|(e, _)| (e.unum, e.time, e.reports))
            .collect();
        assert_eq!(events, vec![(7, 2.24, 4), (8, 2.30, 1), (7, 40.0, 1)]);
    }
}
