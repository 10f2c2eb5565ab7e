//! One world update (body, localization, ball, players, game) on recorded
//! vision messages. `cargo bench --bench world`; figures in docs/BENCHMARKS.md.
//! Target (world-model issue): under 20 us per vision update.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};

use nao3d::protocol::{parse, RobotType, Side};
use nao3d::world::{World, WorldConfig};

fn config() -> WorldConfig {
    WorldConfig {
        robot_type: RobotType::new(0),
        team_name: Some("UTAustinVilla_Base".into()),
        unum: Some(2),
        side: Some(Side::Left),
    }
}

fn bench_world(c: &mut Criterion) {
    // A match recording: walking, many players and lines in view.
    let text = include_str!("../tests/fixtures/ut_2_t0/server.sexp");
    let lines: Vec<&str> = text.lines().collect();
    let perceptions: Vec<_> = lines
        .iter()
        .filter_map(|l| parse(l.as_bytes()).ok())
        .collect();
    // The world as it stands right before each vision message of the
    // second half; each timed update runs on a copy of that state, so the
    // step is the real one (tracking, not a jump).
    let half = perceptions.len() / 2;
    let mut world = World::new(config());
    let mut states = Vec::new();
    for (k, p) in perceptions.iter().enumerate() {
        if k >= half && p.vision.is_some() {
            states.push((world.clone(), k));
        }
        world.update(p);
    }
    // On a shared, loaded machine criterion's wall-clock means include the
    // time the thread is preempted. The fastest of many runs of the same
    // update is a robust estimate of its own cost; print its mean over the
    // states too.
    let mut sum = 0.0;
    let mut worst: f64 = 0.0;
    for (w, k) in &states {
        let mut best = f64::INFINITY;
        for _ in 0..200 {
            let mut w = w.clone();
            let t = std::time::Instant::now();
            w.update(black_box(&perceptions[*k]));
            best = best.min(t.elapsed().as_secs_f64());
            black_box(w.localizer.valid);
        }
        sum += best;
        worst = worst.max(best);
    }
    println!(
        "world/update on a vision message, fastest of 200 per message: mean {:.1} us, max {:.1} us over {} messages",
        sum / states.len() as f64 * 1e6,
        worst * 1e6,
        states.len()
    );
    let mut group = c.benchmark_group("world");
    let mut n = 0;
    group.bench_function("update on a vision message", |b| {
        b.iter_batched_ref(
            || {
                n = (n + 1) % states.len();
                states[n].clone()
            },
            |(w, k)| {
                w.update(black_box(&perceptions[*k]));
                w.localizer.valid
            },
            BatchSize::SmallInput,
        )
    });
    group.bench_function("update, whole recording per message", |b| {
        b.iter(|| {
            let mut w = World::new(config());
            for p in &perceptions {
                w.update(black_box(p));
            }
            w.localizer.valid
        })
    });
    group.finish();
}

criterion_group!(benches, bench_world);
criterion_main!(benches);
