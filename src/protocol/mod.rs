//! The wire: server messages into typed [`Perception`]s, [`Action`]s into
//! effector text, and the joint name tables. Nothing else lives here, and
//! nothing here knows of sockets, the world model or skills.

pub mod action;
pub mod joints;
pub mod number;
pub mod parse;
pub mod perception;
pub mod play_mode;
pub mod robot_type;

pub use action::{Action, Beam, SayError, SayMessage};
pub use joints::{JointId, Joints, JOINT_COUNT};
pub use parse::{parse, ParseError};
pub use perception::*;
pub use play_mode::ServerPlayMode;
pub use robot_type::RobotType;
