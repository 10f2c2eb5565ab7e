//! Team play: situation, SBSP formation targets, DPRE roles, the active
//! player's behaviour. Sees the world, commands skills; never sees joints.
//!
//! [`Strategy::decide`] runs once a cycle after the world update and
//! returns a [`Decision`]: the order for the skills, a beam where the play
//! mode allows it, and a message to say.

pub mod formation;

use crate::protocol::{Beam, SayMessage};
use crate::skills::walk::WalkCommand;
use crate::world::World;

use self::formation::BeamFormation;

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
    /// Fall over on purpose, forward or backward, then let fall handling
    /// get up (the get-up bench): once per order.
    Fall { forward: bool },
}

/// One cycle's decision.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    pub order: Order,
    pub beam: Option<Beam>,
    pub say: Option<SayMessage>,
}

/// One player's strategy state.
#[derive(Debug, Clone)]
pub struct Strategy {
    formation: BeamFormation,
    /// The play mode in which this player last beamed (once per entry into a
    /// beam mode).
    beamed_in: Option<crate::world::game::PlayMode>,
}

impl Strategy {
    pub fn new(formation: BeamFormation) -> Strategy {
        Strategy {
            formation,
            beamed_in: None,
        }
    }

    /// This cycle's decision: beam to the formation's kick-off place once
    /// each time a beam mode begins (the side and unum must be known), and
    /// stand otherwise.
    pub fn decide(&mut self, world: &World) -> Decision {
        let mode = world.game.play_mode();
        let mut beam = None;
        match mode {
            Some(m) if m.allows_beam() => {
                if self.beamed_in != Some(m) && world.game.side.is_some() {
                    if let Some(unum) = world.game.unum {
                        beam = self.formation.position(unum);
                        self.beamed_in = Some(m);
                    }
                }
            }
            _ => self.beamed_in = None,
        }
        Decision {
            order: Order::Stand,
            beam,
            say: None,
        }
    }
}
