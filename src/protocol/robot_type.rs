//! The five heterogeneous NAO bodies (protocol.md §3) as the wire sees them.

use super::joints::JointId;

/// Robot types of the heterogeneous NAO, 0..=4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RobotType(u8);

impl RobotType {
    pub const ALL: [RobotType; 5] = [
        RobotType(0),
        RobotType(1),
        RobotType(2),
        RobotType(3),
        RobotType(4),
    ];

    pub const fn new(t: u8) -> Option<RobotType> {
        if t <= 4 {
            Some(RobotType(t))
        } else {
            None
        }
    }

    pub fn id(self) -> u8 {
        self.0
    }

    /// Only type 4 has toe joints.
    pub fn has_toes(self) -> bool {
        self.0 == 4
    }

    /// Whether the body has this joint.
    pub fn has_joint(self, joint: JointId) -> bool {
        !joint.is_toe() || self.has_toes()
    }

    /// Largest speed the server accepts for a joint, rad/s (protocol.md §3:
    /// type 2 has a faster ankle pitch and a slower ankle roll).
    pub fn max_joint_speed(self, joint: JointId) -> f64 {
        match (self.0, joint) {
            (2, JointId::LeftAnklePitch | JointId::RightAnklePitch) => 8.80667,
            (2, JointId::LeftAnkleRoll | JointId::RightAnkleRoll) => 3.47234,
            _ => 6.1395,
        }
    }
}
