//! Field geometry of rcssserver3d 0.7.2 (protocol.md §6), own-team frame:
//! own goal at -x.

/// Half the field length (x from -15 to 15), metres.
pub const HALF_LENGTH: f64 = 15.0;
/// Half the field width (y from -10 to 10), metres.
pub const HALF_WIDTH: f64 = 10.0;
/// Half the goal mouth width, metres.
pub const GOAL_HALF_WIDTH: f64 = 1.05;
/// Goal depth behind the goal line, metres.
pub const GOAL_DEPTH: f64 = 0.6;
/// Height of the goal's crossbar, metres.
pub const GOAL_HEIGHT: f64 = 0.8;
/// Penalty area: x from 13.2 to 15 (either end), |y| <= 3.
pub const PENALTY_AREA_DEPTH: f64 = 1.8;
pub const PENALTY_AREA_HALF_WIDTH: f64 = 3.0;
/// Centre circle radius, metres.
pub const CENTER_CIRCLE_RADIUS: f64 = 2.0;
/// Ball radius, metres.
pub const BALL_RADIUS: f64 = 0.042;

/// How far behind the half-way line a beam puts the torso at least, m.
/// In `BeforeKickOff` (and after a goal) the server moves every player
/// whose body's bounding rectangle reaches into the opponents' half by
/// 2.2-4.4 m further back (rcssserver3d 0.7.2,
/// `SoccerRuleAspect::UpdateBeforeKickOff` and `ClearPlayersBeforeKickOff`:
/// `ClearPlayers(mRightHalf, FreeKickMoveDist, TI_LEFT)` on the agent's
/// bounding rectangle, not its torso). A standing NAO's feet, arms and hands
/// reach up to about 0.15 m from the torso centre in any heading; a kick-off
/// place nearer the line than this margin is a place the server punishes.
pub const BEAM_OWN_HALF_MARGIN_M: f64 = 0.3;

/// x of the penalty-area front lines (`soccer.rsg`: half length - 1.8).
pub const PENALTY_X: f64 = HALF_LENGTH - PENALTY_AREA_DEPTH;

/// A field line segment on the ground (z = 0), metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldLine {
    pub a: (f64, f64),
    pub b: (f64, f64),
}

const fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> FieldLine {
    FieldLine {
        a: (ax, ay),
        b: (bx, by),
    }
}

/// Circle vertex k (0..10) of the centre circle, at 36 k degrees
/// (`fieldring.rsg` lists the cosines and sines literally).
const fn ring(k: usize) -> (f64, f64) {
    // Copied digit for digit from fieldring.rsg, more than f64 holds.
    #[allow(clippy::excessive_precision)]
    const C: [(f64, f64); 10] = [
        (1.0, 0.0),
        (0.809_016_994_374_947_45, 0.587_785_252_292_473_14),
        (0.309_016_994_374_947_45, 0.951_056_516_295_153_53),
        (-0.309_016_994_374_947_34, 0.951_056_516_295_153_64),
        (-0.809_016_994_374_947_34, 0.587_785_252_292_473_25),
        (-1.0, 0.0),
        (-0.809_016_994_374_947_34, -0.587_785_252_292_473_25),
        (-0.309_016_994_374_947_34, -0.951_056_516_295_153_64),
        (0.309_016_994_374_947_45, -0.951_056_516_295_153_53),
        (0.809_016_994_374_947_45, -0.587_785_252_292_473_14),
    ];
    (C[k].0 * CENTER_CIRCLE_RADIUS, C[k].1 * CENTER_CIRCLE_RADIUS)
}

const fn chord(k: usize) -> FieldLine {
    let a = ring(k);
    let b = ring((k + 1) % 10);
    seg(a.0, a.1, b.0, b.1)
}

