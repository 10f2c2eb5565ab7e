//! The data files a player reads (`nao3d player --data DIR`): every
//! tunable of its skills and strategy, its motions and setplays. The
//! trainer's fielded players load the same [`PlayerData`], so a benched
//! player is the player of a match.

use std::path::Path;

use super::brain::Brain;
use crate::protocol::RobotType;
use crate::setplay::bind::BoundSetplay;
use crate::skills::getup::{GetUpMotions, GetUpParams};
use crate::skills::joint_control::JointControlGains;
use crate::skills::kick::{KickParameterSet, LongKickMotion};
use crate::skills::stand::StandPose;
use crate::skills::walk::{WalkParameterSet, WalkToParams};
use crate::strategy::behaviour::BehaviourParams;
use crate::strategy::formation::BeamFormation;
use crate::strategy::Order;

/// The data files our players read: everything `nao3d player --data DIR`
/// reads (that command builds its brain with [`PlayerData::brain`] too, so
/// a fielded player is the player of a match).
#[derive(Debug, Clone)]
pub struct PlayerData {
    pub stand: StandPose,
    pub formation: BeamFormation,
    pub walk: WalkParameterSet,
    pub kick: KickParameterSet,
    /// The long keyframe kick, `DIR/motions/kick_long.toml` and the types'
    /// own `DIR/motions/kick_long.typeN.toml`.
    pub long_kick: LongKickMotion,
    pub joint_control: JointControlGains,
    pub walk_to: WalkToParams,
    pub behaviour: BehaviourParams,
    /// Fall handling: `DIR/motions/` get-ups and `DIR/params/getup.toml`.
    pub getup: (GetUpMotions, GetUpParams),
    /// The setplays the players run (`DIR/setplays/`, each bound to the
    /// definition beside it); a kick-off trial puts the declared setplay
    /// bound with its definition here, a skill bench none.
    pub setplays: Vec<BoundSetplay>,
    /// A fixed order for every player (skill benches), in place of
    /// strategy's.
    pub order: Option<Order>,
}

impl PlayerData {
    /// Reads `DIR/params/*.toml`, `DIR/formations/beam.toml`,
    /// `DIR/motions/` and `DIR/setplays/`; the first bad file is the error
    /// (`file:line: what is wrong`).
    pub fn load(dir: &Path) -> Result<PlayerData, String> {
        let s = |e: &dyn std::fmt::Display| e.to_string();
        let params = |name: &str| dir.join("params").join(name);
        Ok(PlayerData {
            stand: StandPose::load(&params("stand.toml")).map_err(|e| s(&e))?,
            formation: BeamFormation::load(&dir.join("formations/beam.toml")).map_err(|e| s(&e))?,
            walk: WalkParameterSet::load(&params("walk.toml")).map_err(|e| s(&e))?,
            kick: KickParameterSet::load(&params("kick.toml")).map_err(|e| s(&e))?,
            long_kick: LongKickMotion::load(&dir.join("motions")).map_err(|e| e.join("\n"))?,
            joint_control: JointControlGains::load(&params("joint_control.toml"))
                .map_err(|e| s(&e))?,
            walk_to: WalkToParams::load(&params("walk_to.toml")).map_err(|e| s(&e))?,
            behaviour: BehaviourParams::load(&params("behaviour.toml")).map_err(|e| s(&e))?,
            getup: (
                GetUpMotions::load(&dir.join("motions")).map_err(|e| e.join("\n"))?,
                GetUpParams::load(&params("getup.toml")).map_err(|e| s(&e))?,
            ),
            setplays: crate::setplay::load_setplays(&dir.join("setplays")).map_err(|e| s(&e))?,
            order: None,
        })
    }

    /// The brain of player `unum` of `team` with these data files (and
    /// [`Self::order`] in place of strategy's when set).
    pub fn brain(&self, robot_type: RobotType, unum: u8, team: &str) -> Brain {
        let mut brain = Brain::new(robot_type, unum, self.stand.clone(), self.formation.clone())
            .with_team(team)
            .with_walk_parameters(&self.walk)
            .with_kick_parameters(&self.kick, &self.walk)
            .with_long_kick(self.long_kick.clone())
            .with_joint_control(self.joint_control)
            .with_walk_to(self.walk_to)
            .with_behaviour(self.behaviour)
            .with_getup(self.getup.0.clone(), self.getup.1);
        if !self.setplays.is_empty() {
            brain = brain.with_setplays(self.setplays.clone());
        }
        if let Some(order) = self.order {
            brain.set_order(order);
        }
        brain
    }
}
