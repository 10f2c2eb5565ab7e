//! Omnidirectional IK kicks after thesis §2.3.1.1: the kicking foot follows
//! a planned path through the ball toward the wanted direction
//! ([`path`]), the leg IK turns it into joints each cycle and the support
//! side balances ([`skill`]); passes scale the swing by a distance mapping
//! fitted on the live server ([`parameters`], `params/kick.toml`); the long
//! kick is a keyframe motion that swings the whole leg at full speed
//! ([`long_kick`], `motions/kick_long.toml`, or a type's own
//! `kick_long.typeN.toml`); the approach walks into the §4.4 tolerances
//! ([`approach`]); [`behaviour`] runs approach and kick for one order
//! (the long kick optionally after a walked run-up, [`run_up`]);
//! [`choice`] tells strategy what to expect of each kick.

pub mod approach;
pub mod behaviour;
pub mod choice;
pub mod contact_speed;
pub mod long_kick;
pub mod parameters;
pub mod path;
pub mod run_up;
pub mod skill;
pub mod step_fit;

pub use behaviour::{KickBehaviour, KickOrder};
pub use long_kick::LongKickMotion;
pub use parameters::{KickParameterSet, KickParameters};
pub use skill::{KickKind, KickSkill};