/// The 21 line segments the server's vision reports (`soccer.rsg`,
/// `fieldline.rsg`, `fieldring.rsg`): centre line, goal lines, touch lines,
/// six penalty-area lines, ten centre-circle chords. The set is symmetric
/// under the 180 degree turn, so it is the same in both teams' frames.
pub const LINES: [FieldLine; 21] = [
    seg(0.0, -HALF_WIDTH, 0.0, HALF_WIDTH),
    seg(HALF_LENGTH, -HALF_WIDTH, HALF_LENGTH, HALF_WIDTH),
    seg(-HALF_LENGTH, -HALF_WIDTH, -HALF_LENGTH, HALF_WIDTH),
    seg(HALF_LENGTH, HALF_WIDTH, -HALF_LENGTH, HALF_WIDTH),
    seg(HALF_LENGTH, -HALF_WIDTH, -HALF_LENGTH, -HALF_WIDTH),
    seg(
        PENALTY_X,
        PENALTY_AREA_HALF_WIDTH,
        PENALTY_X,
        -PENALTY_AREA_HALF_WIDTH,
    ),
    seg(
        PENALTY_X,
        PENALTY_AREA_HALF_WIDTH,
        HALF_LENGTH,
        PENALTY_AREA_HALF_WIDTH,
    ),
    seg(
        PENALTY_X,
        -PENALTY_AREA_HALF_WIDTH,
        HALF_LENGTH,
        -PENALTY_AREA_HALF_WIDTH,
    ),
    seg(
        -PENALTY_X,
        PENALTY_AREA_HALF_WIDTH,
        -PENALTY_X,
        -PENALTY_AREA_HALF_WIDTH,
    ),
    seg(
        -PENALTY_X,
        PENALTY_AREA_HALF_WIDTH,
        -HALF_LENGTH,
        PENALTY_AREA_HALF_WIDTH,
    ),
    seg(
        -PENALTY_X,
        -PENALTY_AREA_HALF_WIDTH,
        -HALF_LENGTH,
        -PENALTY_AREA_HALF_WIDTH,
    ),
    chord(0),
    chord(1),
    chord(2),
    chord(3),
    chord(4),
    chord(5),
    chord(6),
    chord(7),
    chord(8),
    chord(9),
];

/// Where lines end (field corners, centre-line ends, penalty-area corners,
/// circle vertices): a seen line end that was not clipped by the view is
/// one of these.
pub const LINE_ENDS: [(f64, f64); 24] = [
    (HALF_LENGTH, HALF_WIDTH),
    (HALF_LENGTH, -HALF_WIDTH),
    (-HALF_LENGTH, HALF_WIDTH),
    (-HALF_LENGTH, -HALF_WIDTH),
    (0.0, HALF_WIDTH),
    (0.0, -HALF_WIDTH),
    (PENALTY_X, PENALTY_AREA_HALF_WIDTH),
    (PENALTY_X, -PENALTY_AREA_HALF_WIDTH),
    (HALF_LENGTH, PENALTY_AREA_HALF_WIDTH),
    (HALF_LENGTH, -PENALTY_AREA_HALF_WIDTH),
    (-PENALTY_X, PENALTY_AREA_HALF_WIDTH),
    (-PENALTY_X, -PENALTY_AREA_HALF_WIDTH),
    (-HALF_LENGTH, PENALTY_AREA_HALF_WIDTH),
    (-HALF_LENGTH, -PENALTY_AREA_HALF_WIDTH),
    ring(0),
    ring(1),
    ring(2),
    ring(3),
    ring(4),
    ring(5),
    ring(6),
    ring(7),
    ring(8),
    ring(9),
];

/// Whether a point (x, y) lies on the field, lines included.
pub fn is_on_field(x: f64, y: f64) -> bool {
    x.abs() <= HALF_LENGTH && y.abs() <= HALF_WIDTH
}

#[cfg(test)]
mod tests {
    #[test]
    fn field_bounds() {
        assert!(super::is_on_field(15.0, -10.0));
        assert!(!super::is_on_field(15.01, 0.0));
        assert!(!super::is_on_field(0.0, 10.5));
    }

    #[test]
    fn every_line_end_is_listed_and_lines_are_symmetric() {
        use super::*;
        let near = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).hypot(p.1 - q.1) < 1e-9;
        for l in LINES {
            for e in [l.a, l.b] {
                assert!(LINE_ENDS.iter().any(|&c| near(c, e)), "{e:?}");
            }
            // The 180 degree turn maps the line set onto itself.
            let m = ((-l.a.0, -l.a.1), (-l.b.0, -l.b.1));
            assert!(LINES
                .iter()
                .any(|k| (near(k.a, m.0) && near(k.b, m.1)) || (near(k.a, m.1) && near(k.b, m.0))));
        }
    }
}
