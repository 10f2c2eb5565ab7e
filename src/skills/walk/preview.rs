//! ZMP preview control of the cart-table model (Kajita et al., "Biped
//! walking pattern generation by using preview control of zero-moment
//! point", ICRA 2003, §III; the integral-action form of Katayama et al.
//! 1985 as used there, eq. 10-13).
//!
//! Per horizontal axis the centre of mass is a cart on a table of height
//! `z_c` (the 3D linear inverted pendulum with constant height): state
//! `X = [x, x', x'']`, input the jerk, output the ZMP `p = x - z_c/g x''`.
//! Given the ZMP reference over the next `N` cycles, the controller chooses
//! the jerk that keeps the ZMP on it, so the CoM moves early, before each
//! step, as a walking human's does.

use nalgebra::{Matrix3, Matrix4, RowVector3, RowVector4, Vector3, Vector4};

/// Gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// The discrete cart-table model and its preview gains.
#[derive(Debug, Clone)]
pub struct PreviewController {
    a: Matrix3<f64>,
    b: Vector3<f64>,
    c: RowVector3<f64>,
    /// Gain on the summed tracking error.
    gain_integral: f64,
    /// State feedback gain.
    gain_state: RowVector3<f64>,
    /// Preview gains on the reference j = 1..=N cycles ahead.
    gain_preview: Vec<f64>,
    dt: f64,
}

/// One axis of the cart: its state and the summed ZMP error.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CartState {
    /// Position, velocity, acceleration of the CoM.
    pub x: Vector3<f64>,
    /// Sum of (ZMP - reference) so far (integral action).
    pub error_sum: f64,
}

impl CartState {
    /// A cart at rest at `position`.
    pub fn at_rest(position: f64) -> CartState {
        CartState {
            x: Vector3::new(position, 0.0, 0.0),
            error_sum: 0.0,
        }
    }
}

impl PreviewController {
    /// Gains for a cycle of `dt` seconds, CoM height `com_height`, a preview
    /// of `horizon` cycles, tracking weight `q` and jerk weight `r`.
    pub fn new(dt: f64, com_height: f64, horizon: usize, q: f64, r: f64) -> PreviewController {
        let a = Matrix3::new(1.0, dt, dt * dt / 2.0, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
        let b = Vector3::new(dt * dt * dt / 6.0, dt * dt / 2.0, dt);
        let c = RowVector3::new(1.0, 0.0, -com_height / GRAVITY);
        // Augmented system with the output error as the first state.
        let ca = c * a;
        let cb = (c * b)[0];
        let mut at = Matrix4::zeros();
        at[(0, 0)] = 1.0;
        for j in 0..3 {
            at[(0, j + 1)] = ca[j];
            for i in 0..3 {
                at[(i + 1, j + 1)] = a[(i, j)];
            }
        }
        let bt = Vector4::new(cb, b[0], b[1], b[2]);
        let it = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let mut qt = Matrix4::zeros();
        qt[(0, 0)] = q;
        // Discrete algebraic Riccati equation by fixed-point iteration.
        let mut p = qt;
        for _ in 0..10_000 {
            let s = r + (bt.transpose() * p * bt)[0];
            let next = at.transpose() * p * at
                - (at.transpose() * p * bt) * (bt.transpose() * p * at) / s
                + qt;
            let diff = (next - p).abs().max();
            p = next;
            if diff < 1e-12 * p.abs().max().max(1.0) {
                break;
            }
        }
        let s = r + (bt.transpose() * p * bt)[0];
        let k: RowVector4<f64> = (bt.transpose() * p * at) / s;
        let ac = at - bt * k;
        let mut x = -(ac.transpose() * p * it);
        let mut gain_preview = Vec::with_capacity(horizon);
        for _ in 0..horizon {
            gain_preview.push((bt.transpose() * x)[0] / s);
            x = ac.transpose() * x;
        }
        PreviewController {
            a,
            b,
            c,
            gain_integral: k[0],
            gain_state: RowVector3::new(k[1], k[2], k[3]),
            gain_preview,
            dt,
        }
    }

    /// Cycles of preview the controller uses.
    pub fn horizon(&self) -> usize {
        self.gain_preview.len()
    }

    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The ZMP of a cart state.
    pub fn zmp(&self, state: &CartState) -> f64 {
        (self.c * state.x)[0]
    }

    /// Advances one cycle. `reference(j)` is the ZMP reference `j` cycles
    /// ahead (j = 0 is now, 1..=horizon the preview).
    pub fn step(&self, state: &mut CartState, reference: impl Fn(usize) -> f64) {
        let zmp = self.zmp(state);
        state.error_sum += zmp - reference(0);
        let mut preview = 0.0;
        for (j, g) in self.gain_preview.iter().enumerate() {
            preview += g * reference(j + 1);
        }
        let jerk = -self.gain_integral * state.error_sum - (self.gain_state * state.x)[0] - preview;
        state.x = self.a * state.x + self.b * jerk;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller() -> PreviewController {
        PreviewController::new(0.02, 0.25, 80, 1.0, 1e-6)
    }

    #[test]
    fn preview_gains_decay() {
        let c = controller();
        let g = &c.gain_preview;
        assert!(g[0].abs() > 10.0 * g[g.len() - 1].abs(), "{:?}", &g[..5]);
    }

    #[test]
    fn tracks_a_step_in_the_zmp_reference_and_moves_early() {
        let c = controller();
        let mut s = CartState::at_rest(0.0);
        let step_at = 100;
        let reference = |k: usize| if k >= step_at { 0.1 } else { 0.0 };
        let mut moved_before = false;
        let mut zmps = Vec::new();
        for k in 0..300 {
            c.step(&mut s, |j| reference(k + j));
            zmps.push(c.zmp(&s));
            if k < step_at && s.x[0] > 0.005 {
                moved_before = true;
            }
        }
        assert!(moved_before, "the CoM starts moving before the ZMP step");
        assert!(
            (s.x[0] - 0.1).abs() < 1e-3,
            "CoM settles over the new ZMP: {}",
            s.x[0]
        );
        assert!(s.x[1].abs() < 1e-3);
        // ZMP follows the reference closely away from the step
        for (k, z) in zmps.iter().enumerate() {
            if !(step_at - 30..step_at + 30).contains(&k) {
                assert!((z - reference(k + 1)).abs() < 0.01, "k={k} zmp={z}");
            }
        }
    }

    #[test]
    fn obeys_the_cart_table_equation() {
        // p = x - z_c/g x'' must hold for the state the integration produces
        let c = controller();
        let mut s = CartState::at_rest(0.0);
        let mut xs = Vec::new();
        for k in 0..200 {
            c.step(&mut s, |j| if (k + j) % 50 < 25 { 0.05 } else { -0.05 });
            xs.push((s.x[0], s.x[2], c.zmp(&s)));
        }
        for w in xs.windows(3) {
            let acc_fd = (w[2].0 - 2.0 * w[1].0 + w[0].0) / (0.02 * 0.02);
            assert!((acc_fd - w[1].1).abs() < 0.5, "{acc_fd} vs {}", w[1].1);
            let zmp = w[1].0 - 0.25 / GRAVITY * w[1].1;
            assert!((zmp - w[1].2).abs() < 1e-12);
        }
    }
}
