//! How far a ball on the ground is: from the ground plane, within what the
//! printed distance allows.
//!
//! The server prints a seen point's distance to 0.01 m (`%.2f`,
//! protocol.md §5) and its angles to 0.01 deg. A ball at a kicking foot is
//! about 0.5 m from the camera, so the rounding alone moves it by up to
//! 5 mm along the line of sight, about 3 mm along the ground: as much as
//! the long kick's window (docs/BENCHMARKS.md, issue 7, session 21). The
//! angles are good to the server's noise (0.12-0.15 deg, about 1.3 mm
//! there). A ball lying on the ground has its centre one radius above it,
//! and the kinematics say how high the camera is and which way is up, so
//! the line of sight meets that height at one distance. That distance is
//! used where the printed one allows it (its rounding, plus the server's
//! distance noise, 0.0965 % of it, three sigmas), else the nearest end of
//! that interval: a ball in the air or a wrong height estimate never moves
//! the sighting farther than the rounding could have.

use nalgebra::Vector3;

/// Half the printed distance's step, m.
const ROUNDING: f64 = 0.005;
/// The server's distance noise, a fraction of the distance (sigma).
const DISTANCE_NOISE: f64 = 0.000_965;
/// The line of sight must point at least this steeply down (cosine with
/// the down direction) for the ground to decide its length.
const MIN_DOWN: f64 = 0.3;

/// The distance along the unit line of sight `dir` (camera frame) at which
/// a point is `height` above the ground, for a camera `camera_height` above
/// it with `up` the world's up direction in the camera frame (unit);
/// `printed` is the distance the server sent. `None` when the line of sight
/// is too flat or the numbers are not finite.
pub fn ground_distance(
    dir: &Vector3<f64>,
    up: &Vector3<f64>,
    camera_height: f64,
    height: f64,
    printed: f64,
) -> Option<f64> {
    let down = -dir.dot(up);
    if !(down >= MIN_DOWN && camera_height.is_finite() && printed.is_finite()) {
        return None;
    }
    let from_ground = (camera_height - height) / down;
    let slack = ROUNDING + 3.0 * DISTANCE_NOISE * printed;
    from_ground
        .is_finite()
        .then(|| from_ground.clamp(printed - slack, printed + slack))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ball_on_the_ground_gets_its_distance_back_from_the_rounded_one() {
        // camera 0.5 m up, looking 50 deg down at a ball centre 0.042 m up
        let up = Vector3::z();
        let e = 50f64.to_radians();
        let dir = Vector3::new(e.cos(), 0.0, -e.sin());
        let true_d = (0.5 - 0.042) / e.sin();
        let printed = (true_d * 100.0).round() / 100.0;
        assert!((printed - true_d).abs() > 0.001);
        let d = ground_distance(&dir, &up, 0.5, 0.042, printed).unwrap();
        assert!((d - true_d).abs() < 1e-9, "{d} {true_d}");
    }

    #[test]
    fn a_ball_in_the_air_stays_within_the_rounding() {
        let up = Vector3::z();
        let dir = Vector3::new(0.6, 0.0, -0.8);
        // the ball 0.2 m up: the ground says 0.375 m, the print 0.6
        let d = ground_distance(&dir, &up, 0.5, 0.042, 0.6).unwrap();
        assert!(
            (d - (0.6 - ROUNDING - 3.0 * DISTANCE_NOISE * 0.6)).abs() < 1e-12,
            "{d}"
        );
        assert!(d < 0.6 && d > 0.59);
    }

    #[test]
    fn a_flat_or_upward_line_of_sight_or_bad_numbers_give_none() {
        let up = Vector3::z();
        let flat = Vector3::new(1.0, 0.0, -0.1).normalize();
        assert_eq!(ground_distance(&flat, &up, 0.5, 0.042, 4.0), None);
        let upward = Vector3::new(1.0, 0.0, 0.5).normalize();
        assert_eq!(ground_distance(&upward, &up, 0.5, 0.042, 1.0), None);
        let down = Vector3::new(0.6, 0.0, -0.8);
        assert_eq!(ground_distance(&down, &up, f64::NAN, 0.042, 0.6), None);
        assert_eq!(ground_distance(&down, &up, 0.5, 0.042, f64::INFINITY), None);
    }
}
