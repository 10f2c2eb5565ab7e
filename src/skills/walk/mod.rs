//! Omnidirectional walk on the 3D linear inverted pendulum: footsteps from
//! a walk command ([`footsteps`]), the CoM by ZMP preview control of the
//! cart-table model ([`preview`]), swing-foot paths and both feet as poses
//! in the torso frame ([`engine`]), all tunables in `params/walk.toml`
//! ([`parameters`]). Leg inverse kinematics turns the foot poses into joint
//! angles; the engine itself knows nothing of joints or sockets.

pub mod engine;
pub mod footsteps;
pub mod parameters;
pub mod preview;
pub mod skill;

pub use engine::{WalkEngine, WalkMode, WalkOutput, WalkRequest};
pub use footsteps::{Foot, WalkCommand};
pub use parameters::{WalkParameterSet, WalkParameters};
pub use skill::{WalkSkill, WalkTargets};
