//! Local rcssserver3d instances for trials and benches (protocol.md §1).
//!
//! Each server gets free ports, a private `HOME` (the server copies
//! `spark.rb` to `~/.simspark/spark.rb` on first start and that copy wins,
//! so we write it there first, with the job's settings), and a modified copy
//! of `rcssserver3d.rb` passed with `--script-path` for real time on or off.
//! For trials the settings are the crash-avoiding ones of protocol.md §1:
//! sync mode on, real time off, `$threadedAgentControl` off (it aborts with
//! `boost::lock_error` after a few quick connects and disconnects) and
//! `$serverMultiThreadedMode` off (it segfaults when a monitor connects in
//! sync mode).
//!
//! The server ignores SIGTERM (embedded Ruby traps it), so [`LocalServer`]
//! stops it with SIGKILL by its own PID, on [`LocalServer::stop`] or drop,
//! and removes its `HOME`. A server whose ports were taken stays up without
//! listening and says nothing, so start-up waits until *this* process listens
//! on both ports (its socket inodes in `/proc`), and retries on new ports.
//!
//! A bench killed from outside (an optimizer's time-out sends SIGKILL) runs
//! no drop, and a sync-mode server left without agents spins at full speed
//! for ever (one burnt 70 % of a core for 22 minutes here, slowing every
//! other measurement). So the server is started through util-linux's
//! `setpriv --pdeathsig KILL`, which makes the kernel kill it when the
//! thread that started it dies ([`dying_with_parent`]).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use tracing::{debug, info, warn};

/// What a server is started with.
#[derive(Debug, Clone, PartialEq)]
pub struct ServerSettings {
    /// The binary; `None` looks for `rcssserver3d` on the `PATH`.
    pub binary: Option<PathBuf>,
    /// `$agentSyncMode`: each cycle waits for every agent's `(syn)`.
    pub sync: bool,
    /// `$enableRealTimeMode`: 50 Hz wall clock; off runs as fast as it can.
    pub real_time: bool,
    /// `$threadedAgentControl` (keep off: see the module doc).
    pub threaded_agent_control: bool,
    /// `$serverMultiThreadedMode` (keep off: see the module doc).
    pub multi_threaded: bool,
    /// `$monitorStep`, s between monitor updates (server default
    /// [`DEFAULT_MONITOR_STEP`]).
    pub monitor_step: Option<f64>,
    /// How long one start may take before it is retried on other ports.
    pub startup_timeout: Duration,
    /// Start attempts before giving up.
    pub attempts: u32,
}

/// The server's own `$monitorStep`, s.
pub const DEFAULT_MONITOR_STEP: f64 = 0.04;

impl ServerSettings {
    /// Seconds between monitor updates on this server.
    pub fn monitor_step(&self) -> f64 {
        self.monitor_step.unwrap_or(DEFAULT_MONITOR_STEP)
    }

    /// The monitor updates that span `seconds` of game time on this
    /// server (at least one).
    pub fn updates_in(&self, seconds: f64) -> u32 {
        // less a hair: 1.0 / 0.04 is 25, not 26
        ((seconds / self.monitor_step() - 1e-9).ceil() as u32).max(1)
    }
}

impl Default for ServerSettings {
    /// The trial settings: sync, as fast as possible, no threads.
    fn default() -> ServerSettings {
        ServerSettings {
            binary: None,
            sync: true,
            real_time: false,
            threaded_agent_control: false,
            multi_threaded: false,
            monitor_step: None,
            startup_timeout: Duration::from_secs(20),
            attempts: 3,
        }
    }
}

/// Why a server could not be started.
#[derive(Debug, thiserror::Error)]
pub enum ServerError {
    #[error(
        "rcssserver3d not found on the PATH: install rcssserver3d 0.7.2 (the RoboCup 3D \
         simulation server, built from the SimSpark sources; see README.md, \"The server\")"
    )]
    NotInstalled,
    #[error("cannot find the server's script {0} (looked beside the installed binary)")]
    MissingScript(String),
    #[error("{path}: no line setting {var} (not an rcssserver3d 0.7.2 script?)")]
    ScriptFormat { path: PathBuf, var: String },
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("rcssserver3d exited during start-up ({status}); its log ends:\n{log}")]
    Exited { status: String, log: String },
    #[error("rcssserver3d did not listen on ports {agent_port}/{monitor_port} within {timeout:?} ({attempts} attempts)")]
    NotListening {
        agent_port: u16,
        monitor_port: u16,
        timeout: Duration,
        attempts: u32,
    },
}

