//! The executor against a scripted world, step by step: the thesis's
//! kick-off (setplays/kickoff-mixed.xml) from BeforeKickOff through pass,
//! receive and shot to its finish, its aborts, the kick-off rules, and the
//! participants kept in step by team messages. Eleven executors, one per
//! agent, hear what the others said the cycle before.

use std::path::{Path, PathBuf};

use nalgebra::{Point2, Vector2};
use nao3d::setplay::bind::{bind, BoundSetplay, Options};
use nao3d::setplay::executor::{Event, Executor, Outcome, Tick};
use nao3d::setplay::reader::read_setplay;
use nao3d::setplay::sync_message::{SyncMessage, SyncState};
use nao3d::setplay::view::{
    BallView, Opponent, Order, PlayMode, Team as Owner, Teammate, WorldView,
};
use nao3d::setplay::xml;

/// formations/beam.toml
const BEAM: [(f64, f64); 11] = [
    (-14.0, 0.0),
    (-9.0, -3.0),
    (-9.0, 3.0),
    (-11.0, 0.0),
    (-6.0, -6.0),
    (-6.0, 6.0),
    (-5.0, 0.0),
    (-2.5, -4.0),
    (-2.5, 4.0),
    (-0.6, -1.2),
    (-1.2, 0.0),
];

fn kickoff(options: Options<'_>) -> BoundSetplay {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("setplays/kickoff-mixed.xml");
    let text = std::fs::read_to_string(&path).expect("setplay");
    let el = xml::parse(&path, &text).unwrap_or_else(|d| panic!("{d}"));
    let sp = read_setplay(&path, &el).unwrap_or_else(|d| panic!("{d}"));
    bind(&sp, Path::new("kickoff-mixed.xml"), None, options).unwrap_or_else(|d| panic!("{d}"))
}

/// The scripted world: what every agent knows alike, plus a ball each agent
/// may see differently.
struct World {
    time: f64,
    mode: PlayMode,
    ball: Point2<f64>,
    vel: Vector2<f64>,
    /// Per agent: a stale ball (this agent has not seen the change yet).
    stale_ball: Vec<(u8, Point2<f64>, Vector2<f64>)>,
    mates: Vec<Teammate>,
    opponents: Vec<Opponent>,
}

impl World {
    fn new() -> World {
        World {
            time: 0.0,
            mode: PlayMode::BeforeKickOff,
            ball: Point2::origin(),
            vel: Vector2::zeros(),
            stale_ball: Vec::new(),
            mates: BEAM
                .iter()
                .enumerate()
                .map(|(k, &(x, y))| Teammate {
                    unum: k as u8 + 1,
                    pos: Point2::new(x, y),
                    down: false,
                })
                .collect(),
            opponents: vec![Opponent {
                unum: Some(1),
                pos: Point2::new(14.0, 0.0),
            }],
        }
    }

    fn place(&mut self, unum: u8, at: Point2<f64>) {
        if let Some(t) = self.mates.iter_mut().find(|t| t.unum == unum) {
            t.pos = at;
        }
    }
}

struct Team {
    agents: Vec<(u8, Executor)>,
    /// What each agent said last cycle.
    said: Vec<(u8, SyncMessage)>,
    /// Hear as the server lets one: one teammate message in two cycles at
    /// most, the others lost (else every agent hears every message).
    budget: bool,
    cycle: usize,
    /// Per unum, the cycle it last heard a teammate.
    last_heard: [usize; 12],
}

impl Team {
    fn new(book: Vec<BoundSetplay>) -> Team {
        Team {
            agents: (1..=11)
                .map(|u| (u, Executor::new(book.clone(), u)))
                .collect(),
            said: Vec::new(),
            budget: false,
            cycle: 0,
            last_heard: [0; 12],
        }
    }

