//! Angles: the one wrap into (-pi, pi] that headings, bearings and joint
//! angles share.

use std::f64::consts::PI;

/// `a` wrapped into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_into_the_half_open_range() {
        for (a, want) in [
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (1.5 * PI, -0.5 * PI),
            (-1.5 * PI, 0.5 * PI),
            (7.0, 7.0 - 2.0 * PI),
            (0.5 - 4.0 * PI, 0.5),
            (-0.5, -0.5),
        ] {
            assert!(
                (wrap_angle(a) - want).abs() < 1e-12,
                "{a}: {}",
                wrap_angle(a)
            );
        }
    }
}
