//! Kick choice helpers for strategy: what a kick is expected to do, from
//! the live measurements kept in `params/kick.toml` (docs/BENCHMARKS.md,
//! "Kicks (issue 7)").

use super::parameters::KickParameters;
use super::skill::KickKind;

/// Expected ball travel of a kick and its spread (one standard deviation,
/// along the kick direction), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickExpectation {
    pub distance: f64,
    pub spread: f64,
}

/// What `kind` is expected to do: a long kick its measured travel, a pass
/// its requested distance (capped by the long kick's reach).
pub fn expected(p: &KickParameters, kind: KickKind) -> KickExpectation {
    match kind {
        KickKind::Long => KickExpectation {
            distance: p.long_distance,
            spread: p.long_spread,
        },
        KickKind::Pass { distance } => KickExpectation {
            distance: distance.clamp(0.0, p.long_distance),
            spread: p.pass_spread,
        },
    }
}

/// The kick for a ball that should travel `distance` m: a pass when the
/// pass reaches it, else the long kick.
pub fn kick_for(p: &KickParameters, distance: f64) -> KickKind {
    let reach = p.pass_table.last().map_or(0.0, |l| l[0]);
    if distance <= reach.min(p.long_distance) {
        KickKind::Pass { distance }
    } else {
        KickKind::Long
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use crate::skills::kick::parameters::KickParameterSet;

    #[test]
    fn short_targets_get_a_pass_far_ones_the_long_kick() {
        let p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        let short = 0.5 * p.long_distance;
        assert_eq!(kick_for(&p, short), KickKind::Pass { distance: short });
        assert_eq!(kick_for(&p, 40.0), KickKind::Long);
        let e = expected(&p, KickKind::Pass { distance: 100.0 });
        assert!(e.distance <= p.long_distance);
        assert_eq!(expected(&p, KickKind::Long).distance, p.long_distance);
    }
}
