//! Who plays which role, and which opponent each marker shadows.
//!
//! Every agent runs the same assignment on the same shared data, so all
//! agree without talking (thesis §2.3.1: players take part by role; §4.7:
//! "our players would have to agree between themselves who blocks who").
//! The shared data are our players' unums and the positions all agents
//! share (see [`super::view::Teammate`]) and the anchor point (the centre
//! spot at a kick-off). The result does not depend on the order of the
//! input; distance ties go to the lower unum. The sync message then carries
//! the first participant's result, so residual disagreements settle.

use nalgebra::Point2;

use super::model::{Anchor, Choose, Role};
use super::view::{Opponent, Teammate};

/// The goalie's unum: never chosen by distance.
pub const GOALIE: u8 = 1;

/// The unum for each role (`None` when no free player is left), roles in
/// order: first every `Unum` role whose player is on the field, then the
/// others in file order, each taking the closest free field player.
pub fn assign(roles: &[Role], teammates: &[Teammate], ball: Point2<f64>) -> Vec<Option<u8>> {
    let mut out: Vec<Option<u8>> = vec![None; roles.len()];
    let mut taken: Vec<u8> = Vec::with_capacity(roles.len());
    for (slot, role) in out.iter_mut().zip(roles) {
        if let Choose::Unum { unum, .. } = role.choose {
            if teammates.iter().any(|t| t.unum == unum) && !taken.contains(&unum) {
                *slot = Some(unum);
                taken.push(unum);
            }
        }
    }
    for (slot, role) in out.iter_mut().zip(roles) {
        if slot.is_some() {
            continue;
        }
        let point = match &role.choose {
            Choose::ClosestTo(p)
            | Choose::Unum {
                fallback: Some(p), ..
            } => p,
            Choose::Unum { fallback: None, .. } => continue,
        };
        let origin = match point.anchor {
            Anchor::Ball => ball,
            Anchor::Field | Anchor::Role(_) => Point2::origin(),
        };
        let target = origin + nalgebra::Vector2::new(point.x.value(), point.y.value());
        let best = teammates
            .iter()
            .filter(|t| t.unum != GOALIE && !taken.contains(&t.unum))
            .map(|t| ((t.pos - target).norm(), t.unum))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some((_, unum)) = best {
            *slot = Some(unum);
            taken.push(unum);
        }
    }
    out
}