    /// One cycle for every agent; returns each agent's tick.
    fn tick(&mut self, w: &World) -> Vec<(u8, Tick)> {
        let mut out = Vec::new();
        let mut said = Vec::new();
        self.cycle += 1;
        for (unum, ex) in &mut self.agents {
            let mut heard: Vec<SyncMessage> = self
                .said
                .iter()
                .filter(|(u, _)| u != unum)
                .map(|(_, m)| *m)
                .collect();
            if self.budget {
                let slot = usize::from(*unum);
                let can_hear =
                    self.last_heard[slot] == 0 || self.cycle >= self.last_heard[slot] + 2;
                heard = if can_hear && !heard.is_empty() {
                    self.last_heard[slot] = self.cycle;
                    // "The first one processed wins": some order of the says.
                    let mix = (self.cycle as u64 * 0x9E37_79B9 + slot as u64 * 0x85EB_CA6B) >> 7;
                    vec![heard[(mix % heard.len() as u64) as usize]]
                } else {
                    Vec::new()
                };
            }
            let (pos, vel) = w
                .stale_ball
                .iter()
                .find(|(u, _, _)| u == unum)
                .map_or((w.ball, w.vel), |&(_, p, v)| (p, v));
            let view = WorldView {
                time: w.time,
                play_mode: w.mode,
                ball: BallView { pos, vel },
                teammates: &w.mates,
                opponents: &w.opponents,
                heard: &heard,
            };
            let t = ex.tick(&view);
            if let Some(m) = t.say {
                // What a teammate hears is what the say text parses back to.
                let back =
                    SyncMessage::parse(m.to_say().expect("fits a say").as_str()).expect("parses");
                said.push((*unum, back));
            }
            out.push((*unum, t));
        }
        self.said = said;
        out
    }

    /// A cycle, then the next one 20 ms later: a step decided by one role
    /// reaches the others through its message. Returns the second cycle.
    fn tick2(&mut self, w: &mut World) -> Vec<(u8, Tick)> {
        let first = self.tick(w);
        w.time += 0.02;
        let mut second = self.tick(w);
        for ((_, a), (_, b)) in first.into_iter().zip(second.iter_mut()) {
            let mut events = a.events;
            events.append(&mut b.events);
            b.events = events;
        }
        second
    }

    fn step_of(&self, unum: u8) -> Option<String> {
        self.agents
            .iter()
            .find(|(u, _)| *u == unum)
            .and_then(|(_, e)| e.status())
            .map(|s| s.step.to_owned())
    }

    fn all_in(&self, step: &str) -> bool {
        self.agents
            .iter()
            .all(|(_, e)| e.status().is_some_and(|s| s.step == step))
    }
}

fn order(ticks: &[(u8, Tick)], unum: u8) -> Option<Order> {
    ticks
        .iter()
        .find(|(u, _)| *u == unum)
        .and_then(|(_, t)| t.order)
}

fn close(a: Point2<f64>, b: (f64, f64)) -> bool {
    (a - Point2::new(b.0, b.1)).norm() < 1e-9
}

/// BeforeKickOff: everyone starts the setplay, agrees on the roles, and the
/// participants are told where to beam. Returns the team in step "position".
fn start(options: Options<'_>) -> (Team, World, Vec<(u8, Tick)>) {
    let mut team = Team::new(vec![kickoff(options)]);
    let w = World::new();
    let ticks = team.tick(&w);
    for (u, t) in &ticks {
        assert!(
            t.events.contains(&Event::Started {
                setplay: 2,
                joined: false
            }),
            "#{u}: {:?}",
            t.events
        );
    }
    (team, w, ticks)
}

