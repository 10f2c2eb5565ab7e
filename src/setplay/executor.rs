//! The setplay executor (thesis §2.3.1, ch. 4): a plain state machine, one
//! per agent, fed a [`WorldView`] each cycle. It starts a setplay when the
//! play mode becomes one of its triggers, assigns players to roles the same
//! way on every agent ([`super::roles`]), advances steps on the conditions
//! as this agent sees them, keeps the participants in step with
//! [`SyncMessage`]s (the newer state wins; at equal age the smaller one, and
//! the earliest step start, so all converge), and hands back to normal play
//! (`order: None`) on abort or finish.
//!
//! Kick-off rules (protocol.md §8): the taker never touches twice (checked
//! in the file, [`super::validate`]); in a kick-off setplay a shot is not
//! taken while the ball is still inside the centre circle and no opponent
//! has touched it: the shooter first dribbles it out.

use nalgebra::{Point2, Vector2};

use super::bind::BoundSetplay;
use super::conditions::{holds, Context};
use super::model::{Action, Anchor, Heading, PassTarget, Point, Setplay, Target};
use super::roles::{assign, assign_marks};
use super::sync_message::{to_ds, SyncMessage, SyncState};
use super::view::{Order, PlayMode, Team, WorldView};
use crate::world::field;

/// How a setplay ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Finished,
    Aborted,
}

/// Something that happened this cycle (for logs and tests).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    /// Started on a trigger, or `joined` from a teammate's message.
    Started {
        setplay: u8,
        joined: bool,
    },
    /// Now in step `step` (by own conditions or a teammate's message).
    Stepped {
        setplay: u8,
        step: usize,
    },
    Ended {
        setplay: u8,
        outcome: Outcome,
    },
}

/// The executor's answer for one cycle.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tick {
    /// This agent's order; `None`: normal play.
    pub order: Option<Order>,
    /// A message to say, if the say slot is free.
    pub say: Option<SyncMessage>,
    pub events: Vec<Event>,
}

/// Cycles between repeats of the state: 0.5 s at 50 cycles a second.
pub const REPEAT_EVERY: u32 = 25;
/// A new state (a start, a change, an answer to a larger state heard, an
/// end) is said this many times more, this many cycles apart: a listener
/// hears one teammate message in two cycles and loses the rest
/// (protocol.md §4).
pub const BURST: u8 = 3;
pub const BURST_EVERY: u32 = 3;

/// A distance at which an opponent is taken to have touched the ball.
pub const OPPONENT_TOUCH: f64 = 0.25;
/// How far outside the centre circle the ball must be before a kick-off
/// shot, metres (the ball's own size and the error of its estimate).
pub const CIRCLE_MARGIN: f64 = 0.2;

#[derive(Debug, Clone)]
struct Running {
    book: usize,
    step: usize,
    seq: u8,
    started: f64,
    step_started: f64,
    ball_at_step_start: Point2<f64>,
    assignment: Vec<Option<u8>>,
    /// Cycles since this agent last said the state.
    since_said: u32,
    /// This agent made the last change (it repeats it, like the leader).
    told: bool,
    /// Joined from a message this cycle: judge transitions from the next.
    joined: bool,
    /// Says of the state still to come ([`BURST`]).
    burst: u8,
    opponent_touched: bool,
}

/// What runs now, for strategy and logs.
#[derive(Debug, Clone, PartialEq)]
pub struct Status<'a> {
    pub setplay: &'a str,
    pub step: &'a str,
    /// This agent's role, if it takes part.
    pub role: Option<&'a str>,
}

/// One agent's setplay executor.
#[derive(Debug, Clone)]
pub struct Executor {
    book: Vec<BoundSetplay>,
    me: u8,
    last_mode: Option<PlayMode>,
    run: Option<Running>,
    /// The setplay that just ended and the play mode then: it is not
    /// restarted or joined until the mode changes.
    ended: Option<(u8, PlayMode)>,
    down_since: [Option<f64>; 12],
    /// The end of the last setplay, still to be said: message, says left,
    /// cycles since the last.
    farewell: Option<(SyncMessage, u8, u32)>,
    /// The first participant (and whoever made the last change) repeats
    /// the state every this many cycles (game time stands still before a
    /// kick-off, cycles do not). A teammate hears one message in two cycles
    /// at most (protocol.md §4).
    pub repeat_every: u32,
}

