//! The setplay executor inside strategy: each cycle the setplay
//! [`WorldView`] is built from the [`World`] and the [`Executor`] runs on it
//! (docs/setplays.md, "The executor").
//!
//! What the view holds, and why:
//! - the world's play mode (`world::game::PlayMode`, which setplays name
//!   `OurKickOff` and so on); an unknown mode runs no executor;
//! - the ball: at the centre spot in the kick-off modes (the rules hold it
//!   there, protocol.md §8, and every agent then starts from the same
//!   point), else the world's estimate;
//! - our players with positions every agent shares, so that all agents
//!   assign roles alike (`setplay::roles`): in the kick-off modes and
//!   after a goal the formation's places (`formations/beam.toml`), not each
//!   agent's estimate. Outside them there are no shared positions yet (no
//!   position messages): the agent's own estimate and the teammates it
//!   sees, the formation place for the others; the sync message's
//!   assignment then settles disagreements. `down` is the agent's own fall
//!   state, and for the others what it sees;
//! - opponents as seen; heard setplay messages of teammates parsed with
//!   [`SyncMessage::parse`] (others' talk parses to `None`).
//!
//! The buffers are kept between cycles: no allocation per cycle.

use nalgebra::{Point2, Vector2};

use super::formation::BeamFormation;
use crate::setplay::bind::BoundSetplay;
use crate::setplay::executor::{Executor, Status, Tick};
use crate::setplay::sync_message::SyncMessage;
use crate::setplay::view::{BallView, Opponent, PlayMode, Teammate, WorldView};
use crate::world::World;

/// Modes in which every agent knows where its teammates are meant to be:
/// the formation's places (kick-offs, and after a goal, when all beam).
fn shared_places(mode: PlayMode) -> bool {
    mode.is_kick_off() || matches!(mode, PlayMode::Goal(_))
}

/// The ball the setplay sees: the centre spot in the kick-off modes, else
/// the world's estimate (the centre if there is none yet).
pub fn setplay_ball(world: &World, mode: PlayMode) -> BallView {
    if mode.is_kick_off() {
        return BallView {
            pos: Point2::origin(),
            vel: Vector2::zeros(),
        };
    }
    let pos = world
        .ball
        .position()
        .map_or(Point2::origin(), |p| Point2::new(p.x, p.y));
    let vel = world.ball.velocity().unwrap_or_else(Vector2::zeros);
    BallView { pos, vel }
}

/// The executor with the view it is fed.
#[derive(Debug, Clone)]
pub struct SetplayAdapter {
    executor: Executor,
    me: u8,
    /// The formation's place for unums 1..=11.
    places: Vec<Teammate>,
    teammates: Vec<Teammate>,
    opponents: Vec<Opponent>,
    heard: Vec<SyncMessage>,
}

/// One cycle's result: the executor's tick and the view's ball and mode.
#[derive(Debug, Clone, PartialEq)]
pub struct SetplayCycle {
    pub tick: Tick,
    pub ball: BallView,
    pub play_mode: PlayMode,
}

impl SetplayAdapter {
    /// An executor for player `me` running `book` (first trigger wins).
    pub fn new(book: Vec<BoundSetplay>, me: u8, formation: &BeamFormation) -> SetplayAdapter {
        let places = (1..=11u8)
            .filter_map(|unum| {
                let b = formation.position(unum)?;
                Some(Teammate {
                    unum,
                    pos: Point2::new(b.x, b.y),
                    down: false,
                })
            })
            .collect();
        SetplayAdapter {
            executor: Executor::new(book, me),
            me,
            places,
            teammates: Vec::with_capacity(11),
            opponents: Vec::with_capacity(11),
            heard: Vec::with_capacity(4),
        }
    }

