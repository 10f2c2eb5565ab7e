//! The vision's calibration offset, estimated from the robot's own limbs.
//!
//! rcssserver3d 0.7.2 adds one fixed error to every point an agent sees:
//! `RestrictedVisionPerceptor::SetNoiseParams` draws `mError`, each axis
//! uniform in ±0.005 m, once per agent, and `DynamicAxisPercept` adds it to
//! every object's position relative to the camera in the world frame
//! before turning it into the camera's angles (the server's
//! `plugin/soccer/restrictedvisionperceptor/restrictedvisionperceptor.cpp`,
//! with `addNoise true` in `rsg/agent/nao/naoneckhead.rsg`). Far
//! landmarks hardly notice 5 mm; a kick does: the ball's place along the
//! kicking foot decides the long kick's loft, and the offset alone spreads
//! it with a standard deviation of 2.9 mm (5 mm / √3) from one connection
//! to the next, as the kick bench measured (docs/BENCHMARKS.md, issue 7,
//! session 18: the true ball-to-toe distance, sd 2.9 mm).
//!
//! The agent also sees its own lower arms and feet (the server's "exclude
//! node of self" is commented out; protocol.md §5), with the same offset. Forward
//! kinematics says where they really are, so each sighting measures the
//! offset. Only the two angles are used: the distance comes rounded to
//! 0.01 m, coarse next to 0.19 m to an arm, while the angles come to
//! 0.01 deg with noise of 0.12-0.15 deg (about 0.4 mm at an arm's
//! distance). A sighting at direction `u` (the kinematic one, unit) of a
//! part `d` away measures the offset's component across the line of sight,
//! `P e_cam ≈ d P w` with `P = I - u uᵀ` and `w` the seen direction; parts
//! in two directions fix all three axes. The estimate is the weighted
//! least-squares offset in the team frame over every sighting of the
//! connection, with a prior of the server's spread.

use nalgebra::{Matrix3, Vector3};

use crate::protocol::Polar;

/// Standard deviation of the server's offset per axis: uniform in ±0.005 m.
pub const PRIOR_SIGMA: f64 = 0.005 / 1.732_050_807_568_877_2;
/// Angle noise of a sighting, rad (the server's sigma for the horizontal
/// angle, 0.1480 deg, the larger of the two).
const ANGLE_SIGMA: f64 = 0.1480 * std::f64::consts::PI / 180.0;
/// What the kinematic model may be off by at a limb, m.
const MODEL_SIGMA: f64 = 0.001;
/// A sighting this far across its line of sight from the current estimate
/// is not the own limb where the model says (m): the offset itself is at
/// most 8.7 mm long (±5 mm an axis), the angle noise at an arm 0.4 mm.
const GATE: f64 = 0.010;
/// The estimate never leaves the server's box (±5 mm an axis) by more than
/// this, m.
const BOX: f64 = 0.006;
/// Parts nearer than this or farther than this are not used, m (the server
/// drops points within 0.1 m; an own limb is within 0.6 m of the camera).
const NEAREST: f64 = 0.1;
const FARTHEST: f64 = 0.7;

/// The estimate of the server's calibration offset (team frame, m).
#[derive(Debug, Clone, PartialEq)]
pub struct VisionOffset {
    /// Information matrix and vector of the least-squares estimate, prior
    /// included.
    info: Matrix3<f64>,
    vector: Vector3<f64>,
    offset: Vector3<f64>,
    sightings: usize,
    rejected: usize,
}

impl Default for VisionOffset {
    fn default() -> Self {
        VisionOffset {
            info: Matrix3::identity() / (PRIOR_SIGMA * PRIOR_SIGMA),
            vector: Vector3::zeros(),
            offset: Vector3::zeros(),
            sightings: 0,
            rejected: 0,
        }
    }
}

impl VisionOffset {
    /// The estimated offset in the team frame, m: what the server added to
    /// every seen point's position relative to the camera.
    pub fn offset(&self) -> Vector3<f64> {
        self.offset
    }

    /// Sightings used and sightings rejected by the gate.
    pub fn sightings(&self) -> (usize, usize) {
        (self.sightings, self.rejected)
    }

    /// One sighting of an own limb: `seen` as the vision reported it,
    /// `predicted` the limb's centre in the camera frame by forward
    /// kinematics, `camera_rot` the camera's rotation in the team frame.
    /// Returns whether it was used.
    pub fn observe(
        &mut self,
        seen: &Polar,
        predicted: &Vector3<f64>,
        camera_rot: &Matrix3<f64>,
    ) -> bool {
        let d = predicted.norm();
        if !(NEAREST..=FARTHEST).contains(&d)
            || !seen.azimuth.is_finite()
            || !seen.elevation.is_finite()
        {
            return false;
        }
        let u = predicted / d;
        let w = Polar {
            distance: 1.0,
            ..*seen
        }
        .to_camera_cartesian();
        let across = Matrix3::identity() - u * u.transpose();
        // the offset across the line of sight, camera frame
        let z = across * w * d;
        let expected = across * camera_rot.transpose() * self.offset;
        if (z - expected).norm() > GATE {
            self.rejected += 1;
            return false;
        }
        let sigma2 = (ANGLE_SIGMA * d).powi(2) + MODEL_SIGMA * MODEL_SIGMA;
        let weight = 1.0 / sigma2;
        // z = P Rᵀ e: normal equations in the team frame
        let a = camera_rot * across * camera_rot.transpose();
        self.info += a * weight;
        self.vector += camera_rot * z * weight;
        if let Some(e) = self.info.try_inverse().map(|i| i * self.vector) {
            if e.iter().all(|v| v.is_finite()) {
                self.offset = e.map(|v| v.clamp(-BOX, BOX));
            }
        }
        self.sightings += 1;
        true
    }