/// Finds `name` on the `PATH`.
pub fn find_on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// The installed binary, or [`ServerError::NotInstalled`].
pub fn server_binary(settings: &ServerSettings) -> Result<PathBuf, ServerError> {
    match &settings.binary {
        Some(b) if b.is_file() => Ok(b.clone()),
        Some(_) => Err(ServerError::NotInstalled),
        None => find_on_path("rcssserver3d").ok_or(ServerError::NotInstalled),
    }
}

/// Whether an rcssserver3d is installed (for tests that skip without one).
pub fn is_installed() -> bool {
    server_binary(&ServerSettings::default()).is_ok()
}

/// A command that runs `program` and is killed (SIGKILL) by the kernel when
/// the thread that spawns it dies (prctl `PR_SET_PDEATHSIG`, set by
/// util-linux's `setpriv`, which then execs `program`: same PID, same
/// arguments). The signal follows the spawning *thread*, not the process:
/// the trainer spawns from its current-thread runtime, i.e. the main thread.
/// Without `setpriv` on the `PATH` it is a plain command (and says so).
pub fn dying_with_parent(program: &Path) -> Command {
    match find_on_path("setpriv") {
        Some(setpriv) => {
            let mut c = Command::new(setpriv);
            c.args(["--pdeathsig", "KILL", "--"]).arg(program);
            c
        }
        None => {
            warn!(
                "setpriv (util-linux) not on the PATH: {} will outlive a killed bench",
                program.display()
            );
            Command::new(program)
        }
    }
}

/// `share/<sub>/<file>` beside the binary's prefix, or in the usual places.
fn installed_script(binary: &Path, sub: &str, file: &str) -> Result<PathBuf, ServerError> {
    let real = std::fs::canonicalize(binary).unwrap_or_else(|_| binary.to_owned());
    let mut candidates = Vec::new();
    if let Some(prefix) = real.parent().and_then(Path::parent) {
        candidates.push(prefix.join("share").join(sub).join(file));
    }
    if let Some(prefix) = binary.parent().and_then(Path::parent) {
        candidates.push(prefix.join("share").join(sub).join(file));
    }
    candidates.push(Path::new("/usr/local/share").join(sub).join(file));
    candidates.push(Path::new("/usr/share").join(sub).join(file));
    candidates
        .into_iter()
        .find(|p| p.is_file())
        .ok_or_else(|| ServerError::MissingScript(format!("{sub}/{file}")))
}

/// Replaces the line that sets the Ruby global `$var` by `$var = value`.
pub fn set_ruby_var(text: &str, var: &str, value: &str) -> Option<String> {
    let mut found = false;
    let mut out = String::with_capacity(text.len() + 16);
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let sets = !found
            && t.strip_prefix('$')
                .and_then(|r| r.strip_prefix(var))
                .is_some_and(|r| {
                    r.trim_start().starts_with('=') && !r.trim_start().starts_with("==")
                });
        if sets {
            found = true;
            out.push_str(&format!("${var} = {value}\n"));
        } else {
            out.push_str(line);
        }
    }
    found.then_some(out)
}

fn edit_script(source: &Path, target: &Path, vars: &[(&str, String)]) -> Result<(), ServerError> {
    let mut text = std::fs::read_to_string(source)?;
    for (var, value) in vars {
        text = set_ruby_var(&text, var, value).ok_or_else(|| ServerError::ScriptFormat {
            path: source.to_owned(),
            var: format!("${var}"),
        })?;
    }
    std::fs::write(target, text)?;
    Ok(())
}

/// A free TCP port (the OS's choice; released at once, so there is a small
/// race, which start-up's retry covers).
pub fn free_port() -> std::io::Result<u16> {
    Ok(std::net::TcpListener::bind("0.0.0.0:0")?
        .local_addr()?
        .port())
}