#[test]
fn kick_off_walks_through_every_step_to_the_finish() {
    let (mut team, mut w, ticks) = start(Options::Only(&["CrouchWall"]));
    // Roles: the same on every agent; #11 is nearest the ball, #10 the
    // kicker's place; five distinct wall players, never the goalie.
    let first = team.agents[0].1.assignment().expect("running").to_vec();
    assert_eq!(first[..2], [Some(11), Some(10)]);
    for (u, e) in &team.agents {
        assert_eq!(e.assignment(), Some(first.as_slice()), "#{u} disagrees");
    }
    let mut wall: Vec<u8> = first[2..].iter().map(|u| u.expect("wall filled")).collect();
    wall.sort_unstable();
    wall.dedup();
    assert_eq!(wall.len(), 5);
    assert!(!wall.contains(&1) && !wall.contains(&10) && !wall.contains(&11));
    let passers: Vec<u8> = team
        .agents
        .iter()
        .filter(|(_, e)| e.status().and_then(|s| s.role) == Some("passer"))
        .map(|(u, _)| *u)
        .collect();
    assert_eq!(
        passers,
        vec![11],
        "exactly one agent believes it is the passer"
    );
    // Step "position": beam next to the ball / behind.
    let Some(Order::MoveTo {
        target, beam: true, ..
    }) = order(&ticks, 11)
    else {
        panic!("{:?}", order(&ticks, 11))
    };
    assert!(close(target, (-0.3, 0.0)));
    let Some(Order::MoveTo {
        target: k,
        heading,
        beam: true,
    }) = order(&ticks, 10)
    else {
        panic!()
    };
    assert!(close(k, (-2.6, -1.6)));
    assert!(
        (heading - (1.6f64).atan2(2.6)).abs() < 1e-9,
        "faces the ball"
    );
    assert_eq!(order(&ticks, 1), None, "the goalie plays normally");
    assert!(
        ticks.iter().any(|(_, t)| t.say.is_some()),
        "the start is announced"
    );
    // Everyone beams where told.
    for (u, t) in &ticks {
        if let Some(Order::MoveTo { target, .. }) = t.order {
            w.place(*u, target);
        }
    }
    let ticks = team.tick(&w);
    assert!(
        team.all_in("position"),
        "nothing happens before the kick-off"
    );
    assert!(ticks.iter().all(|(_, t)| t.events.is_empty()));

    // The referee starts the kick-off: pass.
    w.mode = PlayMode::KickOff(Owner::Us);
    let ticks = team.tick(&w);
    assert!(team.all_in("pass"));
    let Some(Order::PassTo {
        target,
        distance,
        approach,
    }) = order(&ticks, 11)
    else {
        panic!("{:?}", order(&ticks, 11))
    };
    assert!(close(target, (-2.3, -1.45)));
    assert!((distance - (2.3f64).hypot(1.45)).abs() < 1e-9);
    assert_eq!(approach, Default::default());
    assert_eq!(
        order(&ticks, first[2].unwrap()),
        Some(Order::Wait {
            face: Point2::origin()
        })
    );

    // The pass: the ball rolls, play is on.
    w.time = 1.0;
    w.mode = PlayMode::PlayOn;
    w.vel = Vector2::new(-2.0, -1.3);
    w.ball = Point2::new(-0.05, -0.03);
    let ticks = team.tick(&w);
    assert_eq!(
        team.step_of(11).as_deref(),
        Some("receive"),
        "the passer sees its pass go"
    );
    assert_eq!(
        team.step_of(10).as_deref(),
        Some("pass"),
        "the kicker waits for the passer's word"
    );
    assert!(ticks.iter().any(|(u, t)| *u == 11 && t.say.is_some()));
    let ticks = team.tick2(&mut w);
    assert!(team.all_in("receive"));
    let Some(Order::MoveTo { target, .. }) = order(&ticks, 11) else {
        panic!()
    };
    assert!(
        close(target, (-0.8, 1.0)),
        "the passer leaves the ball alone"
    );
    assert_eq!(
        order(&ticks, first[4].unwrap()),
        Some(Order::Crouch),
        "the wall crouches after the pass"
    );
    let Some(Order::MoveTo { target, .. }) = order(&ticks, 10) else {
        panic!()
    };
    assert!(
        close(target, (-0.35, -0.03)),
        "the kicker gets behind the ball"
    );

    // Still rolling: nothing changes.
    w.time = 1.5;
    w.ball = Point2::new(-1.2, -0.8);
    team.tick(&w);
    assert!(team.all_in("receive"));

    // The ball stops at the kicker, outside the centre circle: shoot.
    w.time = 2.5;
    w.ball = Point2::new(-2.3, -1.45);
    w.vel = Vector2::new(0.05, 0.0);
    let ticks = team.tick2(&mut w);
    assert!(team.all_in("shoot"));
    let Some(Order::KickAtGoal { target, .. }) = order(&ticks, 10) else {
        panic!("{:?}", order(&ticks, 10))
    };
    assert!(close(target, (15.0, 0.0)));

    // The shot: the setplay is done, back to normal play.
    w.time = 3.5;
    w.vel = Vector2::new(9.0, 0.8);
    w.ball = Point2::new(-1.8, -1.4);
    let ticks = team.tick2(&mut w);
    for (u, t) in &ticks {
        assert!(
            t.events.contains(&Event::Ended {
                setplay: 2,
                outcome: Outcome::Finished
            }),
            "#{u}: {:?}",
            t.events
        );
        assert_eq!(t.order, None);
    }
    assert!(team.agents.iter().all(|(_, e)| e.status().is_none()));
    // PlayOn is no trigger: it does not start again.
    w.time = 3.6;
    let ticks = team.tick(&w);
    assert!(ticks
        .iter()
        .all(|(_, t)| t.order.is_none() && t.events.is_empty()));
}

