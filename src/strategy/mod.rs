//! Team play: situation, SBSP formation targets, DPRE roles, the active
//! player's behaviour. Sees the world, commands skills; never sees joints.
//!
//! [`Strategy::decide`] runs once a cycle after the world update and
//! returns a [`Decision`]: the order for the skills, a beam where the play
//! mode allows it, and a message to say.
//!
//! One concept a file: [`formation`] (kick-off places), [`setplay_adapter`]
//! (the setplay executor fed from the world), [`setplay_orders`] (its
//! orders as ours), [`behaviour`] (ball behaviours: the shot, walk-only
//! approaches).

pub mod behaviour;
pub mod formation;
pub mod setplay_adapter;
pub mod setplay_orders;

use nalgebra::Point2;

use crate::protocol::{Beam, SayMessage};
use crate::setplay::bind::BoundSetplay;
use crate::skills::kick::KickOrder;
use crate::skills::walk::{Pose2, WalkCommand};
use crate::world::game::PlayMode;
use crate::world::{field, World};

use self::behaviour::BehaviourParams;
use self::formation::BeamFormation;
use self::setplay_adapter::SetplayAdapter;
use self::setplay_orders::OrderContext;

/// What the skills are told to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Order {
    /// Stand still (finishing a step under way).
    Stand,
    /// Walk with this command, robot frame.
    Walk(WalkCommand),
    /// Walk with this command's forward and sideways speeds, holding the
    /// heading the torso had when the order began (the command's turn is
    /// ignored): straight lines for benches and approaches.
    WalkStraight(WalkCommand),
    /// Walk to this pose (team frame) with the walk-to controller, around
    /// the players near the way, and around the ball at `avoid_ball` when
    /// given (a kick approach must not push the ball on the way).
    WalkTo {
        target: Pose2,
        avoid_ball: Option<Point2<f64>>,
    },
    /// The blocking crouch (thesis §4.7) where the robot stands.
    Crouch,
    /// Approach the ball and kick it (skills::kick).
    Kick(KickOrder),
    /// Fall over on purpose, then let fall handling get up (the get-up
    /// bench): once per order.
    Fall { direction: FallDirection },
}

/// Which way an [`Order::Fall`] tips the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FallDirection {
    /// Onto the face.
    Forward,
    /// Onto the back.
    Backward,
    /// Onto the left side.
    Left,
    /// Onto the right side.
    Right,
}

/// One cycle's decision.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    pub order: Order,
    pub beam: Option<Beam>,
    pub say: Option<SayMessage>,
}

/// A beam is sent again in the same beam mode only if its target moved
/// this much (m, deg): the server adds noise to every beam (protocol.md §7).
const BEAM_AGAIN_M: f64 = 0.05;
const BEAM_AGAIN_DEG: f64 = 3.0;

pub use crate::world::field::BEAM_OWN_HALF_MARGIN_M;

/// `b` kept where the server lets it stay before a kick-off: the torso at
/// least [`BEAM_OWN_HALF_MARGIN_M`] inside the own half (team frame: own
/// half is x < 0) and on the field.
pub fn legal_beam(b: Beam) -> Beam {
    Beam {
        x: b.x.clamp(-field::HALF_LENGTH, -BEAM_OWN_HALF_MARGIN_M),
        y: b.y.clamp(-field::HALF_WIDTH, field::HALF_WIDTH),
        rotation_deg: b.rotation_deg,
    }
}

/// One player's strategy state.
#[derive(Debug, Clone)]
pub struct Strategy {
    formation: BeamFormation,
    behaviour: BehaviourParams,
    setplays: Option<SetplayAdapter>,
    /// The beam mode in which this player last beamed, and where to.
    beamed: Option<(PlayMode, Beam)>,
    /// Last cycle's shot was the kick (not the walk to behind the ball):
    /// the hand-over's hysteresis ([`behaviour::shoot`]).
    shooting: bool,
    /// Last cycle this player was the one nearest the ball (its hysteresis,
    /// [`behaviour::nearest_to_ball`]).
    nearest: bool,
}

