//! The trainer against a real rcssserver3d. Opt-in: set `NAO3D_LIVE=1` and
//! have rcssserver3d on the PATH; otherwise each test says it skipped and
//! passes. Every server is started by the test on free ports with a private
//! HOME and killed by PID at the end.

mod common;

use std::path::Path;
use std::time::Duration;

use nao3d::protocol::Side;
use nao3d::trainer::fitness::{kickoff_fitness, Goal};
use nao3d::trainer::monitor::{Monitor, PlayMode, TrainerCommand};
use nao3d::trainer::players::PlayerData;
use nao3d::trainer::server::{is_installed, LocalServer, ServerError, ServerSettings};
use nao3d::trainer::trial::{run_kickoff_trials, EndReason, TrialSpec};

fn live() -> bool {
    let on = std::env::var("NAO3D_LIVE").is_ok_and(|v| v == "1") && is_installed();
    if !on {
        eprintln!("skipped: set NAO3D_LIVE=1 with rcssserver3d installed");
    }
    on
}

fn fixture(name: &str) -> std::path::PathBuf {
    common::fixtures().join("trainer").join(name)
}

fn data() -> PlayerData {
    PlayerData::load(&common::crate_dir()).expect("data files")
}

fn brains() -> nao3d::trainer::players::BrainFactory {
    data().brains()
}

#[tokio::test]
async fn a_placed_ball_reads_back_within_a_centimetre() {
    if !live() {
        return;
    }
    let server = LocalServer::start(&ServerSettings::default())
        .await
        .expect("server");
    let mut m = Monitor::connect("127.0.0.1", server.monitor_port())
        .await
        .expect("monitor");
    m.wait_for("a first update", Duration::from_secs(20), |_| true)
        .await
        .unwrap();
    // BeforeKickOff holds the ball at the centre: place it in PlayOn
    for target in [[1.5, -2.25, 0.042], [-7.3, 4.1, 0.042], [10.0, 0.5, 0.2]] {
        m.send(&[
            TrainerCommand::PlayMode(PlayMode::PlayOn),
            TrainerCommand::Ball {
                pos: target,
                vel: Some([0.0; 3]),
            },
        ])
        .unwrap();
        let s = m
            .wait_for("the ball", Duration::from_secs(20), |s| {
                s.ball.is_some_and(|b| (b.x - target[0]).abs() < 0.5)
            })
            .await
            .unwrap();
        let b = s.ball.unwrap();
        let d = ((b.x - target[0]).powi(2) + (b.y - target[1]).powi(2) + (b.z - target[2]).powi(2))
            .sqrt();
        // a ball placed in the air falls between placement and the update
        let tol = if target[2] > 0.05 { 0.03 } else { 0.01 };
        assert!(d < tol, "placed {target:?}, read {b:?}: {d} m");
        assert_eq!(s.play_mode, Some(PlayMode::PlayOn));
    }
    assert_eq!(
        m.counters()
            .bad_messages
            .load(std::sync::atomic::Ordering::Relaxed),
        0
    );
}

#[tokio::test]
async fn servers_run_in_parallel_and_stop_by_pid() {
    if !live() {
        return;
    }
    let mut servers = LocalServer::start_many(&ServerSettings::default(), 2)
        .await
        .expect("servers");
    let (a, b) = (&servers[0], &servers[1]);
    assert_ne!(a.agent_port(), b.agent_port());
    assert_ne!(a.monitor_port(), b.monitor_port());
    assert_ne!(a.pid(), b.pid());
    let log = a.log_path().to_owned();
    let spark = log.parent().unwrap().join(".simspark/spark.rb");
    let text = std::fs::read_to_string(&spark).unwrap();
    assert!(text.contains("$agentSyncMode = true"));
    assert!(text.contains("$threadedAgentControl = false"));
    assert!(text.contains("$serverMultiThreadedMode = false"));
    let pid = a.pid();
    servers[0].stop();
    assert!(
        !Path::new(&format!("/proc/{pid}")).exists(),
        "pid {pid} still there"
    );
    assert!(!log.exists(), "HOME not removed");
    assert!(servers[1].is_running());
}

#[tokio::test]
async fn a_missing_server_names_what_to_install() {
    let s = ServerSettings {
        binary: Some("/nonexistent/rcssserver3d".into()),
        ..ServerSettings::default()
    };
    match LocalServer::start(&s).await {
        Err(e @ ServerError::NotInstalled) => assert!(e.to_string().contains("rcssserver3d 0.7.2")),
        other => panic!("{other:?}"),
    }
}