/// Walks a team (no wall) to step "receive".
fn to_receive() -> (Team, World) {
    let (mut team, mut w, _) = start(Options::FromFile);
    w.place(11, Point2::new(-0.3, 0.0));
    w.place(10, Point2::new(-2.6, -1.6));
    w.mode = PlayMode::KickOff(Owner::Us);
    team.tick(&w);
    w.time = 1.0;
    w.mode = PlayMode::PlayOn;
    w.vel = Vector2::new(-2.0, -1.3);
    team.tick2(&mut w);
    assert!(team.all_in("receive"));
    (team, w)
}

#[test]
fn no_shot_from_inside_the_centre_circle() {
    let (mut team, mut w) = to_receive();
    // A short pass: the ball stops 1.2 m from the centre.
    w.time = 2.0;
    w.ball = Point2::new(-1.0, -0.6);
    w.vel = Vector2::zeros();
    let ticks = team.tick2(&mut w);
    assert!(team.all_in("shoot"));
    let Some(Order::Dribble { target }) = order(&ticks, 10) else {
        panic!("{:?}", order(&ticks, 10))
    };
    assert!(
        (target.coords.norm() - 2.5).abs() < 1e-9,
        "out of the circle first: {target}"
    );
    assert!(target.x < 0.0 && target.y < 0.0, "along the ball's way out");
    // Once outside, the shot.
    w.time = 3.0;
    w.ball = Point2::new(-2.1, -1.3);
    let ticks = team.tick(&w);
    assert!(
        matches!(order(&ticks, 10), Some(Order::KickAtGoal { .. })),
        "{:?}",
        order(&ticks, 10)
    );
}

#[test]
fn an_opponent_on_the_ball_aborts() {
    let (mut team, mut w) = to_receive();
    w.time = 1.4;
    w.ball = Point2::new(-1.0, -0.7);
    w.vel = Vector2::new(-1.0, -0.6);
    w.opponents.push(Opponent {
        unum: Some(9),
        pos: Point2::new(-0.9, -0.6),
    });
    let ticks = team.tick(&w);
    for (u, t) in &ticks {
        assert!(
            t.events.contains(&Event::Ended {
                setplay: 2,
                outcome: Outcome::Aborted
            }),
            "#{u}"
        );
        assert_eq!(t.order, None);
    }
    let said: Vec<SyncState> = ticks
        .iter()
        .filter_map(|(_, t)| t.say.map(|m| m.state))
        .collect();
    assert!(
        !said.is_empty() && said.iter().all(|s| *s == SyncState::Aborted),
        "{said:?}"
    );
    // Not restarted while the mode stays the same.
    w.time = 1.5;
    assert!(team.tick(&w).iter().all(|(_, t)| t.order.is_none()));
}

