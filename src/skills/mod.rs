//! How to move: joint control, poses, keyframe motions, get-ups, walk and
//! kicks, producing joint targets from commands and the body state.

pub mod getup;
pub mod joint_control;
pub mod keyframe;
pub mod kick;
pub mod leg_geometry;
pub mod leg_kinematics;
pub mod pose;
pub mod stand;
pub mod walk;
