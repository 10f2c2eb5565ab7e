//! The trainer's commands: `nao3d trial`, `nao3d bench`, `nao3d referee`,
//! `nao3d monitor`. `main.rs` only dispatches here.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use tracing::error;

use super::bench;
use super::players::PlayerData;
use super::referee;
use super::report::Summary;
use super::trial::{run_kickoff_trials, TrialResult, TrialRun, TrialSpec};
use super::{monitor_cmd, plot};

/// The thesis's declaration (listing 3.1), used when `--declaration` is
/// not given.
pub const DEFAULT_DECLARATION: &str = include_str!("default-declaration.xml");

#[derive(Debug, Args)]
pub struct TrialArgs {
    #[command(subcommand)]
    pub what: TrialKind,
}

#[derive(Debug, Subcommand)]
pub enum TrialKind {
    /// Score a kick-off setplay definition by N attempts (eq. 4.2).
    Kickoff(KickoffArgs),
    /// Score a walk parameter set: metres walked forward in S seconds from
    /// standing, less a penalty for a fall.
    Walk(super::walk_bench::WalkTrialArgs),
}

#[derive(Debug, Args)]
pub struct KickoffArgs {
    /// The parameter set (a SetplayDefinition file).
    #[arg(long)]
    pub definition: PathBuf,
    /// The SetplayDeclaration (reward parameters, players, command, time);
    /// default: the thesis's listing 3.1.
    #[arg(long)]
    pub declaration: Option<PathBuf>,
    /// Attempts.
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    /// Local servers to spread the attempts over.
    #[arg(long, default_value_t = 1)]
    pub servers: usize,
    #[command(flatten)]
    pub common: CommonArgs,
    /// Opponents' command line (run through sh -c; {host} {port} {team}
    /// {unum} {type} are replaced); default: our own player.
    #[arg(long)]
    pub opponent: Option<String>,
    /// Our team name.
    #[arg(long, default_value = "nao3d")]
    pub team: String,
    /// Draw the fitness histogram into this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Override the declaration's MaxTime (game seconds).
    #[arg(long)]
    pub max_time: Option<f64>,
}

/// Options every trainer command shares.
#[derive(Debug, Args, Clone)]
pub struct CommonArgs {
    /// One JSON document on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Folder with the players' data files (params/, formations/).
    #[arg(long, default_value = ".")]
    pub data: PathBuf,
    /// The rcssserver3d binary (default: rcssserver3d on the PATH).
    #[arg(long)]
    pub server_binary: Option<PathBuf>,
    /// Seconds between monitor updates (the server's $monitorStep, 0.04 by
    /// default, 0.02..1): larger is cheaper but samples the ball coarser;
    /// 0.02 sees every physics step (a kick's contact, say).
    #[arg(long, value_parser = monitor_step)]
    pub monitor_step: Option<f64>,
    /// Cycles the bench player's actions are held back before they go out
    /// (0..=3): how a skill copes with the server applying them late (in
    /// sync mode it can run a cycle late, docs/BENCHMARKS.md, issue 7).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u8).range(0..=3))]
    pub action_delay: u8,
}

/// `--monitor-step`'s value: within 0.02..1 s (a physics step at most
/// once a cycle, at least once a second).
fn monitor_step(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.02..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("{s}: must be within 0.02..1 s")),
    }
}

/// A current-thread runtime (as the player uses), or `None` after logging
/// why not.
pub fn runtime() -> Option<tokio::runtime::Runtime> {
    match tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
    {
        Ok(r) => Some(r),
        Err(e) => {
            error!("cannot start the runtime: {e}");
            None
        }
    }
}