/// Pairs markers with opponents: all (marker, opponent) pairs by distance,
/// shortest first, each taking the pair if both are free. Only opponents
/// within `within` of the ball count. Returns, per marker, the index of its
/// opponent in `opponents`. Ties go by marker unum, then opponent position.
pub fn assign_marks(
    markers: &[(u8, Point2<f64>)],
    opponents: &[Opponent],
    ball: Point2<f64>,
    within: f64,
) -> Vec<Option<usize>> {
    let mut pairs: Vec<(f64, u8, usize, usize)> = Vec::new();
    for (m, (unum, pos)) in markers.iter().enumerate() {
        for (o, opp) in opponents.iter().enumerate() {
            if (opp.pos - ball).norm() <= within {
                pairs.push(((opp.pos - pos).norm(), *unum, m, o));
            }
        }
    }
    pairs.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(a.1.cmp(&b.1))
            .then(opponents[a.3].pos.x.total_cmp(&opponents[b.3].pos.x))
            .then(opponents[a.3].pos.y.total_cmp(&opponents[b.3].pos.y))
    });
    let mut out = vec![None; markers.len()];
    let mut used = vec![false; opponents.len()];
    for (_, _, m, o) in pairs {
        if out[m].is_none() && !used[o] {
            out[m] = Some(o);
            used[o] = true;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setplay::expr::Expr;
    use crate::setplay::model::Point;
    use proptest::prelude::*;

    fn role(name: &str, choose: Choose) -> Role {
        Role {
            name: name.into(),
            choose,
            when: vec![],
            line: 1,
        }
    }

    fn near(x: f64, y: f64, anchor: Anchor) -> Choose {
        Choose::ClosestTo(Point {
            anchor,
            x: Expr::number(x, 1),
            y: Expr::number(y, 1),
        })
    }

    fn mate(unum: u8, x: f64, y: f64) -> Teammate {
        Teammate {
            unum,
            pos: Point2::new(x, y),
            down: false,
        }
    }

    fn roles() -> Vec<Role> {
        vec![
            role("passer", near(-0.2, 0.0, Anchor::Ball)),
            role(
                "kicker",
                Choose::Unum {
                    unum: 9,
                    fallback: Some(Point {
                        anchor: Anchor::Field,
                        x: Expr::number(-2.5, 1),
                        y: Expr::number(-1.5, 1),
                    }),
                },
            ),
            role("wall1", near(-0.5, 2.0, Anchor::Field)),
            role("wall2", near(-0.5, -3.0, Anchor::Field)),
        ]
    }

    #[test]
    fn fixed_unum_first_then_closest_not_the_goalie() {
        let t = [
            mate(1, 0.0, 0.0),
            mate(9, -8.0, 0.0),
            mate(6, -0.3, 0.1),
            mate(7, -0.4, 1.5),
            mate(8, -1.0, -3.0),
        ];
        let a = assign(&roles(), &t, Point2::origin());
        assert_eq!(a, vec![Some(6), Some(9), Some(7), Some(8)]);
        // Without #9 the kicker falls back to the player nearest its place.
        let t = [
            mate(1, 0.0, 0.0),
            mate(6, -0.3, 0.1),
            mate(7, -0.4, 1.5),
            mate(8, -2.0, -1.0),
            mate(4, -0.6, -3.1),
        ];
        assert_eq!(
            assign(&roles(), &t, Point2::origin()),
            vec![Some(6), Some(8), Some(7), Some(4)]
        );
        // Too few players: the last role stays empty.
        let t = [mate(6, -0.3, 0.1), mate(7, -0.4, 1.5)];
        assert_eq!(
            assign(&roles(), &t, Point2::origin()),
            vec![Some(6), Some(7), None, None]
        );
    }

    #[test]
    fn ties_go_to_the_lower_unum() {
        let t = [mate(8, 1.0, 0.0), mate(5, -1.0, 0.0)];
        let r = [role("a", near(0.0, 0.0, Anchor::Field))];
        assert_eq!(assign(&r, &t, Point2::origin()), vec![Some(5)]);
    }

    #[test]
    fn marks_pair_nearest_first() {
        let opp = |x: f64, y: f64| Opponent {
            unum: None,
            pos: Point2::new(x, y),
        };
        let opponents = [opp(2.0, 0.0), opp(2.0, 3.0), opp(12.0, 0.0)];
        let markers = [
            (4, Point2::new(0.0, 3.0)),
            (5, Point2::new(0.0, 0.5)),
            (6, Point2::new(0.0, -3.0)),
        ];
        let m = assign_marks(&markers, &opponents, Point2::origin(), 6.0);
        assert_eq!(m, vec![Some(1), Some(0), None]);
    }

    fn team() -> impl Strategy<Value = Vec<Teammate>> {
        proptest::collection::btree_map(1u8..=11, (-15.0f64..0.0, -10.0f64..10.0), 0..=11).prop_map(
            |m| {
                m.into_iter()
                    .map(|(u, (x, y))| Teammate {
                        unum: u,
                        pos: Point2::new(x, y),
                        down: false,
                    })
                    .collect()
            },
        )
    }

    proptest! {
        /// Two agents with the same shared data but their own private
        /// knowledge (here: their own fallen state and the order in which
        /// their world model lists players) compute the same assignment; no
        /// player holds two roles; with enough field players no role is
        /// empty.
        #[test]
        fn agents_agree(team in team(), seed in any::<u64>(), down in any::<u16>()) {
            let mut other = team.clone();
            let n = other.len().max(1);
            other.rotate_left((seed as usize) % n);
            if seed % 2 == 1 { other.reverse(); }
            for (k, t) in other.iter_mut().enumerate() { t.down = down >> (k % 16) & 1 == 1; }
            let r = roles();
            let a = assign(&r, &team, Point2::origin());
            let b = assign(&r, &other, Point2::origin());
            prop_assert_eq!(&a, &b);
            let filled: Vec<u8> = a.iter().flatten().copied().collect();
            let mut dedup = filled.clone();
            dedup.sort_unstable();
            dedup.dedup();
            prop_assert_eq!(dedup.len(), filled.len(), "a player in two roles: {:?}", a);
            let field_players = team.iter().filter(|t| t.unum != GOALIE).count();
            if field_players >= r.len() {
                prop_assert!(a.iter().all(Option::is_some), "a role left empty: {:?}", a);
            }
            for u in &filled { prop_assert!(team.iter().any(|t| t.unum == *u)); }
        }

        #[test]
        fn marks_are_distinct_and_order_free(
            markers in proptest::collection::vec((1u8..=11, -5.0f64..0.0, -5.0f64..5.0), 0..6),
            opps in proptest::collection::vec((-2.0f64..8.0, -6.0f64..6.0), 0..8),
        ) {
            let markers: Vec<(u8, Point2<f64>)> = markers.into_iter().map(|(u, x, y)| (u, Point2::new(x, y))).collect();
            let opponents: Vec<Opponent> = opps.iter().map(|&(x, y)| Opponent { unum: None, pos: Point2::new(x, y) }).collect();
            let a = assign_marks(&markers, &opponents, Point2::origin(), 6.0);
            let mut used: Vec<usize> = a.iter().flatten().copied().collect();
            let n = used.len();
            used.sort_unstable();
            used.dedup();
            prop_assert_eq!(used.len(), n);
            // Reversing the opponents list changes indices, not who is marked.
            let rev: Vec<Opponent> = opponents.iter().rev().copied().collect();
            let b = assign_marks(&markers, &rev, Point2::origin(), 6.0);
            for (x, y) in a.iter().zip(&b) {
                let px = x.map(|i| opponents[i].pos);
                let py = y.map(|i| rev[i].pos);
                prop_assert_eq!(px, py);
            }
        }
    }
}