impl Executor {
    /// An executor for player `me` with these setplays (the first whose
    /// trigger matches wins).
    pub fn new(book: Vec<BoundSetplay>, me: u8) -> Executor {
        Executor {
            book,
            me,
            last_mode: None,
            run: None,
            ended: None,
            down_since: [None; 12],
            farewell: None,
            repeat_every: REPEAT_EVERY,
        }
    }

    pub fn status(&self) -> Option<Status<'_>> {
        let run = self.run.as_ref()?;
        let sp = &self.book[run.book].setplay;
        let role = run
            .assignment
            .iter()
            .position(|u| *u == Some(self.me))
            .map(|k| sp.roles[k].name.as_str());
        Some(Status {
            setplay: &sp.name,
            step: &sp.steps[run.step].name,
            role,
        })
    }

    /// The unum for each role of the running setplay.
    pub fn assignment(&self) -> Option<&[Option<u8>]> {
        self.run.as_ref().map(|r| r.assignment.as_slice())
    }

    /// One cycle.
    pub fn tick(&mut self, view: &WorldView<'_>) -> Tick {
        let mut tick = Tick::default();
        for t in view.teammates {
            if let Some(slot) = self.down_since.get_mut(usize::from(t.unum)) {
                *slot = match (t.down, *slot) {
                    (true, None) => Some(view.time),
                    (true, since) => since,
                    (false, _) => None,
                };
            }
        }
        let mode_changed = self.last_mode != Some(view.play_mode);
        self.last_mode = Some(view.play_mode);
        if self.ended.is_some_and(|(_, m)| m != view.play_mode) {
            self.ended = None;
        }
        let mut started = false;
        if self.run.is_none() {
            started = self.try_start(view, mode_changed, &mut tick);
        }
        if started {
            self.farewell = None;
        }
        if let Some(run) = self.run.take() {
            self.run = self.advance(run, view, started, &mut tick);
        }
        if tick.say.is_none() && self.run.is_none() {
            if let Some((msg, left, since)) = self.farewell.as_mut() {
                *since += 1;
                if *since >= BURST_EVERY {
                    tick.say = Some(*msg);
                    *left -= 1;
                    *since = 0;
                }
                if *left == 0 {
                    self.farewell = None;
                }
            }
        }
        tick
    }

    fn blocked(&self, id: u8, mode: PlayMode) -> bool {
        self.ended == Some((id, mode))
    }

    fn try_start(&mut self, view: &WorldView<'_>, mode_changed: bool, tick: &mut Tick) -> bool {
        let mode = view.play_mode;
        // Join a teammate's setplay that this agent missed.
        for m in view.heard {
            let SyncState::Step(step) = m.state else {
                continue;
            };
            let Some(k) = self.book.iter().position(|b| b.setplay.id == m.setplay) else {
                continue;
            };
            let sp = &self.book[k].setplay;
            if self.blocked(sp.id, mode)
                || !sp.triggers.iter().any(|t| t.play_mode == mode)
                || usize::from(step) >= sp.steps.len()
            {
                continue;
            }
            let heard: Vec<Option<u8>> = m.roles().collect();
            let assignment = if heard.len() == sp.roles.len() {
                heard
            } else {
                self.assign(sp, view)
            };
            self.run = Some(Running {
                book: k,
                step: usize::from(step),
                seq: m.seq,
                started: m.since(),
                step_started: m.since(),
                ball_at_step_start: view.ball.pos,
                assignment,
                since_said: 0,
                told: false,
                joined: true,
                burst: 0,
                opponent_touched: false,
            });
            tick.events.push(Event::Started {
                setplay: sp.id,
                joined: true,
            });
            return false;
        }
        if !mode_changed {
            return false;
        }
        for (k, b) in self.book.iter().enumerate() {
            let sp = &b.setplay;
            if self.blocked(sp.id, mode) || !sp.triggers.iter().any(|t| t.play_mode == mode) {
                continue;
            }
            let assignment = self.assign(sp, view);
            if assignment.iter().any(Option::is_none) {
                tracing::debug!(setplay = %sp.name, "not enough players for every role");
                continue;
            }
            let participant = assignment.contains(&Some(self.me));
            self.run = Some(Running {
                book: k,
                step: 0,
                seq: 0,
                started: view.time,
                step_started: view.time,
                ball_at_step_start: view.ball.pos,
                assignment,
                since_said: 0,
                told: participant,
                joined: false,
                burst: BURST,
                opponent_touched: false,
            });
            tick.events.push(Event::Started {
                setplay: sp.id,
                joined: false,
            });
            return true;
        }
        false
    }

    fn assign(&self, sp: &Setplay, view: &WorldView<'_>) -> Vec<Option<u8>> {
        // The ball spot every agent knows: the centre at a kick-off.
        let anchor = if view.play_mode.is_kick_off() || view.play_mode == PlayMode::Goal(Team::Them)
        {
            Point2::origin()
        } else {
            view.ball.pos
        };
        assign(&sp.roles, view.teammates, anchor)
    }

    /// Runs one cycle of a running setplay; `None` when it ended.
    fn advance(
        &mut self,
        mut run: Running,
        view: &WorldView<'_>,
        started: bool,
        tick: &mut Tick,
    ) -> Option<Running> {
        let mut changed = false;
        let sp = &self.book[run.book].setplay;
        let id = sp.id;
        // Teammates' messages: a newer state wins.
        let mut adopted = std::mem::take(&mut run.joined);
        for m in view.heard.iter().filter(|m| m.setplay == id) {
            let step = match m.state {
                SyncState::Aborted | SyncState::Finished if m.seq >= run.seq => {
                    let outcome = if m.state == SyncState::Finished {
                        Outcome::Finished
                    } else {
                        Outcome::Aborted
                    };
                    return self.end(run, view, outcome, false, tick);
                }
                SyncState::Step(s) if usize::from(s) < sp.steps.len() => usize::from(s),
                _ => continue,
            };
            let roles: Vec<Option<u8>> = m.roles().collect();
            let roles = if roles.len() == run.assignment.len() {
                roles
            } else {
                run.assignment.clone()
            };
            let mine = (run.seq, run.step, &run.assignment, to_ds(run.step_started));
            let theirs = (m.seq, step, &roles, m.since_ds);
            let newer = m.seq > run.seq
                || (m.seq == run.seq
                    && (step, &roles, m.since_ds) < (run.step, &run.assignment, mine.3));
            if !newer && m.seq == run.seq && theirs != mine {
                // A teammate holds a larger state of the same age: answer
                // with this one, so that the smallest reaches everyone.
                run.burst = BURST;
            }
            if newer {
                if step != run.step || m.seq != run.seq {
                    run.ball_at_step_start = view.ball.pos;
                    tick.events.push(Event::Stepped { setplay: id, step });
                }
                run.seq = m.seq;
                run.step = step;
                run.step_started = m.since();
                run.assignment = roles;
                run.told = false;
                run.burst = 0;
                adopted = true;
            }
        }
        if view
            .opponents
            .iter()
            .any(|o| (o.pos - view.ball.pos).norm() <= OPPONENT_TOUCH)
        {
            run.opponent_touched = true;
        }
        if self.shot_held_back(sp, &run, view) {
            // The shooter is walking the ball out of the centre circle: that
            // is no kick, keep "ball kicked" measured from here.
            run.ball_at_step_start = view.ball.pos;
        }
        let my_role = run
            .assignment
            .iter()
            .position(|u| *u == Some(self.me))
            .map(|k| sp.roles[k].name.as_str());
        let down_since = &self.down_since;
        let assignment = &run.assignment;
        let longest_down = |roles: &[String]| -> Option<f64> {
            sp.roles
                .iter()
                .zip(assignment)
                .filter(|(r, _)| roles.is_empty() || roles.contains(&r.name))
                .filter_map(|(_, u)| {
                    (*u).and_then(|u| down_since.get(usize::from(u)).copied().flatten())
                })
                .map(|since| view.time - since)
                .reduce(f64::max)
        };
        let role_pos = |name: &str| -> Option<Point2<f64>> {
            let k = sp.role_index(name)?;
            let unum = run.assignment.get(k).copied().flatten()?;
            view.teammate(unum).map(|t| t.pos)
        };
        let ctx = Context {
            view,
            setplay_started: run.started,
            step_started: run.step_started,
            ball_at_step_start: run.ball_at_step_start,
            role_pos: &role_pos,
            longest_down: &longest_down,
        };
        let outcome = if sp.finish.iter().any(|c| holds(&c.condition, &ctx)) {
            Some(Outcome::Finished)
        } else if sp.abort.iter().any(|c| holds(&c.condition, &ctx)) {
            Some(Outcome::Aborted)
        } else {
            None
        };
        // Right after following a teammate into a step, this agent's view may
        // lag: judge the step's transitions from the next cycle on.
        let transition = sp.steps[run.step]
            .transitions
            .iter()
            .filter(|_| !adopted)
            .filter(|t| t.by.as_deref().is_none_or(|r| my_role == Some(r)))
            .find(|t| t.conditions.iter().all(|c| holds(&c.condition, &ctx)))
            .map(|t| t.target);
        let outcome = match (outcome, transition) {
            (Some(o), _) => Some(o),
            (None, Some(Target::Finish)) => Some(Outcome::Finished),
            (None, Some(Target::Abort)) => Some(Outcome::Aborted),
            (None, Some(Target::Step(k))) => {
                run.step = k;
                run.seq = run.seq.saturating_add(1).min(35);
                run.step_started = view.time;
                run.ball_at_step_start = view.ball.pos;
                changed = true;
                run.told = true;
                tick.events.push(Event::Stepped {
                    setplay: id,
                    step: k,
                });
                None
            }
            (None, None) => None,
        };
        if let Some(o) = outcome {
            return self.end(run, view, o, true, tick);
        }
        if let Some(role) = run.assignment.iter().position(|u| *u == Some(self.me)) {
            tick.order = Some(self.order(&run, view, role));
        }
        // Every agent says the state it started with (an assignment that
        // nobody in it holds must be heard too); participants say their
        // changes; the leader and whoever made the last change repeat; and
        // an agent that heard a larger state than its own answers with its
        // own, so the smallest reaches everyone.
        run.since_said = run.since_said.saturating_add(1);
        let leader = run.assignment.iter().flatten().next() == Some(&self.me);
        let participant = run.assignment.contains(&Some(self.me));
        let new_state = started || (changed && participant);
        if changed && participant {
            run.burst = BURST;
        }
        let repeat = (leader || run.told) && run.since_said >= self.repeat_every;
        let burst = run.burst > 0 && run.since_said >= BURST_EVERY;
        if new_state || repeat || burst {
            if burst && !new_state {
                run.burst -= 1;
            }
            tick.say = SyncMessage::new(
                id,
                SyncState::Step(run.step as u8),
                run.seq,
                run.step_started,
                &run.assignment,
            );
            run.since_said = 0;
        }
        Some(run)
    }

    fn end(
        &mut self,
        run: Running,
        view: &WorldView<'_>,
        outcome: Outcome,
        tell: bool,
        tick: &mut Tick,
    ) -> Option<Running> {
        let id = self.book[run.book].setplay.id;
        tick.events.push(Event::Ended {
            setplay: id,
            outcome,
        });
        tracing::debug!(setplay = id, ?outcome, "setplay ended");
        if tell && run.assignment.contains(&Some(self.me)) {
            let state = if outcome == Outcome::Finished {
                SyncState::Finished
            } else {
                SyncState::Aborted
            };
            tick.say = SyncMessage::new(id, state, run.seq, view.time, &run.assignment);
            self.farewell = tick.say.map(|m| (m, BURST, 0));
        }
        self.ended = Some((id, view.play_mode));
        None
    }

    /// Whether the step has a shot that the kick-off rules hold back: the
    /// ball is still in the centre circle and no opponent touched it.
    fn shot_held_back(&self, sp: &Setplay, run: &Running, view: &WorldView<'_>) -> bool {
        sp.is_kick_off()
            && !run.opponent_touched
            && view.ball.pos.coords.norm() <= field::CENTER_CIRCLE_RADIUS + CIRCLE_MARGIN
            && sp.steps[run.step]
                .actions
                .iter()
                .any(|a| matches!(a.action, Action::KickAtGoal { .. }))
    }

    fn order(&self, run: &Running, view: &WorldView<'_>, role: usize) -> Order {
        let sp = &self.book[run.book].setplay;
        let step = &sp.steps[run.step];
        let ball = view.ball.pos;
        let wait = Order::Wait { face: ball };
        let role_name = &sp.roles[role].name;
        let Some(ra) = step.actions.iter().find(|a| a.role == *role_name) else {
            return wait;
        };
        let role_pos = |name: &str| {
            let k = sp.role_index(name)?;
            let unum = run.assignment.get(k).copied().flatten()?;
            view.teammate(unum).map(|t| t.pos)
        };
        let at = |p: &Point| -> Point2<f64> {
            let origin = match &p.anchor {
                Anchor::Field => Point2::origin(),
                Anchor::Ball => ball,
                Anchor::Role(r) => role_pos(r).unwrap_or(ball),
            };
            origin + Vector2::new(p.x.value(), p.y.value())
        };
        let facing = |from: Point2<f64>, to: Point2<f64>| (to.y - from.y).atan2(to.x - from.x);
        match &ra.action {
            Action::MoveTo {
                at: p,
                heading,
                beam,
            } => {
                let target = at(p);
                let heading = match heading {
                    Heading::Degrees(d) => d.value().to_radians(),
                    Heading::Ball => facing(target, ball),
                    Heading::Goal => facing(target, Point2::new(field::HALF_LENGTH, 0.0)),
                };
                Order::MoveTo {
                    target,
                    heading,
                    beam: *beam,
                }
            }
            Action::PassTo { target, approach } => {
                let target = match target {
                    PassTarget::Role(r) => role_pos(r).unwrap_or(ball),
                    PassTarget::Point(p) => at(p),
                };
                Order::PassTo {
                    target,
                    distance: (target - ball).norm(),
                    approach: super::view::ApproachDeltas::from_slice(&approach.deltas)
                        .unwrap_or_default(),
                }
            }
            Action::KickAtGoal { target, approach } => {
                if self.shot_held_back(sp, run, view) {
                    // No goal before the ball left the circle (protocol.md §8).
                    let r = field::CENTER_CIRCLE_RADIUS;
                    let dir = ball
                        .coords
                        .try_normalize(1e-6)
                        .unwrap_or(Vector2::new(-1.0, 0.0));
                    return Order::Dribble {
                        target: Point2::from(dir * (r + 0.5)),
                    };
                }
                Order::KickAtGoal {
                    target: at(target),
                    approach: super::view::ApproachDeltas::from_slice(&approach.deltas)
                        .unwrap_or_default(),
                }
            }
            Action::Dribble { to } => Order::Dribble { target: at(to) },
            Action::Wait => wait,
            Action::Crouch => Order::Crouch,
            Action::Mark { within, distance } => {
                let mut markers = Vec::new();
                let mut mine = None;
                for a in step
                    .actions
                    .iter()
                    .filter(|a| matches!(a.action, Action::Mark { .. }))
                {
                    let Some(k) = sp.role_index(&a.role) else {
                        continue;
                    };
                    let Some(unum) = run.assignment.get(k).copied().flatten() else {
                        continue;
                    };
                    let Some(t) = view.teammate(unum) else {
                        continue;
                    };
                    if k == role {
                        mine = Some(markers.len());
                    }
                    markers.push((unum, t.pos));
                }
                let marks = assign_marks(&markers, view.opponents, ball, *within);
                let Some(o) = mine.and_then(|m| marks[m]) else {
                    return wait;
                };
                let opp = view.opponents[o];
                let towards = (ball - opp.pos)
                    .try_normalize(1e-6)
                    .unwrap_or(Vector2::new(-1.0, 0.0));
                let stand_at = opp.pos + towards * *distance;
                Order::Mark {
                    opponent: opp.unum,
                    opponent_pos: opp.pos,
                    stand_at,
                    heading: facing(stand_at, opp.pos),
                }
            }
        }
    }
}
