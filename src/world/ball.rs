//! The ball: position and velocity in the team frame (a Kalman filter on the
//! ground plane), where and when a rolling ball stops, and how long ago it
//! was seen.
//!
//! Rolling model: the speed of a free ball decays exponentially,
//! `v(t) = v0 exp(-t / TAU)`. `TAU` was fitted on the trainer's rolls in
//! `../shared/recordings/scan/*/truth.jsonl` (2.3 m/s to 1.0 m/s in 0.72 s,
//! 1.0 to 0.33 m/s in 1.0 s: a rate of about 1.15 /s; the server's
//! `DragController` linear drag 0.01 on 0.026 kg alone would give 0.38 /s,
//! the rest is rolling contact). So a ball at `p` with velocity `v` stops at
//! `p + v TAU`.

use nalgebra::{Matrix2, Matrix4, Vector2, Vector3, Vector4};

use super::field::BALL_RADIUS;

/// Time constant of the rolling ball's speed decay, s.
pub const TAU: f64 = 1.0 / 1.15;
/// Acceleration noise of the rolling model, m/s² (tuned on the recordings:
/// lower makes a still ball's velocity quieter, kicks reset anyway).
pub const ACCEL_NOISE: f64 = 0.5;
/// Below this speed the ball counts as still, m/s.
pub const STILL_SPEED: f64 = 0.05;

/// A ball measurement in the team frame with its horizontal sigma.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallMeasurement {
    pub pos: Vector3<f64>,
    pub sigma: f64,
    /// The same point relative to the torso (x forward, y left, z up).
    pub relative: Vector3<f64>,
}

/// The ball belief.
#[derive(Debug, Clone, PartialEq)]
pub struct Ball {
    /// x, y, vx, vy in the team frame.
    x: Vector4<f64>,
    p: Matrix4<f64>,
    /// Height of the centre, m.
    pub z: f64,
    /// Last seen position relative to the torso, m.
    pub relative: Option<Vector3<f64>>,
    /// Simulator time of the last sighting and of the last update.
    pub last_seen: Option<f64>,
    pub time: Option<f64>,
    known: bool,
}

impl Default for Ball {
    fn default() -> Self {
        Ball {
            x: Vector4::zeros(),
            p: Matrix4::identity() * 100.0,
            z: BALL_RADIUS,
            relative: None,
            last_seen: None,
            time: None,
            known: false,
        }
    }
}

impl Ball {
    /// Whether the ball was ever seen.
    pub fn known(&self) -> bool {
        self.known
    }

    pub fn position(&self) -> Option<Vector3<f64>> {
        self.known
            .then(|| Vector3::new(self.x[0], self.x[1], self.z))
    }

    pub fn velocity(&self) -> Option<Vector2<f64>> {
        self.known.then(|| Vector2::new(self.x[2], self.x[3]))
    }

    /// Seconds since the ball was last seen at simulator time `now`.
    pub fn time_since_seen(&self, now: f64) -> Option<f64> {
        self.last_seen.map(|t| (now - t).max(0.0))
    }

    /// Where a rolling ball comes to rest, and in how many seconds (the time
    /// until its speed drops under [`STILL_SPEED`]).
    pub fn stop(&self) -> Option<(Vector2<f64>, f64)> {
        let v = self.velocity()?;
        let p = Vector2::new(self.x[0], self.x[1]);
        let s = v.norm();
        if s <= STILL_SPEED {
            return Some((p, 0.0));
        }
        Some((p + v * TAU, TAU * (s / STILL_SPEED).ln()))
    }

