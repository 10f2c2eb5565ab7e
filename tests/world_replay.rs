//! The world model against ground truth: runs `nao3d replay` (in process)
//! over recordings and computes the figures of `../shared/tools/eval_replay.py`
//! with the same definitions, then asserts the world-model issue's targets.
//!
//! - On vision messages where the true head height is over 0.45 m and the
//!   message shows at least two landmarks or lines: camera position error
//!   (median <= 0.03 m, p95 <= 0.10 m), camera heading error (median <= 1
//!   deg, p95 <= 3 deg), ball error where the ball is seen (median <= 0.05 m).
//! - Fallen state (head below 0.25 m) agrees on >= 98 % of vision messages
//!   outside 0.3 s windows around each true change.
//!
//! `fixtures` runs on the trimmed copies in tests/fixtures; `full_recordings`
//! on ../shared/recordings when that folder exists.

mod common;

use std::path::Path;

use common::recording_dirs;
use serde_json::Value;

#[derive(Default)]
struct Figures {
    pos: Vec<f64>,
    yaw: Vec<f64>,
    ball: Vec<f64>,
    fall_ok: usize,
    fall_n: usize,
    missing: usize,
}

/// eval_replay.py's `pct`: the element at index int(q * n) of the sorted list.
fn pct(xs: &[f64], q: f64) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v[((q * v.len() as f64) as usize).min(v.len() - 1)]
}

