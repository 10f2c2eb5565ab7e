//! One whole player cycle — parse the server's message, update the world,
//! decide (strategy, setplays), run the skills (walk preview control, kick,
//! fall handling), joint control and encode the effectors — with the data
//! files a match player reads (`PlayerData::load` of the crate's own
//! `params/`, `motions/`, `formations/`, `setplays/`). `cargo bench --bench
//! cycle`; figures in docs/BENCHMARKS.md ("Think time").
//!
//! Why: 11 players (22 in a match of ours against ours) and the server share
//! two cores; a peer team at 3.3 ms a cycle already stops a real-time server
//! from keeping 50 Hz. Target: a cycle in microseconds, under 100 us.
//!
//! The recordings are real server traffic (tests/fixtures): a peer's player
//! in play (PlayOn and a free kick), a player before and at the kick-off, a
//! player falling. The recorded joints are not ours, so the skills react to
//! a body they do not drive, but every layer runs each cycle.

use std::path::Path;
use std::time::Instant;

use criterion::{black_box, criterion_group, criterion_main, Criterion};

use nao3d::agent::brain::Brain;
use nao3d::agent::data::PlayerData;
use nao3d::protocol::{parse, RobotType};

/// A recording and the player it was recorded for.
struct Recording {
    name: &'static str,
    text: &'static str,
    robot_type: RobotType,
    unum: u8,
    team: &'static str,
}

const RECORDINGS: [Recording; 3] = [
    Recording {
        name: "ut_2_t0 (play on, free kick)",
        text: include_str!("../tests/fixtures/ut_2_t0/server.sexp"),
        robot_type: RobotType::ALL[0],
        unum: 2,
        team: "UTAustinVilla_Base",
    },
    Recording {
        name: "away_1_t4 (before and at the kick-off)",
        text: include_str!("../tests/fixtures/away_1_t4/server.sexp"),
        robot_type: RobotType::ALL[4],
        unum: 1,
        team: "Away",
    },
    Recording {
        name: "fall_1_t0 (a fall)",
        text: include_str!("../tests/fixtures/fall_1_t0/server.sexp"),
        robot_type: RobotType::ALL[0],
        unum: 1,
        team: "Fall",
    },
];

/// One player cycle on one server message, as `nao3d player` runs it
/// (a malformed message is skipped there too; the recordings have none).
fn cycle(brain: &mut Brain, line: &str, out: &mut String) {
    if let Ok(p) = parse(black_box(line.as_bytes())) {
        brain.perceive(&p);
        out.clear();
        brain.act(out);
    }
}

/// Times every cycle of `rec` `repeats` times, each run on a fresh brain
/// (the replay is deterministic, so cycle k does the same work each run);
/// returns the fastest time of each cycle, s. On a shared, loaded machine
/// the fastest of many runs is the cycle's own cost, without the time the
/// thread waited for a core.
fn fastest_cycles(data: &PlayerData, rec: &Recording, repeats: usize) -> Vec<f64> {
    let lines: Vec<&str> = rec.text.lines().collect();
    let mut best = vec![f64::INFINITY; lines.len()];
    let mut out = String::with_capacity(4096);
    for _ in 0..repeats {
        let mut brain = data.brain(rec.robot_type, rec.unum, rec.team);
        for (k, line) in lines.iter().enumerate() {
            let t = Instant::now();
            cycle(&mut brain, line, &mut out);
            best[k] = best[k].min(t.elapsed().as_secs_f64());
            black_box(out.len());
        }
    }
    best
}

fn bench_cycle(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let data = match PlayerData::load(dir) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("the crate's data files do not load: {e}");
            std::process::exit(2);
        }
    };
    // `cargo test --all-targets` runs this unoptimized, once: two repeats
    // prove it runs; `cargo bench` passes --bench and gets the figures.
    let repeats = if std::env::args().any(|a| a == "--bench") {
        50
    } else {
        2
    };
    for rec in &RECORDINGS {
        let mut best = fastest_cycles(&data, rec, repeats);
        best.sort_by(f64::total_cmp);
        let mean = best.iter().sum::<f64>() / best.len() as f64;
        let p99 = best[(best.len() * 99 / 100).min(best.len() - 1)];
        let max = best.last().copied().unwrap_or(f64::NAN);
        println!(
            "cycle/{}: fastest of {} per cycle: mean {:.1} us, p99 {:.1} us, max {:.1} us over {} cycles",
            rec.name,
            repeats,
            mean * 1e6,
            p99 * 1e6,
            max * 1e6,
            best.len()
        );
    }
    let mut group = c.benchmark_group("cycle");
    for rec in &RECORDINGS {
        let lines: Vec<&str> = rec.text.lines().collect();
        group.bench_function(format!("whole recording {}", rec.name), |b| {
            b.iter(|| {
                let mut brain = data.brain(rec.robot_type, rec.unum, rec.team);
                let mut out = String::with_capacity(4096);
                for line in &lines {
                    cycle(&mut brain, line, &mut out);
                }
                out.len()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_cycle);
criterion_main!(benches);
