//! A scripted fake server (tokio, 127.0.0.1, port 0) that plays recorded
//! server messages to a real `nao3d player` process and checks every reply,
//! then feeds it bad input.

mod common;

use std::path::Path;
use std::process::Stdio;
use std::time::Duration;

use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use tokio::process::{Child, Command};
use tokio::time::timeout;

const BIN: &str = env!("CARGO_BIN_EXE_nao3d");

async fn write_frame(s: &mut TcpStream, body: &[u8]) {
    let mut buf = (body.len() as u32).to_be_bytes().to_vec();
    buf.extend_from_slice(body);
    s.write_all(&buf).await.expect("write to player");
}

/// The next frame, or None on timeout or close.
async fn read_frame(s: &mut TcpStream, wait: Duration) -> Option<String> {
    let mut len = [0u8; 4];
    timeout(wait, s.read_exact(&mut len)).await.ok()?.ok()?;
    let n = u32::from_be_bytes(len) as usize;
    assert!(n < 1 << 20, "player sent a {n}-byte frame");
    let mut body = vec![0u8; n];
    timeout(Duration::from_secs(5), s.read_exact(&mut body))
        .await
        .ok()?
        .ok()?;
    Some(String::from_utf8(body).expect("player replies are ASCII"))
}

async fn start_player(robot_type: u8, sync: bool) -> (Child, TcpStream) {
    let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
    let port = listener.local_addr().unwrap().port().to_string();
    let mut cmd = Command::new(BIN);
    cmd.args(["player", "--host", "127.0.0.1", "--port", &port])
        .args(["--team", "FakeTest", "--unum", "2", "--type"])
        .arg(robot_type.to_string())
        .arg("--data")
        .arg(common::crate_dir())
        .env("RUST_LOG", "info")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .kill_on_drop(true);
    if sync {
        cmd.arg("--sync");
    }
    let child = cmd.spawn().expect("start nao3d player");
    let (conn, _) = timeout(Duration::from_secs(20), listener.accept())
        .await
        .expect("player connects within 20 s")
        .unwrap();
    conn.set_nodelay(true).unwrap();
    (child, conn)
}

fn max_speed(robot_type: u8, effector: &str) -> f64 {
    let leg = effector.starts_with("lle") || effector.starts_with("rle");
    match (robot_type, leg, effector.chars().last()) {
        (2, true, Some('5')) => 8.80667,
        (2, true, Some('6')) => 3.47234,
        _ => 6.1395,
    }
}

/// Checks of one reply, as a list of what is wrong.
fn check_reply(reply: &str, robot_type: u8, play_mode: &str, sync: bool) -> Vec<String> {
    let mut wrong = Vec::new();
    if sync && !reply.ends_with("(syn)") {
        wrong.push(format!("reply does not end with (syn): {reply}"));
    }
    let mut rest = reply;
    while let Some(start) = rest.find('(') {
        let Some(end) = rest[start..].find(')') else {
            wrong.push(format!("unbalanced reply: {reply}"));
            break;
        };
        let cmd = &rest[start + 1..start + end];
        rest = &rest[start + end + 1..];
        let mut words = cmd.split_whitespace();
        let name = words.next().unwrap_or("");
        let is_joint = (name.starts_with("he") || name.len() == 4)
            && (name.starts_with("he")
                || name.starts_with("lae")
                || name.starts_with("rae")
                || name.starts_with("lle")
                || name.starts_with("rle"));
        if is_joint {
            let v: f64 = match words.next().and_then(|w| w.parse().ok()) {
                Some(v) => v,
                None => {
                    wrong.push(format!("joint command without a number: ({cmd})"));
                    continue;
                }
            };
            if v.is_nan() || v.abs() > max_speed(robot_type, name) * 1.0001 {
                wrong.push(format!("({cmd}) over the type-{robot_type} limit"));
            }
            if name.ends_with('7') && robot_type != 4 {
                wrong.push(format!("toe command for type {robot_type}: ({cmd})"));
            }
        } else if name == "beam" {
            if !matches!(play_mode, "BeforeKickOff" | "Goal_Left" | "Goal_Right") {
                wrong.push(format!("beam in {play_mode}"));
            }
        } else if name == "say" {
            let msg = cmd.strip_prefix("say ").unwrap_or("");
            if msg.is_empty() || msg.len() > 20 || msg.bytes().any(|b| !(0x21..=0x7e).contains(&b))
            {
                wrong.push(format!("invalid say: ({cmd})"));
            }
        } else if !matches!(name, "syn" | "init" | "unum" | "teamname" | "pass") {
            wrong.push(format!("unknown effector ({cmd})"));
        }
    }
    wrong
}