#[test]
fn time_out_aborts() {
    let (mut team, mut w) = to_receive();
    // The ball sits still in the circle, the kicker keeps dribbling.
    w.vel = Vector2::new(1.0, 0.0);
    w.ball = Point2::new(-0.2, 0.0);
    let mut ended_at = None;
    for k in 0..=30 {
        w.time = 1.02 + f64::from(k);
        let ticks = team.tick(&w);
        if ticks.iter().any(|(_, t)| {
            t.events.iter().any(|e| {
                matches!(
                    e,
                    Event::Ended {
                        outcome: Outcome::Aborted,
                        ..
                    }
                )
            })
        }) {
            ended_at = Some(w.time);
            break;
        }
    }
    // Started at 0 (BeforeKickOff), TimeOut 25 s.
    assert_eq!(ended_at, Some(25.02));
}

#[test]
fn the_kicker_down_aborts_a_wall_player_down_does_not() {
    let (mut team, mut w, _) = start(Options::Only(&["CrouchWall"]));
    let wall = team.agents[0].1.assignment().unwrap()[2].unwrap();
    w.mode = PlayMode::KickOff(Owner::Us);
    team.tick(&w);
    w.mates.iter_mut().find(|t| t.unum == wall).unwrap().down = true;
    for k in 1..=5 {
        w.time = f64::from(k);
        team.tick(&w);
    }
    assert!(
        team.all_in("pass"),
        "a fallen wall player is no reason to stop"
    );
    w.mates.iter_mut().find(|t| t.unum == 10).unwrap().down = true;
    w.time = 6.0;
    team.tick(&w);
    w.time = 8.9;
    team.tick(&w);
    assert!(team.all_in("pass"), "down for 2.9 s only");
    w.time = 9.0;
    let ticks = team.tick(&w);
    assert!(ticks.iter().all(|(_, t)| t.events.contains(&Event::Ended {
        setplay: 2,
        outcome: Outcome::Aborted
    })));
}

#[test]
fn team_messages_keep_the_participants_in_step() {
    let (mut team, mut w, _) = start(Options::FromFile);
    w.place(11, Point2::new(-0.3, 0.0));
    w.place(10, Point2::new(-2.6, -1.6));
    w.mode = PlayMode::KickOff(Owner::Us);
    team.tick(&w);
    // Only the passer sees the ball go; everyone else still sees it still.
    w.time = 1.0;
    w.ball = Point2::new(-0.1, -0.06);
    w.vel = Vector2::new(-2.0, -1.3);
    w.stale_ball = (1..=10)
        .map(|u| (u, Point2::origin(), Vector2::zeros()))
        .collect();
    let ticks = team.tick(&w);
    assert_eq!(team.step_of(11).as_deref(), Some("receive"));
    assert_eq!(team.step_of(10).as_deref(), Some("pass"));
    let msg = ticks
        .iter()
        .find(|(u, _)| *u == 11)
        .and_then(|(_, t)| t.say)
        .expect("the passer tells");
    assert_eq!(
        (msg.state, msg.seq, msg.since()),
        (SyncState::Step(2), 2, 1.0)
    );
    // Next cycle the kicker, still blind, hears it and follows, with the
    // passer's clock for the step. Only the kicker decides when the ball has
    // stopped ("By"): the others, who still see a ball at rest, wait.
    w.time = 1.02;
    let ticks = team.tick(&w);
    assert!(
        team.all_in("receive"),
        "{:?}",
        team.agents
            .iter()
            .map(|(u, e)| (*u, e.status().map(|s| s.step.to_owned())))
            .collect::<Vec<_>>()
    );
    assert!(ticks.iter().any(|(u, t)| *u == 10
        && t.events.contains(&Event::Stepped {
            setplay: 2,
            step: 2
        })));
    // The kicker now sees the rolling ball; the others stay blind.
    w.stale_ball.retain(|(u, _, _)| *u != 10);
    w.time = 1.04;
    team.tick(&w);
    assert!(
        team.all_in("receive"),
        "the blind wall does not move on alone"
    );
    // TimeInStep 4 in "receive" then fires on every agent at once, timed
    // from 1.0 (the passer's step start), not from when each heard.
    w.stale_ball.clear();
    w.vel = Vector2::new(-1.0, -0.6);
    w.ball = Point2::new(-1.5, -1.0);
    w.time = 4.99;
    team.tick(&w);
    assert!(team.all_in("receive"));
    w.time = 5.0;
    team.tick(&w);
    assert!(team.all_in("shoot"));
}