/// A progress bar on stderr for `n` steps (hidden when stderr is no
/// terminal).
pub fn progress(n: usize, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(n as u64);
    let style = indicatif::ProgressStyle::with_template(
        "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} ({eta} left) {msg}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar.set_prefix(what.to_owned());
    bar
}

pub fn run_trial(args: TrialArgs) -> ExitCode {
    match args.what {
        TrialKind::Kickoff(a) => run_kickoff(a),
        TrialKind::Walk(a) => super::walk_bench::run_walk_trial(a),
    }
}

fn load_kickoff_spec(a: &KickoffArgs) -> Result<TrialSpec, String> {
    let mut spec = TrialSpec::kickoff_files(
        a.declaration.as_deref(),
        DEFAULT_DECLARATION,
        &a.definition,
        &a.common.data,
        &a.team,
        a.opponent.as_deref(),
    )?;
    if let Some(t) = a.max_time {
        if !(t > 0.0 && t.is_finite()) {
            return Err("--max-time must be positive".into());
        }
        spec.max_time = t;
    }
    spec.server.binary = a.common.server_binary.clone();
    spec.server.monitor_step = a.common.monitor_step;
    Ok(spec)
}

fn run_kickoff(a: KickoffArgs) -> ExitCode {
    let spec = match load_kickoff_spec(&a) {
        Ok(s) => s,
        Err(e) => {
            error!("{e}");
            return ExitCode::from(2);
        }
    };
    let data = match PlayerData::load(&a.common.data) {
        Ok(d) => d,
        Err(e) => {
            error!("{e}");
            return ExitCode::from(2);
        }
    };
    let Some(rt) = runtime() else {
        return ExitCode::FAILURE;
    };
    let brains = spec.brains(data);
    let bar = progress(a.trials, "kick-off");
    let on_result = |r: &TrialResult| {
        bar.inc(1);
        bar.set_message(format!("last f={:.3}", r.fitness));
    };
    let run = rt.block_on(run_kickoff_trials(
        &spec, &brains, a.trials, a.servers, &on_result,
    ));
    bar.finish_and_clear();
    let run = match run {
        Ok(r) => r,
        Err(e) => {
            error!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let fitness: Vec<f64> = run.trials.iter().map(|t| t.fitness).collect();
    let summary = Summary::of(&fitness, 10);
    if let Some(path) = &a.plot {
        if let Err(e) = plot::histogram_png(
            path,
            &summary,
            &format!("{} ({} trials)", run.name, run.trials.len()),
        ) {
            error!("{}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    let out = std::io::stdout();
    let mut out = out.lock();
    let written = if a.common.json {
        write_json(&mut out, &run, &summary)
    } else {
        write_table(&mut out, &run, &summary)
    };
    if let Err(e) = written {
        error!("stdout: {e}");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

fn write_json(out: &mut impl Write, run: &TrialRun, summary: &Summary) -> std::io::Result<()> {
    let per_trial = if run.trials.is_empty() {
        0.0
    } else {
        (run.wall_seconds - run.startup_seconds) / run.trials.len() as f64
    };
    let doc = serde_json::json!({
        "name": run.name,
        "setplay": run.setplay,
        "servers": run.servers,
        "wall_seconds": run.wall_seconds,
        "startup_seconds": run.startup_seconds,
        "seconds_per_trial": per_trial,
        "fitness": summary,
        "trials": run.trials,
    });
    serde_json::to_writer(&mut *out, &doc)?;
    writeln!(out)
}

fn write_table(out: &mut impl Write, run: &TrialRun, summary: &Summary) -> std::io::Result<()> {
    writeln!(
        out,
        "{}: {} trials on {} server(s)",
        run.name,
        run.trials.len(),
        run.servers
    )?;
    match &run.setplay {
        Some(sp) => {
            let values: Vec<String> = sp
                .values
                .iter()
                .map(|(n, v)| format!("{n}={v:?}"))
                .collect();
            writeln!(out, "setplay {} played with {}", sp.path, values.join(" "))?;
        }
        None => writeln!(out, "no setplay (the declaration has no parameters)")?,
    }
    writeln!(
        out,
        "{:>5} {:>3} {:>9} {:>9} {:>7} {:>6} {:>7} {:<24} {:>5}",
        "trial", "srv", "fitness", "goal", "t(s)", "h(m)", "wall(s)", "end", "fouls"
    )?;
    for t in &run.trials {
        writeln!(
            out,
            "{:>5} {:>3} {:>9.4} {:>9} {:>7.2} {:>6.3} {:>7.2} {:<24} {:>5}",
            t.index,
            t.server,
            t.fitness,
            format!("{:?}", t.outcome.goal),
            t.outcome.time,
            t.outcome.max_height,
            t.wall_seconds,
            format!("{:?}", t.end),
            t.fouls.len()
        )?;
    }
    writeln!(
        out,
        "fitness: mean {:.4}  sd {:.4}  min {:.4}  max {:.4}  (n = {})",
        summary.mean, summary.sd, summary.min, summary.max, summary.n
    )?;
    write!(out, "{}", summary.histogram_text(40))?;
    let n = run.trials.len().max(1) as f64;
    writeln!(
        out,
        "wall {:.1} s ({:.1} s server start-up), {:.2} s per trial",
        run.wall_seconds,
        run.startup_seconds,
        (run.wall_seconds - run.startup_seconds) / n
    )
}

pub use bench::{run_bench, BenchArgs};
pub use monitor_cmd::{run_monitor, MonitorArgs};
pub use referee::{run_referee, RefereeArgs};

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(subcommand)]
        what: TrialKind,
    }

    #[test]
    fn both_trials_take_the_issues_flags() {
        let flags = [
            "--definition",
            "d.xml",
            "--trials",
            "7",
            "--servers",
            "2",
            "--json",
            "--plot",
            "h.png",
        ];
        for kind in ["kickoff", "walk"] {
            let head = ["trial", kind];
            let cli = Cli::try_parse_from(head.iter().chain(&flags))
                .unwrap_or_else(|e| panic!("{kind}: {e}"));
            let (trials, servers, json, plot) = match &cli.what {
                TrialKind::Kickoff(a) => (a.trials, a.servers, a.common.json, a.plot.clone()),
                TrialKind::Walk(a) => (a.trials, a.servers, a.common.json, a.plot.clone()),
            };
            assert_eq!((trials, servers, json), (7, 2, true), "{kind}");
            assert_eq!(plot, Some(PathBuf::from("h.png")), "{kind}");
        }
        let e = Cli::try_parse_from(["trial", "walk", "--definition", "d", "--bogus"]);
        assert!(e.is_err());
    }

    /// `--monitor-step` is every command's (a bench's too) and refuses a
    /// step the server cannot keep (under a cycle) or a non-number.
    #[test]
    fn the_monitor_step_is_checked() {
        let parse = |v: &str| {
            Cli::try_parse_from(["trial", "kickoff", "--definition", "d", "--monitor-step", v]).map(
                |c| match c.what {
                    TrialKind::Kickoff(a) => a.common.monitor_step,
                    TrialKind::Walk(a) => a.common.monitor_step,
                },
            )
        };
        assert_eq!(parse("0.02").ok(), Some(Some(0.02)));
        assert_eq!(parse("0.5").ok(), Some(Some(0.5)));
        for bad in ["0.01", "2", "nan", "fast"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }
}
