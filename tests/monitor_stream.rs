//! The monitor parse on a stream recorded from a live rcssserver3d 0.7.2
//! (tests/fixtures/monitor/stream.sexp, made by capture.py beside it): three
//! players join, the trainer kicks off, places the ball, moves robots
//! (one onto another, for a touching foul), throws the ball into the right
//! goal, resets time, score and play mode, and kills a player.

mod common;

use std::path::PathBuf;

use nao3d::protocol::Side;
use nao3d::trainer::monitor::{FoulKind, MonitorState, PlayMode, Snapshot};

fn stream_path() -> PathBuf {
    common::fixtures().join("monitor/stream.sexp")
}

fn messages() -> Vec<Vec<u8>> {
    let bytes = std::fs::read(stream_path()).expect("fixture");
    bytes
        .split(|&c| c == b'\n')
        .filter(|l| !l.is_empty())
        .map(<[u8]>::to_vec)
        .collect()
}

fn snapshots() -> Vec<Snapshot> {
    let mut st = MonitorState::new();
    let out: Vec<Snapshot> = messages()
        .iter()
        .map(|m| st.apply(m).expect("every recorded message parses"))
        .collect();
    assert_eq!(st.bad_messages, 0);
    out
}

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn first_full_update_names_every_robot() {
    let s = &snapshots()[0];
    assert!(s.full);
    assert_eq!(s.play_mode, Some(PlayMode::BeforeKickOff));
    assert_eq!(s.agents.len(), 3);
    let types: Vec<_> = [(Side::Left, 9), (Side::Right, 3), (Side::Left, 7)]
        .iter()
        .map(|&(side, unum)| s.agent(side, unum).expect("robot").robot_type)
        .collect();
    assert_eq!(types, vec![Some(1), Some(4), Some(0)]);
    for a in &s.agents {
        // standing or settling, upright
        assert!(a.position.z > 0.3 && a.position.z < 0.45, "{a:?}");
        assert!(a.up.z > 0.9, "{a:?}");
    }
    // the left team faces +x, the right team -x after their beams
    assert!(s.agent(Side::Left, 9).unwrap().yaw.abs() < 0.3);
    assert!(s.agent(Side::Right, 3).unwrap().yaw.abs() > 2.8);
    assert!(near(s.ball.unwrap().z, 0.042, 0.001), "{:?}", s.ball);
}

#[test]
fn play_modes_follow_the_trainer() {
    let snaps = snapshots();
    let mut modes: Vec<PlayMode> = snaps.iter().filter_map(|s| s.play_mode).collect();
    modes.dedup();
    assert_eq!(
        modes,
        vec![
            PlayMode::BeforeKickOff,
            PlayMode::KickOffLeft,
            PlayMode::PlayOn,
            PlayMode::GoalLeft,
            // the server's own kick-off for the team that conceded, 3 s on
            PlayMode::KickOffRight,
            PlayMode::BeforeKickOff
        ]
    );
    // game time runs from the kick-off and is reset by (time 0)
    assert!(snaps.iter().any(|s| s.time > 5.0));
    assert_eq!(snaps.last().map(|s| s.time), Some(0.0));
}

#[test]
fn a_placed_ball_reads_back_within_a_centimetre() {
    let snaps = snapshots();
    let placed: Vec<_> = snaps
        .iter()
        .filter(|s| s.play_mode == Some(PlayMode::PlayOn) && s.ball.is_some_and(|b| b.x > 1.0))
        .take(10)
        .collect();
    assert_eq!(placed.len(), 10);
    for s in placed {
        let b = s.ball.unwrap();
        let d = ((b.x - 1.5).powi(2) + (b.y + 2.25).powi(2) + (b.z - 0.042).powi(2)).sqrt();
        assert!(d < 0.01, "ball {b:?} is {d} m from (1.5, -2.25, 0.042)");
    }
}

#[test]
fn moved_robots_have_their_position_and_heading() {
    let snaps = snapshots();
    // (move -3 1 0.4 -90): the server's -90 faces +x, our yaw 0;
    // (move 2 2 0.4 0) faces +y, our yaw +90 deg
    let s = snaps
        .iter()
        .find(|s| {
            s.agent(Side::Left, 9)
                .is_some_and(|a| near(a.position.x, -3.0, 0.01) && near(a.position.y, 1.0, 0.01))
        })
        .expect("L9 moved");
    let l9 = s.agent(Side::Left, 9).unwrap();
    assert!(l9.yaw.to_degrees().abs() < 2.0, "{l9:?}");
    let r3 = s.agent(Side::Right, 3).unwrap();
    assert!(
        near(r3.position.x, 2.0, 0.01) && near(r3.position.y, 2.0, 0.01),
        "{r3:?}"
    );
    assert!(near(r3.yaw.to_degrees(), 90.0, 2.0), "{r3:?}");
}