impl Strategy {
    pub fn new(formation: BeamFormation) -> Strategy {
        Strategy {
            formation,
            behaviour: BehaviourParams::builtin(),
            setplays: None,
            beamed: None,
            shooting: false,
            nearest: false,
        }
    }

    /// Runs these setplays (from `setplay::load_setplays`) for player `me`.
    pub fn with_setplays(mut self, book: Vec<BoundSetplay>, me: u8) -> Strategy {
        self.setplays = Some(SetplayAdapter::new(book, me, &self.formation));
        self
    }

    /// Uses these behaviour parameters (`params/behaviour.toml`).
    pub fn with_behaviour(mut self, behaviour: BehaviourParams) -> Strategy {
        self.behaviour = behaviour;
        self
    }

    /// The running setplay, step and role, if any.
    pub fn setplay_status(&self) -> Option<crate::setplay::executor::Status<'_>> {
        self.setplays.as_ref()?.status()
    }

    /// This cycle's decision: the running setplay's order if it gives one;
    /// else normal play: beam to the formation's kick-off place in a beam
    /// mode, the nearest player shoots at the goal in play-on
    /// ([`behaviour::nearest_to_ball`], [`behaviour::shoot`]), the others
    /// stand. Beams go once
    /// each time a beam mode begins (again only if the target moves), and
    /// only when the side is known.
    pub fn decide(&mut self, world: &World) -> Decision {
        let mode = world.game.play_mode();
        let beam_mode = mode.is_some_and(|m| m.allows_beam());
        if !beam_mode {
            self.beamed = None;
        }
        let own = own_pose(world);
        let cycle = self.setplays.as_mut().and_then(|a| a.tick(world));
        let say = cycle
            .as_ref()
            .and_then(|c| c.tick.say)
            .and_then(|m| m.to_say());
        let (order, beam_to) = match cycle.as_ref().and_then(|c| c.tick.order.map(|o| (o, c))) {
            Some((o, c)) => {
                let ctx = OrderContext {
                    beam_mode,
                    own,
                    ball: c.ball.pos,
                };
                setplay_orders::from_setplay(&o, &ctx, &self.behaviour)
            }
            None => self.normal_play(world, mode, cycle.map(|c| c.play_mode)),
        };
        let beam = match (beam_to, mode) {
            (Some(b), Some(m)) if beam_mode && world.game.side.is_some() => {
                self.beam_once(m, legal_beam(b))
            }
            _ => None,
        };
        Decision { order, beam, say }
    }

    fn normal_play(
        &mut self,
        world: &World,
        mode: Option<PlayMode>,
        setplay_mode: Option<PlayMode>,
    ) -> (Order, Option<Beam>) {
        let shooting = std::mem::take(&mut self.shooting);
        let holding = std::mem::take(&mut self.nearest);
        if mode.is_some_and(|m| m.allows_beam()) {
            let beam = world.game.unum.and_then(|u| self.formation.position(u));
            return (Order::Stand, beam);
        }
        if mode == Some(PlayMode::PlayOn) && self.behaviour.nearest_walks_to_ball {
            let ball = setplay_mode
                .map(|m| setplay_adapter::setplay_ball(world, m).pos)
                .or_else(|| world.ball.position().map(|p| Point2::new(p.x, p.y)));
            if let Some(ball) = ball {
                if world.ball.known() && behaviour::nearest_to_ball(world, ball, holding) {
                    self.nearest = true;
                    let goal = Point2::new(field::HALF_LENGTH, 0.0);
                    let order = if self.behaviour.nearest_kicks {
                        let shot = behaviour::shoot(
                            ball,
                            goal,
                            own_pose(world),
                            shooting,
                            &self.behaviour,
                        );
                        self.shooting = matches!(shot, Order::Kick(_));
                        shot
                    } else {
                        behaviour::approach_ball_for_kick(ball, goal, &self.behaviour)
                    };
                    return (order, None);
                }
            }
        }
        (Order::Stand, None)
    }

    fn beam_once(&mut self, mode: PlayMode, b: Beam) -> Option<Beam> {
        if let Some((m, last)) = self.beamed {
            let same = m == mode
                && (last.x - b.x).hypot(last.y - b.y) < BEAM_AGAIN_M
                && (last.rotation_deg - b.rotation_deg).abs() < BEAM_AGAIN_DEG;
            if same {
                return None;
            }
        }
        self.beamed = Some((mode, b));
        Some(b)
    }
}