#[tokio::test]
async fn a_kickoff_trial_with_a_hand_written_definition_reports_eq_4_2() {
    if !live() {
        return;
    }
    // listing 3.1's players: ours are 11 (passer) and 6 (kicker); the
    // definition moves the passer by (-0.3, -0.3) from its base beside the
    // ball (-0.3, 0) and the kicker by (-0.5, 0.25) from (-2.6, -1.6)
    let decl = fixture("listing-3.1-declaration.xml");
    let def = fixture("kickoff-definition.xml");
    let mut spec =
        TrialSpec::kickoff_files(Some(&decl), "", &def, &common::crate_dir(), "nao3d", None)
            .unwrap();
    assert_eq!(
        spec.setplay.as_ref().map(|s| s.bound.setplay.name.as_str()),
        Some("Pass and Kick")
    );
    spec.max_time = 3.0;
    let run = run_kickoff_trials(&spec, &spec.brains(data()), 2, 1, &|_| {})
        .await
        .expect("trials");
    assert_eq!(run.trials.len(), 2);
    for t in &run.trials {
        // it completed, within MaxTime, and reports eq. 4.2 of its outcome
        assert!(t.outcome.time <= 3.2, "{t:?}");
        assert_eq!(
            t.fitness,
            kickoff_fitness(&t.outcome, &spec.reward),
            "{t:?}"
        );
        assert_eq!(t.end == EndReason::Goal, t.outcome.goal == Goal::Scored);
        assert!(t.outcome.max_height >= 0.03, "{t:?}");
        // the monitor saw our players where the definition put them
        let at = |unum: u8| {
            t.start
                .iter()
                .find(|p| p.side == Some(Side::Left) && p.unum == Some(unum))
                .map(|p| (p.x, p.y))
                .unwrap_or_else(|| panic!("unum {unum} not on the field: {t:?}"))
        };
        // Nearer the definition's place than the setplay's base place (so the
        // values did reach the players), and within 0.3 m of it: the server's
        // beam noise is up to 0.05 m an axis, the release build's torso
        // settles about 0.08 m forward of the beamed point in the stand (mean
        // over 20 attempts, 2026-12-13), and in this test's debug build the
        // kicker was seen up to 0.26 m behind it (not yet explained).
        for (unum, want, base) in [
            (11, (-0.6, -0.3), (-0.3, 0.0)),
            (6, (-3.1, -1.35), (-2.6, -1.6)),
        ] {
            let (x, y) = at(unum);
            let dist = |p: (f64, f64)| ((x - p.0).powi(2) + (y - p.1).powi(2)).sqrt();
            assert!(
                dist(want) < 0.3 && dist(want) < dist(base),
                "attempt {}: unum {unum} at ({x:.3}, {y:.3}), the definition says {want:?}, the base {base:?}: {t:?}",
                t.index
            );
        }
    }
}

#[tokio::test]
async fn a_thrown_ball_goal_is_timed_and_measured() {
    if !live() {
        return;
    }
    let decl = fixture("thrown-ball-declaration.xml");
    let def = fixture("empty-definition.xml");
    let spec = TrialSpec::kickoff_files(Some(&decl), "", &def, &common::crate_dir(), "nao3d", None)
        .unwrap();
    let run = run_kickoff_trials(&spec, &spec.brains(data()), 2, 2, &|_| {})
        .await
        .expect("trials");
    assert_eq!(run.servers, 2);
    let mut servers: Vec<usize> = run.trials.iter().map(|t| t.server).collect();
    servers.sort();
    servers.dedup();
    assert_eq!(servers.len(), 2, "both servers ran attempts");
    for t in &run.trials {
        assert_eq!(t.outcome.goal, Goal::Scored, "{t:?}");
        assert_eq!(t.end, EndReason::Goal);
        // 4 m at 7 m/s
        assert!(t.outcome.time > 0.3 && t.outcome.time < 1.5, "{t:?}");
        // thrown up from 0.3 m at 2 m/s: apex about 0.5 m
        assert!(
            t.outcome.max_height > 0.35 && t.outcome.max_height < 0.6,
            "{t:?}"
        );
        // eq. 4.2, t <= 10: f = g h
        assert!((t.fitness - t.outcome.max_height).abs() < 1e-12, "{t:?}");
    }
}

