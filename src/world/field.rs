//! Field geometry of rcssserver3d 0.7.2 (protocol.md §6), own-team frame:
//! own goal at -x.

/// Half the field length (x from -15 to 15), metres.
pub const HALF_LENGTH: f64 = 15.0;
/// Half the field width (y from -10 to 10), metres.
pub const HALF_WIDTH: f64 = 10.0;
/// Half the goal mouth width, metres.
pub const GOAL_HALF_WIDTH: f64 = 1.05;
/// Goal depth behind the goal line, metres.
pub const GOAL_DEPTH: f64 = 0.6;
/// Height of the goal's crossbar, metres.
pub const GOAL_HEIGHT: f64 = 0.8;
/// Penalty area: x from 13.2 to 15 (either end), |y| <= 3.
pub const PENALTY_AREA_DEPTH: f64 = 1.8;
pub const PENALTY_AREA_HALF_WIDTH: f64 = 3.0;
/// Centre circle radius, metres.
pub const CENTER_CIRCLE_RADIUS: f64 = 2.0;
/// Ball radius, metres.
pub const BALL_RADIUS: f64 = 0.042;

/// Whether a point (x, y) lies on the field, lines included.
pub fn is_on_field(x: f64, y: f64) -> bool {
    x.abs() <= HALF_LENGTH && y.abs() <= HALF_WIDTH
}

#[cfg(test)]
mod tests {
    #[test]
    fn field_bounds() {
        assert!(super::is_on_field(15.0, -10.0));
        assert!(!super::is_on_field(15.01, 0.0));
        assert!(!super::is_on_field(0.0, 10.5));
    }
}