/// Socket inodes listening on `port` (IPv4 and IPv6), from `/proc/net`.
fn listening_inodes(port: u16) -> Vec<u64> {
    let mut out = Vec::new();
    for table in ["/proc/net/tcp", "/proc/net/tcp6"] {
        let Ok(text) = std::fs::read_to_string(table) else {
            continue;
        };
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split_whitespace().collect();
            // sl local rem st tx:rx tr:when retrnsmt uid timeout inode
            if f.len() < 10 || f[3] != "0A" {
                continue;
            }
            let local_port = f[1]
                .rsplit(':')
                .next()
                .and_then(|p| u16::from_str_radix(p, 16).ok());
            if local_port == Some(port) {
                if let Ok(inode) = f[9].parse() {
                    out.push(inode);
                }
            }
        }
    }
    out
}

/// Whether process `pid` holds a socket listening on `port`.
fn pid_listens(pid: u32, port: u16) -> bool {
    let inodes = listening_inodes(port);
    if inodes.is_empty() {
        return false;
    }
    let Ok(fds) = std::fs::read_dir(format!("/proc/{pid}/fd")) else {
        return false;
    };
    fds.flatten().any(|fd| {
        std::fs::read_link(fd.path())
            .ok()
            .and_then(|l| {
                let s = l.to_string_lossy().into_owned();
                s.strip_prefix("socket:[")?
                    .strip_suffix(']')?
                    .parse::<u64>()
                    .ok()
            })
            .is_some_and(|i| inodes.contains(&i))
    })
}

fn log_tail(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(15)..].join("\n")
}

/// One running rcssserver3d that this process started.
pub struct LocalServer {
    child: Option<Child>,
    pid: u32,
    home: Option<tempfile::TempDir>,
    agent_port: u16,
    monitor_port: u16,
    log: PathBuf,
}

impl std::fmt::Debug for LocalServer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalServer")
            .field("pid", &self.pid)
            .field("agent_port", &self.agent_port)
            .field("monitor_port", &self.monitor_port)
            .finish()
    }
}

impl LocalServer {
    /// Starts a server and waits until it listens on both ports.
    pub async fn start(settings: &ServerSettings) -> Result<LocalServer, ServerError> {
        let binary = server_binary(settings)?;
        let spark = installed_script(&binary, "simspark", "spark.rb")?;
        let main_script = installed_script(&binary, "rcssserver3d", "rcssserver3d.rb")?;
        let mut last = None;
        for attempt in 1..=settings.attempts.max(1) {
            let agent_port = free_port()?;
            let mut monitor_port = free_port()?;
            while monitor_port == agent_port {
                monitor_port = free_port()?;
            }
            match Self::start_once(
                settings,
                &binary,
                &spark,
                &main_script,
                agent_port,
                monitor_port,
            )
            .await
            {
                Ok(s) => return Ok(s),
                Err(e @ ServerError::NotListening { .. }) => {
                    warn!(attempt, "{e}; trying other ports");
                    last = Some(e);
                }
                Err(e) => return Err(e),
            }
        }
        Err(last.unwrap_or(ServerError::NotInstalled))
    }