#[test]
fn the_goal_shows_in_score_mode_and_ball() {
    let snaps = snapshots();
    let goal = snaps
        .iter()
        .find(|s| s.score.left == 1)
        .expect("a goal for the left team");
    assert_eq!(goal.play_mode, Some(PlayMode::GoalLeft));
    assert_eq!(goal.score.right, 0);
    assert!(goal.ball.unwrap().x > 15.0);
    // the ball was thrown up: its highest point is above the throw's 0.3 m
    let top = snaps
        .iter()
        .filter_map(|s| s.ball)
        .map(|b| b.z)
        .fold(0.0, f64::max);
    assert!(top > 0.3 && top < 0.5, "{top}");
    // and the reset brings 0:0 back
    assert_eq!(snaps.last().unwrap().score.left, 0);
}

#[test]
fn fouls_are_reported_once_each() {
    let snaps = snapshots();
    let fouls: Vec<_> = snaps.iter().flat_map(|s| s.new_fouls.iter()).collect();
    assert!(!fouls.is_empty());
    assert!(fouls
        .iter()
        .all(|f| f.kind == FoulKind::Touching && f.side == Some(Side::Left) && f.unum == 7));
    let mut idx: Vec<u32> = fouls.iter().map(|f| f.index).collect();
    let n = idx.len();
    idx.dedup();
    assert_eq!(idx.len(), n, "a foul index came twice");
}

#[test]
fn a_killed_robot_leaves_the_scene() {
    let snaps = snapshots();
    let last = snaps.last().unwrap();
    assert_eq!(last.agents.len(), 2);
    assert!(last.agent(Side::Left, 7).is_none());
    assert!(snaps.iter().filter(|s| s.full).count() >= 2);
}

#[test]
fn bad_messages_are_counted_and_the_next_full_update_recovers() {
    let msgs = messages();
    let is_full = |m: &Vec<u8>| m.windows(5).any(|w| w == b"(RSG ");
    let diffs: Vec<&Vec<u8>> = msgs.iter().filter(|m| !is_full(m)).take(2).collect();
    let mut st = MonitorState::new();
    st.apply(&msgs[0]).unwrap();
    // a truncated difference update, then garbage
    let cut = &diffs[0][..diffs[0].len() / 2];
    assert!(st.apply(cut).is_err());
    assert!(st.apply(b"\xff\xfe(((").is_err());
    // diffs cannot apply to a scene that is no longer whole
    assert!(st.apply(diffs[1]).is_err());
    assert_eq!(st.bad_messages, 3);
    let s = st.apply(&msgs[0]).unwrap();
    assert_eq!(s.agents.len(), 3);
    assert!(s.ball.is_some());
}

/// Our parse against the Python reference (shared/tools/monitor_truth.py)
/// on every message: ball and every torso within 1e-6 m. Skips without
/// python3 or ../shared.
#[test]
fn agrees_with_the_python_reference() {
    let tool = common::crate_dir().join("../shared/tools/monitor_truth.py");
    let python = std::process::Command::new("python3")
        .arg("--version")
        .output();
    if !tool.is_file() || python.is_err() {
        eprintln!("skipped: needs python3 and ../shared/tools/monitor_truth.py");
        return;
    }
    let script = r#"
import json, sys
sys.path.insert(0, sys.argv[1])
from monitor_truth import MonitorTruth
m = MonitorTruth.__new__(MonitorTruth)
m.roots = []; m.time = None; m.play_mode = None; m.play_modes = []; m.score = [0, 0]
m.half = None; m.n_msgs = 0; m.n_rsg = 0; m.last_raw = b''; m.paths = []
for line in open(sys.argv[2], 'rb').read().split(b'\n'):
    if not line:
        continue
    m.process(line)
    ball, agents = m.objects()
    print(json.dumps({'t': m.time, 'ball': ball, 'agents': agents}))
"#;
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(tool.parent().unwrap())
        .arg(stream_path())
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reference: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let ours = snapshots();
    assert_eq!(reference.len(), ours.len());
    for (k, (r, s)) in reference.iter().zip(&ours).enumerate() {
        let rb = r["ball"].as_array().unwrap();
        let b = s.ball.unwrap();
        for (i, v) in [b.x, b.y, b.z].iter().enumerate() {
            assert!(near(*v, rb[i].as_f64().unwrap(), 1e-6), "message {k}: ball");
        }
        let agents = r["agents"].as_object().unwrap();
        assert_eq!(agents.len(), s.agents.len(), "message {k}");
        for a in &s.agents {
            let side = if a.side == Some(Side::Left) { "L" } else { "R" };
            let name = format!("{side}{}", a.unum.unwrap());
            let p = agents[&name].as_array().unwrap();
            for (i, v) in [a.position.x, a.position.y, a.position.z]
                .iter()
                .enumerate()
            {
                assert!(
                    near(*v, p[i].as_f64().unwrap(), 1e-6),
                    "message {k}: {name}"
                );
            }
        }
    }
}

/// The parse is cheap: it runs every second cycle in the bench process.
#[test]
fn parse_cost_is_small() {
    let msgs = messages();
    let mut st = MonitorState::new();
    let started = std::time::Instant::now();
    let rounds = 5;
    for _ in 0..rounds {
        for m in &msgs {
            let _ = st.apply(m);
        }
    }
    let per = started.elapsed().as_secs_f64() / (rounds * msgs.len()) as f64;
    eprintln!("monitor parse: {:.1} us a message", per * 1e6);
    // generous for a debug build on a loaded machine; release is ~10x less
    assert!(per < 0.005, "{per} s a message");
}
