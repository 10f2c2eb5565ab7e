//! `nao3d monitor`: the monitor's ground truth, one line an update, from a
//! live server (optionally sending trainer commands first, optionally
//! recording the raw stream) or from a recorded stream file (one message a
//! line, as `--record` writes and tests/fixtures/monitor holds). The Rust
//! counterpart of shared/tools/monitor_truth.py.

use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Args;
use futures_util::{SinkExt, StreamExt};
use tracing::{error, warn};

use super::monitor::{MonitorState, Snapshot};
use crate::agent::connection::codec;
use crate::protocol::Side;

#[derive(Debug, Args)]
pub struct MonitorArgs {
    /// Server host.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// Monitor port.
    #[arg(long, default_value_t = 3200)]
    pub port: u16,
    /// A trainer command to send after connecting (repeatable), e.g.
    /// '(kickOff Left)'.
    #[arg(long)]
    pub send: Vec<String>,
    /// Stop after this many wall seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Stop after this many updates.
    #[arg(long)]
    pub updates: Option<u64>,
    /// Write every raw message, one a line, to this file.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Read a recorded stream instead of a server.
    #[arg(long)]
    pub replay: Option<PathBuf>,
    /// One JSON object a line instead of text.
    #[arg(long)]
    pub json: bool,
}

fn side_letter(s: Option<Side>) -> char {
    match s {
        Some(Side::Left) => 'L',
        Some(Side::Right) => 'R',
        None => '?',
    }
}

/// One text line for an update.
pub fn format_line(s: &Snapshot) -> String {
    let pm = s.play_mode.map_or("?", |m| m.name());
    let ball = s.ball.map_or("None".to_owned(), |b| {
        format!("{:.3},{:.3},{:.3}", b.x, b.y, b.z)
    });
    let mut line = format!(
        "t={:.2} pm={pm} score={}:{} ball={ball}",
        s.time, s.score.left, s.score.right
    );
    for a in &s.agents {
        let unum = a.unum.map_or("#".to_owned(), |u| u.to_string());
        line.push_str(&format!(
            " {}{unum}={:.3},{:.3},{:.3}@{:.0}",
            side_letter(a.side),
            a.position.x,
            a.position.y,
            a.position.z,
            a.yaw.to_degrees()
        ));
    }
    for f in &s.new_fouls {
        line.push_str(&format!(
            " foul={:?}:{}{}",
            f.kind,
            side_letter(f.side),
            f.unum
        ));
    }
    line
}

/// The update as JSON.
pub fn to_json(s: &Snapshot) -> serde_json::Value {
    serde_json::json!({
        "time": s.time,
        "play_mode": s.play_mode.map(|m| m.name()),
        "score": s.score,
        "ball": s.ball.map(|b| [b.x, b.y, b.z]),
        "agents": s.agents.iter().map(|a| serde_json::json!({
            "side": a.side.map(|s| side_letter(Some(s)).to_string()),
            "unum": a.unum,
            "type": a.robot_type,
            "pos": [a.position.x, a.position.y, a.position.z],
            "yaw_deg": a.yaw.to_degrees(),
            "up_z": a.up.z,
        })).collect::<Vec<_>>(),
        "fouls": s.new_fouls,
    })
}

fn print(out: &mut impl Write, s: &Snapshot, json: bool) -> std::io::Result<()> {
    if json {
        writeln!(out, "{}", to_json(s))
    } else {
        writeln!(out, "{}", format_line(s))
    }
}

pub fn run_monitor(a: MonitorArgs) -> ExitCode {
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    if let Some(path) = &a.replay {
        let file = match std::fs::File::open(path) {
            Ok(f) => f,
            Err(e) => {
                error!("{}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        };
        let mut state = MonitorState::new();
        for (i, line) in std::io::BufReader::new(file).split(b'\n').enumerate() {
            let Ok(line) = line else { break };
            match state.apply(&line) {
                Ok(s) => {
                    if print(&mut out, &s, a.json).is_err() {
                        return ExitCode::FAILURE;
                    }
                }
                Err(e) => warn!("{}:{}: {e}", path.display(), i + 1),
            }
        }
        return ExitCode::SUCCESS;
    }
    let Some(rt) = super::cli::runtime() else {
        return ExitCode::FAILURE;
    };
    match rt.block_on(live(&a, &mut out)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            error!("{e}");
            ExitCode::FAILURE
        }
    }
}

/// Reads the live stream itself (not through [`super::monitor::Monitor`]),
/// so that `--record` keeps the raw bytes.
async fn live(a: &MonitorArgs, out: &mut impl Write) -> Result<(), String> {
    let addr = format!("{}:{}", a.host, a.port);
    let stream = tokio::net::TcpStream::connect(&addr)
        .await
        .map_err(|e| format!("cannot connect to {addr}: {e}"))?;
    let mut framed = tokio_util::codec::Framed::new(stream, codec());
    for c in &a.send {
        framed
            .send(bytes::Bytes::from(c.clone()))
            .await
            .map_err(|e| e.to_string())?;
    }
    let mut record = match &a.record {
        Some(p) => Some(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?,
        )),
        None => None,
    };
    let started = Instant::now();
    let limit = a.duration.map(Duration::from_secs_f64);
    let mut state = MonitorState::new();
    let mut n = 0u64;
    while let Some(frame) = framed.next().await {
        let frame = frame.map_err(|e| e.to_string())?;
        if let Some(r) = record.as_mut() {
            let ok = r.write_all(&frame).and_then(|_| r.write_all(b"\n"));
            ok.map_err(|e| format!("recording: {e}"))?;
        }
        match state.apply(&frame) {
            Ok(s) => print(out, &s, a.json).map_err(|e| e.to_string())?,
            Err(e) => warn!("skipped a monitor message: {e}"),
        }
        n += 1;
        if a.updates.is_some_and(|u| n >= u) || limit.is_some_and(|l| started.elapsed() > l) {
            break;
        }
    }
    if let Some(mut r) = record {
        r.flush().map_err(|e| e.to_string())?;
    }
    out.flush().map_err(|e| e.to_string())
}