#[test]
fn an_agent_that_missed_the_start_joins_from_messages() {
    let (mut team, mut w, _) = start(Options::FromFile);
    w.mode = PlayMode::KickOff(Owner::Us);
    w.time = 0.0;
    let ticks = team.tick(&w);
    let heard: Vec<SyncMessage> = ticks.iter().filter_map(|(_, t)| t.say).collect();
    assert!(!heard.is_empty());
    // #10 reconnects: a fresh executor, first cycle in OurKickOff.
    let mut late = Executor::new(vec![kickoff(Options::FromFile)], 10);
    let view = WorldView {
        time: 0.02,
        play_mode: w.mode,
        ball: BallView {
            pos: w.ball,
            vel: w.vel,
        },
        teammates: &w.mates,
        opponents: &w.opponents,
        heard: &heard,
    };
    let t = late.tick(&view);
    assert!(
        t.events.contains(&Event::Started {
            setplay: 2,
            joined: true
        }),
        "{:?}",
        t.events
    );
    let s = late.status().expect("running");
    assert_eq!((s.step, s.role), ("pass", Some("kicker")));
    assert!(matches!(t.order, Some(Order::MoveTo { .. })));
}

#[test]
fn the_shadow_wall_marks_distinct_opponents() {
    let (mut team, mut w, _) = start(Options::Only(&["ShadowWall"]));
    let assignment = team.agents[0].1.assignment().unwrap().to_vec();
    w.mode = PlayMode::KickOff(Owner::Us);
    w.opponents = vec![
        Opponent {
            unum: Some(2),
            pos: Point2::new(2.5, 0.5),
        },
        Opponent {
            unum: Some(3),
            pos: Point2::new(2.2, -2.0),
        },
        Opponent {
            unum: Some(4),
            pos: Point2::new(3.0, 3.0),
        },
        Opponent {
            unum: Some(5),
            pos: Point2::new(4.0, -4.0),
        },
        Opponent {
            unum: Some(6),
            pos: Point2::new(5.0, 1.0),
        },
        Opponent {
            unum: Some(1),
            pos: Point2::new(14.5, 0.0),
        },
    ];
    let ticks = team.tick(&w);
    let mut marked = Vec::new();
    for u in assignment[2..].iter().flatten() {
        let Some(Order::Mark {
            opponent,
            opponent_pos,
            stand_at,
            ..
        }) = order(&ticks, *u)
        else {
            panic!("#{u}: {:?}", order(&ticks, *u))
        };
        assert!(((stand_at - opponent_pos).norm() - 0.7).abs() < 1e-9);
        assert!(
            (stand_at - w.ball).norm() < (opponent_pos - w.ball).norm(),
            "between the opponent and the ball"
        );
        marked.push(opponent.expect("seen"));
    }
    marked.sort_unstable();
    assert_eq!(
        marked,
        vec![2, 3, 4, 5, 6],
        "each opponent once; the goalie is too far"
    );
}

