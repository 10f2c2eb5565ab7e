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

/// The kick for a ball that should travel `distance` m: a pass when a pass
/// (the IK kick's table or the keyframe kick's) reaches it, else the long
/// kick.
pub fn kick_for(p: &KickParameters, distance: f64) -> KickKind {
    let keyframe = p.keyframe_pass_table.last().map_or(0.0, |l| l[0]);
    let reach = p.ik_pass_reach().max(keyframe);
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

    #[test]
    fn keyframe_passes_extend_the_pass_reach() {
        let mut p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        p.pass_table = vec![[0.5, 0.5], [1.0, 1.0]];
        p.keyframe_pass_table = vec![[1.5, 8.0], [3.0, 2.0]];
        p.long_distance = 4.0;
        assert_eq!(kick_for(&p, 2.5), KickKind::Pass { distance: 2.5 });
        assert_eq!(kick_for(&p, 3.5), KickKind::Long);
        p.keyframe_pass_table.clear();
        assert_eq!(kick_for(&p, 2.5), KickKind::Long);
    }
}
