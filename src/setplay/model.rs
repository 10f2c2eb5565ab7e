//! The setplay language as types (thesis §2.2.4, §2.3.1): a setplay names
//! the roles that take part and how players are chosen for them, its
//! parameters, steps that give every role an action, transitions between
//! steps on conditions, and the abort and finish conditions that hand back to
//! normal play. `docs/setplays.md` documents the XML; [`super::reader`]
//! reads it.

use super::expr::Expr;
use super::view::{PlayMode, Team};

/// The most steps a setplay may have (they travel as one base-36 digit in
/// the sync message, two digits being kept for the outcome).
pub const MAX_STEPS: usize = 34;
/// Our players on the field.
pub const MAX_PLAYERS: usize = 11;

#[derive(Debug, Clone, PartialEq)]
pub struct Setplay {
    pub name: String,
    /// 0..=35, distinct among the loaded setplays (sent in team messages).
    pub id: u8,
    pub line: usize,
    pub triggers: Vec<Trigger>,
    pub options: Vec<OptionDecl>,
    pub parameters: Vec<Parameter>,
    pub roles: Vec<Role>,
    pub steps: Vec<Step>,
    /// Any one of these ends the setplay as failed.
    pub abort: Vec<Cond>,
    /// Any one of these ends the setplay as done.
    pub finish: Vec<Cond>,
}

/// Starts the setplay when the play mode becomes `play_mode`.
#[derive(Debug, Clone, PartialEq)]
pub struct Trigger {
    pub play_mode: PlayMode,
    pub line: usize,
}

/// A switch for parts of a setplay (the thesis's blocking wall, §4.7).
#[derive(Debug, Clone, PartialEq)]
pub struct OptionDecl {
    pub name: String,
    pub enabled: bool,
    pub line: usize,
}

/// A parameter: hand-picked base values that a definition's deltas are
/// added to (thesis §4.3). `components` optionally names each value so it
/// can be used alone.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub base: Vec<f64>,
    pub components: Vec<String>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Role {
    pub name: String,
    pub choose: Choose,
    /// Options of which at least one must be on for the role to exist;
    /// empty: always.
    pub when: Vec<String>,
    pub line: usize,
}

/// How a player is chosen for a role (see [`super::roles`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Choose {
    /// This uniform number, if it is on the field; else the free player
    /// closest to `fallback`, if given.
    Unum { unum: u8, fallback: Option<Point> },
    /// The free field player (not the goalie) closest to the point.
    ClosestTo(Point),
}

/// What a point is relative to.
#[derive(Debug, Clone, PartialEq)]
pub enum Anchor {
    Field,
    Ball,
    Role(String),
}

/// A point: `(x, y)` from its anchor.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub anchor: Anchor,
    pub x: Expr,
    pub y: Expr,
}

/// Which way to face at a MoveTo.
#[derive(Debug, Clone, PartialEq)]
pub enum Heading {
    /// Degrees in the file, 0 = towards the opponent goal.
    Degrees(Expr),
    Ball,
    Goal,
}

/// The 8 kick-approach deltas of thesis §4.4, from a parameter with 8 values.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Approach {
    pub parameter: Option<String>,
    pub deltas: [f64; 8],
}

#[derive(Debug, Clone, PartialEq)]
pub enum PassTarget {
    Role(String),
    Point(Point),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    MoveTo {
        at: Point,
        heading: Heading,
        beam: bool,
    },
    PassTo {
        target: PassTarget,
        approach: Approach,
    },
    KickAtGoal {
        target: Point,
        approach: Approach,
    },
    Dribble {
        to: Point,
    },
    Wait,
    Crouch,
    /// Shadow an opponent given by the step's assignment (thesis §4.7):
    /// opponents within `within` of the ball, standing `distance` from the
    /// opponent towards the ball.
    Mark {
        within: f64,
        distance: f64,
    },
}

impl Action {
    /// Whether the action touches the ball.
    pub fn touches_ball(&self) -> bool {
        matches!(
            self,
            Action::PassTo { .. } | Action::KickAtGoal { .. } | Action::Dribble { .. }
        )
    }

    pub fn name(&self) -> &'static str {
        match self {
            Action::MoveTo { .. } => "MoveTo",
            Action::PassTo { .. } => "PassTo",
            Action::KickAtGoal { .. } => "KickAtGoal",
            Action::Dribble { .. } => "Dribble",
            Action::Wait => "Wait",
            Action::Crouch => "Crouch",
            Action::Mark { .. } => "Mark",
        }
    }
}

/// One role's action in a step.
#[derive(Debug, Clone, PartialEq)]
pub struct RoleAction {
    pub role: String,
    pub when: Vec<String>,
    pub action: Action,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub name: String,
    pub actions: Vec<RoleAction>,
    pub transitions: Vec<Transition>,
    pub line: usize,
}