fn play_mode_of(line: &str) -> Option<&str> {
    let i = line.find("(pm ")?;
    let rest = &line[i + 4..];
    Some(&rest[..rest.find(')')?])
}

async fn replay_recording(dir: &Path, robot_type: u8) {
    let text = std::fs::read_to_string(dir.join("server.sexp")).unwrap();
    let (mut child, mut conn) = start_player(robot_type, true).await;
    let first = read_frame(&mut conn, Duration::from_secs(5))
        .await
        .expect("scene frame");
    assert_eq!(
        first,
        format!("(scene rsg/agent/nao/nao_hetero.rsg {robot_type})"),
        "the first frame is the scene alone"
    );
    // sync mode: a (syn) after the scene, and no init yet
    let second = read_frame(&mut conn, Duration::from_secs(2))
        .await
        .expect("(syn) after the scene");
    assert_eq!(second, "(syn)");
    let mut play_mode = String::from("BeforeKickOff");
    let mut wrong = Vec::new();
    let mut beams = 0;
    for (i, line) in text.lines().enumerate() {
        if let Some(pm) = play_mode_of(line) {
            play_mode = pm.to_owned();
        }
        write_frame(&mut conn, line.as_bytes()).await;
        let reply = read_frame(&mut conn, Duration::from_secs(3))
            .await
            .unwrap_or_else(|| panic!("no reply to message {i}"));
        assert_eq!(
            i == 0,
            reply.contains("(init "),
            "init must come with the reply to the first message, only: {i}: {reply}"
        );
        if i == 0 {
            assert!(
                reply.starts_with("(init (unum 2)(teamname FakeTest))"),
                "{reply}"
            );
        }
        beams += reply.matches("(beam ").count();
        wrong.extend(
            check_reply(&reply, robot_type, &play_mode, true)
                .into_iter()
                .map(|w| format!("message {i}: {w}")),
        );
    }
    // exactly one reply a message: nothing more arrives
    assert!(
        read_frame(&mut conn, Duration::from_millis(300))
            .await
            .is_none(),
        "an extra reply arrived"
    );
    assert!(wrong.is_empty(), "{}: {wrong:#?}", dir.display());
    assert!(beams >= 1, "the player never beamed in BeforeKickOff");
    drop(conn);
    let status = timeout(Duration::from_secs(10), child.wait())
        .await
        .expect("player exits once the server is gone")
        .unwrap();
    assert!(!status.success(), "losing the server is not a success");
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .await
        .unwrap();
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("server closed the connection"), "{err}");
    assert!(err.contains("joined as unum"), "{err}");
}

#[tokio::test]
async fn replays_each_committed_recording_in_sync_mode() {
    for (name, ty) in [("scan_1_t0", 0u8), ("scan_5_t4", 4), ("away_1_t4", 4)] {
        replay_recording(&common::fixtures().join(name), ty).await;
    }
}

#[tokio::test]
async fn every_robot_type_respects_its_speed_limits() {
    // the type-2 ankles have other limits; the recording's body is type 0,
    // which the player's controller does not need to match
    for ty in [1u8, 2, 3] {
        replay_recording(&common::fixtures().join("scan_1_t0"), ty).await;
    }
}

