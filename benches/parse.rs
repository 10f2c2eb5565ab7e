//! Parsing whole recorded server messages into `Perception`s.
//! `cargo bench --bench parse`; figures in docs/BENCHMARKS.md.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

fn messages() -> Vec<Vec<u8>> {
    let text = include_str!("../tests/fixtures/scan_1_t0/server.sexp");
    text.lines().map(|l| l.as_bytes().to_vec()).collect()
}

fn bench_parse(c: &mut Criterion) {
    let msgs = messages();
    let bytes: usize = msgs.iter().map(Vec::len).sum();
    let mut group = c.benchmark_group("parse");
    group.throughput(Throughput::Bytes(bytes as u64));
    group.bench_function(format!("{} recorded messages", msgs.len()), |b| {
        b.iter(|| {
            let mut n = 0usize;
            for m in &msgs {
                if let Ok(p) = nao3d::protocol::parse(black_box(m)) {
                    n += p.vision.is_some() as usize;
                }
            }
            n
        })
    });
    group.finish();
}

criterion_group!(benches, bench_parse);
criterion_main!(benches);