/// The torso's pose in the team frame, when localized.
pub fn own_pose(world: &World) -> Option<Pose2> {
    let p = world.torso_position()?;
    let h = world.torso_heading()?;
    Some(Pose2::new(p.x, p.y, h)).filter(Pose2::is_finite)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::parse;
    use crate::setplay::load_setplays;
    use crate::world::WorldConfig;
    use std::path::Path;

    fn setup(unum: u8) -> (Strategy, World) {
        let book = load_setplays(Path::new("setplays")).unwrap();
        let s = Strategy::new(BeamFormation::builtin()).with_setplays(book, unum);
        let w = World::new(WorldConfig {
            robot_type: None,
            team_name: Some("nao3d".to_owned()),
            unum: Some(unum),
            side: None,
        });
        (s, w)
    }

    #[test]
    fn the_passer_beams_to_the_setplay_place_not_the_formation() {
        let (mut s, mut w) = setup(11);
        w.update(&parse(b"(GS (unum 11) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        let d = s.decide(&w);
        let b = d.beam.expect("a beam");
        assert!((b.x + 0.3).abs() < 1e-9 && b.y.abs() < 1e-9, "{b:?}");
        assert_eq!(d.order, Order::Stand);
        assert!(d.say.is_some_and(|m| m.as_str().starts_with('$')));
        // once
        assert!(s.decide(&w).beam.is_none());
        // a player without a part beams to its formation place
        let (mut s, mut w) = setup(4);
        w.update(&parse(b"(GS (unum 4) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        let b = s.decide(&w).beam.unwrap();
        assert_eq!((b.x, b.y), (-11.0, 0.0));
    }

    #[test]
    fn at_our_kick_off_the_passer_passes_and_others_stand() {
        let (mut s, mut w) = setup(11);
        w.update(&parse(b"(GS (unum 11) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        s.decide(&w);
        w.update(&parse(b"(GS (t 0.00) (pm KickOff_Left))").unwrap());
        let d = s.decide(&w);
        assert!(d.beam.is_none());
        // it passes back toward the kicker's side (the base pass target
        // (-2.3, -1.45) from the ball at the centre)
        let Order::Kick(k) = d.order else {
            panic!("{:?}", d.order)
        };
        assert!(
            matches!(k.kind, crate::skills::kick::KickKind::Pass { distance } if distance > 2.0)
        );
        assert!((k.direction - (-1.45f64).atan2(-2.3)).abs() < 1e-9, "{k:?}");
        let status = s.setplay_status().unwrap();
        assert_eq!((status.step, status.role), ("pass", Some("passer")));
        let (mut s, mut w) = setup(4);
        w.update(&parse(b"(GS (unum 4) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        s.decide(&w);
        w.update(&parse(b"(GS (t 0.00) (pm KickOff_Left))").unwrap());
        assert_eq!(s.decide(&w).order, Order::Stand);
    }

    #[test]
    fn without_setplays_the_formation_beam_stays() {
        let mut s = Strategy::new(BeamFormation::builtin());
        let mut w = World::new(WorldConfig::default());
        w.update(&parse(b"(GS (unum 7) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        let b = s.decide(&w).beam.unwrap();
        assert_eq!((b.x, b.y), (-5.0, 0.0));
        w.update(&parse(b"(GS (t 0.00) (pm PlayOn))").unwrap());
        // not localized: nobody walks to the ball
        assert_eq!(s.decide(&w).order, Order::Stand);
    }

    /// A lone player 7 beamed to (-1, 0) facing the goal, then in PlayOn
    /// seeing the ball straight ahead at `(pol r 0 v)`.
    fn lone_player_seeing_the_ball(behaviour: BehaviourParams, pol: &str) -> (Strategy, World) {
        let s = Strategy::new(BeamFormation::builtin()).with_behaviour(behaviour);
        let mut w = World::new(WorldConfig {
            team_name: Some("nao3d".to_owned()),
            ..WorldConfig::default()
        });
        let first = b"(time (now 1.00))(GS (unum 7) (team left) (t 0.00) (pm BeforeKickOff))";
        w.update(&parse(first).unwrap());
        w.beamed(-1.0, 0.0, 0.0);
        for t in ["1.02", "1.04", "1.06"] {
            let m = format!("(time (now {t}))(GS (t 0.00) (pm BeforeKickOff))");
            w.update(&parse(m.as_bytes()).unwrap());
        }
        for t in ["1.08", "1.10", "1.12"] {
            let m = format!("(time (now {t}))(GS (t 0.10) (pm PlayOn))(See (B (pol {pol})))");
            w.update(&parse(m.as_bytes()).unwrap());
        }
        (s, w)
    }

    #[test]
    fn in_play_on_the_nearest_player_shoots_at_the_goal() {
        let goal = Point2::new(field::HALF_LENGTH, 0.0);
        let shooter = BehaviourParams {
            nearest_kicks: true,
            ..BehaviourParams::builtin()
        };
        // the ball 1.2 m ahead: walk around to behind it first
        let (mut s, w) = lone_player_seeing_the_ball(shooter, "1.3 0 -20");
        let ball = w.ball.position().expect("the ball is seen");
        assert!(
            ball.x > -0.2 && ball.x < 0.5 && ball.y.abs() < 0.05,
            "{ball:?}"
        );
        let Order::WalkTo { target, avoid_ball } = s.decide(&w).order else {
            panic!("not a walk: {:?}", s.decide(&w).order)
        };
        assert!(avoid_ball.is_some());
        assert!(
            (target.x - (ball.x - s.behaviour.shot_from)).abs() < 0.05,
            "{target:?}"
        );
        // the ball 0.5-0.6 m ahead (the kick bench's start): the long kick
        let (mut s, w) = lone_player_seeing_the_ball(shooter, "0.7 0 -40");
        let ball = w.ball.position().expect("the ball is seen");
        assert!(ball.x > -0.6 && ball.x < -0.3, "{ball:?}");
        let Order::Kick(k) = s.decide(&w).order else {
            panic!("not a kick: {:?}", s.decide(&w).order)
        };
        assert_eq!(k.kind, crate::skills::kick::KickKind::Long);
        let want = (goal.y - ball.y).atan2(goal.x - ball.x);
        assert!((k.direction - want).abs() < 1e-9, "{k:?} vs {want}");
        // without kicks it walks to the approach pose behind the ball
        let walk_only = BehaviourParams {
            nearest_kicks: false,
            ..BehaviourParams::builtin()
        };
        let (mut s, w) = lone_player_seeing_the_ball(walk_only, "0.7 0 -40");
        let Order::WalkTo { target, .. } = s.decide(&w).order else {
            panic!("{:?}", s.decide(&w).order)
        };
        assert!((target.x - (ball.x - s.behaviour.approach_distance)).abs() < 0.05);
    }

    #[test]
    fn the_player_at_the_ball_keeps_it_until_a_teammate_is_clearly_nearer() {
        let (mut s, mut w) = lone_player_seeing_the_ball(BehaviourParams::builtin(), "0.7 0 -40");
        // going to the ball: a shot (walk behind it or kick), not standing
        let at_ball = |o: Order| matches!(o, Order::WalkTo { .. } | Order::Kick(_));
        assert!(at_ball(s.decide(&w).order), "nearest alone");
        // teammate 8 comes a little nearer the ball than this player
        let mate = |d: f64, bearing: f64| {
            format!(
                "(time (now 1.14))(GS (t 0.16) (pm PlayOn))(See (B (pol 0.7 0 -40)) \
                 (P (team nao3d) (id 8) (head (pol {d} {bearing} 0))))"
            )
        };
        w.update(&parse(mate(0.75, -35.0).as_bytes()).unwrap());
        let t = w
            .players
            .teammates()
            .find(|t| t.unum == 8)
            .expect("teammate 8 seen");
        let ball = w.ball.position().unwrap();
        let theirs = (t.pos.x - ball.x).hypot(t.pos.y - ball.y);
        let own = w.torso_position().unwrap();
        let mine = (own.x - ball.x).hypot(own.y - ball.y);
        assert!(
            theirs < mine && theirs > mine - behaviour::NEAREST_HYSTERESIS_M,
            "{theirs} {mine}"
        );
        // this player keeps the ball ...
        assert!(at_ball(s.decide(&w).order));
        // ... which a player that did not have it would leave to 8
        let (mut fresh, _) = lone_player_seeing_the_ball(BehaviourParams::builtin(), "0.7 0 -40");
        assert_eq!(fresh.decide(&w).order, Order::Stand);
        // a teammate much nearer takes it over
        w.update(&parse(mate(0.6, 0.0).as_bytes()).unwrap());
        let t = w.players.teammates().find(|t| t.unum == 8).unwrap();
        let theirs = (t.pos.x - ball.x).hypot(t.pos.y - ball.y);
        assert!(
            theirs < mine - behaviour::NEAREST_HYSTERESIS_M,
            "{theirs} {mine}"
        );
        assert_eq!(s.decide(&w).order, Order::Stand);
    }

    #[test]
    fn beams_keep_the_body_out_of_the_opponents_half() {
        // a setplay place 0.1 m behind the line (which the server would
        // punish by 2.2-4.4 m) becomes 0.3 m behind it; the heading stays
        let near_line = Beam {
            x: -0.1,
            y: -0.2,
            rotation_deg: 30.0,
        };
        let b = legal_beam(near_line);
        assert_eq!(
            (b.x, b.y, b.rotation_deg),
            (-BEAM_OWN_HALF_MARGIN_M, -0.2, 30.0)
        );
        // in the opponents' half or off the field: back inside
        let b = legal_beam(Beam {
            x: 3.0,
            y: 12.0,
            rotation_deg: 0.0,
        });
        assert_eq!((b.x, b.y), (-BEAM_OWN_HALF_MARGIN_M, field::HALF_WIDTH));
        let b = legal_beam(Beam {
            x: -20.0,
            y: -12.0,
            rotation_deg: 0.0,
        });
        assert_eq!((b.x, b.y), (-field::HALF_LENGTH, -field::HALF_WIDTH));
        // a legal place is untouched
        let far = Beam {
            x: -2.6,
            y: -1.6,
            rotation_deg: 45.0,
        };
        assert_eq!(legal_beam(far), far);
    }

    #[test]
    fn decide_sends_the_legal_beam() {
        let mut places = vec![[-5.0, 0.0, 0.0]; 11];
        places[8] = [-0.05, 0.5, 0.0];
        let f = BeamFormation { positions: places };
        let mut s = Strategy::new(f);
        let mut w = World::new(WorldConfig::default());
        w.update(&parse(b"(GS (unum 9) (team left) (t 0.00) (pm BeforeKickOff))").unwrap());
        let b = s.decide(&w).beam.unwrap();
        assert_eq!((b.x, b.y), (-BEAM_OWN_HALF_MARGIN_M, 0.5));
    }
}