#[tokio::test]
async fn bad_input_is_skipped_and_the_player_keeps_answering() {
    let text = std::fs::read_to_string(common::fixtures().join("scan_1_t0/server.sexp")).unwrap();
    let good: Vec<&str> = text.lines().collect();
    let (mut child, mut conn) = start_player(0, true).await;
    read_frame(&mut conn, Duration::from_secs(5)).await.unwrap();
    read_frame(&mut conn, Duration::from_secs(2)).await.unwrap();
    write_frame(&mut conn, good[0].as_bytes()).await;
    read_frame(&mut conn, Duration::from_secs(3)).await.unwrap();

    let deep = "(".repeat(10_000);
    let truncated = &good[3][..good[3].len() / 2];
    let bad: Vec<&[u8]> = vec![
        b"garbage ) ( (",
        b"(time (now 1e999))(GS (t nan) (pm PlayOn))",
        deep.as_bytes(),
        b"(HJ (n hj1) (ax",
        b"\xff\xfe\x00(time (now 3.0))",
        truncated.as_bytes(),
        b"",
        b"))))",
    ];
    for (k, b) in bad.iter().enumerate() {
        write_frame(&mut conn, b).await;
        let r = read_frame(&mut conn, Duration::from_secs(3))
            .await
            .unwrap_or_else(|| panic!("no reply to bad message {k}"));
        assert!(r.ends_with("(syn)"), "{r}");
        write_frame(&mut conn, good[1 + k].as_bytes()).await;
        let r = read_frame(&mut conn, Duration::from_secs(3))
            .await
            .unwrap_or_else(|| panic!("no reply to the good message after bad {k}"));
        assert!(check_reply(&r, 0, "BeforeKickOff", true).is_empty(), "{r}");
    }

    // one message split over many TCP writes
    let msg = good[20].as_bytes();
    let mut framed = (msg.len() as u32).to_be_bytes().to_vec();
    framed.extend_from_slice(msg);
    for chunk in framed.chunks(7) {
        conn.write_all(chunk).await.unwrap();
        conn.flush().await.unwrap();
        tokio::time::sleep(Duration::from_millis(1)).await;
    }
    assert!(read_frame(&mut conn, Duration::from_secs(3))
        .await
        .is_some());

    // several messages in one write: one reply each
    let mut many = Vec::new();
    for line in &good[30..35] {
        many.extend_from_slice(&(line.len() as u32).to_be_bytes());
        many.extend_from_slice(line.as_bytes());
    }
    conn.write_all(&many).await.unwrap();
    for k in 0..5 {
        assert!(
            read_frame(&mut conn, Duration::from_secs(3))
                .await
                .is_some(),
            "reply {k} of 5"
        );
    }
    assert!(read_frame(&mut conn, Duration::from_millis(300))
        .await
        .is_none());

    // a length prefix of 2^31: never allocated, the connection is dropped
    conn.write_all(&0x8000_0000u32.to_be_bytes()).await.unwrap();
    conn.write_all(b"(time").await.unwrap();
    let status = timeout(Duration::from_secs(10), child.wait())
        .await
        .expect("player exits after an absurd frame")
        .unwrap();
    assert!(!status.success());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .await
        .unwrap();
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("frame size too big"), "{err}");
    assert_eq!(
        err.matches("skipped a malformed server message").count(),
        bad.len() - 1,
        "every bad message but the empty one is counted and logged: {err}"
    );
}

#[tokio::test]
async fn real_time_mode_replies_without_syn() {
    let text = std::fs::read_to_string(common::fixtures().join("scan_1_t0/server.sexp")).unwrap();
    let (_child, mut conn) = start_player(0, false).await;
    let first = read_frame(&mut conn, Duration::from_secs(5)).await.unwrap();
    assert!(first.starts_with("(scene "));
    for (i, line) in text.lines().take(30).enumerate() {
        write_frame(&mut conn, line.as_bytes()).await;
        let r = read_frame(&mut conn, Duration::from_secs(3))
            .await
            .unwrap_or_else(|| panic!("no reply to {i}"));
        assert!(!r.contains("(syn)"), "{r}");
        assert_eq!(i == 0, r.contains("(init "));
    }
}