    /// Which setplay, step and role this agent has.
    pub fn status(&self) -> Option<Status<'_>> {
        self.executor.status()
    }

    /// Runs the executor for this cycle; `None` when there is no view yet
    /// (side or play mode unknown).
    pub fn tick(&mut self, world: &World) -> Option<SetplayCycle> {
        world.game.side?;
        let mode = world.game.play_mode().filter(|m| *m != PlayMode::Unknown)?;
        let time = world.game.game_time.unwrap_or(0.0);
        let ball = setplay_ball(world, mode);
        self.fill_teammates(world, mode);
        self.opponents.clear();
        self.opponents
            .extend(world.players.opponents().map(|o| Opponent {
                unum: Some(o.unum),
                pos: Point2::new(o.pos.x, o.pos.y),
            }));
        self.heard.clear();
        self.heard.extend(
            world
                .game
                .heard
                .iter()
                .filter(|h| h.direction.is_some() && h.ours != Some(false))
                .filter_map(|h| SyncMessage::parse(h.message.as_str())),
        );
        let view = WorldView {
            time,
            play_mode: mode,
            ball,
            teammates: &self.teammates,
            opponents: &self.opponents,
            heard: &self.heard,
        };
        let tick = self.executor.tick(&view);
        for e in &tick.events {
            tracing::info!(event = ?e, status = ?self.executor.status(), "setplay");
        }
        Some(SetplayCycle {
            tick,
            ball,
            play_mode: mode,
        })
    }

    fn fill_teammates(&mut self, world: &World, mode: PlayMode) {
        self.teammates.clear();
        self.teammates.extend_from_slice(&self.places);
        let shared = shared_places(mode);
        for t in &mut self.teammates {
            if t.unum == self.me {
                t.down = world.fallen;
                if !shared {
                    if let Some(p) = world.torso_position() {
                        t.pos = Point2::new(p.x, p.y);
                    }
                }
            } else if let Some(seen) = world.players.teammates().find(|p| p.unum == t.unum) {
                t.down = seen.fallen;
                if !shared {
                    t.pos = Point2::new(seen.pos.x, seen.pos.y);
                }
            }
        }
    }

    /// The view's teammates of the last cycle (tests, logs).
    pub fn teammates(&self) -> &[Teammate] {
        &self.teammates
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::parse;
    use crate::setplay::load_setplays;
    use crate::setplay::view::Order as SetplayOrder;
    use crate::world::WorldConfig;
    use std::path::Path;

    fn world(unum: u8) -> World {
        World::new(WorldConfig {
            robot_type: None,
            team_name: Some("nao3d".to_owned()),
            unum: Some(unum),
            side: None,
        })
    }

    fn book() -> Vec<BoundSetplay> {
        load_setplays(Path::new("setplays")).unwrap()
    }

    #[test]
    fn no_view_before_the_side_and_mode_are_known() {
        let mut a = SetplayAdapter::new(book(), 11, &BeamFormation::builtin());
        assert!(a.tick(&world(11)).is_none());
    }

    /// The scripted kick-off: every agent of the team, with only the game
    /// state messages, gets the same assignment and its beam order; the
    /// passer (#11, the formation's nearest to the ball) beams 0.3 m
    /// behind the centre, the kicker (#10) to (-2.6, -1.6); at our
    /// kick-off the passer is told to pass and the kicker to hold its place.
    #[test]
    fn scripted_kick_off_gives_each_agent_its_order() {
        let formation = BeamFormation::builtin();
        let mut orders = Vec::new();
        for unum in 1..=11u8 {
            let mut a = SetplayAdapter::new(book(), unum, &formation);
            let mut w = world(unum);
            let gs = format!("(GS (unum {unum}) (team left) (t 0.00) (pm BeforeKickOff))");
            w.update(&parse(gs.as_bytes()).unwrap());
            let c = a.tick(&w).unwrap();
            assert_eq!(c.play_mode, PlayMode::BeforeKickOff);
            assert_eq!(c.ball.pos, Point2::origin());
            assert_eq!(a.teammates().len(), 11);
            // the start is said by every agent
            assert!(c.tick.say.is_some(), "#{unum} says nothing");
            let before = c.tick.order;
            w.update(&parse(b"(GS (t 0.00) (pm KickOff_Left))").unwrap());
            let after = a.tick(&w).unwrap().tick.order;
            orders.push((
                unum,
                before,
                after,
                a.status().and_then(|s| s.role.map(str::to_owned)),
            ));
        }
        let role = |u: u8| orders[usize::from(u) - 1].3.clone();
        assert_eq!(role(11).as_deref(), Some("passer"));
        assert_eq!(role(10).as_deref(), Some("kicker"));
        match orders[10].1 {
            Some(SetplayOrder::MoveTo { target, beam, .. }) => {
                assert!(beam && (target - Point2::new(-0.3, 0.0)).norm() < 1e-9)
            }
            o => panic!("passer before the kick-off: {o:?}"),
        }
        match orders[9].1 {
            Some(SetplayOrder::MoveTo { target, beam, .. }) => {
                assert!(beam && (target - Point2::new(-2.6, -1.6)).norm() < 1e-9)
            }
            o => panic!("kicker before the kick-off: {o:?}"),
        }
        assert!(matches!(orders[10].2, Some(SetplayOrder::PassTo { .. })));
        assert!(matches!(
            orders[9].2,
            Some(SetplayOrder::MoveTo { beam: false, .. })
        ));
        // the others have no part (the wall is off by default)
        for u in 1..=9usize {
            assert_eq!(orders[u - 1].1, None, "#{u}");
        }
    }

    /// A teammate's message is joined from; the same words from another
    /// team are not (the agent then starts on its own trigger).
    #[test]
    fn heard_setplay_messages_of_teammates_reach_the_executor() {
        let mut a = SetplayAdapter::new(book(), 11, &BeamFormation::builtin());
        let mut w = world(11);
        w.update(&parse(b"(GS (unum 11) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        let said = a.tick(&w).unwrap().tick.say.unwrap().encode();
        for (team, joined) in [("nao3d", true), ("other", false)] {
            let mut b = SetplayAdapter::new(book(), 5, &BeamFormation::builtin());
            let mut w5 = world(5);
            w5.update(&parse(b"(GS (unum 5) (team left) (t 0.00) (pm PlayOn))").unwrap());
            assert!(b.tick(&w5).unwrap().tick.events.is_empty());
            let text = format!("(GS (t 0.00) (pm BeforeKickOff))(hear {team} 0.00 -30.0 {said})");
            w5.update(&parse(text.as_bytes()).unwrap());
            assert_eq!(w5.game.heard.len(), 1);
            let events = b.tick(&w5).unwrap().tick.events;
            assert!(
                events.contains(&crate::setplay::Event::Started { setplay: 1, joined }),
                "{team}: {events:?}"
            );
        }
    }
}