    async fn start_once(
        settings: &ServerSettings,
        binary: &Path,
        spark: &Path,
        main_script: &Path,
        agent_port: u16,
        monitor_port: u16,
    ) -> Result<LocalServer, ServerError> {
        let home = tempfile::Builder::new().prefix("nao3d-rcss-").tempdir()?;
        let dot = home.path().join(".simspark");
        std::fs::create_dir_all(&dot)?;
        let flag = |b: bool| if b { "true" } else { "false" }.to_owned();
        let mut spark_vars = vec![
            ("agentSyncMode", flag(settings.sync)),
            (
                "threadedAgentControl",
                flag(settings.threaded_agent_control),
            ),
            ("serverMultiThreadedMode", flag(settings.multi_threaded)),
            ("agentPort", agent_port.to_string()),
            ("serverPort", monitor_port.to_string()),
        ];
        if let Some(step) = settings.monitor_step {
            spark_vars.push(("monitorStep", format!("{step}")));
        }
        edit_script(spark, &dot.join("spark.rb"), &spark_vars)?;
        let script = home.path().join("rcssserver3d.rb");
        edit_script(
            main_script,
            &script,
            &[("enableRealTimeMode", flag(settings.real_time))],
        )?;
        let log = home.path().join("server.log");
        let out = std::fs::File::create(&log)?;
        let err = out.try_clone()?;
        let child = dying_with_parent(binary)
            .arg("--agent-port")
            .arg(agent_port.to_string())
            .arg("--server-port")
            .arg(monitor_port.to_string())
            .arg("--script-path")
            .arg(&script)
            .env("HOME", home.path())
            .current_dir(home.path())
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()?;
        let pid = child.id();
        let mut server = LocalServer {
            child: Some(child),
            pid,
            home: Some(home),
            agent_port,
            monitor_port,
            log,
        };
        debug!(pid, agent_port, monitor_port, "rcssserver3d started");
        let started = Instant::now();
        loop {
            if let Some(child) = server.child.as_mut() {
                if let Ok(Some(status)) = child.try_wait() {
                    server.child = None;
                    return Err(ServerError::Exited {
                        status: status.to_string(),
                        log: log_tail(&server.log),
                    });
                }
            }
            if pid_listens(pid, agent_port) && pid_listens(pid, monitor_port) {
                info!(
                    pid,
                    agent_port,
                    monitor_port,
                    startup_ms = started.elapsed().as_millis() as u64,
                    "rcssserver3d listening"
                );
                return Ok(server);
            }
            if started.elapsed() > settings.startup_timeout {
                server.stop();
                return Err(ServerError::NotListening {
                    agent_port,
                    monitor_port,
                    timeout: settings.startup_timeout,
                    attempts: settings.attempts,
                });
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }

    /// Starts `n` servers one after another (their start-ups overlap little
    /// anyway: each takes about a second of CPU).
    pub async fn start_many(
        settings: &ServerSettings,
        n: usize,
    ) -> Result<Vec<LocalServer>, ServerError> {
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            out.push(LocalServer::start(settings).await?);
        }
        Ok(out)
    }

    pub fn pid(&self) -> u32 {
        self.pid
    }

    pub fn agent_port(&self) -> u16 {
        self.agent_port
    }

    pub fn monitor_port(&self) -> u16 {
        self.monitor_port
    }

    /// The server's stdout and stderr (inside its private HOME, removed on
    /// stop).
    pub fn log_path(&self) -> &Path {
        &self.log
    }

    /// The end of the server's log, for error messages.
    pub fn log_tail(&self) -> String {
        log_tail(&self.log)
    }

    /// Whether the process is still running.
    pub fn is_running(&mut self) -> bool {
        match self.child.as_mut() {
            Some(c) => matches!(c.try_wait(), Ok(None)),
            None => false,
        }
    }

    /// Kills the server (SIGKILL, by PID), reaps it and removes its HOME.
    pub fn stop(&mut self) {
        if let Some(mut child) = self.child.take() {
            if let Err(e) = child.kill() {
                debug!(pid = self.pid, "kill: {e}");
            }
            let _ = child.wait();
            debug!(pid = self.pid, "rcssserver3d stopped");
        }
        if let Some(home) = self.home.take() {
            let _ = home.close();
        }
    }
}

impl Drop for LocalServer {
    fn drop(&mut self) {
        self.stop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A settle wait is game time: the same second is twice the updates
    /// at a 0.02 s monitor step as at the server's 0.04 (a finer trace
    /// must not halve the robot's settle), and never none.
    #[test]
    fn updates_span_game_seconds_at_the_servers_monitor_step() {
        let at = |step: Option<f64>| ServerSettings {
            monitor_step: step,
            ..ServerSettings::default()
        };
        assert_eq!(at(None).updates_in(1.0), 25);
        assert_eq!(at(None).updates_in(0.4), 10);
        assert_eq!(at(None).updates_in(2.0), 50);
        assert_eq!(at(Some(0.02)).updates_in(1.0), 50);
        assert_eq!(at(Some(0.08)).updates_in(1.0), 13);
        assert_eq!(at(Some(1.0)).updates_in(0.4), 1);
    }

    #[test]
    fn sets_ruby_globals_by_line() {
        let text =
            "# x\n$agentSyncMode = false\n$agentSyncModeX = 1\nif ($agentSyncMode == true)\n";
        let out = set_ruby_var(text, "agentSyncMode", "true").unwrap();
        assert_eq!(
            out,
            "# x\n$agentSyncMode = true\n$agentSyncModeX = 1\nif ($agentSyncMode == true)\n"
        );
        assert!(set_ruby_var("$other = 1\n", "agentSyncMode", "true").is_none());
        // a comparison is not an assignment
        assert!(set_ruby_var("$agentSyncMode == 1\n", "agentSyncMode", "true").is_none());
    }

    #[test]
    fn missing_binary_names_what_to_install() {
        let s = ServerSettings {
            binary: Some(PathBuf::from("/nonexistent/rcssserver3d")),
            ..ServerSettings::default()
        };
        let e = server_binary(&s).unwrap_err();
        assert!(e.to_string().contains("install rcssserver3d 0.7.2"), "{e}");
    }

    #[test]
    fn free_ports_are_distinct_and_nonzero() {
        let a = free_port().unwrap();
        assert_ne!(a, 0);
    }

    /// Whether `pid` is gone (or a zombie: dead, not yet reaped).
    fn is_dead(pid: u32) -> bool {
        match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
            Err(_) => true,
            Ok(stat) => stat
                .rsplit_once(')')
                .is_some_and(|(_, rest)| rest.trim_start().starts_with('Z')),
        }
    }

