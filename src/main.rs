//! The `nao3d` command: a player, and the tools around the team.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use tracing::error;

use nao3d::agent::brain::Brain;
use nao3d::agent::player::{self, PlayerConfig};
use nao3d::protocol::RobotType;
use nao3d::skills::kick::KickOrder;
use nao3d::skills::walk::WalkCommand;
use nao3d::strategy::Order;

#[derive(Parser)]
#[command(
    name = "nao3d",
    version,
    about = "A RoboCup 3D Simulation League team for rcssserver3d"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Play as one NAO on a server.
    Player {
        /// Server host.
        #[arg(long, default_value = "127.0.0.1")]
        host: String,
        /// Server agent port.
        #[arg(long, default_value_t = 3100)]
        port: u16,
        /// Team name (at most 15 characters of letters, digits, '_' or '-').
        #[arg(long, default_value = "nao3d")]
        team: String,
        /// Uniform number, 1..=11 (1 is the goalie).
        #[arg(long, value_parser = clap::value_parser!(u8).range(1..=11))]
        unum: u8,
        /// Robot type, 0..=4.
        #[arg(long = "type", value_parser = clap::value_parser!(u8).range(0..=4), default_value_t = 0)]
        robot_type: u8,
        /// Sync mode: end every reply with (syn) (for trials and benches).
        #[arg(long)]
        sync: bool,
        /// Skill testing: walk with this constant command whenever beaming
        /// is not allowed, instead of playing: "FORWARD,LEFT,TURN" in m/s,
        /// m/s, deg/s.
        #[arg(long, value_name = "FWD,LEFT,TURN", value_parser = parse_walk_command)]
        scripted_walk: Option<WalkCommand>,
        /// Skill testing: approach the ball and kick it whenever beaming is
        /// not allowed: "long" or "pass:DIST" (m), optionally "@DEG" for
        /// the direction in the team frame (default 0, toward the
        /// opponent goal), e.g. "pass:5@45".
        #[arg(long, value_name = "long|pass:DIST[@DEG]", value_parser = KickOrder::parse, conflicts_with = "scripted_walk")]
        scripted_kick: Option<KickOrder>,
        /// Folder with the data files (params/, formations/, motions/,
        /// setplays/).
        #[arg(long, default_value = ".")]
        data: PathBuf,
    },
    /// Feed DIR/server.sexp through protocol and world; one JSON line a message.
    Replay {
        /// A recording folder with server.sexp.
        dir: PathBuf,
    },
    /// Validate data files (params, motions, formations, setplays) or a
    /// whole data folder, as the player reads them; prints
    /// `file:line: what is wrong` and exits 1 on any error.
    Check {
        /// The files to check; a folder with params/ in it is a whole data
        /// folder, any other folder is checked file by file.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Score a parameter set by trials on local servers.
    Trial(nao3d::trainer::cli::TrialArgs),
    /// Measure a skill on local servers.
    Bench(nao3d::trainer::cli::BenchArgs),
    /// Referee a match on a running server (kick-offs, score, fouls).
    Referee(nao3d::trainer::cli::RefereeArgs),
    /// Print the monitor's ground truth (ball, play mode, torsos) or record it.
    Monitor(nao3d::trainer::cli::MonitorArgs),
}

fn parse_walk_command(text: &str) -> Result<WalkCommand, String> {
    let v: Vec<f64> = text
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("{x:?}: {e}")))
        .collect::<Result<_, _>>()?;
    match v[..] {
        [forward, left, turn_deg] if v.iter().all(|x| x.is_finite()) => Ok(WalkCommand {
            forward,
            left,
            turn: turn_deg.to_radians(),
        }),
        _ => Err("expected three finite numbers: FORWARD,LEFT,TURN".to_owned()),
    }
}

fn init_logging() {
    use tracing_subscriber::EnvFilter;
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(false)
        .init();
}

/// A player's brain with every data file of `data` (params/, formations/,
/// motions/, setplays/; the trainer's fielded players load the same
/// `PlayerData`); the first bad file stops start-up with its `file:line:`
/// message.
fn load_brain(
    robot_type: RobotType,
    unum: u8,
    team: &str,
    data: &std::path::Path,
) -> Result<Brain, String> {
    let data = nao3d::agent::data::PlayerData::load(data)?;
    // By name order the high-level kick-off comes first and wins the
    // triggers it shares with the mixed-level one.
    tracing::info!(
        setplays = ?data
            .setplays
            .iter()
            .map(|b| (b.setplay.name.as_str(), b.options.as_slice()))
            .collect::<Vec<_>>(),
        "setplays loaded"
    );
    Ok(data.brain(robot_type, unum, team))
}

fn valid_team_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 15
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

fn main() -> ExitCode {
    init_logging();
    let cli = Cli::parse();
    match cli.command {
        Command::Player {
            host,
            port,
            team,
            unum,
            robot_type,
            sync,
            data,
            scripted_walk,
            scripted_kick,
        } => {
            if !valid_team_name(&team) {
                error!("--team {team:?}: use 1-15 letters, digits, '_' or '-'");
                return ExitCode::from(2);
            }
            let Some(robot_type) = RobotType::new(robot_type) else {
                return ExitCode::from(2);
            };
            let mut brain = match load_brain(robot_type, unum, &team, &data) {
                Ok(b) => b,
                Err(e) => {
                    error!("{e}");
                    return ExitCode::from(2);
                }
            };
            if let Some(c) = scripted_walk {
                brain.set_order(Order::Walk(c));
            }
            if let Some(k) = scripted_kick {
                brain.set_order(Order::Kick(k));
            }
            let config = PlayerConfig {
                host,
                port,
                team,
                unum,
                robot_type,
                sync,
                action_delay: 0,
            };
            let runtime = match tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
            {
                Ok(r) => r,
                Err(e) => {
                    error!("cannot start the runtime: {e}");
                    return ExitCode::FAILURE;
                }
            };
            match runtime.block_on(player::run(config, brain)) {
                // The server ending the game is a normal end of a player, but
                // a lost connection is still reported as one.
                Ok(stats) => {
                    tracing::info!(?stats, "disconnected");
                    ExitCode::from(3)
                }
                Err(e) => {
                    error!("player stopped: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Command::Check { files } => {
            let mut failed = false;
            for file in &files {
                match nao3d::agent::check::check_file(file) {
                    Ok(report) => {
                        eprintln!("{}: ok, {}", file.display(), report.summary);
                        for note in &report.notes {
                            eprintln!("{}: note: {note}", file.display());
                        }
                    }
                    Err(diagnostics) => {
                        failed = true;
                        for d in &diagnostics {
                            eprintln!("{d}");
                        }
                    }
                }
            }
            if failed {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            }
        }
        Command::Trial(a) => nao3d::trainer::cli::run_trial(a),
        Command::Bench(a) => nao3d::trainer::cli::run_bench(a),
        Command::Referee(a) => nao3d::trainer::cli::run_referee(a),
        Command::Monitor(a) => nao3d::trainer::cli::run_monitor(a),
        Command::Replay { dir } => {
            let stdout = std::io::stdout();
            let mut out = std::io::BufWriter::new(stdout.lock());
            match nao3d::agent::replay::replay(&dir, &mut out) {
                Ok(summary) => {
                    eprintln!(
                        "replay: {} messages, {} parse errors, {} unknown predicates, {} non-finite sensors dropped",
                        summary.messages,
                        summary.parse_errors,
                        summary.unknown_predicates,
                        summary.non_finite_predicates
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    error!("replay: {e}");
                    ExitCode::FAILURE
                }
            }
        }
    }
}