fn angdiff(a: f64, b: f64) -> f64 {
    ((a - b + 180.0).rem_euclid(360.0) - 180.0).abs()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn vec3(v: &Value) -> Option<Vec<f64>> {
    let a = v.as_array()?;
    let out: Vec<f64> = a.iter().filter_map(Value::as_f64).collect();
    (out.len() >= 3).then_some(out)
}

/// Landmarks `(G1L (pol` ... `(F2R (pol` plus `(L (pol` in a raw line.
fn marks(line: &str) -> usize {
    let mut n = line.matches("(L (pol").count();
    for name in ["G1L", "G2L", "G1R", "G2R", "F1L", "F2L", "F1R", "F2R"] {
        n += line.matches(&format!("({name} (pol")).count();
    }
    n
}

/// A recording's truth lines and the replay's lines for it.
fn truth_and_replay(dir: &Path) -> (Vec<Value>, Vec<Value>) {
    let truth: Vec<Value> = std::fs::read_to_string(dir.join("truth.jsonl"))
        .expect("truth.jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).expect("truth line"))
        .collect();
    let mut out = Vec::new();
    nao3d::agent::replay::replay(dir, &mut out).expect("replay runs");
    let est: Vec<Value> = String::from_utf8(out)
        .expect("utf8")
        .lines()
        .map(|l| serde_json::from_str(l).expect("replay line is JSON"))
        .collect();
    (truth, est)
}

fn score(dir: &Path, f: &mut Figures) -> String {
    let server = std::fs::read_to_string(dir.join("server.sexp")).expect("server.sexp");
    let (truth, est) = truth_and_replay(dir);
    let by_i: std::collections::HashMap<u64, &Value> = est
        .iter()
        .filter_map(|e| Some((e.get("i")?.as_u64()?, e)))
        .collect();
    let heads: Vec<(f64, f64)> = truth
        .iter()
        .filter_map(|t| Some((t["time"].as_f64()?, vec3(&t["mypos"])?[2])))
        .collect();
    let changes: Vec<f64> = heads
        .windows(2)
        .filter(|w| (w[1].1 < 0.25) != (w[0].1 < 0.25))
        .map(|w| w[1].0)
        .collect();
    let (mut pos, mut yaw, mut ball) = (Vec::new(), Vec::new(), Vec::new());
    let (mut ok, mut n) = (0, 0);
    for (k, (line, t)) in server.lines().zip(&truth).enumerate() {
        let Some(e) = by_i.get(&(k as u64)) else {
            f.missing += 1;
            continue;
        };
        let Some(mypos) = vec3(&t["mypos"]) else {
            continue;
        };
        let hz = mypos[2];
        let time = t["time"].as_f64().unwrap_or(f64::NAN);
        if !changes.iter().any(|c| (time - c).abs() < 0.3) {
            if let Some(fallen) = e.get("fallen").and_then(Value::as_bool) {
                n += 1;
                ok += usize::from(fallen == (hz < 0.25));
            }
        }
        if hz <= 0.45 || marks(line) < 2 {
            continue;
        }
        pos.push(vec3(&e["camera"]).map_or(f64::INFINITY, |c| dist(&c, &mypos)));
        let myorien = t["myorien"].as_f64().unwrap_or(f64::NAN);
        yaw.push(
            e["camera_yaw_deg"]
                .as_f64()
                .map_or(f64::INFINITY, |y| angdiff(y, myorien)),
        );
        if line.contains("(B (pol") {
            if let Some(b) = vec3(&t["ballpos"]) {
                ball.push(vec3(&e["ball"]).map_or(f64::INFINITY, |e| dist(&e, &b)));
            }
        }
    }
    let summary = format!(
        "{}: n={} pos med {:.3} p95 {:.3} m | yaw med {:.2} p95 {:.2} deg | ball med {:.3} m (n={}) | fallen {}/{}",
        dir.display(),
        pos.len(),
        pct(&pos, 0.5),
        pct(&pos, 0.95),
        pct(&yaw, 0.5),
        pct(&yaw, 0.95),
        pct(&ball, 0.5),
        ball.len(),
        ok,
        n
    );
    f.pos.extend(pos);
    f.yaw.extend(yaw);
    f.ball.extend(ball);
    f.fall_ok += ok;
    f.fall_n += n;
    summary
}

fn assert_targets(root: &Path) {
    let mut f = Figures::default();
    let dirs = recording_dirs(root);
    assert!(!dirs.is_empty(), "no recordings under {}", root.display());
    for d in &dirs {
        println!("{}", score(d, &mut f));
    }
    let fall = f.fall_ok as f64 / f.fall_n.max(1) as f64;
    let (pm, p95) = (pct(&f.pos, 0.5), pct(&f.pos, 0.95));
    let (ym, y95) = (pct(&f.yaw, 0.5), pct(&f.yaw, 0.95));
    let bm = pct(&f.ball, 0.5);
    println!(
        "world: pos med {pm:.3} p95 {p95:.3} m, yaw med {ym:.2} p95 {y95:.2} deg, ball med {bm:.3} m, fallen {fall:.3}, n={}",
        f.pos.len()
    );
    assert!(!f.pos.is_empty(), "no scored messages");
    assert_eq!(f.missing, 0, "replay lines missing");
    assert!(pm <= 0.03, "camera position median {pm}");
    assert!(p95 <= 0.10, "camera position p95 {p95}");
    assert!(ym <= 1.0, "camera heading median {ym}");
    assert!(y95 <= 3.0, "camera heading p95 {y95}");
    assert!(bm <= 0.05, "ball median {bm}");
    assert!(fall >= 0.98, "fallen agreement {fall}");
}

#[test]
fn fixtures() {
    assert_targets(&common::fixtures());
}

#[test]
fn full_recordings() {
    let Some(root) = common::shared_recordings() else {
        println!("skipped: ../shared/recordings not found");
        return;
    };
    assert_targets(&root);
}

#[test]
fn replay_prints_the_schema_on_every_line() {
    let dir = common::fixtures().join("ut_2_t0");
    let mut out = Vec::new();
    let summary = nao3d::agent::replay::replay(&dir, &mut out).expect("replay runs");
    let text = String::from_utf8(out).expect("utf8");
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect();
    assert_eq!(lines.len(), summary.messages);
    for (k, e) in lines.iter().enumerate() {
        assert_eq!(e["i"].as_u64(), Some(k as u64));
        for key in [
            "time",
            "game_time",
            "play_mode",
            "side",
            "camera",
            "camera_yaw_deg",
            "torso",
            "yaw_deg",
            "fallen",
            "ball",
            "ball_vel",
            "teammates",
            "opponents",
        ] {
            assert!(e.get(key).is_some(), "line {k} lacks {key}");
        }
    }
    // This player sees teammates and opponents in a match, never itself.
    let last = lines.last().expect("lines");
    assert_eq!(last["side"], "left");
    let mates = lines
        .iter()
        .filter_map(|e| e["teammates"].as_array())
        .flatten()
        .filter(|m| m["unum"].as_u64() == Some(2))
        .count();
    assert_eq!(mates, 0, "the agent (unum 2) listed as its own teammate");
    assert!(lines
        .iter()
        .any(|e| e["opponents"].as_array().is_some_and(|o| !o.is_empty())));
    assert!(lines
        .iter()
        .any(|e| e["teammates"].as_array().is_some_and(|o| !o.is_empty())));
}

/// The vision's calibration offset (`world::vision_offset`), estimated from
/// the own limbs, against the truth: the landmarks all carry the offset, so
/// the pose that fits them is shifted by minus it, and the world reports
/// its camera and torso with the offset's ground part added back. Over a
/// match's moving views the mean of true minus reported camera position is
/// then near 0, x and y, though the offset is 3-6 mm long in every match
/// recording (the kinematic height holds z). A standing scan keeps its own
/// few-mm localization bias, so only the match recordings.
#[test]
fn the_reported_pose_has_the_vision_offset_taken_out_in_a_match() {
    let mut dirs = vec![common::fixtures().join("ut_2_t0")];
    if let Some(root) = common::shared_recordings() {
        for d in recording_dirs(&root) {
            if d.to_string_lossy().contains("/match/") {
                dirs.push(d);
            }
        }
    }
    for dir in dirs {
        let (truth, est) = truth_and_replay(&dir);
        let (mut sum, mut n) = ([0.0; 2], 0.0);
        for (e, t) in est.iter().zip(&truth) {
            let (Some(c), Some(m)) = (vec3(&e["camera"]), vec3(&t["mypos"])) else {
                continue;
            };
            let good = e["vision"].as_bool() == Some(true)
                && e["marks"].as_u64().is_some_and(|k| k >= 4)
                && m[2] > 0.45;
            let d = [m[0] - c[0], m[1] - c[1]];
            if good && d[0].abs() < 0.1 && d[1].abs() < 0.1 {
                sum[0] += d[0];
                sum[1] += d[1];
                n += 1.0;
            }
        }
        assert!(n >= 50.0, "{}: {n} views", dir.display());
        let bias = [sum[0] / n, sum[1] / n];
        let last = est.last().expect("lines");
        let offset = vec3(&last["vision_offset"]).expect("vision_offset");
        assert!(
            last["vision_offset_sightings"]
                .as_u64()
                .is_some_and(|k| k >= 50),
            "{}: {last}",
            dir.display()
        );
        println!(
            "{}: reported camera's mean bias {:.2} {:.2} mm, vision offset {:.2} {:.2} mm",
            dir.display(),
            1000.0 * bias[0],
            1000.0 * bias[1],
            1000.0 * offset[0],
            1000.0 * offset[1]
        );
        assert!(
            offset[0].hypot(offset[1]) > 0.0025,
            "{}: {offset:?}",
            dir.display()
        );
        assert!(
            bias[0].hypot(bias[1]) < 0.0015,
            "{}: bias {bias:?}",
            dir.display()
        );
    }
}