/// Where a transition leads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// Index in [`Setplay::steps`].
    Step(usize),
    /// End the setplay as done.
    Finish,
    /// End the setplay as failed.
    Abort,
}

/// Go to step `to` (or end) when all conditions hold.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// The step name, or `Finish` / `Abort` from the `End` attribute.
    pub to: String,
    /// Resolved by the reader.
    pub target: Target,
    /// Only the agent playing this role judges the conditions; the others
    /// follow its team message. `None`: every participant judges.
    pub by: Option<String>,
    pub conditions: Vec<Cond>,
    pub line: usize,
}

/// A region of the field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    Rect {
        x_min: f64,
        x_max: f64,
        y_min: f64,
        y_max: f64,
    },
    Circle {
        x: f64,
        y: f64,
        radius: f64,
    },
}

impl Region {
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match *self {
            Region::Rect {
                x_min,
                x_max,
                y_min,
                y_max,
            } => (x_min..=x_max).contains(&x) && (y_min..=y_max).contains(&y),
            Region::Circle {
                x: cx,
                y: cy,
                radius,
            } => (x - cx).hypot(y - cy) <= radius,
        }
    }
}

/// A condition, as the agent evaluating it sees the world
/// ([`super::conditions`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Condition {
    /// The ball moves faster than `speed` or is `moved` metres from where
    /// it was when the step began.
    BallKicked {
        speed: f64,
        moved: f64,
    },
    /// The ball is within `distance` of the role's player.
    BallNear {
        role: String,
        distance: f64,
    },
    /// The ball moves slower than `speed`.
    BallStopped {
        speed: f64,
    },
    /// At least `seconds` in the current step.
    TimeInStep {
        seconds: f64,
    },
    BallIn(Region),
    BallOut(Region),
    PlayMode(PlayMode),
    /// An opponent is within `distance` of the ball.
    OpponentOnBall {
        distance: f64,
    },
    /// At least `seconds` since the setplay started.
    TimeOut {
        seconds: f64,
    },
    /// A participant (of `roles`, or any if empty) has been down for at
    /// least `seconds`.
    ParticipantDown {
        seconds: f64,
        roles: Vec<String>,
    },
    /// We scored.
    Goal,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Cond {
    pub condition: Condition,
    pub line: usize,
}

impl Setplay {
    pub fn role_index(&self, name: &str) -> Option<usize> {
        self.roles.iter().position(|r| r.name == name)
    }

    pub fn parameter(&self, name: &str) -> Option<&Parameter> {
        self.parameters.iter().find(|p| p.name == name)
    }

    /// Whether every trigger is a kick-off mode (the ball is then at the
    /// centre spot and the kick-off rules of protocol.md §8 apply).
    pub fn is_kick_off(&self) -> bool {
        !self.triggers.is_empty()
            && self.triggers.iter().all(|t| {
                matches!(
                    t.play_mode,
                    PlayMode::BeforeKickOff
                        | PlayMode::KickOff(Team::Us)
                        | PlayMode::Goal(Team::Them)
                )
            })
    }

    /// Every expression, for binding parameters.
    pub fn visit_exprs_mut(
        &mut self,
        f: &mut dyn FnMut(&mut Expr) -> Result<(), String>,
    ) -> Result<(), (usize, String)> {
        let on_point = |p: &mut Point, f: &mut dyn FnMut(&mut Expr) -> Result<(), String>| {
            for e in [&mut p.x, &mut p.y] {
                let line = e.line;
                f(e).map_err(|m| (line, m))?;
            }
            Ok::<(), (usize, String)>(())
        };
        for role in &mut self.roles {
            match &mut role.choose {
                Choose::ClosestTo(p)
                | Choose::Unum {
                    fallback: Some(p), ..
                } => on_point(p, f)?,
                Choose::Unum { fallback: None, .. } => {}
            }
        }
        for step in &mut self.steps {
            for ra in &mut step.actions {
                match &mut ra.action {
                    Action::MoveTo { at, heading, .. } => {
                        on_point(at, f)?;
                        if let Heading::Degrees(e) = heading {
                            let line = e.line;
                            f(e).map_err(|m| (line, m))?;
                        }
                    }
                    Action::PassTo {
                        target: PassTarget::Point(p),
                        ..
                    }
                    | Action::KickAtGoal { target: p, .. }
                    | Action::Dribble { to: p } => on_point(p, f)?,
                    Action::PassTo { .. } | Action::Wait | Action::Crouch | Action::Mark { .. } => {
                    }
                }
            }
        }
        Ok(())
    }

    /// Every approach reference, for binding parameters.
    pub fn approaches_mut(&mut self) -> impl Iterator<Item = (&mut Approach, usize)> {
        self.steps
            .iter_mut()
            .flat_map(|s| s.actions.iter_mut())
            .filter_map(|ra| match &mut ra.action {
                Action::PassTo { approach, .. } | Action::KickAtGoal { approach, .. } => {
                    Some((approach, ra.line))
                }
                _ => None,
            })
    }
}
