//! Any bytes into the server-message parser: it must return, never panic,
//! and every number it accepts must be finite.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(p) = nao3d::protocol::parse(data) {
        if let Some(t) = p.time {
            assert!(t.is_finite());
        }
        for (_, a) in p.joints.iter() {
            assert!(a.is_none_or(f64::is_finite));
        }
        if let Some(v) = &p.vision {
            for l in &v.lines {
                assert!(l.start.distance.is_finite() && l.end.azimuth.is_finite());
            }
        }
    }
});