#[test]
fn too_few_players_means_no_setplay() {
    let mut ex = Executor::new(vec![kickoff(Options::Only(&["CrouchWall"]))], 11);
    let mates = [
        Teammate {
            unum: 11,
            pos: Point2::new(-1.2, 0.0),
            down: false,
        },
        Teammate {
            unum: 10,
            pos: Point2::new(-0.6, -1.2),
            down: false,
        },
    ];
    let view = WorldView {
        time: 0.0,
        play_mode: PlayMode::BeforeKickOff,
        ball: BallView {
            pos: Point2::origin(),
            vel: Vector2::zeros(),
        },
        teammates: &mates,
        opponents: &[],
        heard: &[],
    };
    let t = ex.tick(&view);
    assert_eq!((t.order, t.events.len()), (None, 0));
    // Without the wall two players are enough.
    let mut ex = Executor::new(vec![kickoff(Options::FromFile)], 11);
    assert!(ex.tick(&view).order.is_some());
}

#[test]
fn their_kick_off_aborts_the_waiting_setplay() {
    let (mut team, mut w, _) = start(Options::FromFile);
    w.mode = PlayMode::KickOff(Owner::Them);
    let ticks = team.tick(&w);
    assert!(ticks.iter().all(|(_, t)| t.order.is_none()));
    assert!(team.agents.iter().all(|(_, e)| e.status().is_none()));
}

/// A free kick whose roles are chosen near the ball, which each agent sees
/// a little differently: the first assignments may differ, but after one
/// exchange of messages every agent holds the same one, and no player is
/// in two roles.
mod free_kick_agreement {
    use super::*;
    use proptest::prelude::*;

    const FREE_KICK: &str = r#"<Setplay Name="Free Kick" Id="9">
  <Trigger PlayMode="OurFreeKick"/>
  <Roles>
    <Role Name="taker" Choose="ClosestTo" Relative="Ball" X="-0.3"/>
    <Role Name="receiver" Choose="ClosestTo" Relative="Ball" X="3" Y="1"/>
  </Roles>
  <Step Name="kick">
    <Do Role="taker"><PassTo Role="receiver"/></Do>
    <Transition End="Finish"><TimeInStep Seconds="5"/></Transition>
  </Step>
</Setplay>"#;

    fn free_kick() -> BoundSetplay {
        let p = Path::new("free-kick.xml");
        let el = xml::parse(p, FREE_KICK).unwrap_or_else(|d| panic!("{d}"));
        let sp = read_setplay(p, &el).unwrap_or_else(|d| panic!("{d}"));
        bind(&sp, p, None, Options::FromFile).unwrap_or_else(|d| panic!("{d}"))
    }

    /// A team at a free kick: `mates` on the field (shared), each agent
    /// seeing the ball off by its `noise` (private).
    fn free_kick_team(
        mates: &std::collections::BTreeMap<u8, (f64, f64)>,
        noise: &[(f64, f64)],
        budget: bool,
    ) -> (Team, World) {
        let mut team = Team::new(vec![free_kick()]);
        team.budget = budget;
        team.agents.retain(|(u, _)| mates.contains_key(u));
        let mut w = World::new();
        w.mode = PlayMode::FreeKick(Owner::Us);
        w.time = 100.0;
        w.mates = mates
            .iter()
            .map(|(&u, &(x, y))| Teammate {
                unum: u,
                pos: Point2::new(x, y),
                down: false,
            })
            .collect();
        w.stale_ball = noise
            .iter()
            .enumerate()
            .map(|(k, &(dx, dy))| (k as u8 + 1, Point2::new(dx, dy), Vector2::zeros()))
            .collect();
        (team, w)
    }

