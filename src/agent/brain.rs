//! The per-cycle decision of one player, between perception and action.
//!
//! For now: keep the last joint angles and the game state, beam to the
//! player's kick-off position when beaming is allowed, and hold the
//! standing pose through the joint controller. The world model
//! ([`crate::world::World`]) is updated every cycle and told of the own
//! beams; strategy and skills replace the other pieces as they land.

use std::path::Path;

use serde::Deserialize;

use crate::protocol::{Action, Beam, Joints, Perception, RobotType, Side};
use crate::skills::joint_control::{velocity_commands, JointControlGains};
use crate::skills::stand::StandPose;
use crate::world::{World, WorldConfig};

/// Kick-off positions (own-team frame) by unum, from `formations/beam.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamFormation {
    /// `[x, y, rotation_deg]` for unums 1..=11, in order.
    pub positions: Vec<[f64; 3]>,
}

/// The built-in copy of `formations/beam.toml`.
pub const DEFAULT_BEAM_TOML: &str = include_str!("../../formations/beam.toml");

impl BeamFormation {
    pub fn builtin() -> BeamFormation {
        toml::from_str(DEFAULT_BEAM_TOML).unwrap_or(BeamFormation {
            positions: Vec::new(),
        })
    }

    pub fn load(path: &Path) -> Result<BeamFormation, crate::agent::config::ConfigError> {
        let f: BeamFormation = crate::agent::config::load_toml(path)?;
        f.validate(path)?;
        Ok(f)
    }

    fn validate(&self, path: &Path) -> Result<(), crate::agent::config::ConfigError> {
        let bad = |message: String| crate::agent::config::ConfigError::Invalid {
            path: path.to_owned(),
            line: 1,
            message,
        };
        if self.positions.len() != 11 {
            return Err(bad(format!(
                "positions: {} entries, one per unum 1..11 expected",
                self.positions.len()
            )));
        }
        for (k, [x, y, r]) in self.positions.iter().enumerate() {
            let finite = x.is_finite() && y.is_finite() && r.is_finite();
            if !finite || !(-15.0..=0.0).contains(x) || y.abs() > 10.0 {
                return Err(bad(format!(
                    "positions[{k}]: ({x}, {y}) is not in the own half"
                )));
            }
        }
        Ok(())
    }

    pub fn position(&self, unum: u8) -> Option<Beam> {
        let [x, y, rotation_deg] = *self.positions.get(usize::from(unum).checked_sub(1)?)?;
        Some(Beam { x, y, rotation_deg })
    }
}

/// One player's state and decisions.
pub struct Brain {
    robot_type: RobotType,
    requested_unum: u8,
    unum: Option<u8>,
    side: Option<Side>,
    play_mode: String,
    joint_angles: Joints<Option<f64>>,
    stand: Joints<Option<f64>>,
    gains: JointControlGains,
    formation: BeamFormation,
    beamed_in_mode: bool,
    action: Action,
    /// What the team knows, updated by every perception.
    pub world: World,
}

impl Brain {
    pub fn new(
        robot_type: RobotType,
        unum: u8,
        stand: StandPose,
        formation: BeamFormation,
    ) -> Brain {
        Brain {
            robot_type,
            requested_unum: unum,
            unum: None,
            side: None,
            play_mode: String::new(),
            joint_angles: Joints::default(),
            stand: stand.targets(),
            gains: JointControlGains::default(),
            formation,
            beamed_in_mode: false,
            action: Action::default(),
            world: World::new(WorldConfig {
                robot_type: Some(robot_type),
                unum: Some(unum),
                ..WorldConfig::default()
            }),
        }
    }

    /// Our team name, so that the world tells teammates from opponents.
    pub fn set_team_name(&mut self, name: &str) {
        self.world.game.team_name = Some(name.to_owned());
    }

    /// Our unum and side, once the server has told them.
    pub fn identity(&self) -> Option<(u8, Side)> {
        Some((self.unum?, self.side?))
    }

    pub fn play_mode(&self) -> &str {
        &self.play_mode
    }

    pub fn perceive(&mut self, p: &Perception<'_>) {
        self.world.update(p);
        for (j, a) in p.joints.iter() {
            if a.is_some() {
                self.joint_angles[j] = *a;
            }
        }
        if let Some(gs) = &p.game_state {
            if let Some(u) = gs.unum {
                self.unum = Some(u);
            }
            if let Some(s) = gs.side {
                self.side = Some(s);
            }
            if let Some(pm) = gs.play_mode {
                if pm != self.play_mode {
                    self.play_mode.clear();
                    self.play_mode.push_str(pm);
                    self.beamed_in_mode = false;
                }
            }
        }
    }

    fn beam_allowed(&self) -> bool {
        matches!(
            self.play_mode.as_str(),
            "BeforeKickOff" | "Goal_Left" | "Goal_Right"
        )
    }

    /// Appends this cycle's effector commands.
    pub fn act(&mut self, out: &mut String) {
        self.action.joint_speeds = velocity_commands(
            self.robot_type,
            self.gains,
            &self.joint_angles,
            &self.stand,
            None,
        );
        self.action.beam = None;
        if self.beam_allowed() && !self.beamed_in_mode && self.identity().is_some() {
            let unum = self.unum.unwrap_or(self.requested_unum);
            self.action.beam = self.formation.position(unum);
            self.beamed_in_mode = true;
            if let Some(b) = &self.action.beam {
                self.world.beamed(b.x, b.y, b.rotation_deg);
            }
        }
        self.action.encode(self.robot_type, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::parse;

    fn brain() -> Brain {
        Brain::new(
            RobotType::new(0).unwrap(),
            3,
            StandPose::builtin(),
            BeamFormation::builtin(),
        )
    }

    #[test]
    fn builtin_formation_is_valid() {
        let f: BeamFormation = toml::from_str(DEFAULT_BEAM_TOML).unwrap();
        f.validate(Path::new("formations/beam.toml")).unwrap();
    }

    #[test]
    fn beams_once_per_beam_mode_and_only_then() {
        let mut b = brain();
        let mut out = String::new();
        b.perceive(
            &parse(b"(GS (unum 3) (team left) (t 0.00) (pm BeforeKickOff))(HJ (n hj1) (ax 0.00))")
                .unwrap(),
        );
        b.act(&mut out);
        assert!(out.contains("(beam "), "{out}");
        out.clear();
        b.act(&mut out);
        assert!(!out.contains("(beam "), "{out}");
        b.perceive(&parse(b"(GS (t 1.00) (pm PlayOn))").unwrap());
        out.clear();
        b.act(&mut out);
        assert!(!out.contains("(beam "));
        b.perceive(&parse(b"(GS (t 9.00) (pm Goal_Right))").unwrap());
        out.clear();
        b.act(&mut out);
        assert!(out.contains("(beam "));
    }

    #[test]
    fn no_beam_before_the_side_is_known() {
        let mut b = brain();
        let mut out = String::new();
        b.perceive(&parse(b"(GS (t 0.00) (pm BeforeKickOff))").unwrap());
        b.act(&mut out);
        assert!(!out.contains("(beam "));
    }

    #[test]
    fn drives_measured_joints_toward_the_stand_pose() {
        let mut b = brain();
        let mut out = String::new();
        b.perceive(&parse(b"(HJ (n llj4) (ax 0.00))(HJ (n hj1) (ax 0.00))").unwrap());
        b.act(&mut out);
        // the knee bends (negative), the head is already at its target
        assert!(out.contains("(lle4 -"), "{out}");
        assert!(out.contains("(he1 0)"), "{out}");
    }
}