    /// Moves the belief to simulator time `now`.
    pub fn predict(&mut self, now: Option<f64>) {
        let dt = match (self.time, now) {
            (Some(a), Some(b)) if b > a && b - a < 1.0 => b - a,
            (Some(_), Some(_)) => 0.0,
            _ => 0.02,
        };
        if now.is_some() {
            self.time = now;
        }
        if !self.known || dt <= 0.0 {
            return;
        }
        let decay = (-dt / TAU).exp();
        let moved = TAU * (1.0 - decay);
        let f = Matrix4::new(
            1.0, 0.0, moved, 0.0, //
            0.0, 1.0, 0.0, moved, //
            0.0, 0.0, decay, 0.0, //
            0.0, 0.0, 0.0, decay,
        );
        self.x = f * self.x;
        // White acceleration noise (bumps, uneven rolls); kicks are caught
        // by the innovation gate in `observe`.
        let q = ACCEL_NOISE * ACCEL_NOISE * dt;
        let qm = Matrix4::from_diagonal(&Vector4::new(
            q * dt * dt / 3.0 + 1e-6,
            q * dt * dt / 3.0 + 1e-6,
            q,
            q,
        ));
        self.p = f * self.p * f.transpose() + qm;
    }

    /// Takes in a sighting.
    pub fn observe(&mut self, m: &BallMeasurement, now: Option<f64>) {
        self.relative = Some(m.relative);
        self.last_seen = now.or(self.time);
        let r = Matrix2::identity() * m.sigma.powi(2);
        let z = Vector2::new(m.pos.x, m.pos.y);
        let ground = (m.pos.z - BALL_RADIUS).abs() < 3.0 * m.sigma + 0.05;
        self.z = if ground { BALL_RADIUS } else { m.pos.z };
        if !self.known {
            self.reset(z, m.sigma);
            return;
        }
        let hx = Vector2::new(self.x[0], self.x[1]);
        let innov = z - hx;
        let s = self.p.fixed_view::<2, 2>(0, 0) + r;
        let Some(s_inv) = s.try_inverse() else {
            self.reset(z, m.sigma);
            return;
        };
        // A kick or a wrong earlier estimate: start over from the sighting.
        if innov.dot(&(s_inv * innov)) > 25.0 {
            self.reset(z, m.sigma);
            return;
        }
        let pht = self.p.fixed_view::<4, 2>(0, 0).into_owned();
        let k = pht * s_inv;
        self.x += k * innov;
        let mut h = nalgebra::Matrix2x4::zeros();
        h[(0, 0)] = 1.0;
        h[(1, 1)] = 1.0;
        self.p = (Matrix4::identity() - k * h) * self.p;
    }

    fn reset(&mut self, z: Vector2<f64>, sigma: f64) {
        self.x = Vector4::new(z.x, z.y, 0.0, 0.0);
        let s2 = sigma * sigma;
        self.p = Matrix4::from_diagonal(&Vector4::new(s2, s2, 4.0, 4.0));
        self.known = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meas(x: f64, y: f64) -> BallMeasurement {
        BallMeasurement {
            pos: Vector3::new(x, y, BALL_RADIUS),
            sigma: 0.02,
            relative: Vector3::new(1.0, 0.0, 0.0),
        }
    }

    #[test]
    fn filter_learns_a_roll_and_predicts_its_stop() {
        let mut b = Ball::default();
        let v0 = 2.0;
        // Exact rolling-model positions every 0.06 s.
        let pos = |t: f64| v0 * TAU * (1.0 - (-t / TAU).exp());
        let mut t = 0.0;
        for _ in 0..10 {
            b.predict(Some(t));
            b.observe(&meas(pos(t), 1.0), Some(t));
            t += 0.06;
        }
        let v = b.velocity().unwrap();
        let expect = v0 * (-(t - 0.06) / TAU).exp();
        assert!((v.x - expect).abs() < 0.25, "{v:?} {expect}");
        let (stop, _) = b.stop().unwrap();
        assert!((stop.x - v0 * TAU).abs() < 0.25, "{stop:?}");
        assert!((stop.y - 1.0).abs() < 0.05);
    }

    #[test]
    fn a_kick_resets_the_filter() {
        let mut b = Ball::default();
        for k in 0..5 {
            b.predict(Some(k as f64 * 0.06));
            b.observe(&meas(0.0, 0.0), Some(k as f64 * 0.06));
        }
        b.predict(Some(0.36));
        b.observe(&meas(3.0, 0.0), Some(0.36));
        assert!((b.position().unwrap().x - 3.0).abs() < 1e-9);
        assert_eq!(b.time_since_seen(1.36), Some(1.0));
    }
}