    /// All agents hold one assignment, with one taker and distinct players.
    fn agreed(team: &Team) -> Result<(), TestCaseError> {
        let first = team.agents[0].1.assignment().map(<[Option<u8>]>::to_vec);
        prop_assert!(first.is_some(), "the free kick started");
        for (u, e) in &team.agents {
            prop_assert_eq!(
                e.assignment().map(<[Option<u8>]>::to_vec),
                first.clone(),
                "#{} disagrees",
                u
            );
        }
        let a = first.unwrap_or_default();
        prop_assert!(a.iter().all(Option::is_some));
        prop_assert_ne!(a[0], a[1]);
        let takers = team
            .agents
            .iter()
            .filter(|(_, e)| e.status().and_then(|s| s.role) == Some("taker"))
            .count();
        prop_assert_eq!(takers, 1);
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Everyone hears everyone: one exchange settles it.
        #[test]
        fn agents_converge(
            mates in proptest::collection::btree_map(2u8..=11, (-4.0f64..4.0, -4.0f64..4.0), 2..=10),
            noise in proptest::collection::vec((-0.4f64..0.4, -0.4f64..0.4), 11),
        ) {
            let (mut team, mut w) = free_kick_team(&mates, &noise, false);
            team.tick(&w);
            w.time += 0.02;
            team.tick(&w);
            agreed(&team)?;
        }

        /// With the server's hearing budget (one teammate message in two
        /// cycles, the rest lost) it takes longer, but within 1.5 s all agree.
        #[test]
        fn agents_converge_on_the_servers_budget(
            mates in proptest::collection::btree_map(2u8..=11, (-4.0f64..4.0, -4.0f64..4.0), 2..=10),
            noise in proptest::collection::vec((-0.4f64..0.4, -0.4f64..0.4), 11),
        ) {
            let (mut team, mut w) = free_kick_team(&mates, &noise, true);
            for _ in 0..75 {
                team.tick(&w);
                w.time += 0.02;
            }
            agreed(&team)?;
        }
    }
}

/// Ticks until `done` holds, at most `max` cycles; how many it took.
fn run_until(
    team: &mut Team,
    w: &mut World,
    max: usize,
    done: impl Fn(&Team) -> bool,
) -> Option<usize> {
    for k in 1..=max {
        team.tick(w);
        w.time += 0.02;
        if done(team) {
            return Some(k);
        }
    }
    None
}

/// The whole kick-off on the server's hearing budget (one teammate message
/// in two cycles reaches a listener, the rest are lost): every step and the
/// end still reach every agent within a few cycles.
#[test]
fn kick_off_on_the_servers_hearing_budget() {
    let mut team = Team::new(vec![kickoff(Options::Only(&["CrouchWall"]))]);
    team.budget = true;
    let mut w = World::new();
    team.tick(&w);
    assert!(team.all_in("position"));
    w.mode = PlayMode::KickOff(Owner::Us);
    assert_eq!(
        run_until(&mut team, &mut w, 1, |t| t.all_in("pass")),
        Some(1)
    );
    // The pass: only the passer judges it, the rest follow by message.
    w.mode = PlayMode::PlayOn;
    w.vel = Vector2::new(-2.0, -1.3);
    w.ball = Point2::new(-0.1, -0.06);
    let k = run_until(&mut team, &mut w, 25, |t| t.all_in("receive"));
    assert!(
        k.is_some_and(|k| k <= 12),
        "receive reached everyone after {k:?} cycles"
    );
    // The ball stops at the kicker: it judges, the rest follow.
    w.vel = Vector2::zeros();
    w.ball = Point2::new(-2.3, -1.45);
    let k = run_until(&mut team, &mut w, 25, |t| t.all_in("shoot"));
    assert!(
        k.is_some_and(|k| k <= 12),
        "shoot reached everyone after {k:?} cycles"
    );
    // The shot: the kicker ends it, its farewell reaches the others.
    w.vel = Vector2::new(9.0, 0.5);
    let k = run_until(&mut team, &mut w, 25, |t| {
        t.agents.iter().all(|(_, e)| e.status().is_none())
    });
    assert!(
        k.is_some_and(|k| k <= 12),
        "the end reached everyone after {k:?} cycles"
    );
}