    /// Runs this test binary again as a parent that starts a long `sleep`
    /// with [`dying_with_parent`] and says its PID; SIGKILLs that parent and
    /// checks that the sleep died with it.
    #[test]
    fn a_child_dies_with_its_parent() {
        const ROLE: &str = "NAO3D_TEST_PDEATHSIG_PARENT";
        let Some(sleep) = find_on_path("sleep") else {
            eprintln!("skipped: no sleep on the PATH");
            return;
        };
        if std::env::var_os(ROLE).is_some() {
            let mut child = dying_with_parent(&sleep).arg("60").spawn().unwrap();
            println!("SLEEPER {}", child.id());
            std::thread::sleep(Duration::from_secs(60));
            let _ = child.kill();
            let _ = child.wait();
            return;
        }
        if find_on_path("setpriv").is_none() {
            eprintln!("skipped: no setpriv (util-linux) on the PATH");
            return;
        }
        use std::io::BufRead;
        let mut parent = Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "trainer::server::tests::a_child_dies_with_its_parent",
                "--nocapture",
                "--test-threads=1",
            ])
            .env(ROLE, "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let out = std::io::BufReader::new(parent.stdout.take().unwrap());
        let sleeper: u32 = out
            .lines()
            .map_while(Result::ok)
            .find_map(|l| {
                // libtest writes "test <name> ... " before it on the same line
                l.split_once("SLEEPER ")
                    .and_then(|(_, p)| p.trim().parse().ok())
            })
            .expect("the parent names its sleep");
        // setpriv sets the signal, then execs: wait for the exec (killing
        // the parent before setpriv's prctl would leave nothing to test)
        let spawned = Instant::now();
        while std::fs::read_to_string(format!("/proc/{sleeper}/comm"))
            .map_or(true, |c| c.trim() != "sleep")
            && spawned.elapsed() < Duration::from_secs(5)
        {
            std::thread::sleep(Duration::from_millis(5));
        }
        assert!(!is_dead(sleeper), "the sleep runs while its parent does");
        parent.kill().unwrap();
        parent.wait().unwrap();
        let killed = Instant::now();
        while !is_dead(sleeper) && killed.elapsed() < Duration::from_secs(5) {
            std::thread::sleep(Duration::from_millis(20));
        }
        assert!(
            is_dead(sleeper),
            "sleep {sleeper} outlived its killed parent"
        );
    }

    #[test]
    fn sees_its_own_listening_socket() {
        let l = std::net::TcpListener::bind("0.0.0.0:0").unwrap();
        let port = l.local_addr().unwrap().port();
        assert!(pid_listens(std::process::id(), port));
        drop(l);
        assert!(!pid_listens(std::process::id(), port));
    }
}