    /// A seen point in the camera frame with the offset taken out:
    /// `camera_rot` is the camera's rotation in the team frame.
    pub fn corrected(&self, seen: &Vector3<f64>, camera_rot: &Matrix3<f64>) -> Vector3<f64> {
        seen - camera_rot.transpose() * self.offset
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    /// The polar the server would send for a point at `true_cam` (camera
    /// frame) with the world offset `e`, the camera turned by `rot`; the
    /// distance rounded to 0.01 m as the server prints it.
    fn seen(true_cam: &Vector3<f64>, e: &Vector3<f64>, rot: &Matrix3<f64>) -> Polar {
        let c = true_cam + rot.transpose() * e;
        let d = c.norm();
        Polar {
            distance: (d * 100.0).round() / 100.0,
            azimuth: c.y.atan2(c.x),
            elevation: (c.z / d).asin(),
        }
    }

    fn camera(yaw: f64, pitch: f64) -> Matrix3<f64> {
        *(Rotation3::from_euler_angles(0.0, 0.0, yaw)
            * Rotation3::from_euler_angles(0.0, pitch, 0.0))
        .matrix()
    }

    /// Lower arms and feet where a standing NAO sees them (camera frame).
    const PARTS: [[f64; 3]; 4] = [
        [0.12, 0.10, -0.08],
        [0.12, -0.10, -0.08],
        [0.05, 0.055, -0.45],
        [0.05, -0.055, -0.45],
    ];

    #[test]
    fn finds_the_offset_from_own_limbs_in_a_few_views() {
        let e = Vector3::new(0.0042, -0.0031, 0.0047);
        let mut v = VisionOffset::default();
        for k in 0..60 {
            // the head pans and tilts as it scans
            let rot = camera(f64::from(k % 7) * 0.1 - 0.3, f64::from(k % 5) * 0.1);
            for p in PARTS {
                let p = Vector3::from(p);
                assert!(v.observe(&seen(&p, &e, &rot), &p, &rot));
            }
        }
        let err = v.offset() - e;
        assert!(err.norm() < 2e-4, "{:?} against {:?}", v.offset(), e);
        // and the correction takes it out of a ball's sighting
        let rot = camera(0.2, 0.5);
        let ball = Vector3::new(0.25, 0.02, -0.45);
        let s = seen(&ball, &e, &rot);
        let unrounded = Polar {
            distance: (ball + rot.transpose() * e).norm(),
            ..s
        };
        let fixed = v.corrected(&unrounded.to_camera_cartesian(), &rot);
        assert!((fixed - ball).norm() < 3e-4, "{fixed:?}");
        assert!((unrounded.to_camera_cartesian() - ball).norm() > 4e-3);
    }

    #[test]
    fn one_direction_leaves_its_own_axis_to_the_prior() {
        // only one arm, the head still: the offset along that line of
        // sight is not measured and stays near the prior's 0
        let e = Vector3::new(0.004, 0.004, 0.004);
        let rot = camera(0.0, 0.0);
        let p = Vector3::new(0.12, 0.10, -0.08);
        let mut v = VisionOffset::default();
        for _ in 0..100 {
            v.observe(&seen(&p, &e, &rot), &p, &rot);
        }
        let u = p.normalize();
        let along = v.offset().dot(&u);
        let across = (v.offset() - u * along) - (e - u * e.dot(&u));
        assert!(across.norm() < 3e-4, "{:?}", v.offset());
        assert!(along.abs() < 0.2 * e.dot(&u).abs(), "{along}");
    }

    #[test]
    fn a_sighting_off_the_model_is_gated_and_bad_input_ignored() {
        let e = Vector3::new(-0.003, 0.002, 0.001);
        let rot = camera(0.1, 0.3);
        let mut v = VisionOffset::default();
        for k in 0..30 {
            let p = Vector3::from(PARTS[k % 4]);
            v.observe(&seen(&p, &e, &rot), &p, &rot);
        }
        let before = v.offset();
        // the arm 3 cm from where the model puts it (it hit something)
        let p = Vector3::from(PARTS[0]);
        let moved = p + Vector3::new(0.0, 0.03, 0.0);
        assert!(!v.observe(&seen(&moved, &e, &rot), &p, &rot));
        assert_eq!(v.sightings(), (30, 1));
        assert_eq!(v.offset(), before);
        let nan = Polar {
            distance: 0.2,
            azimuth: f64::NAN,
            elevation: 0.0,
        };
        assert!(!v.observe(&nan, &p, &rot));
        // a part the model puts inside the server's 0.1 m cut
        assert!(!v.observe(&seen(&p, &e, &rot), &(p * 0.3), &rot));
        assert!(v.offset().iter().all(|x| x.is_finite()));
    }
}