#[tokio::test]
async fn the_referee_kicks_off_both_halves_and_reports_the_score() {
    if !live() {
        return;
    }
    use nao3d::protocol::RobotType;
    use nao3d::trainer::players::{field, PlayerKind, PlayerSpec};
    use nao3d::trainer::referee::referee;
    let server = LocalServer::start(&ServerSettings::default())
        .await
        .expect("server");
    let mut m = Monitor::connect("127.0.0.1", server.monitor_port())
        .await
        .expect("monitor");
    let spec = |team: &str, unum, side| PlayerSpec {
        team: team.into(),
        unum,
        robot_type: RobotType::new(0).unwrap(),
        side,
        kind: PlayerKind::Ours,
        action_delay: 0,
    };
    let specs = [spec("home", 2, Side::Left), spec("away", 2, Side::Right)];
    let _players = field(
        &mut m,
        "127.0.0.1",
        server.agent_port(),
        &specs,
        &brains(),
        Duration::from_secs(20),
        None,
    )
    .await
    .expect("players");
    // a second monitor fast-forwards the clock and scores a goal, so the
    // test needs seconds, not a 600 s match
    let mut helper = Monitor::connect("127.0.0.1", server.monitor_port())
        .await
        .expect("second monitor");
    let driver = tokio::spawn(async move {
        let mut phase = 0;
        while let Ok(s) = helper.next().await {
            match (phase, s.play_mode) {
                (0, Some(PlayMode::PlayOn | PlayMode::KickOffLeft))
                    if s.half == Some(1) || s.half.is_none() =>
                {
                    helper
                        .send_raw("(playMode PlayOn)(ball (pos 11 0.3 0.3) (vel 7 0 2))")
                        .unwrap();
                    phase = 1;
                }
                (1, Some(PlayMode::KickOffRight)) => {
                    // after the goal's pause the server kicks off itself
                    helper.send(&[TrainerCommand::Time(299.0)]).unwrap();
                    phase = 2;
                }
                (2, Some(PlayMode::KickOffRight | PlayMode::PlayOn)) if s.time > 300.0 => {
                    helper.send(&[TrainerCommand::Time(599.0)]).unwrap();
                    phase = 3;
                }
                _ => {}
            }
            if s.play_mode == Some(PlayMode::GameOver) {
                break;
            }
        }
    });
    let report = tokio::time::timeout(
        Duration::from_secs(120),
        referee(&mut m, Duration::from_millis(300)),
    )
    .await
    .expect("the match ends")
    .expect("referee");
    driver.abort();
    assert!(report.finished, "{report:?}");
    assert_eq!(report.kick_offs_sent, 2, "{report:?}");
    assert_eq!(
        (report.score.left, report.score.right),
        (1, 0),
        "{report:?}"
    );
    assert_eq!(report.goals.len(), 1);
    assert_eq!(report.team_left.as_deref(), Some("home"));
    assert_eq!(report.team_right.as_deref(), Some("away"));
}

/// `nao3d bench ball` (issue 7): the same throw goes much farther lofted
/// than along the ground, the server's drag in the air being a fraction of
/// its loss on the grass; the bench sees the throw's elevation.
#[tokio::test]
async fn a_lofted_throw_outruns_a_ground_throw() {
    if !live() {
        return;
    }
    use nao3d::trainer::ball_bench::BallBench;
    use nao3d::trainer::bench::{measure_robot_bench, BenchRun};
    use nao3d::trainer::cli::CommonArgs;
    let bench = BallBench::new(&[10.0], &[0.0, 30.0], 1);
    let common = CommonArgs {
        json: true,
        data: common::crate_dir(),
        server_binary: None,
        monitor_step: None,
        action_delay: 0,
    };
    let run = BenchRun {
        robot_type: nao3d::protocol::RobotType::new(0).unwrap(),
        trials: bench.trials,
        servers: 1,
        common: &common,
        plot: None,
    };
    let mut data = data();
    data.order = Some(nao3d::strategy::Order::Stand);
    let bar = indicatif::ProgressBar::hidden();
    let report = measure_robot_bench(&bench, &run, &data.brains(), &bar)
        .await
        .expect("bench");
    let row = |elevation: f64| {
        report
            .rows
            .iter()
            .find(|r| r.values[1] == elevation)
            .map(|r| r.values.clone())
            .expect("a row a throw")
    };
    let (ground, lofted) = (row(0.0), row(30.0));
    assert!(ground[6] > 4.0 && ground[6] < 12.0, "{ground:?}");
    assert!(ground[5] == 0.0 && ground[3].abs() < 5.0, "{ground:?}");
    assert!((lofted[3] - 30.0).abs() < 8.0, "{lofted:?}");
    assert!(lofted[5] > 3.0, "{lofted:?}");
    assert!(lofted[6] > 1.15 * ground[6], "{ground:?} {lofted:?}");
}
