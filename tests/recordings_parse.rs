//! Every recorded server message parses with zero errors: the committed
//! fixtures always, the full ../shared/recordings when present.

mod common;

use std::path::Path;

fn parse_all(dir: &Path) -> (usize, Vec<String>) {
    let text = std::fs::read(dir.join("server.sexp")).expect("server.sexp readable");
    let mut errors = Vec::new();
    let mut n = 0;
    for (i, line) in text.split(|&c| c == b'\n').enumerate() {
        if line.is_empty() {
            continue;
        }
        n += 1;
        match nao3d::protocol::parse(line) {
            Ok(p) => {
                assert!(p.time.is_some(), "{}:{}: no time", dir.display(), i + 1);
            }
            Err(e) => errors.push(format!("{}:{}: {e}", dir.display(), i + 1)),
        }
    }
    (n, errors)
}

#[test]
fn committed_fixtures_parse_without_errors() {
    let dirs = common::recording_dirs(&common::fixtures());
    assert!(dirs.len() >= 5, "fixtures missing: {dirs:?}");
    for d in dirs {
        let (n, errors) = parse_all(&d);
        assert!(n >= 300, "{}: only {n} messages", d.display());
        assert!(errors.is_empty(), "{errors:#?}");
    }
}

#[test]
fn full_shared_recordings_parse_without_errors() {
    let Some(root) = common::shared_recordings() else {
        println!("skipped: ../shared/recordings not found");
        return;
    };
    let dirs = common::recording_dirs(&root);
    assert!(!dirs.is_empty());
    let mut total = 0;
    for d in dirs {
        let (n, errors) = parse_all(&d);
        total += n;
        assert!(errors.is_empty(), "{errors:#?}");
    }
    println!("parsed {total} recorded messages, zero errors");
}

#[test]
fn vision_messages_see_what_the_truth_says_is_there() {
    // Every third message carries See; the training entries were cut out of
    // the recordings, so no training truth may appear.
    let d = common::fixtures().join("scan_1_t0");
    let text = std::fs::read_to_string(d.join("server.sexp")).unwrap();
    let mut vision = 0;
    for line in text.lines() {
        let p = nao3d::protocol::parse(line.as_bytes()).unwrap();
        if let Some(v) = &p.vision {
            vision += 1;
            assert!(
                v.landmark_count() + v.lines.len() > 0
                    || v.ball.is_some()
                    || !v.players.is_empty()
                    || line.contains("(See)")
            );
        }
        assert!(p.training.my_position.is_none());
        assert_eq!(p.unknown_predicates, 0, "{line}");
    }
    assert!(
        (90..=110).contains(&vision),
        "{vision} vision messages in 300"
    );
}
